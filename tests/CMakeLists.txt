# Unit and scene tests, all run by ctest.
#
# Every tests/<subsystem>/<name>.cc is one GoogleTest executable
# (test_<subsystem>_<name>) with the common main in tests/main.cc, which traps
# invalid floating-point operations so that a NaN fails loudly. Tests that
# take minutes carry the ctest label "long"; .ci/run excludes that label.
find_package(GTest REQUIRED)

add_library(spall_test_main STATIC main.cc)
target_link_libraries(spall_test_main spall GTest::gtest)
deal_ii_setup_target(spall_test_main)

# Tests listed here run longer than a minute and are left out of CI.
set(SPALL_LONG_TESTS "")

file(GLOB_RECURSE SPALL_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cc)
foreach(source ${SPALL_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(subsystem ${dir} NAME)
  set(target test_${subsystem}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} spall_test_main)
  deal_ii_setup_target(${target})
  add_test(NAME ${subsystem}/${name} COMMAND ${target})
  set_tests_properties(${subsystem}/${name} PROPERTIES
    ENVIRONMENT "SPALL_BINARY=$<TARGET_FILE:spall-bin>;SPALL_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    TIMEOUT 900 SKIP_RETURN_CODE 77)
  if(${subsystem}/${name} IN_LIST SPALL_LONG_TESTS)
    set_tests_properties(${subsystem}/${name} PROPERTIES LABELS long)
  endif()
endforeach()

# The layout: no include cycle between the subsystem folders
# (doc/architecture.md), and the check itself finds a planted one.
find_program(SPALL_PYTHON3 python3 REQUIRED)
add_test(NAME layout/include_layers
  COMMAND ${SPALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_include_layers.py
          ${CMAKE_SOURCE_DIR})
add_test(NAME layout/include_layers_self_test
  COMMAND ${SPALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_include_layers.py
          --self-test)
# benchmarks/scene_summaries.py (results equal between two builds) in a
# smoke run: determinism of one scene, and a planted difference is found.
add_test(NAME benchmarks/scene_summaries
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout/scene_summaries_smoke.sh
          $<TARGET_FILE:spall-bin> ${CMAKE_SOURCE_DIR})
set_tests_properties(benchmarks/scene_summaries PROPERTIES TIMEOUT 300)

# The stability suite: random scenes and hard cases (label "stability").
add_subdirectory(stability)

# Checkpoint and restart (label "checkpoint").
add_subdirectory(checkpoint)

# A random field of a material parameter in a coupled scene (issue 11).
add_test(NAME stochastic/random_field_scene
  COMMAND ${SPALL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/stochastic/random_field_scene.py
          $<TARGET_FILE:spall-bin> ${CMAKE_SOURCE_DIR} random_field_scene)
set_tests_properties(stochastic/random_field_scene PROPERTIES TIMEOUT 120)

# Scene tests driven through the command line (bad input and the like).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/CMakeLists.txt)
  add_subdirectory(scenes)
endif()

# Issue 13's damage must-show at half the spacing too (the notched plate and
# the spalled block as efg, fe and coupled at h and h/2, each within 10 % of
# the others and of itself at h/2): benchmarks/damage_consistency.py --check,
# about 5 minutes on one thread, so label long. The coarse half of it is
# coupling/damage_consistency.
add_test(NAME coupling/damage_consistency_half
  COMMAND ${SPALL_PYTHON3} ${CMAKE_SOURCE_DIR}/benchmarks/damage_consistency.py
          --binary $<TARGET_FILE:spall-bin> --check)
set_tests_properties(coupling/damage_consistency_half PROPERTIES
  LABELS long TIMEOUT 1800)

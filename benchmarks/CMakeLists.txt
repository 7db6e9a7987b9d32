# Throughput and accuracy-cost benchmarks. C++ ones (benchmarks/*.cc) are
# built with the project; the measurements themselves are run by hand, with
# the commands of doc/performance.md and doc/coupling.md.
file(GLOB SPALL_BENCHMARK_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(source ${SPALL_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(benchmark_${name} ${source})
  target_link_libraries(benchmark_${name} spall)
  deal_ii_setup_target(benchmark_${name})
endforeach()

# So that no script rots, ctest runs each in its smoke mode (--smoke: tiny
# sizes, one repeat, seconds; every step of the script, from the runs to the
# parsing of their summaries and the tables and plots it writes), label
# "benchmarks", writing into the build tree. Their numbers measure nothing.
# The scripts that plot need an interpreter with matplotlib (the first of
# /usr/bin/python3 and the configured python3 that has it); without one
# those tests report "skipped" (exit 77), the others run on plain python3.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(SPALL_PLOT_PYTHON "")
foreach(candidate /usr/bin/python3 ${Python3_EXECUTABLE})
  execute_process(COMMAND ${candidate} -c "import matplotlib"
    RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(no_matplotlib EQUAL 0)
    set(SPALL_PLOT_PYTHON ${candidate})
    break()
  endif()
endforeach()

# spall_benchmark_smoke(<script> <python> [arguments...]): the test
# benchmarks/<script>, <script>.py --smoke --binary spall [arguments...].
function(spall_benchmark_smoke script python)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/smoke/${script})
  if(python)
    add_test(NAME benchmarks/${script}
      COMMAND ${python} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py --smoke
        --binary $<TARGET_FILE:spall-bin> ${ARGN})
  else()
    add_test(NAME benchmarks/${script}
      COMMAND sh -c "echo 'no Python interpreter with matplotlib: ${script}.py not run' && exit 77")
  endif()
  file(MAKE_DIRECTORY ${output})
  set_tests_properties(benchmarks/${script} PROPERTIES
    LABELS benchmarks TIMEOUT 300 SKIP_RETURN_CODE 77
    WORKING_DIRECTORY ${output})
endfunction()

spall_benchmark_smoke(step_loop ${Python3_EXECUTABLE} --markdown step_loop.md)
spall_benchmark_smoke(effects_overhead ${Python3_EXECUTABLE})
spall_benchmark_smoke(coupled_cost "${SPALL_PLOT_PYTHON}" --output .)
spall_benchmark_smoke(interface_reflection "${SPALL_PLOT_PYTHON}" --output .)

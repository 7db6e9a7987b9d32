# The stability suite (issue 12, ctest label "stability", run by .ci/run):
# random valid scenes that try to break the solver, and fixed hard cases.
# tests/stability/random_scenes.py documents what a scene draws and what
# passing means; doc/testing.md lists the cases and their measured results.
set(SPALL_STABILITY ${CMAKE_CURRENT_SOURCE_DIR}/random_scenes.py)
set(SPALL_STABILITY_SEED 2026)
set(SPALL_STABILITY_SCENES 50)

add_test(NAME stability/checker_self_test
  COMMAND ${SPALL_PYTHON3} ${SPALL_STABILITY} self-test)
set_tests_properties(stability/checker_self_test PROPERTIES LABELS stability)

math(EXPR last "${SPALL_STABILITY_SCENES} - 1")
foreach(i RANGE ${last})
  string(LENGTH "${i}" digits)
  set(name ${i})
  if(digits EQUAL 1)
    set(name 0${i})
  endif()
  add_test(NAME stability/random_${name}
    COMMAND ${SPALL_PYTHON3} ${SPALL_STABILITY} run
      --spall $<TARGET_FILE:spall-bin> --seed ${SPALL_STABILITY_SEED}
      --index ${i} --work random_${name})
  set_tests_properties(stability/random_${name} PROPERTIES
    LABELS stability TIMEOUT 300)
endforeach()

# spall_stability_case(<name> <random_scenes.py case arguments>...)
function(spall_stability_case name)
  add_test(NAME stability/${name}
    COMMAND ${SPALL_PYTHON3} ${SPALL_STABILITY} case
      --spall $<TARGET_FILE:spall-bin> --work ${name} ${ARGN})
  set_tests_properties(stability/${name} PROPERTIES LABELS stability TIMEOUT 600)
endfunction()

# Particles off the lattice: the jittered mesh (30 % of the cell size), at
# 0.95 of the stable step, about 3,000 steps, each discretisation.
foreach(disc efg fe coupled)
  spall_stability_case(jittered_${disc}
    --scene ${CMAKE_CURRENT_SOURCE_DIR}/jittered_block.prm
    --jittered-mesh 2:40,20:0.2,0.1
    --set "Discretization=${disc}"
    --max-energy-error 0.01 --min-steps 1000)
endforeach()

# Long elastic runs: 1e5 steps of the free vibration of the coupled bar of
# parameter_files/ (its fixed step 2e-6 s to 0.2 s), and of the same bar as
# pure EFG and pure FE.
foreach(disc coupled efg fe)
  spall_stability_case(long_elastic_${disc}
    --scene ${CMAKE_SOURCE_DIR}/parameter_files/free-vibration-coupled.prm
    --set "Discretization=${disc}" --set "Time/End time=0.2"
    --set "Output/Output directory=output" --set "Output/Test mode=true"
    --set "Output/Output interval=0.1" --set "Output/Statistics interval=1000"
    --max-energy-error 0.01 --min-steps 100000)
endforeach()

# A guard that trips on NaN leaves no NaN behind: a pressure that turns
# into NaN at 20 us makes the velocities NaN; the run stops on the
# non-finite guard, and no output (statistics, VTU, summary) holds a NaN,
# the summary reporting the last finite level.
spall_stability_case(non_finite_leaves_no_nan
  --scene ${CMAKE_SOURCE_DIR}/tests/scenes/good/small_box.prm
  --set "Output/Output directory=output"
  --set "Boundary conditions/Pressure boundaries=0"
  "--set=Boundary conditions/Pressure/Function expression=t > 2e-5 ? sqrt(-1) : 1e6"
  --set "Output/Output interval=1e-5" --set "Output/Statistics interval=1"
  --expect-failure "^non-finite velocity component 0 at particle [0-9]+ .*at time 2\\.1[0-9.e+-]+ s, step 11$")

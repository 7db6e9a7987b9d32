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

# spall_benchmark(<test> <script> <python> [arguments...]): the test
# benchmarks/<test>, <script>.py --binary spall [arguments...], run in
# build/benchmarks/<test>/, label "benchmarks".
function(spall_benchmark test script python)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/${test})
  if(python)
    add_test(NAME benchmarks/${test}
      COMMAND ${python} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py
        --binary $<TARGET_FILE:spall-bin> ${ARGN})
  else()
    add_test(NAME benchmarks/${test}
      COMMAND sh -c "echo 'no Python interpreter with matplotlib: ${script}.py not run' && exit 77")
  endif()
  file(MAKE_DIRECTORY ${output})
  set_tests_properties(benchmarks/${test} PROPERTIES
    LABELS benchmarks TIMEOUT 300 SKIP_RETURN_CODE 77
    WORKING_DIRECTORY ${output})
endfunction()

spall_benchmark(step_loop step_loop ${Python3_EXECUTABLE} --smoke
  --markdown step_loop.md)
spall_benchmark(effects_overhead effects_overhead ${Python3_EXECUTABLE}
  --smoke)
# --agree 1,1: the agreement check's code runs; the smoke slab (1 cm cells,
# a 2-cell patch) is too coarse for the three to agree closely.
spall_benchmark(coupled_cost coupled_cost "${SPALL_PLOT_PYTHON}" --smoke
  --agree 1,1 --output . --variants coupled,efg,fe,fe:reduced,coupled:reduced)
spall_benchmark(interface_reflection interface_reflection
  "${SPALL_PLOT_PYTHON}" --smoke --output .)

# A validation run that CI skips (label long, about 3 minutes): the 3D slab of
# parameter_files/slab-impact-zone-3d.prm (129,600 cells) run coupled, efg
# and fe, whose back-face probe must agree (v_z peak and half-peak arrival,
# each of efg and fe against coupled). Measured: peaks efg -1.7 %, fe
# -0.9 to -1.1 % (doc/figures/coupled_cost.md and a run of this test);
# arrivals efg -0.3 %, fe -2.0 %. Bounds 2.5 % and 3 %: the largest
# measured differences with a margin of 0.8 and 1 point.
spall_benchmark(coupled_cost_agreement coupled_cost "${SPALL_PLOT_PYTHON}"
  --repeat 1 --threads 1 --agree 0.025,0.03 --output .)
set_tests_properties(benchmarks/coupled_cost_agreement PROPERTIES
  LABELS long TIMEOUT 1800)

# The Hanchak perforation (axisymmetric): resolution and coupled against
# pure EFG are run by hand (doc/validation.md); the smoke run keeps the
# script alive.
spall_benchmark(hanchak_perforation hanchak_perforation ${Python3_EXECUTABLE}
  --smoke --markdown hanchak_perforation.md)
spall_benchmark(large_deformation large_deformation ${Python3_EXECUTABLE}
  --smoke --markdown large_deformation.md)
# The peer benchmark (doc/performance.md): Spall's side of the LAMMPS
# peridynamic indenter in its smoke mode (3,487 particles, 20 steps; LAMMPS
# is not run in CI).
spall_benchmark(peri_indenter peri_indenter ${Python3_EXECUTABLE} --smoke
  --markdown peri_indenter.md)
# Issue 13's interface scripts: one oblique case at a coarse spacing, and the
# slab comparison at 2 cm cells to 60 us (doc/coupling.md has the real runs).
spall_benchmark(oblique_reflection oblique_reflection ${Python3_EXECUTABLE}
  --angles 30 --waves P --spacing 0.02)
# Issue 10's far field at its own resolution: the reflection at FE/EFG size
# ratios 1 and 2 at 10 far-field cells per pulse (doc/coupling.md has 1, 2, 4
# in 2D and 3D).
spall_benchmark(size_ratio_reflection size_ratio_reflection ${Python3_EXECUTABLE}
  --smoke)
# Issue 10's subcycling: 400 steps of the graded beam with and without it
# (doc/performance.md has the 20,000-step rounds).
spall_benchmark(subcycling subcycling ${Python3_EXECUTABLE} --smoke)
spall_benchmark(slab_coupled_vs_pure slab_coupled_vs_pure ${Python3_EXECUTABLE}
  --smoke)
spall_benchmark(slab_coupled_vs_pure_probe_line slab_coupled_vs_pure
  ${Python3_EXECUTABLE} --probe-line --spacing 0.01 --smoke)
# Issue 13's block-with-hole must-show (curved zone, probes inside and
# outside it, against a pure-FE reference): 2 cm cells, one refinement, 30 us.
spall_benchmark(curved_zone curved_zone ${Python3_EXECUTABLE} --smoke)
# Issue 13's damage must-show (dissipated energy of efg, fe and coupled, at h
# and h/2, for the notched plate and the spalled block): the smoke run at
# each scene's spacing to a fifth of its time, with the plot.
spall_benchmark(damage_consistency damage_consistency "${SPALL_PLOT_PYTHON}"
  --smoke --csv damage_consistency.csv --plot damage_consistency.png)

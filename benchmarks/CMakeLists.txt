# Throughput and accuracy-cost benchmarks: built with the project, never run
# by ctest. See doc/performance.md for the commands.
file(GLOB SPALL_BENCHMARK_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(source ${SPALL_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(benchmark_${name} ${source})
  target_link_libraries(benchmark_${name} spall)
  deal_ii_setup_target(benchmark_${name})
endforeach()

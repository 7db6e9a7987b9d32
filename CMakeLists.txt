# Spall: explicit FE/EFG solver for concrete under projectile impact.
#
# The library libspall holds everything; source/main.cc is the thin command
# line. Sources are collected per subsystem directory so that adding a
# header/source pair needs no edit here.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} ../ ../../ $ENV{DEAL_II_DIR})
if(NOT CMAKE_BUILD_TYPE)
  # deal.II's DEAL_II_INITIALIZE_CACHED_VARIABLES defaults to Debug; timed
  # runs and the test suite want optimised code.
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(spall CXX)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)

file(GLOB_RECURSE SPALL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM SPALL_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

add_library(spall SHARED ${SPALL_SOURCES})
target_include_directories(spall PUBLIC ${CMAKE_SOURCE_DIR}/include)
find_library(GMSH_LIBRARY gmsh REQUIRED)
# CHOLMOD (SuiteSparse, which deal.II's package depends on) factorises the
# velocity constraints: supernodal, with METIS ordering.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
set_property(SOURCE ${CMAKE_SOURCE_DIR}/source/constraints/velocity_constraints.cc
  APPEND PROPERTY INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(spall Eigen3::Eigen TBB::tbb ${GMSH_LIBRARY}
  ${CHOLMOD_LIBRARY})
target_compile_definitions(spall PUBLIC
  SPALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(spall)

add_executable(spall-bin source/main.cc)
set_target_properties(spall-bin PROPERTIES OUTPUT_NAME spall)
target_link_libraries(spall-bin spall)
deal_ii_setup_target(spall-bin)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)

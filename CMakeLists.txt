cmake_minimum_required(VERSION 3.25)
project(grt-kokkos VERSION 0.1.0 DESCRIPTION "Granular Rayleigh-Taylor simulator on Kokkos" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard (17 or 20)")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(GRT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GRT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GRT_BUILD_FUZZERS "Build the libFuzzer targets of the readers, tests/fuzz (clang; docs/fuzzing.md)" OFF)
set(GRT_PRECISION "double" CACHE STRING "Floating-point type of grain and field data (double or float)")
set_property(CACHE GRT_PRECISION PROPERTY STRINGS double float)
set(GRT_SANITIZE "" CACHE STRING "Sanitizers for Debug builds, e.g. address,undefined")
set(GRT_ENABLE_MPI "AUTO" CACHE STRING "Spread ensembles over MPI ranks: AUTO (if MPI is found), ON (required) or OFF")
set_property(CACHE GRT_ENABLE_MPI PROPERTY STRINGS AUTO ON OFF)

# scripts/setup.sh builds Kokkos into GRT_KOKKOS_PREFIX or this default prefix; Kokkos_ROOT
# (CMake or environment) wins over both.
set(GRT_DEFAULT_KOKKOS_PREFIX "/opt/grt-kokkos/kokkos-3.4.1")
find_package(Kokkos 3.4 REQUIRED HINTS "$ENV{GRT_KOKKOS_PREFIX}" "${GRT_DEFAULT_KOKKOS_PREFIX}")
message(STATUS "Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}, devices: ${Kokkos_DEVICES}")

# MPI only in the host-only front end (the ensemble command); the C API, not the C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
if(GRT_ENABLE_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
elseif(GRT_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
set(GRT_HAVE_MPI ${MPI_CXX_FOUND})
message(STATUS "MPI for grt-kokkos ensemble: ${GRT_HAVE_MPI} (GRT_ENABLE_MPI=${GRT_ENABLE_MPI})")

include(GrtCompileOptions)
include(GrtBuildInfo)
include(GrtLayers)

add_subdirectory(kernels)
add_subdirectory(solver)
add_subdirectory(apps)
grt_finish_layers()
if(GRT_BUILD_TESTS OR GRT_BUILD_FUZZERS)
  enable_testing()
endif()
if(GRT_BUILD_TESTS)
  add_subdirectory(tests)  # with tests/fuzz
elseif(GRT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(GRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

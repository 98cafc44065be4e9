# Project-wide warning, precision and sanitizer settings, applied through one interface target
# so that third-party code (Kokkos, GoogleTest) is never compiled with our -Werror.
add_library(grt_options INTERFACE)
add_library(grt::options ALIAS grt_options)
# Every header is included by its path from the source root: "solver/io/output_file.hpp".
target_include_directories(grt_options INTERFACE "${PROJECT_SOURCE_DIR}")

if(NOT GRT_PRECISION MATCHES "^(double|float)$")
  message(FATAL_ERROR "GRT_PRECISION must be double or float, not '${GRT_PRECISION}'")
endif()
target_compile_definitions(grt_options INTERFACE GRT_PRECISION_$<UPPER_CASE:${GRT_PRECISION}>=1)

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(grt_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>
    # The layers are position-independent (cmake/GrtLayers.cmake); this keeps GCC inlining
    # their functions within a file as it does in an executable.
    -fno-semantic-interposition
    $<$<BOOL:${GRT_WARNINGS_AS_ERRORS}>:-Werror>)
endif()

# The host's instruction set: for plain x86-64 (SSE2) GCC compiles the kernels' min, max and |x|
# into data-dependent branches, which mispredict on contact data (the APGD contact pass ran
# 1.4x slower). FMA contraction stays off, so results do not depend on the instruction set.
# Not for CUDA builds, whose kernels nvcc compiles with its own options.
set(GRT_HOST_ARCH "native" CACHE STRING "-march= value for host code (empty: the compiler's default target)")
if(NOT "CUDA" IN_LIST Kokkos_DEVICES AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(grt_options INTERFACE -ffp-contract=off)
  if(GRT_HOST_ARCH)
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag("-march=${GRT_HOST_ARCH}" GRT_HOST_ARCH_SUPPORTED)
    if(GRT_HOST_ARCH_SUPPORTED)
      target_compile_options(grt_options INTERFACE -march=${GRT_HOST_ARCH})
    else()
      message(WARNING "the compiler rejects -march=${GRT_HOST_ARCH}: building for its default target")
    endif()
  endif()
endif()

# -fno-sanitize-recover: the first error a sanitizer finds stops the program (UndefinedBehaviorSanitizer
# would print it and go on), in the tests, the fuzzers and every run alike.
if(GRT_SANITIZE)
  target_compile_options(grt_options INTERFACE -fsanitize=${GRT_SANITIZE} -fno-sanitize-recover=all
                                               -fno-omit-frame-pointer)
  target_link_options(grt_options INTERFACE -fsanitize=${GRT_SANITIZE})
endif()

# The fuzz targets (tests/fuzz): every file of ours gets libFuzzer's coverage instrumentation;
# the fuzz_* programs link libFuzzer itself. Needs a sanitizer runtime (GRT_SANITIZE).
if(GRT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT GRT_SANITIZE)
    message(FATAL_ERROR "GRT_BUILD_FUZZERS needs clang and GRT_SANITIZE (the fuzz preset: clang++-14, address,undefined)")
  endif()
  target_compile_options(grt_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

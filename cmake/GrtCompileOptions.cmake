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

if(GRT_SANITIZE)
  target_compile_options(grt_options INTERFACE -fsanitize=${GRT_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(grt_options INTERFACE -fsanitize=${GRT_SANITIZE})
endif()

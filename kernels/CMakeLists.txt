# Kokkos kernels: headers over Views, generic over the execution space. No I/O, no host-only
# libraries: everything here must also compile for CUDA.
add_library(grt_kernels INTERFACE)
add_library(grt::kernels ALIAS grt_kernels)
target_include_directories(grt_kernels INTERFACE "${PROJECT_SOURCE_DIR}")
target_link_libraries(grt_kernels INTERFACE Kokkos::kokkos grt::options)

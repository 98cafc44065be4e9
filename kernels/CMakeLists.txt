# Kokkos kernels: headers over Views, generic over the execution space. No I/O, no host-only
# libraries: everything here must also compile for CUDA. kernels/types holds the plain types
# that host-only layers share with the kernels (no Kokkos).
grt_add_layer(grt_kernel_types FOLDER kernels/types HOST_ONLY INTERFACE)
add_library(grt::kernel_types ALIAS grt_kernel_types)
grt_add_layer(grt_kernels FOLDER kernels INTERFACE USES grt_kernel_types PUBLIC_LIBS Kokkos::kokkos)
add_library(grt::kernels ALIAS grt_kernels)

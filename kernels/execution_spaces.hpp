#pragma once
// The execution spaces that solver templates defined in .cpp files are compiled for:
// Kokkos::Serial (the tests compare it bitwise with the default space) and the default space,
// and the default host space where neither of those runs on the host. Each is listed once,
// as explicit instantiation requires.
//
// Usage in a .cpp: #define GRT_INSTANTIATE(Space) template class Foo<Space>;
//                  GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)

#include <Kokkos_Core.hpp>

#if defined(KOKKOS_ENABLE_SERIAL)
#define GRT_IMPL_SERIAL_SPACE(X) X(Kokkos::Serial)
#else
#define GRT_IMPL_SERIAL_SPACE(X)
#endif

#if defined(KOKKOS_ENABLE_DEFAULT_DEVICE_TYPE_SERIAL)
#define GRT_IMPL_DEFAULT_SPACE(X)
#else
#define GRT_IMPL_DEFAULT_SPACE(X) X(Kokkos::DefaultExecutionSpace)
#endif

#if !defined(KOKKOS_ENABLE_SERIAL) && !defined(KOKKOS_ENABLE_DEFAULT_DEVICE_TYPE_OPENMP) && \
    !defined(KOKKOS_ENABLE_DEFAULT_DEVICE_TYPE_THREADS) && !defined(KOKKOS_ENABLE_DEFAULT_DEVICE_TYPE_HPX)
#define GRT_IMPL_HOST_SPACE(X) X(Kokkos::DefaultHostExecutionSpace)
#else
#define GRT_IMPL_HOST_SPACE(X)
#endif

#define GRT_FOR_EACH_EXECUTION_SPACE(X) GRT_IMPL_SERIAL_SPACE(X) GRT_IMPL_DEFAULT_SPACE(X) GRT_IMPL_HOST_SPACE(X)

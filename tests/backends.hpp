#pragma once
// Running a check on every backend: Kokkos::Serial (one thread) and the default execution
// space (OpenMP with two threads here, CUDA on a GPU build), without duplicates where the
// default space is Serial.

#include <gtest/gtest.h>
#include <Kokkos_Core.hpp>

#include <type_traits>

namespace grt::test {

#if defined(KOKKOS_ENABLE_SERIAL)
using SerialSpace = Kokkos::Serial;
#else
using SerialSpace = Kokkos::DefaultHostExecutionSpace;
#endif
using DefaultSpace = Kokkos::DefaultExecutionSpace;

inline constexpr bool default_is_serial = std::is_same_v<SerialSpace, DefaultSpace>;

/// For TYPED_TEST_SUITE(Suite, grt::test::ExecutionSpaces): one instance per distinct backend.
using ExecutionSpaces =
    std::conditional_t<default_is_serial, ::testing::Types<DefaultSpace>, ::testing::Types<SerialSpace, DefaultSpace>>;

/// Calls check(space) for Serial and, if different, for the default execution space.
template <class Check>
void on_each_backend(Check&& check) {
  check(SerialSpace());
  if constexpr (!default_is_serial) check(DefaultSpace());
}

}  // namespace grt::test

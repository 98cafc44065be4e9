// GoogleTest main for every test binary: Kokkos is initialised once, before any test, and
// finalised after the last one (Kokkos cannot be re-initialised in one process). Listing the
// tests (CTest's discovery) needs no Kokkos, and must print nothing but the list.

#include <gtest/gtest.h>
#include <Kokkos_Core.hpp>

#include <optional>

int main(int argc, char* argv[]) {
  ::testing::InitGoogleTest(&argc, argv);
  std::optional<Kokkos::ScopeGuard> kokkos;
  if (!::testing::GTEST_FLAG(list_tests)) kokkos.emplace(argc, argv);
  return RUN_ALL_TESTS();
}

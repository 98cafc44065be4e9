// Self-checks of the test harness: Kokkos is up, the default space runs with the thread
// count CTest asks for, and the backend helpers visit every backend.

#include <gtest/gtest.h>
#include <Kokkos_Core.hpp>

#include <cstdlib>
#include <set>
#include <string>

#include "backends.hpp"

TEST(Harness, KokkosIsInitialised) {
  EXPECT_TRUE(Kokkos::is_initialized());
}

TEST(Harness, DefaultSpaceUsesRequestedThreads) {
  const char* requested = std::getenv("OMP_NUM_THREADS");
  if (requested == nullptr) GTEST_SKIP() << "OMP_NUM_THREADS not set (run through ctest)";
#if defined(KOKKOS_ENABLE_OPENMP)
  EXPECT_EQ(Kokkos::OpenMP().concurrency(), std::atoi(requested));
#endif
}

TEST(Harness, OnEachBackendVisitsDistinctSpaces) {
  std::set<std::string> names;
  grt::test::on_each_backend([&](auto space) { names.insert(decltype(space)::name()); });
  EXPECT_EQ(names.size(), grt::test::default_is_serial ? 1u : 2u);
  EXPECT_EQ(names.count(Kokkos::DefaultExecutionSpace::name()), 1u);
}

// Device lambdas live in free functions: nvcc rejects them in gtest's private TestBody().
template <class Space>
long sum_of_indices(long n) {
  long sum = 0;
  Kokkos::parallel_reduce(
      "harness_sum", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(const long i, long& s) { s += i; }, sum);
  return sum;
}

template <class Space>
class HarnessTyped : public ::testing::Test {};
TYPED_TEST_SUITE(HarnessTyped, grt::test::ExecutionSpaces);

// An integer reduction is exact, so every backend must give the closed form n(n-1)/2.
TYPED_TEST(HarnessTyped, IntegerReductionIsExact) {
  const long n = 100003;
  EXPECT_EQ(sum_of_indices<TypeParam>(n), n * (n - 1) / 2);
}

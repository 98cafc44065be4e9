// The deterministic reduction: correct, and bit-identical between Serial (1 thread) and the
// default space (2 OpenMP threads) on data where a thread-dependent order would show.

#include <gtest/gtest.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Random.hpp>

#include <cmath>
#include <vector>

#include "backends.hpp"
#include "kernels/reductions.hpp"

namespace {

// Values spanning 12 decades with random signs: a different summation order changes the
// rounded sum almost surely, so bitwise equality is a real test of a fixed order.
std::vector<double> wide_range_values(std::size_t n) {
  std::vector<double> v(n);
  std::uint64_t state = 12345;
  for (auto& x : v) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double u = double(state >> 11) / double(1ull << 53);
    x = (u < 0.5 ? -1.0 : 1.0) * std::pow(10.0, 12.0 * u - 6.0);
  }
  return v;
}

template <class Space>
Kokkos::View<double*, typename Space::memory_space> to_device(const std::vector<double>& host) {
  Kokkos::View<double*, typename Space::memory_space> v("values", host.size());
  auto mirror = Kokkos::create_mirror_view(v);
  for (std::size_t i = 0; i < host.size(); ++i) mirror(i) = host[i];
  Kokkos::deep_copy(v, mirror);
  return v;
}

// Device lambdas live in free functions: nvcc rejects them in gtest's private TestBody().
template <class Space>
double sum_on(const std::vector<double>& host) {
  auto v = to_device<Space>(host);
  return grt::deterministic_sum<Space>(
      "test_sum", v.extent(0), KOKKOS_LAMBDA(const std::size_t i) { return v(i); });
}

template <class Space>
double constant_sum(std::size_t n) {
  return grt::deterministic_sum<Space>(
      "constant", n, KOKKOS_LAMBDA(std::size_t) { return 1.0; });
}

template <class Space>
double sum_of_indices(std::size_t n) {
  return grt::deterministic_sum<Space>(
      "indices", n, KOKKOS_LAMBDA(const std::size_t i) { return double(i); });
}

}  // namespace

template <class Space>
class Reductions : public ::testing::Test {};
TYPED_TEST_SUITE(Reductions, grt::test::ExecutionSpaces);

TYPED_TEST(Reductions, EmptyRangeSumsToZero) {
  EXPECT_EQ(constant_sum<TypeParam>(0), 0.0);
  EXPECT_EQ(constant_sum<TypeParam>(7), 7.0);
}

// Sum of i over [0, n) is exact in double, including a partial last block.
TYPED_TEST(Reductions, SumOfIndicesIsExact) {
  for (std::size_t n :
       {std::size_t(1), grt::reduction_block_size, grt::reduction_block_size + 1, std::size_t(100001)}) {
    EXPECT_EQ(sum_of_indices<TypeParam>(n), double(n) * double(n - 1) / 2.0) << "n = " << n;
  }
}

TYPED_TEST(Reductions, DotMatchesSequentialBlockedSum) {
  const auto a_host = wide_range_values(50000);
  auto a = to_device<TypeParam>(a_host);
  // The documented order: sequential within blocks, then sequential over blocks.
  double expected = 0.0;
  for (std::size_t b = 0; b < a_host.size(); b += grt::reduction_block_size) {
    double block = 0.0;
    for (std::size_t i = b; i < std::min(a_host.size(), b + grt::reduction_block_size); ++i)
      block += a_host[i] * a_host[i];
    expected += block;
  }
  EXPECT_EQ(grt::dot<TypeParam>(a, a), expected);
}

TEST(ReductionsDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const auto values = wide_range_values(300000);
  const double serial = sum_on<grt::test::SerialSpace>(values);
  const double parallel = sum_on<grt::test::DefaultSpace>(values);
  EXPECT_EQ(serial, parallel);
  // And a second run on the parallel space gives the same bits.
  EXPECT_EQ(parallel, sum_on<grt::test::DefaultSpace>(values));
}

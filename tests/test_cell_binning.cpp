// Cell binning against a serial reference: counts, CSR offsets, and grains listed per cell in
// increasing index, on random and adversarial inputs; bitwise equal between backends.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "backends.hpp"
#include "kernels/cell_binning.hpp"

namespace {

struct HostBins {
  std::vector<int> cell_of_grain, offset, sorted_grain;
};

// Reference: cell of each grain by the same rule, then a stable counting sort.
HostBins reference_bins(const std::vector<double>& xy, const grt::CellGrid& g) {
  const int n = int(xy.size() / 2);
  HostBins r;
  r.offset.assign(g.cell_count() + 1, 0);
  for (int i = 0; i < n; ++i) {
    r.cell_of_grain.push_back(g.cell_of(xy[2 * i], xy[2 * i + 1]));
    ++r.offset[r.cell_of_grain.back() + 1];
  }
  for (int c = 0; c < g.cell_count(); ++c) r.offset[c + 1] += r.offset[c];
  std::vector<int> cursor(r.offset.begin(), r.offset.end() - 1);
  r.sorted_grain.assign(n, -1);
  for (int i = 0; i < n; ++i) r.sorted_grain[cursor[r.cell_of_grain[i]]++] = i;
  return r;
}

template <class Space>
HostBins bins_on(const std::vector<double>& xy, const grt::CellGrid& g) {
  const int n = int(xy.size() / 2);
  Kokkos::View<grt::Real* [2], typename Space::memory_space> pos("pos", n);
  auto h = Kokkos::create_mirror_view(pos);
  for (int i = 0; i < n; ++i) h(i, 0) = grt::Real(xy[2 * i]), h(i, 1) = grt::Real(xy[2 * i + 1]);
  Kokkos::deep_copy(pos, h);
  grt::CellBins<typename Space::memory_space> bins;
  grt::bin_grains<Space>(pos, g, bins);
  auto to_vector = [](auto v) {
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return std::vector<int>(m.data(), m.data() + m.extent(0));
  };
  return {to_vector(bins.cell_of_grain), to_vector(bins.offset), to_vector(bins.sorted_grain)};
}

std::vector<double> random_points(int n, double w, double h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h);
  std::vector<double> xy;
  for (int i = 0; i < n; ++i) xy.push_back(ux(rng)), xy.push_back(uy(rng));
  return xy;
}

template <class Space>
void expect_matches_reference(const std::vector<double>& xy, const grt::CellGrid& g) {
  const auto expected = reference_bins(xy, g);
  const auto got = bins_on<Space>(xy, g);
  EXPECT_EQ(got.cell_of_grain, expected.cell_of_grain);
  EXPECT_EQ(got.offset, expected.offset);
  EXPECT_EQ(got.sorted_grain, expected.sorted_grain);
}

}  // namespace

TEST(CellGrid, CellsAreAtLeastTheRequestedSize) {
  const auto g = grt::CellGrid::for_box(0.056, 0.086, 0.00035);
  EXPECT_EQ(g.nx, 160);
  EXPECT_GE(g.cell_dx_m, 0.00035 * (1 - 1e-12));
  EXPECT_GE(g.cell_dy_m, 0.00035);
  EXPECT_NEAR(g.nx * g.cell_dx_m, 0.056, 1e-15);
  EXPECT_NEAR(g.ny * g.cell_dy_m, 0.086, 1e-15);
  const auto tiny = grt::CellGrid::for_box(1e-3, 1e-3, 1.0);
  EXPECT_EQ(tiny.cell_count(), 1);
}

template <class Space>
class CellBinning : public ::testing::Test {};
TYPED_TEST_SUITE(CellBinning, grt::test::ExecutionSpaces);

TYPED_TEST(CellBinning, RandomGrainsMatchReference) {
  const auto g = grt::CellGrid::for_box(1.0, 2.0, 0.1);
  expect_matches_reference<TypeParam>(random_points(5000, 1.0, 2.0, 7), g);
}

TYPED_TEST(CellBinning, AdversarialInputs) {
  const auto g = grt::CellGrid::for_box(1.0, 1.0, 0.25);  // 4×4 cells, edges at multiples of 0.25
  expect_matches_reference<TypeParam>({}, g);             // no grains
  expect_matches_reference<TypeParam>({0.5, 0.5}, g);     // a single grain
  expect_matches_reference<TypeParam>({0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0}, g);  // on the walls
  expect_matches_reference<TypeParam>({0.25, 0.5, 0.5, 0.75, 0.75, 0.25}, g);        // on cell edges
  expect_matches_reference<TypeParam>({-0.1, 0.5, 1.2, 0.5, 0.5, -3.0}, g);          // outside: edge cells
  std::vector<double> one_cell;  // all grains in one cell, listed in reverse-position order
  for (int i = 0; i < 1000; ++i) one_cell.push_back(0.6 + 1e-4 * (1000 - i)), one_cell.push_back(0.3);
  expect_matches_reference<TypeParam>(one_cell, g);
}

TYPED_TEST(CellBinning, OutsideGrainsLandInEdgeCells) {
  const auto g = grt::CellGrid::for_box(1.0, 1.0, 0.25);
  const auto got = bins_on<TypeParam>({-0.1, 0.5, 1.2, 1.2}, g);
  EXPECT_EQ(got.cell_of_grain[0], 2 * 4 + 0);
  EXPECT_EQ(got.cell_of_grain[1], 3 * 4 + 3);
}

TEST(CellBinningDeterminism, SerialAndDefaultSpaceAgree) {
  const auto g = grt::CellGrid::for_box(0.05, 0.08, 0.0004);
  const auto xy = random_points(100000, 0.05, 0.08, 11);
  const auto a = bins_on<grt::test::SerialSpace>(xy, g);
  const auto b = bins_on<grt::test::DefaultSpace>(xy, g);
  EXPECT_EQ(a.sorted_grain, b.sorted_grain);
  EXPECT_EQ(a.offset, b.offset);
}

template <class Space>
std::vector<double> permuted_first_column(const std::vector<double>& values, const std::vector<int>& perm) {
  using Mem = typename Space::memory_space;
  Kokkos::View<double*, Mem> v("v", values.size());
  Kokkos::View<int*, Mem> p("p", perm.size());
  auto hv = Kokkos::create_mirror_view(v);
  auto hp = Kokkos::create_mirror_view(p);
  for (std::size_t i = 0; i < values.size(); ++i) hv(i) = values[i], hp(i) = perm[i];
  Kokkos::deep_copy(v, hv);
  Kokkos::deep_copy(p, hp);
  auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grt::permute_rows<Space>(v, p));
  return std::vector<double>(r.data(), r.data() + r.extent(0));
}

TYPED_TEST(CellBinning, PermuteRowsGathersBySortedOrder) {
  EXPECT_EQ(permuted_first_column<TypeParam>({10, 11, 12, 13}, {2, 0, 3, 1}), (std::vector<double>{12, 10, 13, 11}));
}

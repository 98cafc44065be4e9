// The closing speed that bounds the adaptive step (kernels/closing_speed.hpp): what makes the step
// safe is that every pair of grains closer than the far gap, and every grain closer than it to a
// wall, approaches at most at that speed. Checked against all pairs on random packings, and for
// being tight where motion is coherent; equal on every backend.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "backends.hpp"
#include "kernels/closing_speed.hpp"

namespace {

constexpr double width_m = 0.01, height_m = 0.012, diameter_m = 140e-6, alert_m = 0.4 * diameter_m;

struct Packing {
  std::vector<double> xy, v;  // N×2 each
};

grt::CellGrid cells() {
  return grt::CellGrid::for_box(width_m, height_m, diameter_m + alert_m);
}

template <class Space>
double closing_speed_on(const Packing& p) {
  using Mem = typename Space::memory_space;
  const int n = int(p.xy.size() / 2);
  typename grt::Grains<Mem>::Vector x("x", n), v("v", n);
  auto hx = Kokkos::create_mirror_view(x);
  auto hv = Kokkos::create_mirror_view(v);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) hx(i, d) = grt::Real(p.xy[2 * i + d]), hv(i, d) = grt::Real(p.v[2 * i + d]);
  Kokkos::deep_copy(x, hx);
  Kokkos::deep_copy(v, hv);
  grt::CellBins<Mem> bins;
  grt::bin_grains<Space>(x, cells(), bins);
  grt::VelocityBoxes<Mem> boxes;
  return grt::max_closing_speed_mps<Space>(v, bins, boxes);
}

// A velocity rounded as the kernels store it.
double stored(double value) {
  return double(grt::Real(value));
}

Packing random_packing(int n, double mean_vy, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, width_m), uy(0.0, height_m), uv(-spread, spread);
  Packing p;
  for (int i = 0; i < n; ++i) {
    p.xy.push_back(ux(rng)), p.xy.push_back(uy(rng));
    p.v.push_back(stored(uv(rng))), p.v.push_back(stored(mean_vy + uv(rng)));
  }
  return p;
}

// The property the step relies on, by brute force: the fastest approach of any pair whose gap
// is below the far gap, and of any grain towards a wall nearer than it.
double largest_closing_within_far_gap(const Packing& p) {
  const double far_gap = grt::far_gap_m(cells(), diameter_m);
  const int n = int(p.xy.size() / 2);
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = p.xy[2 * i], y = p.xy[2 * i + 1], vx = p.v[2 * i], vy = p.v[2 * i + 1];
    const double r = 0.5 * diameter_m;
    if (x - r < far_gap) largest = std::max(largest, -vx);
    if (width_m - x - r < far_gap) largest = std::max(largest, vx);
    if (y - r < far_gap) largest = std::max(largest, -vy);
    if (height_m - y - r < far_gap) largest = std::max(largest, vy);
    for (int j = i + 1; j < n; ++j) {
      const double gap = std::hypot(p.xy[2 * j] - x, p.xy[2 * j + 1] - y) - diameter_m;
      if (gap < far_gap) largest = std::max(largest, std::hypot(p.v[2 * j] - vx, p.v[2 * j + 1] - vy));
    }
  }
  return largest;
}

TEST(ClosingSpeed, BoundsEveryPairAndWallWithinTheFarGap) {
  grt::test::on_each_backend([](auto space) {
    using Space = decltype(space);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const Packing p = random_packing(800, -0.5, 0.3, seed);
      const double bound = closing_speed_on<Space>(p);
      EXPECT_GE(bound, largest_closing_within_far_gap(p)) << "seed " << seed;
      // The bound is that of the velocity boxes of cells a few grains wide: with velocities
      // spread over ±0.3 m/s, no more than the largest possible difference, 0.6√2 m/s.
      EXPECT_LE(bound, 0.6 * std::sqrt(2.0) + 1e-12) << "seed " << seed;
    }
  });
}

TEST(ClosingSpeed, GrainsMovingTogetherDoNotClose) {
  // A packing falling at 1 m/s as one body, away from the bottom and top walls: nothing closes,
  // however fast it falls, and sliding along the side walls does not close on them.
  Packing p;
  for (double y = 0.004; y < 0.008; y += 1.1 * diameter_m)
    for (double x = 0.5 * diameter_m; x < width_m - 0.5 * diameter_m; x += 1.1 * diameter_m)
      p.xy.push_back(x), p.xy.push_back(y), p.v.push_back(0.0), p.v.push_back(-1.0);
  grt::test::on_each_backend([&](auto space) { EXPECT_EQ(closing_speed_on<decltype(space)>(p), 0.0); });
  // Near the bottom wall the same packing closes on it at its whole speed.
  for (std::size_t i = 1; i < p.xy.size(); i += 2) p.xy[i] -= 0.004 - diameter_m;
  grt::test::on_each_backend([&](auto space) { EXPECT_EQ(closing_speed_on<decltype(space)>(p), 1.0); });
}

TEST(ClosingSpeed, TwoGrainsCountOnlyWithinReach) {
  const grt::CellGrid g = cells();
  const double y = 0.5 * height_m, x0 = 0.5 * width_m;
  auto pair_at = [&](double dx_m) { return Packing{{x0, y, x0 + dx_m, y}, {0.25, 0.0, -0.5, 0.1}}; };
  grt::test::on_each_backend([&](auto space) {
    using Space = decltype(space);
    const double closing = std::hypot(stored(-0.5) - 0.25, stored(0.1));
    EXPECT_DOUBLE_EQ(closing_speed_on<Space>(pair_at(1.2 * diameter_m)), closing);
    // Two cells and a bit apart, within reach; three and more, beyond it (and beyond the far gap).
    EXPECT_DOUBLE_EQ(closing_speed_on<Space>(pair_at(2.1 * g.cell_dx_m)), closing);
    EXPECT_EQ(closing_speed_on<Space>(pair_at(3.5 * g.cell_dx_m)), 0.0);
  });
}

}  // namespace

// The loose lattice start of a packing: reproducible from the seed, no overlaps, no wall
// contacts, diameters within the polydispersity band, and grains hanging from the top wall.

#include <gtest/gtest.h>

#include <cmath>

#include "solver/model/grain_placement.hpp"

namespace {

grt::PlacementRequest request() {
  grt::PlacementRequest r;
  r.width_m = 0.012;
  r.height_m = 0.02;
  r.count = 3000;
  r.mean_diameter_m = 140e-6;
  r.polydispersity = 0.1;
  return r;
}

}  // namespace

TEST(GrainPlacement, SameSeedSameGrains) {
  std::mt19937_64 a(42), b(42), c(43);
  const auto ga = grt::place_grains_on_lattice(request(), a);
  const auto gb = grt::place_grains_on_lattice(request(), b);
  const auto gc = grt::place_grains_on_lattice(request(), c);
  EXPECT_EQ(ga.x_m, gb.x_m);
  EXPECT_EQ(ga.diameter_m, gb.diameter_m);
  EXPECT_NE(ga.x_m, gc.x_m);
}

TEST(GrainPlacement, NoOverlapsNoWallContactsFromTheTop) {
  const auto r = request();
  std::mt19937_64 rng(7);
  const auto g = grt::place_grains_on_lattice(r, rng);
  ASSERT_EQ(long(g.x_m.size()), r.count);
  double lowest = r.height_m;
  for (long i = 0; i < r.count; ++i) {
    const double ri = 0.5 * g.diameter_m[i];
    EXPECT_GE(g.diameter_m[i], r.mean_diameter_m * (1 - r.polydispersity));
    EXPECT_LE(g.diameter_m[i], r.mean_diameter_m * (1 + r.polydispersity));
    EXPECT_GT(g.x_m[i] - ri, 0.0);
    EXPECT_LT(g.x_m[i] + ri, r.width_m);
    EXPECT_LT(g.y_m[i] + ri, r.height_m);
    lowest = std::min(lowest, g.y_m[i] - ri);
    for (long j = i + 1; j < r.count; ++j) {  // O(N^2) reference, fine for 3000 grains
      const double dist = std::hypot(g.x_m[i] - g.x_m[j], g.y_m[i] - g.y_m[j]);
      ASSERT_GT(dist, ri + 0.5 * g.diameter_m[j]) << i << " " << j;
    }
  }
  EXPECT_GT(lowest, 0.0);
  // Loose lattice, spacing 1.1 d_max: 3000 grains fill about 3000/(12 mm / 0.154 mm) rows.
  EXPECT_LT(r.height_m - lowest, 0.5 * r.height_m);
}

TEST(GrainPlacement, TooManyGrainsIsAClearError) {
  auto r = request();
  r.count = 100000;
  std::mt19937_64 rng(1);
  EXPECT_THROW(grt::place_grains_on_lattice(r, rng), std::invalid_argument);
}

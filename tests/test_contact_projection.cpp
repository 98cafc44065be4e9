// Contact projection: both schemes against analytic results (a grain on a wall, two grains
// head-on, a column on the floor), physical properties of a hexagonal pile, the complementarity
// conditions and a serial Gauss–Seidel reference on random and adversarial contact sets, warm
// starts by key, and bitwise equality between backends.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <type_traits>
#include <vector>

#include "backends.hpp"
#include "contact_fixtures.hpp"
#include "kernels/contact_projection.hpp"
#include "kernels/contact_solver.hpp"
#include "solver/model/grain_placement.hpp"

namespace {

using grt::ProjectionScheme;
using grt::test::HostContacts;
using grt::test::HostGrains;

constexpr double gravity_mps2 = 9.81;
constexpr double dt_s = 2e-5;
constexpr double d_m = 140e-6;
constexpr ProjectionScheme all_schemes[] = {ProjectionScheme::jacobi, ProjectionScheme::coloured_gauss_seidel,
                                            ProjectionScheme::apgd};

/// A residual tolerance relative to g Δt², the gap change that gravity alone makes in one step
/// (the scale of the resting tests; moving grains scale it by their speed over g Δt).
double residual_tolerance_m(double relative) {
  return relative * gravity_mps2 * dt_s * dt_s;
}

grt::ProjectionSettings settings(ProjectionScheme scheme, double tolerance = 1e-14, int max_iterations = 100000) {
  grt::ProjectionSettings s;
  s.scheme = scheme;
  s.dt_s = dt_s;
  s.residual_tolerance_m = residual_tolerance_m(tolerance);
  s.max_iterations = max_iterations;
  s.jacobi_relaxation = 0.3;
  return s;
}

grt::DetectionSettings box(double width_m, double height_m) {
  return {width_m, height_m, 0.1 * d_m};
}

struct Solution {
  grt::ProjectionReport report;
  HostContacts contacts;
  std::vector<double> impulse, vx, vy;

  double impulse_of(int first, int second) const {
    for (std::size_t c = 0; c < contacts.key.size(); ++c)
      if (contacts.key[c] == grt::contact_key(first, second)) return impulse[c];
    ADD_FAILURE() << "no contact (" << first << ", " << second << ")";
    return 0.0;
  }
};

template <class Space>
Solution collect(const grt::test::Detected<Space>& d, const grt::ProjectionReport& report,
                 const grt::ImpulseView<typename Space::memory_space>& impulse,
                 const typename grt::Grains<typename Space::memory_space>::Vector& velocity) {
  Solution r;
  r.report = report;
  r.contacts = grt::test::to_host(d.contacts);
  r.impulse = grt::test::to_host_vector(impulse, d.contacts.count);
  const auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), velocity);
  for (std::size_t i = 0; i < v.extent(0); ++i) r.vx.push_back(v(i, 0)), r.vy.push_back(v(i, 1));
  return r;
}

/// Detects, then solves from zero impulses; the grains' velocities are the free velocities.
template <class Space>
Solution solve(const HostGrains& g, const grt::DetectionSettings& b, const grt::ProjectionSettings& s) {
  using Mem = typename Space::memory_space;
  const auto d = grt::test::detect<Space>(g, b);
  grt::ImpulseView<Mem> impulse("impulse", d.contacts.count);
  typename grt::Grains<Mem>::Vector velocity("velocity", g.size());
  grt::ContactSolverWorkspace<Mem> workspace;
  const auto report = grt::solve_contacts<Space>(d.contacts, d.grains.inv_mass_per_kg, d.grains.velocity_mps, impulse,
                                                 velocity, s, workspace);
  return collect(d, report, impulse, velocity);
}

/// g⁺ + Δt·u of every contact with the solution's velocities (host, double).
std::vector<double> predicted_gaps(const Solution& s, double overlap_recovery) {
  std::vector<double> r;
  for (std::size_t c = 0; c < s.impulse.size(); ++c) {
    const int i = s.contacts.first[c], j = s.contacts.second[c];
    double ux = s.vx[i], uy = s.vy[i];
    if (!grt::is_wall(j)) ux -= s.vx[j], uy -= s.vy[j];
    const double gap = s.contacts.gap_m[c];
    const double target = gap >= 0 ? gap : overlap_recovery * gap;
    r.push_back(target + dt_s * (s.contacts.normal_x[c] * ux + s.contacts.normal_y[c] * uy));
  }
  return r;
}

/// The conditions that define the solution: λ ≥ 0, v = v* + M⁻¹ Σ ±λ n, predicted gap ≥ 0, and
/// λ = 0 wherever the predicted gap is open, to within the given tolerances.
void expect_solves_contact_problem(const HostGrains& g, const Solution& s, double gap_tolerance_m,
                                   double impulse_tolerance_Ns) {
  std::vector<double> px(g.size(), 0.0), py(g.size(), 0.0), scale(g.size(), 0.0);
  for (std::size_t c = 0; c < s.impulse.size(); ++c) {
    EXPECT_GE(s.impulse[c], 0.0);
    const int i = s.contacts.first[c], j = s.contacts.second[c];
    px[i] += s.impulse[c] * s.contacts.normal_x[c], py[i] += s.impulse[c] * s.contacts.normal_y[c];
    scale[i] += s.impulse[c];
    if (grt::is_wall(j)) continue;
    px[j] -= s.impulse[c] * s.contacts.normal_x[c], py[j] -= s.impulse[c] * s.contacts.normal_y[c];
    scale[j] += s.impulse[c];
  }
  for (int i = 0; i < g.size(); ++i) {
    const double inv_mass = HostGrains::inv_mass_per_kg(g.d[i]);
    const double round_off = 1e-13 * (std::abs(g.vx[i]) + std::abs(g.vy[i]) + inv_mass * scale[i]);
    EXPECT_NEAR(s.vx[i], g.vx[i] + inv_mass * px[i], round_off) << "grain " << i;
    EXPECT_NEAR(s.vy[i], g.vy[i] + inv_mass * py[i], round_off) << "grain " << i;
  }
  const auto predicted = predicted_gaps(s, 0.2);
  for (std::size_t c = 0; c < predicted.size(); ++c) {
    EXPECT_GE(predicted[c], -gap_tolerance_m) << "contact " << c;
    if (s.impulse[c] > impulse_tolerance_Ns) {
      EXPECT_LE(predicted[c], gap_tolerance_m) << "contact " << c;
    }
  }
}

HostGrains resting_on_floor() {
  HostGrains g;
  g.add(0.5e-3, 0.5 * d_m, d_m, 0.0, -gravity_mps2 * dt_s);
  return g;
}

}  // namespace

// The tolerances below are stated for double grain data. With GRT_PRECISION=float, velocities
// carry ~1e-7 relative round-off and the sweeps level off there, so these checks of convergence
// to 1e-8 .. 1e-14 do not apply; the bitwise determinism test still runs.
template <class Space>
class ContactProjection : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::is_same_v<grt::Real, double>) GTEST_SKIP() << "the convergence tolerances need double grain data";
  }
};
TYPED_TEST_SUITE(ContactProjection, grt::test::ExecutionSpaces);

TYPED_TEST(ContactProjection, GrainRestingOnTheFloorIsHeldByItsWeight) {
  for (const auto scheme : all_schemes) {
    const auto s = solve<TypeParam>(resting_on_floor(), box(1e-3, 1e-3), settings(scheme));
    const double weight_impulse = HostGrains::mass_kg(d_m) * gravity_mps2 * dt_s;
    EXPECT_NEAR(s.impulse_of(0, grt::wall_code(int(grt::Wall::bottom))), weight_impulse, 1e-12 * weight_impulse);
    EXPECT_NEAR(s.vy[0], 0.0, 1e-12 * gravity_mps2 * dt_s);
    EXPECT_TRUE(s.report.converged);
  }
}

TYPED_TEST(ContactProjection, GrainInACornerStopsAgainstBothWalls) {
  const double push_mps = 0.01;
  HostGrains g;
  g.add(0.5 * d_m, 0.5 * d_m, d_m, -push_mps, -gravity_mps2 * dt_s);
  for (const auto scheme : all_schemes) {
    const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), settings(scheme));
    const double m = HostGrains::mass_kg(d_m);
    EXPECT_NEAR(s.impulse_of(0, grt::wall_code(int(grt::Wall::left))), m * push_mps, 1e-12 * m * push_mps);
    EXPECT_NEAR(s.impulse_of(0, grt::wall_code(int(grt::Wall::bottom))), m * gravity_mps2 * dt_s,
                1e-12 * m * gravity_mps2 * dt_s);
    EXPECT_NEAR(s.vx[0], 0.0, 1e-14);
    EXPECT_NEAR(s.vy[0], 0.0, 1e-14);
  }
}

TYPED_TEST(ContactProjection, FallingGrainLandsExactlyAndLeavingGrainIsFree) {
  const double gap_m = 1e-3 * d_m, fall_mps = 0.05;  // would cross the gap 10 times over in one step
  HostGrains g;
  g.add(0.3e-3, 0.5 * d_m + gap_m, d_m, 0.0, -fall_mps);
  g.add(0.7e-3, 0.5 * d_m + gap_m, d_m, 0.0, +fall_mps);
  for (const auto scheme : all_schemes) {
    const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), settings(scheme));
    EXPECT_NEAR(s.vy[0], -gap_m / dt_s, 1e-12 * fall_mps);  // closes the gap, no overlap
    EXPECT_EQ(s.vy[1], fall_mps);
    EXPECT_EQ(s.impulse_of(1, grt::wall_code(int(grt::Wall::bottom))), 0.0);
  }
}

TYPED_TEST(ContactProjection, OverlapIsRemovedByTheRecoveryFractionPerStep) {
  const double overlap_m = 1e-3 * d_m;
  HostGrains g;
  g.add(0.5e-3, 0.5 * d_m - overlap_m, d_m);
  for (const auto scheme : all_schemes) {
    auto p = settings(scheme);
    p.overlap_recovery = 0.25;
    const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), p);
    // gap + Δt·v = (1 − 0.25)·gap: the grain moves out by a quarter of the overlap.
    EXPECT_NEAR(s.vy[0] * dt_s, 0.25 * overlap_m, 1e-12 * overlap_m);
  }
}

TYPED_TEST(ContactProjection, OverlapRecoveryIsBoundedInSpeed) {
  // r δ/Δt would be 0.25 · 0.05 d / 2e-5 s = 0.09 m/s: the bound of 0.01 m/s holds it.
  const double overlap_m = 0.05 * d_m, max_recovery_mps = 0.01;
  HostGrains g;
  g.add(0.5e-3, 0.5 * d_m - overlap_m, d_m);
  for (const auto scheme : all_schemes) {
    auto p = settings(scheme);
    p.overlap_recovery = 0.25;
    p.max_recovery_speed_mps = max_recovery_mps;
    const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), p);
    EXPECT_NEAR(s.vy[0], max_recovery_mps, 1e-12 * max_recovery_mps);
  }
}

TYPED_TEST(ContactProjection, OverlapWithinTheSlopIsHeldAndOnlyTheExcessIsRecovered) {
  const double slop_m = 1e-3 * d_m;
  for (const double overlap_m : {0.5 * slop_m, 3.0 * slop_m}) {
    HostGrains g;
    g.add(0.5e-3, 0.5 * d_m - overlap_m, d_m, 0.0, -0.01);  // still pressing into the floor
    for (const auto scheme : all_schemes) {
      SCOPED_TRACE(int(scheme));
      auto p = settings(scheme);
      p.overlap_recovery = 0.25;
      p.overlap_slop_m = slop_m;
      const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), p);
      // Within the slop the grain stops (the overlap neither deepens nor is pushed out); beyond
      // it, a quarter of the overlap beyond the slop is removed.
      const double recovered_m = 0.25 * std::max(0.0, overlap_m - slop_m);
      EXPECT_NEAR(s.vy[0] * dt_s, recovered_m, 1e-12 * slop_m);
    }
  }
}

TYPED_TEST(ContactProjection, ImpactSolveGoesOnPastTheCapToTheImpactTolerance) {
  // A touching column of 40 grains falls onto the floor at 1 m/s: stopping it takes the impulse
  // through all 40 contacts, which 5 iterations of any scheme cannot. Past the cap the solve
  // goes on while its residual is above the impact tolerance, and no further.
  HostGrains g;
  const double fall_mps = 1.0;
  for (int k = 0; k < 40; ++k) g.add(0.5e-3, (0.5 + k) * d_m, d_m, 0.0, -fall_mps);
  const double impact_tolerance_m = 1e-3 * fall_mps * dt_s;
  for (const auto scheme : all_schemes) {
    SCOPED_TRACE(int(scheme));
    auto p = settings(scheme, 1e-14, 5);
    const auto capped = solve<TypeParam>(g, box(1e-3, 0.1), p);
    EXPECT_EQ(capped.report.iterations, 5);
    EXPECT_GT(capped.report.residual_m, impact_tolerance_m);
    p.impact_tolerance_m = impact_tolerance_m;
    p.impact_max_iterations = 100000;
    const auto impact = solve<TypeParam>(g, box(1e-3, 0.1), p);
    EXPECT_GT(impact.report.iterations, 5);
    EXPECT_FALSE(impact.report.converged);
    EXPECT_LE(impact.report.residual_m, impact_tolerance_m);
    p.impact_max_iterations = 8;
    EXPECT_EQ(solve<TypeParam>(g, box(1e-3, 0.1), p).report.iterations, 8);
  }
}

TYPED_TEST(ContactProjection, HeadOnGrainsMeetPerfectlyInelastically) {
  // Grain 0 (left) and the heavier grain 1 (right) approach along x; the gap would close.
  const double d0 = d_m, d1 = 1.3 * d_m, v0 = 0.2, v1 = -0.1;
  const double m0 = HostGrains::mass_kg(d0), m1 = HostGrains::mass_kg(d1);
  for (const double gap_m : {0.0, 1e-4 * d_m}) {
    HostGrains g;
    const double x0 = 0.4e-3;
    g.add(x0, 0.5e-3, d0, v0, 0.0);
    g.add(x0 + 0.5 * (d0 + d1) + gap_m, 0.5e-3, d1, v1, 0.0);
    // Momentum is conserved and the grains end up closing exactly the gap: v1' − v0' = −gap/Δt.
    const double momentum = m0 * v0 + m1 * v1;
    const double v0_after = (momentum + m1 * gap_m / dt_s) / (m0 + m1);
    const double v1_after = (momentum - m0 * gap_m / dt_s) / (m0 + m1);
    for (const auto scheme : all_schemes) {
      SCOPED_TRACE(gap_m);
      const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), settings(scheme));
      EXPECT_NEAR(s.vx[0], v0_after, 1e-12 * v0);
      EXPECT_NEAR(s.vx[1], v1_after, 1e-12 * v0);
      EXPECT_NEAR(s.impulse_of(0, 1), m0 * (v0 - v0_after), 1e-12 * m0 * v0);
      EXPECT_EQ(s.vy[0], 0.0);
    }
  }
}

namespace {

// A column of grains on the floor, one above the other, at rest before gravity acts.
HostGrains column(int grains) {
  HostGrains g;
  for (int k = 0; k < grains; ++k) g.add(0.5e-3, (0.5 + k) * d_m, d_m, 0.0, -gravity_mps2 * dt_s);
  return g;
}

}  // namespace

TYPED_TEST(ContactProjection, ColumnOnTheFloorCarriesItsWeight) {
  const int grains = 12;
  const auto g = column(grains);
  const double weight_impulse = HostGrains::mass_kg(d_m) * gravity_mps2 * dt_s;
  for (const auto scheme : all_schemes) {
    const auto s = solve<TypeParam>(g, box(1e-3, 0.1), settings(scheme, 1e-13));
    ASSERT_TRUE(s.report.converged);
    // Stopping at a relative change of 1e-13 leaves an error of at most change·ρ/(1 − ρ), with
    // ρ the contraction factor of the sweeps on this chain: 1 − ρ ≳ 1e-3 for Jacobi at ω = 0.3
    // (the smallest eigenvalue of the chain's scaled Delassus matrix, ~ (π/(2K+1))²/2, times ω),
    // larger for Gauss–Seidel. So 1e-9 relative is a safe bound.
    EXPECT_NEAR(s.impulse_of(0, grt::wall_code(int(grt::Wall::bottom))), grains * weight_impulse,
                1e-9 * grains * weight_impulse);
    for (int k = 1; k < grains; ++k)
      EXPECT_NEAR(s.impulse_of(k - 1, k), (grains - k) * weight_impulse, 1e-9 * grains * weight_impulse);
    for (int k = 0; k < grains; ++k) EXPECT_NEAR(s.vy[k], 0.0, 1e-9 * gravity_mps2 * dt_s);
  }
}

namespace {

// A hexagonal pile on the floor between the side walls: rows of `per_row` grains of diameter d
// (touching each other and both side walls) alternate with rows of per_row − 1 in the grooves.
// The lattice comes from the solver's placement (which hangs it from the top wall), mirrored.
HostGrains hexagonal_pile(int per_row, int rows, double polydispersity, grt::DetectionSettings& b) {
  grt::PlacementRequest r;
  r.mean_diameter_m = d_m;
  r.polydispersity = polydispersity;
  r.spacing_factor = 1.0;
  const double spacing = d_m * (1.0 + polydispersity);
  r.width_m = per_row * spacing * (1.0 + 1e-12);
  r.height_m = spacing + (rows - 1) * spacing * std::sqrt(3.0) / 2.0;
  r.count = rows / 2 * (2 * per_row - 1) + rows % 2 * per_row;
  std::mt19937_64 rng(2007);
  const auto placed = grt::place_grains_on_lattice(r, rng);
  HostGrains g;
  for (long i = 0; i < r.count; ++i)
    g.add(placed.x_m[i], r.height_m - placed.y_m[i], placed.diameter_m[i], 0.0, -gravity_mps2 * dt_s);
  b = {r.width_m, 2 * r.height_m, 0.1 * d_m};
  return g;
}

double kinetic_energy_J(const HostGrains& g, const std::vector<double>& vx, const std::vector<double>& vy, int i) {
  return 0.5 * HostGrains::mass_kg(g.d[i]) * (vx[i] * vx[i] + vy[i] * vy[i]);
}

}  // namespace

TYPED_TEST(ContactProjection, HexagonalPileSettlesWithoutOverlapOrEnergyGain) {
  // Rows touching both side walls alternate with rows in their grooves; a polydispersity of
  // 1e-6 leaves gaps of at most ~3e-10 m, less than the gΔt² = 4e-9 m a grain falls in one step,
  // so every contact closes and the pile settles. (An exactly regular lattice is no good
  // test: its rounding-level gaps make the problem degenerate, and the sweeps stall.)
  grt::DetectionSettings b;
  const auto g = hexagonal_pile(10, 6, 1e-6, b);
  const double fall_m = gravity_mps2 * dt_s * dt_s;
  for (const auto scheme : all_schemes) {
    SCOPED_TRACE(int(scheme));
    // To 1e-6 of the fall of one step: well inside the overlap tolerance checked below.
    const auto s = solve<TypeParam>(g, b, settings(scheme, 1e-6));
    ASSERT_TRUE(s.report.converged);
    // No overlap beyond 1e-4 of the free fall of one step.
    const double overlap_tolerance_m = 1e-4 * fall_m;
    EXPECT_LE(s.report.max_gap_violation_m, overlap_tolerance_m);
    expect_solves_contact_problem(g, s, overlap_tolerance_m, 1e-6 * HostGrains::mass_kg(d_m) * gravity_mps2 * dt_s);
    // With all gaps ≥ 0 the solution is the mass-weighted projection of v* onto a convex set
    // that holds v = 0, so the total kinetic energy cannot grow; here each grain loses some.
    double before_J = 0.0, after_J = 0.0;
    for (int i = 0; i < g.size(); ++i) {
      const double free_J = kinetic_energy_J(g, g.vx, g.vy, i), solved_J = kinetic_energy_J(g, s.vx, s.vy, i);
      EXPECT_LT(solved_J, free_J) << "grain " << i;
      before_J += free_J, after_J += solved_J;
    }
    EXPECT_LT(after_J, before_J);
  }
}

namespace {

// Random grains of about d_m in a box, overlapping a little, velocities up to 0.1 m/s.
constexpr double random_speed_mps = 0.1;

HostGrains random_grains(int n, double width, double height, unsigned seed) {
  return grt::test::random_grains(n, width, height, d_m, seed, random_speed_mps);
}

// The serial reference: plain projected Gauss–Seidel in contact order, to a relative change of
// 1e-15, on the host, returning the velocities.
void reference_velocities(const HostGrains& g, const HostContacts& k, std::vector<double>& vx,
                          std::vector<double>& vy) {
  vx = g.vx, vy = g.vy;
  std::vector<double> impulse(k.key.size(), 0.0);
  for (int sweep = 0; sweep < 1000000; ++sweep) {
    double change = 0.0, largest = 0.0;
    for (std::size_t c = 0; c < impulse.size(); ++c) {
      const int i = k.first[c], j = k.second[c];
      double ux = vx[i], uy = vy[i];
      if (!grt::is_wall(j)) ux -= vx[j], uy -= vy[j];
      const double target = k.gap_m[c] >= 0 ? k.gap_m[c] : 0.2 * k.gap_m[c];
      const double residual = target / dt_s + k.normal_x[c] * ux + k.normal_y[c] * uy;
      const double updated = std::max(0.0, impulse[c] - residual / k.inv_mass_sum[c]);
      const double delta = updated - impulse[c];
      impulse[c] = updated;
      const double inv_i = HostGrains::inv_mass_per_kg(g.d[i]);
      vx[i] += inv_i * delta * k.normal_x[c], vy[i] += inv_i * delta * k.normal_y[c];
      if (!grt::is_wall(j)) {
        const double inv_j = HostGrains::inv_mass_per_kg(g.d[j]);
        vx[j] -= inv_j * delta * k.normal_x[c], vy[j] -= inv_j * delta * k.normal_y[c];
      }
      change = std::max(change, std::abs(delta)), largest = std::max(largest, updated);
    }
    if (change <= 1e-15 * largest) return;
  }
  ADD_FAILURE() << "the reference did not converge";
}

// Both schemes converge to the unique velocities of the reference, and satisfy the conditions.
template <class Space>
void expect_matches_reference(const HostGrains& g, const grt::DetectionSettings& b) {
  for (const auto scheme : all_schemes) {
    SCOPED_TRACE(int(scheme));
    const auto s = solve<Space>(g, b, settings(scheme, 1e-13 * random_speed_mps / (gravity_mps2 * dt_s)));
    EXPECT_TRUE(s.report.converged);
    std::vector<double> vx, vy;
    reference_velocities(g, s.contacts, vx, vy);
    for (int i = 0; i < g.size(); ++i) {
      EXPECT_NEAR(s.vx[i], vx[i], 1e-9) << "grain " << i;
      EXPECT_NEAR(s.vy[i], vy[i], 1e-9) << "grain " << i;
    }
    expect_solves_contact_problem(g, s, 1e-12 * d_m, 1e-6 * HostGrains::mass_kg(d_m) * 0.1);
  }
}

}  // namespace

TYPED_TEST(ContactProjection, RandomContactSetsMatchSerialReference) {
  expect_matches_reference<TypeParam>(random_grains(150, 3e-3, 3e-3, 1), box(3e-3, 3e-3));
  expect_matches_reference<TypeParam>(random_grains(400, 3e-3, 3e-3, 2), box(3e-3, 3e-3));
}

TYPED_TEST(ContactProjection, AdversarialContactSetsMatchSerialReference) {
  HostGrains star;  // twelve small grains touching a big one, all moving inwards
  const double big = 3 * d_m, cx = 1e-3, cy = 1e-3;
  star.add(cx, cy, big, 0.01, 0.0);
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * grt::pi * k / 12, r = 0.5 * (big + d_m);
    star.add(cx + r * std::cos(a), cy + r * std::sin(a), d_m, -0.05 * std::cos(a), -0.05 * std::sin(a));
  }
  expect_matches_reference<TypeParam>(star, box(2e-3, 2e-3));

  HostGrains corners;  // into the corners, two grains at one point, and a lone free grain
  corners.add(0.5 * d_m, 0.5 * d_m, d_m, -0.1, -0.1);
  corners.add(2e-3 - 0.5 * d_m, 2e-3 - 0.4 * d_m, d_m, 0.1, 0.1);
  corners.add(1e-3, 1e-3, d_m, 0.0, 0.0);
  corners.add(1e-3, 1e-3, d_m, 0.01, 0.0);
  corners.add(0.5e-3, 1.5e-3, d_m, 0.02, -0.03);
  expect_matches_reference<TypeParam>(corners, box(2e-3, 2e-3));
}

TYPED_TEST(ContactProjection, NoContactsLeavesTheFreeVelocities) {
  HostGrains g;
  g.add(0.5e-3, 0.5e-3, d_m, 0.3, -0.2);
  for (const auto scheme : all_schemes) {
    const auto s = solve<TypeParam>(g, box(1e-3, 1e-3), settings(scheme));
    EXPECT_EQ(s.report.iterations, 0);
    EXPECT_TRUE(s.report.converged);
    EXPECT_EQ(s.vx[0], 0.3);
    EXPECT_EQ(s.vy[0], -0.2);
  }
}

TYPED_TEST(ContactProjection, DivergingJacobiStopsAndSaysSo) {
  // ω = 1.9 is far beyond what a dense pile allows (about 0.75: bench/bench_contacts.cpp).
  grt::DetectionSettings b;
  const auto g = hexagonal_pile(10, 6, 1e-6, b);
  auto p = settings(ProjectionScheme::jacobi, 1e-8, 100000);
  p.jacobi_relaxation = 1.9;
  const auto s = solve<TypeParam>(g, b, p);
  EXPECT_FALSE(s.report.converged);
  EXPECT_LT(s.report.iterations, p.max_iterations);
  EXPECT_FALSE(std::isfinite(s.report.relative_impulse_change));
}

TYPED_TEST(ContactProjection, JacobiAndGaussSeidelReachTheSameSolution) {
  // On the column the impulses are unique (one contact per grain below it); compare them.
  const auto g = column(8);
  const auto jacobi = solve<TypeParam>(g, box(1e-3, 0.1), settings(ProjectionScheme::jacobi, 1e-13));
  const auto gauss_seidel =
      solve<TypeParam>(g, box(1e-3, 0.1), settings(ProjectionScheme::coloured_gauss_seidel, 1e-13));
  ASSERT_EQ(jacobi.impulse.size(), gauss_seidel.impulse.size());
  for (std::size_t c = 0; c < jacobi.impulse.size(); ++c)
    EXPECT_NEAR(jacobi.impulse[c], gauss_seidel.impulse[c], 1e-9 * gauss_seidel.impulse[0]);
  // Gauss–Seidel needs fewer sweeps than Jacobi on a chain.
  EXPECT_LT(gauss_seidel.report.iterations, jacobi.report.iterations);
}

TYPED_TEST(ContactProjection, OverRelaxedGaussSeidelReachesTheSameSolutionSooner) {
  // Projected SOR: the same unique impulses of the column, the pile's velocities at rest.
  const auto g = column(12);
  auto sor = settings(ProjectionScheme::coloured_gauss_seidel, 1e-13);
  sor.gauss_seidel_relaxation = 1.6;
  const auto plain = solve<TypeParam>(g, box(1e-3, 0.1), settings(ProjectionScheme::coloured_gauss_seidel, 1e-13));
  const auto relaxed = solve<TypeParam>(g, box(1e-3, 0.1), sor);
  ASSERT_TRUE(relaxed.report.converged);
  for (std::size_t c = 0; c < plain.impulse.size(); ++c)
    EXPECT_NEAR(relaxed.impulse[c], plain.impulse[c], 1e-9 * plain.impulse[0]);
  EXPECT_LT(relaxed.report.iterations, plain.report.iterations);

  grt::DetectionSettings b;
  const auto pile = hexagonal_pile(10, 6, 1e-6, b);
  sor.residual_tolerance_m = residual_tolerance_m(1e-8);
  const auto settled = solve<TypeParam>(pile, b, sor);
  ASSERT_TRUE(settled.report.converged);
  expect_solves_contact_problem(pile, settled, 1e-4 * gravity_mps2 * dt_s * dt_s,
                                1e-6 * HostGrains::mass_kg(d_m) * gravity_mps2 * dt_s);
}

namespace {

template <class Space>
grt::ImpulseView<typename Space::memory_space> impulses_from(const std::vector<double>& host) {
  grt::ImpulseView<typename Space::memory_space> v("impulse", host.size());
  auto m = Kokkos::create_mirror_view(v);
  for (std::size_t c = 0; c < host.size(); ++c) m(c) = host[c];
  Kokkos::deep_copy(v, m);
  return v;
}

}  // namespace

template <class Space>
class ContactWarmStart : public ::testing::Test {};
TYPED_TEST_SUITE(ContactWarmStart, grt::test::ExecutionSpaces);

TYPED_TEST(ContactWarmStart, CopiesImpulsesByKey) {
  using Mem = typename TypeParam::memory_space;
  auto g = random_grains(2000, 6e-3, 6e-3, 9);
  const auto before = grt::test::detect<TypeParam>(g, box(6e-3, 6e-3));
  const auto old_contacts = grt::test::to_host(before.contacts);
  std::vector<double> old_impulse;
  std::map<std::int64_t, double> by_key;
  for (std::size_t c = 0; c < old_contacts.key.size(); ++c) {
    old_impulse.push_back(1.0 + double(c));
    by_key[old_contacts.key[c]] = old_impulse.back();
  }
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> shift(-0.05 * d_m, 0.05 * d_m);
  for (int i = 0; i < g.size(); ++i) g.x[i] += shift(rng), g.y[i] += shift(rng);
  const auto after = grt::test::detect<TypeParam>(g, box(6e-3, 6e-3));
  grt::ImpulseView<Mem> impulse;
  grt::warm_start_impulses<TypeParam>(before.contacts, impulses_from<TypeParam>(old_impulse), after.contacts, impulse);
  const auto got = grt::test::to_host_vector(impulse, after.contacts.count);
  const auto new_contacts = grt::test::to_host(after.contacts);
  int kept = 0, fresh = 0;
  for (std::size_t c = 0; c < new_contacts.key.size(); ++c) {
    const auto found = by_key.find(new_contacts.key[c]);
    EXPECT_EQ(got[c], found == by_key.end() ? 0.0 : found->second);
    found == by_key.end() ? ++fresh : ++kept;
  }
  EXPECT_GT(kept, 100);  // both cases occur
  EXPECT_GT(fresh, 10);
}

TYPED_TEST(ContactProjection, WarmStartFromTheSolutionConvergesAtOnce) {
  using Mem = typename TypeParam::memory_space;
  const auto g = random_grains(300, 3e-3, 3e-3, 21);
  for (const auto scheme : all_schemes) {
    const auto d = grt::test::detect<TypeParam>(g, box(3e-3, 3e-3));
    grt::ImpulseView<Mem> impulse("impulse", d.contacts.count);
    typename grt::Grains<Mem>::Vector velocity("velocity", g.size());
    grt::ContactSolverWorkspace<Mem> workspace;
    const auto p = settings(scheme, 1e-8);
    const auto cold = grt::solve_contacts<TypeParam>(d.contacts, d.grains.inv_mass_per_kg, d.grains.velocity_mps,
                                                     impulse, velocity, p, workspace);
    const auto warm = grt::solve_contacts<TypeParam>(d.contacts, d.grains.inv_mass_per_kg, d.grains.velocity_mps,
                                                     impulse, velocity, p, workspace);
    EXPECT_GT(cold.iterations, 10);
    EXPECT_EQ(warm.iterations, 1);
    EXPECT_TRUE(warm.converged);
  }
}

/// The Gauss–Seidel sweeps of project_contacts, one launch per colour or all in one region
/// (`in_one_region`), from zero impulses on the contacts of `g`, capped at 40 sweeps.
template <class Space>
Solution gauss_seidel_sweeps(const HostGrains& g, const grt::DetectionSettings& b, bool in_one_region) {
  using Mem = typename Space::memory_space;
  const auto d = grt::test::detect<Space>(g, b);
  auto s = settings(ProjectionScheme::coloured_gauss_seidel, 1e-12 * d_m, 40);
  s.gauss_seidel_relaxation = 1.3;
  s.colour_order_seed = 7;
  grt::ImpulseView<Mem> impulse("impulse", d.contacts.count);
  typename grt::Grains<Mem>::Vector velocity("velocity", g.size());
  grt::ProjectionWorkspace<Mem> w;
  grt::colour_contacts<Space>(d.contacts, w.colouring);
  const auto order = grt::shuffled_colours(w.colouring.colour_count, s.colour_order_seed);
  grt::detail::colour_order<Space>(d.contacts, w.colouring, w.ordered, impulse, true);
  grt::apply_impulses<Space>(d.contacts, d.grains.inv_mass_per_kg, d.grains.velocity_mps, impulse, velocity);
  grt::ProjectionReport report;
  if (in_one_region)
    grt::detail::gauss_seidel_sweeps_in_one_region<Space>(w, order, d.grains.inv_mass_per_kg, velocity, s, report);
  else
    grt::detail::gauss_seidel_sweeps_per_colour<Space>(w, order, d.grains.inv_mass_per_kg, velocity, s, report);
  grt::detail::colour_order<Space>(d.contacts, w.colouring, w.ordered, impulse, false);
  return collect(d, report, impulse, velocity);
}

// On a host space the sweeps run in one parallel region instead of a launch per colour: the same
// updates in the same order, so the same bits, sweep count, residual and impulse change.
TYPED_TEST(ContactProjection, GaussSeidelInOneRegionIsBitwiseTheSweepsPerColour) {
  if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename TypeParam::memory_space>::accessible) {
    const auto g = random_grains(3000, 0.01, 0.01, 21);
    const auto per_colour = gauss_seidel_sweeps<TypeParam>(g, box(0.01, 0.01), false);
    const auto one_region = gauss_seidel_sweeps<TypeParam>(g, box(0.01, 0.01), true);
    ASSERT_GT(per_colour.contacts.key.size(), 1000u);
    ASSERT_GT(per_colour.report.iterations, 10);
    EXPECT_EQ(per_colour.report.iterations, one_region.report.iterations);
    EXPECT_EQ(per_colour.report.converged, one_region.report.converged);
    EXPECT_EQ(per_colour.report.residual_m, one_region.report.residual_m);
    EXPECT_EQ(per_colour.report.relative_impulse_change, one_region.report.relative_impulse_change);
    EXPECT_EQ(per_colour.impulse, one_region.impulse);
    EXPECT_EQ(per_colour.vx, one_region.vx);
    EXPECT_EQ(per_colour.vy, one_region.vy);
  }
}

TEST(ContactProjectionDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const auto g = random_grains(20000, 0.025, 0.025, 12);
  for (const auto scheme : all_schemes) {
    const auto p = settings(scheme, 1e-9, 300);
    const auto a = solve<grt::test::SerialSpace>(g, box(0.025, 0.025), p);
    const auto b = solve<grt::test::DefaultSpace>(g, box(0.025, 0.025), p);
    EXPECT_EQ(a.report.iterations, b.report.iterations);
    EXPECT_EQ(a.report.relative_impulse_change, b.report.relative_impulse_change);
    EXPECT_EQ(a.impulse, b.impulse);
    EXPECT_EQ(a.vx, b.vx);
    EXPECT_EQ(a.vy, b.vy);
  }
}

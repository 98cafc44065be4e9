// Particle ↔ grid coupling against a serial reference: cloud-in-cell weights, node solid fraction
// (both conversions) and grain velocity field by scattering grain by grain, node pressure
// gradient and gas acceleration; exact mass, uniform velocity, exact gradient of a linear
// pressure at every grain; bitwise equal between backends.
//
// Tolerances are in units of Real's epsilon: the kernels sum in double and round each result
// to Real once, the reference sums in double in another order (grain order instead of cell by
// cell), so results agree to a few roundings of the largest value; 64 ε leaves room for the
// summation order over the ~30 terms of a node and still catches any misplaced weight.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "backends.hpp"
#include "kernels/grid_to_particle.hpp"
#include "kernels/particle_to_grid.hpp"

namespace {

using grt::Real;
constexpr double eps = std::numeric_limits<Real>::epsilon();
constexpr double round_off = 64 * eps;
constexpr auto monolayer = grt::SolidFractionConversion::monolayer_of_spheres;
constexpr auto area = grt::SolidFractionConversion::area;

double as_real(double v) {
  return double(Real(v));
}

struct HostGrains {
  std::vector<double> x, y, vx, vy, d;  // values representable in Real
  int size() const { return int(x.size()); }
  double volume(int i) const { return as_real(grt::pi * d[i] * d[i] * d[i] / 6.0); }
  void add(double xi, double yi, double di, double vxi = 0.0, double vyi = 0.0) {
    x.push_back(as_real(xi)), y.push_back(as_real(yi)), d.push_back(as_real(di));
    vx.push_back(as_real(vxi)), vy.push_back(as_real(vyi));
  }
};

// Grains uniformly in [0,W]×[0,height], diameters d·[0.8, 1.2], velocities in [-1, 1] m/s.
HostGrains random_grains(int n, double width_m, double height_m, double d_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, width_m), uy(0.0, height_m), ud(0.8 * d_m, 1.2 * d_m), uv(-1, 1);
  HostGrains g;
  for (int i = 0; i < n; ++i) g.add(ux(rng), uy(rng), ud(rng), uv(rng), uv(rng));
  return g;
}

HostGrains grains_at(const std::vector<std::array<double, 2>>& points, double d_m) {
  HostGrains g;
  for (std::size_t i = 0; i < points.size(); ++i) g.add(points[i][0], points[i][1], d_m, 0.1 * i, -0.2 * i + 0.05);
  return g;
}

template <class Mem>
grt::Grains<Mem> to_device(const HostGrains& h) {
  grt::Grains<Mem> g(h.size());
  auto pos = Kokkos::create_mirror_view(g.position_m);
  auto vel = Kokkos::create_mirror_view(g.velocity_mps);
  auto dia = Kokkos::create_mirror_view(g.diameter_m);
  auto vol = Kokkos::create_mirror_view(g.volume_m3);
  for (int i = 0; i < h.size(); ++i) {
    pos(i, 0) = Real(h.x[i]), pos(i, 1) = Real(h.y[i]);
    vel(i, 0) = Real(h.vx[i]), vel(i, 1) = Real(h.vy[i]);
    dia(i) = Real(h.d[i]), vol(i) = Real(h.volume(i));
  }
  Kokkos::deep_copy(g.position_m, pos);
  Kokkos::deep_copy(g.velocity_mps, vel);
  Kokkos::deep_copy(g.diameter_m, dia);
  Kokkos::deep_copy(g.volume_m3, vol);
  return g;
}

// Node fields on the host, entry j·nx + i.
using HostField = std::vector<double>;

template <class View>
HostField to_host(const View& v) {
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  return HostField(m.data(), m.data() + m.size());
}

template <class View>
View field_on_device(const grt::NodeGrid& grid, const HostField& values, const std::string& label) {
  View v(label, grid.ny, grid.nx);
  auto m = Kokkos::create_mirror_view(v);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) m(j, i) = typename View::value_type(values[j * grid.nx + i]);
  Kokkos::deep_copy(v, m);
  return v;
}

struct HostFields {
  HostField rho, ux, uy;
};

template <class Space>
HostFields smooth_on(const grt::NodeGrid& grid, const HostGrains& h, double mean_d_m,
                     grt::SolidFractionConversion conversion) {
  using Mem = typename Space::memory_space;
  const auto grains = to_device<Mem>(h);
  grt::CellBins<Mem> bins;
  grt::bin_grains<Space>(grains.position_m, grt::cells_between_nodes(grid), bins);
  grt::SmoothedGrainFields<Mem> fields(grid);
  grt::smooth_grains_to_nodes<Space>(grid, grains, bins, mean_d_m, fields, conversion);
  return {to_host(fields.solid_fraction), to_host(fields.velocity_x_mps), to_host(fields.velocity_y_mps)};
}

template <class Space>
std::array<HostField, 2> gradient_on(const grt::NodeGrid& grid, const HostField& pressure_pa) {
  using Mem = typename Space::memory_space;
  const auto p = field_on_device<grt::NodeFieldDouble<Mem>>(grid, pressure_pa, "pressure");
  grt::PressureGradient<Mem> gradient(grid);
  grt::pressure_gradient_at_nodes<Space>(grid, p, gradient);
  return {to_host(gradient.x_pa_per_m), to_host(gradient.y_pa_per_m)};
}

struct GasParameters {
  double solid_density_kgpm3 = 1050.0;
  double floor = 1e-3;
};

// Accelerations (a_x0, a_y0, a_x1, ...) from node pressure and node solid fraction.
template <class Space>
std::vector<double> acceleration_on(const grt::NodeGrid& grid, const HostGrains& h, const HostField& pressure_pa,
                                    const HostField& rho, const GasParameters& gas) {
  using Mem = typename Space::memory_space;
  const auto grains = to_device<Mem>(h);
  const auto p = field_on_device<grt::NodeFieldDouble<Mem>>(grid, pressure_pa, "pressure");
  const auto solid = field_on_device<grt::NodeField<Mem>>(grid, rho, "solid_fraction");
  grt::PressureGradient<Mem> gradient(grid);
  grt::pressure_gradient_at_nodes<Space>(grid, p, gradient);
  typename grt::Grains<Mem>::Vector acceleration("acceleration", h.size());
  grt::gas_acceleration<Space>(grid, grains.position_m, gradient, solid, gas.solid_density_kgpm3, gas.floor,
                               acceleration);
  return to_host(acceleration);
}

// ---- serial reference -------------------------------------------------------------------

// The four nodes of a point's cell with their bilinear weights.
struct Corner {
  int node;
  double weight;
};

std::array<Corner, 4> reference_corners(const grt::NodeGrid& grid, double x, double y) {
  const double sx = x / grid.dx_m, sy = y / grid.dy_m;
  const int i = std::clamp(int(std::floor(sx)), 0, grid.nx - 2), j = std::clamp(int(std::floor(sy)), 0, grid.ny - 2);
  const double fx = std::clamp(sx - i, 0.0, 1.0), fy = std::clamp(sy - j, 0.0, 1.0);
  const int n = j * grid.nx + i;
  return {{{n, (1 - fx) * (1 - fy)}, {n + 1, fx * (1 - fy)}, {n + grid.nx, (1 - fx) * fy}, {n + grid.nx + 1, fx * fy}}};
}

double reference_area(const grt::NodeGrid& grid, int node) {
  return grid.control_area_m2(node % grid.nx, node / grid.nx);
}

// Scatter grain by grain, then divide.
HostFields reference_smoothing(const grt::NodeGrid& grid, const HostGrains& h, double mean_d_m,
                               grt::SolidFractionConversion conversion) {
  const std::size_t nodes = std::size_t(grid.node_count());
  HostField solid(nodes, 0.0), volume(nodes, 0.0), px(nodes, 0.0), py(nodes, 0.0);
  for (int g = 0; g < h.size(); ++g) {
    const double measure = conversion == area ? grt::pi / 4 * h.d[g] * h.d[g] : h.volume(g) / mean_d_m;
    for (const Corner& c : reference_corners(grid, h.x[g], h.y[g])) {
      solid[c.node] += c.weight * measure;
      volume[c.node] += c.weight * h.volume(g);
      px[c.node] += c.weight * h.volume(g) * h.vx[g];
      py[c.node] += c.weight * h.volume(g) * h.vy[g];
    }
  }
  HostFields r{HostField(nodes), HostField(nodes, 0.0), HostField(nodes, 0.0)};
  for (std::size_t n = 0; n < nodes; ++n) {
    r.rho[n] = solid[n] / reference_area(grid, int(n));
    if (volume[n] > 0) r.ux[n] = px[n] / volume[n], r.uy[n] = py[n] / volume[n];
  }
  return r;
}

std::array<HostField, 2> reference_gradient(const grt::NodeGrid& grid, const HostField& p) {
  std::array<HostField, 2> g{HostField(p.size()), HostField(p.size())};
  const int nx = grid.nx, ny = grid.ny;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int l = std::max(i - 1, 0), r = std::min(i + 1, nx - 1), b = std::max(j - 1, 0),
                t = std::min(j + 1, ny - 1);
      g[0][j * nx + i] = (p[j * nx + r] - p[j * nx + l]) / ((r - l) * grid.dx_m);
      g[1][j * nx + i] = (p[t * nx + i] - p[b * nx + i]) / ((t - b) * grid.dy_m);
    }
  }
  return g;
}

double reference_interpolation(const grt::NodeGrid& grid, const HostField& field, double x, double y) {
  double v = 0.0;
  for (const Corner& c : reference_corners(grid, x, y)) v += c.weight * field[c.node];
  return v;
}

std::vector<double> reference_acceleration(const grt::NodeGrid& grid, const HostGrains& h, const HostField& p,
                                           const HostField& rho, const GasParameters& gas) {
  const auto gradient = reference_gradient(grid, p);
  std::vector<double> a;
  for (int g = 0; g < h.size(); ++g) {
    const double solid = std::max(reference_interpolation(grid, rho, h.x[g], h.y[g]), gas.floor);
    for (const HostField& component : gradient)
      a.push_back(-reference_interpolation(grid, component, h.x[g], h.y[g]) / (gas.solid_density_kgpm3 * solid));
  }
  return a;
}

// ---- comparisons ------------------------------------------------------------------------

double largest_magnitude(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

void expect_close(const std::vector<double>& got, const std::vector<double>& expected, const char* what) {
  ASSERT_EQ(got.size(), expected.size()) << what;
  const double tolerance = round_off * std::max(largest_magnitude(expected), 1e-300);
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], expected[k], tolerance) << what << " at " << k;
}

template <class Space>
void expect_smoothing_matches_reference(const grt::NodeGrid& grid, const HostGrains& h, double mean_d_m) {
  for (const auto conversion : {monolayer, area}) {
    const auto got = smooth_on<Space>(grid, h, mean_d_m, conversion);
    const auto expected = reference_smoothing(grid, h, mean_d_m, conversion);
    expect_close(got.rho, expected.rho, "solid fraction");
    expect_close(got.ux, expected.ux, "velocity x");
    expect_close(got.uy, expected.uy, "velocity y");
  }
}

// Σ_n ρ_n A_n d̄ against Σ_i V_i (monolayer) and Σ_n ρ_n A_n against Σ_i π d_i²/4 (area).
template <class Space>
void expect_exact_mass(const grt::NodeGrid& grid, const HostGrains& h, double mean_d_m) {
  double volume = 0.0, disk_area = 0.0;
  for (int g = 0; g < h.size(); ++g) volume += h.volume(g), disk_area += grt::pi / 4 * h.d[g] * h.d[g];
  const auto on_nodes = [&](grt::SolidFractionConversion conversion) {
    const auto rho = smooth_on<Space>(grid, h, mean_d_m, conversion).rho;
    double total = 0.0;
    for (std::size_t n = 0; n < rho.size(); ++n) total += rho[n] * reference_area(grid, int(n));
    return total;
  };
  EXPECT_NEAR(on_nodes(monolayer) * mean_d_m, volume, round_off * volume);
  EXPECT_NEAR(on_nodes(area), disk_area, round_off * disk_area);
}

// The adversarial grid: 4 × 3 cells of 0.25 m (exactly representable), W = 1, H = 0.75.
const grt::NodeGrid exact_grid = grt::NodeGrid::for_cell(1.0, 0.75, 0.25);
// A grid whose spacing is not representable (W / 14, H / 18): boundary positions round.
const grt::NodeGrid inexact_grid = grt::NodeGrid::for_cell(0.01, 0.013, 0.0007);
constexpr double unit_d = 0.1;

std::vector<HostGrains> adversarial_grain_sets() {
  const double w = exact_grid.width_m(), h = exact_grid.height_m();
  std::vector<HostGrains> sets;
  sets.push_back(grains_at({}, unit_d));                                            // no grains: every cell empty
  sets.push_back(grains_at({{0.4, 0.3}}, unit_d));                                  // a single grain
  sets.push_back(grains_at({{0.0, 0.0}, {w, h}, {0.0, h}, {w, 0.0}}, unit_d));      // corners
  sets.push_back(grains_at({{0.0, 0.3}, {w, 0.4}, {0.6, 0.0}, {0.1, h}}, unit_d));  // centres on walls
  sets.push_back(grains_at({{0.05, 0.3}, {w - 0.05, 0.4}, {0.6, 0.05}, {0.1, h - 0.05}}, unit_d));     // touching walls
  sets.push_back(grains_at({{0.25, 0.3}, {0.5, 0.1}, {0.3, 0.25}, {0.75, 0.6}, {0.6, 0.5}}, unit_d));  // cell edges
  sets.push_back(grains_at({{0.25, 0.25}, {0.5, 0.5}, {0.75, 0.25}, {0.25, 0.5}}, unit_d));            // on nodes
  sets.push_back(grains_at({{-0.01, 0.3}, {w + 0.2, 0.3}, {0.3, -1.0}, {0.3, h + 1e-9}}, unit_d));     // outside
  HostGrains one_cell;  // all grains in one cell, listed in reverse position order
  for (int i = 0; i < 500; ++i)
    one_cell.add(0.51 + 0.0004 * (500 - i), 0.26 + 0.0003 * i, unit_d * (1 + 0.001 * i), 1, 2);
  sets.push_back(one_cell);
  return sets;
}

// Grains on every node and every wall point of the inexact grid: x = i·dx is not exact.
HostGrains grains_on_inexact_nodes() {
  HostGrains g;
  for (int j = 0; j < inexact_grid.ny; ++j)
    for (int i = 0; i < inexact_grid.nx; ++i) g.add(i * inexact_grid.dx_m, j * inexact_grid.dy_m, 3e-4, i, j);
  g.add(inexact_grid.width_m(), 0.5 * inexact_grid.dy_m, 3e-4);
  g.add(0.5 * inexact_grid.dx_m, inexact_grid.height_m(), 3e-4);
  return g;
}

}  // namespace

TEST(BilinearWeights, AreAPartitionOfUnityThatReproducesLinearFunctions) {
  const auto cells = grt::cells_between_nodes(inexact_grid);
  EXPECT_EQ(cells.nx, inexact_grid.nx - 1);
  EXPECT_EQ(cells.ny, inexact_grid.ny - 1);
  EXPECT_EQ(cells.cell_dx_m, inexact_grid.dx_m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-1e-4, 0.0101), uy(-1e-4, 0.0131);
  for (int k = 0; k < 1000; ++k) {
    const double x = ux(rng), y = uy(rng);
    const auto w = grt::bilinear_weights(cells, x, y);
    double sum = 0.0, x_back = 0.0, y_back = 0.0;
    for (int b = 0; b < 2; ++b) {
      for (int a = 0; a < 2; ++a) {
        EXPECT_GE(w.weight(a, b), 0.0);
        sum += w.weight(a, b);
        x_back += w.weight(a, b) * inexact_grid.x_m(w.column + a);
        y_back += w.weight(a, b) * inexact_grid.y_m(w.row + b);
      }
    }
    EXPECT_NEAR(sum, 1.0, 4 * std::numeric_limits<double>::epsilon());
    // Inside the box the weights reproduce the position; outside, the nearest wall point.
    EXPECT_NEAR(x_back, std::clamp(x, 0.0, inexact_grid.width_m()), 1e-15);
    EXPECT_NEAR(y_back, std::clamp(y, 0.0, inexact_grid.height_m()), 1e-15);
  }
}

TEST(BilinearWeights, PointsOnTheFarWallsGoToTheLastNodes) {
  const auto cells = grt::cells_between_nodes(inexact_grid);
  const auto on_right_wall = grt::bilinear_weights(cells, inexact_grid.width_m(), 0.004);
  EXPECT_EQ(on_right_wall.column + 1, inexact_grid.nx - 1);
  EXPECT_NEAR(on_right_wall.fraction_x, 1.0, 1e-12);
  const auto on_top = grt::bilinear_weights(cells, 0.004, inexact_grid.height_m());
  EXPECT_EQ(on_top.row + 1, inexact_grid.ny - 1);
  EXPECT_NEAR(on_top.fraction_y, 1.0, 1e-12);
}

template <class Space>
class Smoothing : public ::testing::Test {};
TYPED_TEST_SUITE(Smoothing, grt::test::ExecutionSpaces);

TYPED_TEST(Smoothing, RandomGrainsMatchReference) {
  const double d = 1e-3;
  const auto grid = grt::NodeGrid::for_cell(0.02, 0.03, 2.5 * d);
  expect_smoothing_matches_reference<TypeParam>(grid, random_grains(3000, 0.02, 0.03, d, 5), d);
  expect_smoothing_matches_reference<TypeParam>(grid, random_grains(300, 0.02, 0.01, d, 6), d);  // empty top
}

TYPED_TEST(Smoothing, AdversarialInputsMatchReference) {
  for (const auto& grains : adversarial_grain_sets())
    expect_smoothing_matches_reference<TypeParam>(exact_grid, grains, unit_d);
  expect_smoothing_matches_reference<TypeParam>(inexact_grid, grains_on_inexact_nodes(), 3e-4);
}

TYPED_TEST(Smoothing, MassIsExact) {
  for (const auto& grains : adversarial_grain_sets()) expect_exact_mass<TypeParam>(exact_grid, grains, unit_d);
  expect_exact_mass<TypeParam>(inexact_grid, grains_on_inexact_nodes(), 3e-4);
  expect_exact_mass<TypeParam>(grt::NodeGrid::for_cell(0.02, 0.03, 2.5e-3), random_grains(3000, 0.02, 0.03, 1e-3, 8),
                               1e-3);
}

TYPED_TEST(Smoothing, UniformVelocityIsThatVelocityWhereThereAreGrains) {
  const double d = 1e-3;
  const auto grid = grt::NodeGrid::for_cell(0.02, 0.03, 2.5 * d);
  auto grains = random_grains(2000, 0.02, 0.012, d, 9);  // the upper nodes stay empty
  std::fill(grains.vx.begin(), grains.vx.end(), as_real(0.3));
  std::fill(grains.vy.begin(), grains.vy.end(), as_real(-1.7));
  const auto got = smooth_on<TypeParam>(grid, grains, d, monolayer);
  int empty = 0;
  for (std::size_t n = 0; n < got.rho.size(); ++n) {
    const bool has_grains = got.rho[n] > 0;
    empty += !has_grains;
    // Σ w V v / Σ w V: both sums of ~30 terms carry their own rounding, a few ε each.
    EXPECT_NEAR(got.ux[n], has_grains ? as_real(0.3) : 0.0, round_off * 0.3) << n;
    EXPECT_NEAR(got.uy[n], has_grains ? as_real(-1.7) : 0.0, round_off * 1.7) << n;
  }
  EXPECT_GT(empty, 0);
}

template <class Space>
class GridToParticle : public ::testing::Test {};
TYPED_TEST_SUITE(GridToParticle, grt::test::ExecutionSpaces);

namespace {

HostField random_pressure(const grt::NodeGrid& grid, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> overpressure(-300.0, 300.0);
  HostField p(std::size_t(grid.node_count()));
  for (double& v : p) v = 101325.0 + overpressure(rng);
  return p;
}

HostField linear_pressure(const grt::NodeGrid& grid, double p0_pa, double dpdx, double dpdy) {
  HostField p(std::size_t(grid.node_count()));
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) p[j * grid.nx + i] = p0_pa + dpdx * grid.x_m(i) + dpdy * grid.y_m(j);
  return p;
}

// Grains everywhere, on nodes and on all four walls of `grid`.
HostGrains grains_everywhere(const grt::NodeGrid& grid, unsigned seed) {
  auto g = random_grains(500, grid.width_m(), grid.height_m(), 0.4 * grid.dx_m, seed);
  const double w = grid.width_m(), h = grid.height_m();
  for (const auto& p : std::vector<std::array<double, 2>>{{0, 0}, {w, h}, {0, h}, {w, 0}, {w, 0.3 * h}, {0.2 * w, h}})
    g.add(p[0], p[1], 0.4 * grid.dx_m);
  for (int i = 0; i < grid.nx; ++i) g.add(grid.x_m(i), grid.y_m(i % grid.ny), 0.4 * grid.dx_m);
  return g;
}

}  // namespace

TYPED_TEST(GridToParticle, GradientMatchesReference) {
  for (const auto& grid : {exact_grid, inexact_grid}) {
    const auto p = random_pressure(grid, 12);
    const auto got = gradient_on<TypeParam>(grid, p);
    const auto expected = reference_gradient(grid, p);
    expect_close(got[0], expected[0], "dP/dx");
    expect_close(got[1], expected[1], "dP/dy");
  }
}

// P = P0 + a x + b y: ∇P = (a, b) at every node, walls included, so at every grain. With ρ_s = 1
// and ρ ≡ 1 the acceleration is −∇P(x_i) itself. Differences of P ≈ P0 = 1e5 Pa lose ~2ε·P0/Δ
// Pa/m (the rounding of each P), interpolation and Real rounding a few ε of the gradient.
TYPED_TEST(GridToParticle, LinearPressureGivesTheExactGradientAtEveryGrain) {
  const double a = 2300.0, b = -5100.0;
  for (const auto& grid : {exact_grid, inexact_grid}) {
    const auto grains = grains_everywhere(grid, 13);
    const HostField ones(std::size_t(grid.node_count()), 1.0);
    const auto acceleration =
        acceleration_on<TypeParam>(grid, grains, linear_pressure(grid, 101325.0, a, b), ones, {1.0, 1e-3});
    const double tolerance = 8 * std::numeric_limits<double>::epsilon() * 101325.0 / grid.dx_m + 4 * eps * 5100.0;
    for (int g = 0; g < grains.size(); ++g) {
      EXPECT_NEAR(acceleration[2 * g], -a, tolerance) << "grain " << g;
      EXPECT_NEAR(acceleration[2 * g + 1], -b, tolerance) << "grain " << g;
    }
  }
}

TYPED_TEST(GridToParticle, AccelerationMatchesReference) {
  const double d = 1e-3;
  const auto grid = grt::NodeGrid::for_cell(0.02, 0.03, 2.5 * d);
  const auto grains = random_grains(2000, 0.02, 0.015, d, 14);
  const auto p = random_pressure(grid, 15);
  const auto rho = smooth_on<TypeParam>(grid, grains, d, monolayer).rho;
  const GasParameters gas{1050.0, 0.05};  // active in part of the dilute region
  expect_close(acceleration_on<TypeParam>(grid, grains, p, rho, gas), reference_acceleration(grid, grains, p, rho, gas),
               "acceleration");
  for (const auto& adversarial : adversarial_grain_sets()) {
    const auto p_exact = random_pressure(exact_grid, 16);
    const auto rho_exact = smooth_on<TypeParam>(exact_grid, adversarial, unit_d, monolayer).rho;
    expect_close(acceleration_on<TypeParam>(exact_grid, adversarial, p_exact, rho_exact, gas),
                 reference_acceleration(exact_grid, adversarial, p_exact, rho_exact, gas), "acceleration");
  }
}

// A grain always weighs on its own nodes: with ρ smoothed from the grains themselves,
// ρ(x_i) ≥ V_i / (4 dx dy d̄) (grt::gas_acceleration's bound), so a floor of 0 is safe. Read ρ(x_i)
// back as −1/a_x for ∂P/∂x = 1 Pa/m, ρ_s = 1.
TYPED_TEST(GridToParticle, AGrainAlwaysSeesItsOwnSolidFraction) {
  const double d = 1e-3;
  const auto grid = grt::NodeGrid::for_cell(0.02, 0.03, 2.5 * d);
  // Lone grains (no two share a node: the tightest case), in corners, on walls, on a node, in cells.
  const auto lone = grains_at(
      {{0, 0}, {0.02, 0.03}, {0.0117, 0.0012}, {0.0199, 0.0151}, {0.005, 0.01}, {0.01, 0.03}, {0.0031, 0.0213}}, d);
  for (const auto& grains : {lone, grains_everywhere(grid, 17)}) {
    const auto rho = smooth_on<TypeParam>(grid, grains, d, monolayer).rho;
    const auto a = acceleration_on<TypeParam>(grid, grains, linear_pressure(grid, 0.0, 1.0, 0.0), rho, {1.0, 0.0});
    for (int g = 0; g < grains.size(); ++g) {
      const double bound = grains.volume(g) / (4 * grid.dx_m * grid.dy_m * d);
      EXPECT_GE(-1.0 / a[2 * g], bound * (1 - round_off)) << "grain " << g;
    }
  }
}

TYPED_TEST(GridToParticle, FloorCapsTheAccelerationOnEmptyNodes) {
  const auto grains = grains_at({{0.3, 0.4}, {1.0, 0.75}}, unit_d);
  const HostField empty(std::size_t(exact_grid.node_count()), 0.0);
  const auto a = acceleration_on<TypeParam>(exact_grid, grains, linear_pressure(exact_grid, 0.0, 2.0, -3.0), empty,
                                            {2000.0, 0.01});
  for (int g = 0; g < grains.size(); ++g) {
    EXPECT_NEAR(a[2 * g], -2.0 / (2000.0 * 0.01), round_off * 0.1);
    EXPECT_NEAR(a[2 * g + 1], 3.0 / (2000.0 * 0.01), round_off * 0.15);
  }
}

TEST(SmoothingDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  using grt::test::DefaultSpace;
  using grt::test::SerialSpace;
  const double d = 1.4e-4;
  const auto grid = grt::NodeGrid::for_cell(0.028, 0.034, 2.5 * d);
  const auto grains = random_grains(100000, 0.028, 0.034, d, 19);
  for (const auto conversion : {monolayer, area}) {
    const auto serial = smooth_on<SerialSpace>(grid, grains, d, conversion);
    const auto parallel = smooth_on<DefaultSpace>(grid, grains, d, conversion);
    EXPECT_EQ(serial.rho, parallel.rho);
    EXPECT_EQ(serial.ux, parallel.ux);
    EXPECT_EQ(serial.uy, parallel.uy);
  }
  const auto rho = smooth_on<SerialSpace>(grid, grains, d, monolayer).rho;
  const auto p = random_pressure(grid, 20);
  EXPECT_EQ(acceleration_on<SerialSpace>(grid, grains, p, rho, {}),
            acceleration_on<DefaultSpace>(grid, grains, p, rho, {}));
}

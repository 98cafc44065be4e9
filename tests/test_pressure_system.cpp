// The discretised gas equation: Carman–Kozeny and the face averaging, second-order
// convergence to a manufactured solution, exact conservation of the gas in a closed cell with
// moving grains, P = P₀ exactly for a packing at rest, Boyle's law under uniform compaction,
// open walls, and the rejection of invalid inputs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "backends.hpp"
#include "pressure_fields.hpp"
#include "solver/pressure/pressure_step.hpp"

namespace {

using grt::test::GasStepHostFields;
using grt::test::HostField;

const grt::GasParameters gas;  // DESIGN.md §2: μ = 1.8e-5 Pa s, d = 140 µm, C = 180, ρ_c = 0.25

/// A value as the device fields of type Real store it.
double as_real(double v) {
  return double(grt::Real(v));
}

grt::SolverSettings tight(grt::SolverKind kind = grt::SolverKind::multigrid_cg) {
  auto s = grt::SolverSettings::defaults_for(kind);
  s.relative_tolerance = 1e-13;
  return s;
}

GasStepHostFields uniform_fields(const grt::NodeGrid& g, double rho_before, double rho_after) {
  return {HostField(g.nx, g.ny, rho_before), HostField(g.nx, g.ny, rho_after), HostField(g.nx, g.ny),
          HostField(g.nx, g.ny), HostField(g.nx, g.ny)};
}

/// One gas step on a backend; returns p'⁺ and the solver's report.
template <class Space>
HostField step_on(const grt::NodeGrid& g, const GasStepHostFields& host, double dt_s, const grt::OpenWalls& open,
                  const grt::SolverSettings& settings, grt::SolveReport* report = nullptr) {
  using Mem = typename Space::memory_space;
  grt::GasPressureStep<Space> step(gas, open, settings);
  grt::NodeFieldDouble<Mem> p_after("p_after", g.ny, g.nx);
  const auto r = step.advance(g, grt::test::to_device<Mem>(host), dt_s, p_after);
  if (report) *report = r;
  EXPECT_TRUE(r.converged()) << r.message;
  return grt::test::to_host(p_after);
}

template <class Space>
HostField assembled_rhs(const grt::NodeGrid& g, const GasStepHostFields& host, double dt_s,
                        const grt::OpenWalls& open) {
  grt::PressureSystem<typename Space::memory_space> system;
  grt::assemble_pressure_system<Space>(g, grt::test::to_device<typename Space::memory_space>(host), gas, dt_s, open,
                                       system);
  return grt::test::to_host(system.rhs);
}

template <class Space>
grt::test::HostOperator assembled_operator(const grt::NodeGrid& g, const GasStepHostFields& host, double dt_s) {
  grt::PressureSystem<typename Space::memory_space> system;
  grt::assemble_pressure_system<Space>(g, grt::test::to_device<typename Space::memory_space>(host), gas, dt_s, {},
                                       system);
  return grt::test::operator_to_host(system.op);
}

double gas_content(const grt::NodeGrid& g, const HostField& rho, const HostField& p) {
  double c = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      c += (1.0 - rho(j, i)) * (gas.ambient_pressure_Pa + p(j, i)) * g.control_area_m2(i, j);
  return c;
}

// ---- the manufactured solution ----

// Smooth fields on a 20 mm × 30 mm cell: ρ ∈ [0.35, 0.55] (above the cutoff, so κ is smooth),
// u·n = 0 and ∂p/∂n = 0 on the walls.
constexpr double mms_w = 0.02, mms_h = 0.03;
double mms_rho(double x, double y) {
  return 0.45 + 0.07 * std::sin(2.0 * grt::pi * x / mms_w) * std::cos(grt::pi * y / mms_h) + 0.03 * y / mms_h;
}
double mms_p(double x, double y) {
  return 400.0 * std::cos(grt::pi * x / mms_w) * std::cos(grt::pi * y / mms_h) +
         150.0 * std::cos(2 * grt::pi * y / mms_h);
}
double mms_px(double x, double y) {
  return -400.0 * grt::pi / mms_w * std::sin(grt::pi * x / mms_w) * std::cos(grt::pi * y / mms_h);
}
double mms_py(double x, double y) {
  return -400.0 * grt::pi / mms_h * std::cos(grt::pi * x / mms_w) * std::sin(grt::pi * y / mms_h) -
         300.0 * grt::pi / mms_h * std::sin(2 * grt::pi * y / mms_h);
}
double mms_ux(double x, double y) {
  return 0.05 * std::sin(grt::pi * x / mms_w) * (1.0 + 0.5 * y / mms_h);
}
double mms_uy(double x, double y) {
  return -0.1 * std::sin(grt::pi * y / mms_h) * (1.0 + 0.3 * std::cos(grt::pi * x / mms_w));
}
double mms_conductivity(double x, double y) {
  return (gas.ambient_pressure_Pa + mms_p(x, y)) * grt::carman_kozeny_permeability_m2(mms_rho(x, y), gas) /
         gas.viscosity_Pa_s;
}
// The flux φ P u − K ∇p; its divergence is the source that makes mms_p the steady solution.
double mms_flux_x(double x, double y) {
  return (1.0 - mms_rho(x, y)) * (gas.ambient_pressure_Pa + mms_p(x, y)) * mms_ux(x, y) -
         mms_conductivity(x, y) * mms_px(x, y);
}
double mms_flux_y(double x, double y) {
  return (1.0 - mms_rho(x, y)) * (gas.ambient_pressure_Pa + mms_p(x, y)) * mms_uy(x, y) -
         mms_conductivity(x, y) * mms_py(x, y);
}
// Fourth-order central difference with step 1e-4·L: truncation ~1e-16, rounding ~1e-12
// relative, far below the discretisation error it is compared with (≥ 1e-5).
double derivative(const std::function<double(double)>& f, double at, double step) {
  return (f(at - 2 * step) - 8 * f(at - step) + 8 * f(at + step) - f(at + 2 * step)) / (12 * step);
}
double mms_source(double x, double y) {
  return derivative([&](double s) { return mms_flux_x(s, y); }, x, 1e-4 * mms_w) +
         derivative([&](double s) { return mms_flux_y(x, s); }, y, 1e-4 * mms_h);
}

/// Largest and area-weighted RMS error of the steady discrete solution on an n-interval grid.
template <class Space>
std::pair<double, double> manufactured_errors(int intervals_x) {
  using Mem = typename Space::memory_space;
  const grt::NodeGrid g{intervals_x + 1, 3 * intervals_x / 2 + 1, mms_w / intervals_x, mms_h / (3 * intervals_x / 2)};
  GasStepHostFields host = uniform_fields(g, 0.0, 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_m(i), y = g.y_m(j);
      host.rho_before(j, i) = host.rho_after(j, i) = mms_rho(x, y);
      host.ux(j, i) = mms_ux(x, y), host.uy(j, i) = mms_uy(x, y), host.p_before(j, i) = mms_p(x, y);
    }
  // Δt with D Δt ≈ L² (D = K/φ ≈ 1 m²/s): at the grid scale diffusion dominates the storage
  // term by D Δt / Δ² = 256…16384, so the error is that of the spatial discretisation; over the
  // cell the storage term still pins the mean (a much longer step leaves the system nearly
  // singular, and the O(Δ²) quadrature error of the source then shifts p by a large constant).
  const double dt_s = 4e-4;
  grt::PressureSystem<Mem> system;
  grt::assemble_pressure_system<Space>(g, grt::test::to_device<Mem>(host), gas, dt_s, {}, system);
  HostField rhs = grt::test::to_host(system.rhs);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) rhs(j, i) += mms_source(g.x_m(i), g.y_m(j)) * g.control_area_m2(i, j);
  Kokkos::deep_copy(system.rhs, grt::test::to_device<double, Mem>(rhs));
  auto p = grt::test::to_device<double, Mem>(host.p_before);
  // A step of 1 s makes the system nearly singular (round-off floor ~3e-13); 1e-11 is far
  // below the discretisation errors measured (≥ 1e-6 relative).
  auto settings = tight();
  settings.relative_tolerance = 1e-11;
  grt::PressureLinearSolver<Space> solver(settings);
  const auto report = solver.solve(system.op, system.rhs, p);
  EXPECT_TRUE(report.converged()) << report.message;
  const auto solution = grt::test::to_host(p);
  double max_error = 0.0, sum_sq = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double e = solution(j, i) - mms_p(g.x_m(i), g.y_m(j));
      max_error = std::max(max_error, std::abs(e));
      sum_sq += e * e * g.control_area_m2(i, j);
    }
  return {max_error, std::sqrt(sum_sq / (mms_w * mms_h))};
}

}  // namespace

TEST(CarmanKozeny, MatchesTheDesignTableAndCutsOffBelowRhoC) {
  EXPECT_NEAR(grt::carman_kozeny_permeability_m2(0.58, gas), 2.4e-11, 0.01 * 2.4e-11);
  auto small = gas;
  small.grain_diameter_m = 70e-6;
  EXPECT_NEAR(grt::carman_kozeny_permeability_m2(0.58, small), 6.0e-12, 0.01 * 6.0e-12);
  EXPECT_EQ(grt::carman_kozeny_permeability_m2(0.0, gas), grt::carman_kozeny_permeability_m2(0.25, gas));
  EXPECT_GT(grt::carman_kozeny_permeability_m2(0.3, gas), grt::carman_kozeny_permeability_m2(0.31, gas));
  // κ(ρ_c)/κ(0.58) ≈ 31: the default cutoff bounds the jump between packing and bubble.
  EXPECT_NEAR(grt::carman_kozeny_permeability_m2(0.0, gas) / grt::carman_kozeny_permeability_m2(0.58, gas), 30.6, 0.1);
}

TEST(GasParameters, ValidateNamesTheBadField) {
  EXPECT_EQ(gas.validate(), "");
  auto bad = gas;
  bad.viscosity_Pa_s = -1.0;
  EXPECT_NE(bad.validate().find("viscosity_Pa_s"), std::string::npos);
  bad = gas;
  bad.permeability_cutoff_solid_fraction = 1.0;
  EXPECT_NE(bad.validate().find("permeability_cutoff_solid_fraction"), std::string::npos);
}

template <class Space>
class PressureSystem : public ::testing::Test {};
TYPED_TEST_SUITE(PressureSystem, grt::test::ExecutionSpaces);

TYPED_TEST(PressureSystem, FacesAreHarmonicMeansOfNodeConductivities) {
  const grt::NodeGrid g{4, 3, 0.35e-3, 0.4e-3};
  auto host = uniform_fields(g, 0.58, 0.58);
  host.rho_before(1, 2) = 0.1;  // a bubble node next to the packing: K jumps ×31
  host.p_before(1, 1) = 250.0;
  const double dt_s = 2e-5;
  const auto op = assembled_operator<TypeParam>(g, host, dt_s);
  auto k = [&](int j, int i) {
    return (gas.ambient_pressure_Pa + host.p_before(j, i)) *
           grt::carman_kozeny_permeability_m2(as_real(host.rho_before(j, i)), gas) / gas.viscosity_Pa_s;
  };
  const double k1 = k(1, 1), k2 = k(1, 2);
  EXPECT_NEAR(op.face_x(1, 2), 2 * k1 * k2 / (k1 + k2) * g.dy_m / g.dx_m, 1e-12 * op.face_x(1, 2));
  EXPECT_NEAR(op.face_x(0, 1), k(0, 0) * 0.5 * g.dy_m / g.dx_m, 1e-12 * op.face_x(0, 1));  // wall row: half face
  EXPECT_EQ(op.face_x(1, 0), 0.0);
  EXPECT_EQ(op.face_y(3, 2), 0.0);
  EXPECT_NEAR(op.storage(0, 0), (1.0 - as_real(0.58)) * g.control_area_m2(0, 0) / dt_s, 1e-12 * op.storage(0, 0));
}

TYPED_TEST(PressureSystem, PackingAtRestKeepsAmbientPressureExactly) {
  const auto g = grt::NodeGrid::for_cell(0.014, 0.0215, 0.35e-3);
  auto random_packing = grt::test::paper_like_fields(g, 5);
  random_packing.rho_after = random_packing.rho_before;
  random_packing.ux = random_packing.uy = random_packing.p_before = HostField(g.nx, g.ny);
  for (const auto& fields : {uniform_fields(g, 0.58, 0.58), random_packing})
    for (const auto kind : {grt::SolverKind::jacobi, grt::SolverKind::gauss_seidel, grt::SolverKind::multigrid,
                            grt::SolverKind::multigrid_cg})
      for (const bool open : {false, true}) {
        grt::SolveReport report;
        const auto p = step_on<TypeParam>(g, fields, 2e-5, {false, false, false, open}, tight(kind), &report);
        EXPECT_EQ(grt::test::max_abs(p), 0.0) << grt::to_string(kind);
        EXPECT_EQ(report.iterations, 0);
      }
}

TYPED_TEST(PressureSystem, UniformCompactionFollowsBoylesLaw) {
  // Porosity 0.42 → 0.40 everywhere, no flow: φ⁺ P⁺ = φ⁻ P₀ exactly, P uniform.
  const auto g = grt::NodeGrid::for_cell(0.01, 0.012, 0.35e-3);
  const auto p = step_on<TypeParam>(g, uniform_fields(g, 0.58, 0.60), 2e-5, {}, tight());
  const double expected = gas.ambient_pressure_Pa * ((1.0 - as_real(0.58)) / (1.0 - as_real(0.60)) - 1.0);
  for (const double v : p.values) EXPECT_NEAR(v, expected, 1e-9 * expected);
}

TYPED_TEST(PressureSystem, ClosedCellConservesGasWithMovingGrains) {
  const grt::NodeGrid g = grt::NodeGrid::for_cell(0.014, 0.021, 0.35e-3);
  auto grains = grt::test::HostGrains::jittered_packing(g, 140e-6, 0.05, 7);
  GasStepHostFields fields = uniform_fields(g, 0.0, 0.0);
  grains.smooth(g, fields.rho_before, fields.ux, fields.uy);
  fields.rho_before = grt::test::rounded_to_real(fields.rho_before);
  const double dt_s = 5e-4;  // 25 µm per step at 0.05 m/s: ρ changes by a few % every step
  double largest_change = 0.0;
  for (int step = 0; step < 6; ++step) {
    grains.move(g, dt_s);
    HostField unused_x, unused_y;
    grains.smooth(g, fields.rho_after, unused_x, unused_y);
    fields.rho_after = grt::test::rounded_to_real(fields.rho_after);
    const auto p_after = step_on<TypeParam>(g, fields, dt_s, {}, tight());
    const double before = gas_content(g, fields.rho_before, fields.p_before);
    const double after = gas_content(g, fields.rho_after, p_after);
    largest_change = std::max(largest_change, std::abs(after - before) / before);
    EXPECT_GT(grt::test::max_abs(p_after), 1.0);  // the grains did compress the gas
    fields.p_before = p_after;
    grains.smooth(g, fields.rho_before, fields.ux, fields.uy);
    fields.rho_before = grt::test::rounded_to_real(fields.rho_before);
  }
  EXPECT_LE(largest_change, 1e-10);
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", largest_change);
  ::testing::Test::RecordProperty("largest_relative_change", text);
}

TYPED_TEST(PressureSystem, OpenWallHoldsAmbientPressureAndReleasesGas) {
  const auto g = grt::NodeGrid::for_cell(0.01, 0.012, 0.35e-3);
  const auto p = step_on<TypeParam>(g, uniform_fields(g, 0.58, 0.60), 2e-5, {false, false, false, true}, tight());
  for (int i = 0; i < g.nx; ++i) EXPECT_EQ(p(g.ny - 1, i), 0.0);
  for (int j = 0; j + 1 < g.ny; ++j) EXPECT_GT(p(j, g.nx / 2), 0.0);
  // Less gas than a closed cell would keep: some left through the top.
  const double closed = gas_content(g, HostField(g.nx, g.ny, 0.60), HostField(g.nx, g.ny, 0.0)) * 0.42 / 0.40;
  EXPECT_LT(gas_content(g, HostField(g.nx, g.ny, 0.60), p), closed);
}

TYPED_TEST(PressureSystem, RightHandSideCarriesGasWithTheGrains) {
  // A uniform packing moving right at 1 cm/s, no porosity change: every interior node gets
  // as much gas as it passes on, and no gas crosses a wall, so the left column loses and the
  // right column gains φ P₀ u per unit face length.
  const grt::NodeGrid g{5, 4, 1e-3, 1e-3};
  auto fields = uniform_fields(g, 0.5, 0.5);
  fields.ux = HostField(g.nx, g.ny, 0.01);
  const auto rhs = assembled_rhs<TypeParam>(g, fields, 1e-3, {});
  const double flux_per_length = (1.0 - as_real(0.5)) * gas.ambient_pressure_Pa * as_real(0.01);
  for (int j = 0; j < g.ny; ++j) {
    const double ly = (j == 0 || j == g.ny - 1) ? 0.5e-3 : 1e-3;
    EXPECT_NEAR(rhs(j, 0), -flux_per_length * ly, 1e-9);
    EXPECT_NEAR(rhs(j, g.nx - 1), flux_per_length * ly, 1e-9);
    for (int i = 1; i + 1 < g.nx; ++i) EXPECT_NEAR(rhs(j, i), 0.0, 1e-12);
  }
}

TEST(PressureDiscretisation, ConvergesAtSecondOrder) {
  std::vector<std::pair<double, double>> errors;
  for (const int n : {16, 32, 64, 128}) errors.push_back(manufactured_errors<grt::test::DefaultSpace>(n));
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double max_order = std::log2(errors[k - 1].first / errors[k].first);
    const double rms_order = std::log2(errors[k - 1].second / errors[k].second);
    RecordProperty("order_max_" + std::to_string(k), std::to_string(max_order));
    RecordProperty("order_rms_" + std::to_string(k), std::to_string(rms_order));
    if (k + 1 == errors.size()) {
      ::testing::Test::RecordProperty("finest_max_error_Pa", std::to_string(errors[k].first));
      EXPECT_GE(max_order, 1.8);
      EXPECT_LE(max_order, 2.2);
      EXPECT_GE(rms_order, 1.8);
      EXPECT_LE(rms_order, 2.2);
    }
  }
}

TYPED_TEST(PressureSystem, InvalidInputsAreRejectedWithAReason) {
  using Mem = typename TypeParam::memory_space;
  const grt::NodeGrid g{6, 5, 1e-3, 1e-3};
  grt::GasPressureStep<TypeParam> step(gas, {}, grt::SolverSettings{});
  grt::NodeFieldDouble<Mem> p_after("p_after", g.ny, g.nx);
  Kokkos::deep_copy(p_after, 7.0);
  auto expect_rejected = [&](const GasStepHostFields& fields, double dt_s, const std::string& reason) {
    const auto report = step.advance(g, grt::test::to_device<Mem>(fields), dt_s, p_after);
    EXPECT_EQ(report.status, grt::SolveStatus::invalid_input);
    EXPECT_NE(report.message.find(reason), std::string::npos) << report.message;
    EXPECT_EQ(grt::test::to_host(p_after).values, HostField(g.nx, g.ny, 7.0).values);  // untouched
  };
  auto fields = uniform_fields(g, 0.5, 0.5);
  expect_rejected(fields, 0.0, "dt_s");
  fields.rho_after(2, 3) = 1.0;
  expect_rejected(fields, 1e-5, "after the step outside [0, 1)");
  fields = uniform_fields(g, 0.5, 0.5);
  fields.uy(1, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(fields, 1e-5, "non-finite grain velocity");
  fields = uniform_fields(g, 0.5, 0.5);
  fields.p_before(0, 0) = std::numeric_limits<double>::infinity();
  expect_rejected(fields, 1e-5, "non-finite overpressure");
}

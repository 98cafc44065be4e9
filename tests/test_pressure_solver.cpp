// The pressure solvers: agreement with Eigen's sparse Cholesky of the same matrix, multigrid
// convergence factor per V-cycle on a paper-like coefficient field (also with a 10³–10⁴ κ
// contrast and on odd/even sizes), the same solution from every solver, clear reporting of
// iteration limits, stalls, divergence and breakdown, and bitwise Serial/default agreement.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "backends.hpp"
#include "pressure_fields.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "sparse_cholesky.hpp"

namespace {

using grt::SolverKind;
using grt::test::HostField;

const std::vector<SolverKind> all_kinds = {SolverKind::jacobi, SolverKind::gauss_seidel, SolverKind::multigrid,
                                           SolverKind::multigrid_cg};

/// The assembled system for paper-like fields on the cell W × H at the given spacing.
template <class Space>
grt::PressureSystem<typename Space::memory_space> paper_like_system(const grt::NodeGrid& g, unsigned seed,
                                                                    double cutoff = 0.25, double dt_s = 2e-5,
                                                                    const grt::OpenWalls& open = {}) {
  grt::GasParameters gas;
  gas.permeability_cutoff_solid_fraction = cutoff;
  grt::PressureSystem<typename Space::memory_space> system;
  const auto fields = grt::test::to_device<typename Space::memory_space>(grt::test::paper_like_fields(g, seed));
  grt::assemble_pressure_system<Space>(g, fields, gas, dt_s, open, system);
  return system;
}

const grt::NodeGrid paper_grid = grt::NodeGrid::for_cell(0.056, 0.086, 0.35e-3);  // 161 × 246

grt::NodeGrid paper_cell(double spacing_m) {
  return grt::NodeGrid::for_cell(0.056, 0.086, spacing_m);
}

template <class Space>
struct Solved {
  HostField x;
  grt::SolveReport report;
};

template <class Space>
Solved<Space> solve_on(const grt::PressureSystem<typename Space::memory_space>& system,
                       const grt::SolverSettings& settings, const HostField& initial = {}) {
  using Mem = typename Space::memory_space;
  grt::NodeFieldDouble<Mem> x("x", system.op.ny, system.op.nx);
  if (!initial.values.empty()) Kokkos::deep_copy(x, grt::test::to_device<double, Mem>(initial));
  grt::PressureLinearSolver<Space> solver(settings);
  const auto report = solver.solve(system.op, system.rhs, x);
  return {grt::test::to_host(x), report};
}

grt::SolverSettings settings_for(SolverKind kind, double tolerance) {
  auto s = grt::SolverSettings::defaults_for(kind);
  s.relative_tolerance = tolerance;
  return s;
}

/// The operator's matrix from the apply kernel, solved by sparse Cholesky on the free nodes
/// (fixed nodes are 0). Columns are probed nine at a time: nodes with equal (i mod 3, j mod 3)
/// are three apart, so each row meets at most one of them within the stencil.
template <class Space>
HostField eigen_solution(const grt::PressureSystem<typename Space::memory_space>& system) {
  using Mem = typename Space::memory_space;
  const int nx = system.op.nx, ny = system.op.ny;
  const auto fixed = system.op.has_fixed_nodes() ? grt::test::to_host(system.op.fixed) : HostField(nx, ny);
  std::vector<int> unknown(std::size_t(nx) * ny, -1);
  int n = 0;
  for (std::size_t k = 0; k < unknown.size(); ++k)
    if (fixed.values[k] == 0.0) unknown[k] = n++;
  std::vector<grt::test::MatrixEntry> entries;
  grt::NodeFieldDouble<Mem> probe("probe", ny, nx), column("column", ny, nx);
  for (int colour = 0; colour < 9; ++colour) {
    HostField e(nx, ny);
    for (int j = colour / 3; j < ny; j += 3)
      for (int i = colour % 3; i < nx; i += 3) e(j, i) = 1.0;
    Kokkos::deep_copy(probe, grt::test::to_device<double, Mem>(e));
    grt::apply_operator<Space>(system.op, probe, column);
    const auto a = grt::test::to_host(column);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int jc = j + dj, ic = i + di;
            if (jc < 0 || jc >= ny || ic < 0 || ic >= nx || e(jc, ic) == 0.0) continue;
            const int row = unknown[std::size_t(j) * nx + i], col = unknown[std::size_t(jc) * nx + ic];
            if (row >= 0 && col >= 0 && a(j, i) != 0.0) entries.push_back({row, col, a(j, i)});
          }
  }
  const auto b = grt::test::to_host(system.rhs);
  std::vector<double> rhs(n);
  for (std::size_t k = 0; k < unknown.size(); ++k)
    if (unknown[k] >= 0) rhs[unknown[k]] = b.values[k];
  const std::vector<double> x = grt::test::sparse_cholesky_solve(n, entries, rhs);
  EXPECT_EQ(x.size(), std::size_t(n)) << "the sparse Cholesky factorisation failed";
  HostField out(nx, ny);
  if (x.size() != std::size_t(n)) return out;
  for (std::size_t k = 0; k < unknown.size(); ++k)
    if (unknown[k] >= 0) out.values[k] = x[unknown[k]];
  return out;
}

double relative_difference(const HostField& a, const HostField& b) {
  return grt::test::max_difference(a, b) / grt::test::max_abs(b);
}

/// Residual norms after each of `cycles` V-cycles from x = 0, the first entry being ‖b‖.
template <class Space>
std::vector<double> multigrid_history(const grt::PressureSystem<typename Space::memory_space>& system, int cycles,
                                      grt::MultigridSettings settings = {}) {
  using Mem = typename Space::memory_space;
  grt::Multigrid<Space> mg(settings);
  EXPECT_TRUE(mg.setup(system.op));
  grt::NodeFieldDouble<Mem> x("x", system.op.ny, system.op.nx), r("r", system.op.ny, system.op.nx);
  std::vector<double> norms{grt::node_norm<Space>(system.rhs)};
  for (int c = 0; c < cycles; ++c) {
    mg.cycle(system.rhs, x);
    grt::compute_residual<Space>(system.op, system.rhs, x, r);
    norms.push_back(grt::node_norm<Space>(r));
  }
  return norms;
}

/// The worst residual reduction of one cycle after the first `skip` cycles, leaving out
/// cycles that start at round-off (below 1e-13 ‖b‖), where the ratio means nothing.
double worst_factor(const std::vector<double>& norms, std::size_t skip) {
  double worst = 0.0;
  for (std::size_t k = skip + 1; k < norms.size(); ++k)
    if (norms[k - 1] > 1e-13 * norms[0]) worst = std::max(worst, norms[k] / norms[k - 1]);
  return worst;
}

}  // namespace

template <class Space>
class PressureSolver : public ::testing::Test {};
TYPED_TEST_SUITE(PressureSolver, grt::test::ExecutionSpaces);

TYPED_TEST(PressureSolver, AgreesWithEigenSparseCholesky) {
  // Conditioning of these systems is below ~1e4, so a relative residual of 1e-13 bounds the
  // relative error by ~1e-9. Jacobi and Gauss–Seidel need ~10⁴ sweeps at 1e-13 on the
  // high-contrast fields; they are compared on the first case (and with the other solvers in
  // AllSolversReachTheSameSolution).
  struct Case {
    grt::NodeGrid grid;
    double cutoff;
    grt::OpenWalls open;
  };
  const std::vector<Case> cases = {{paper_cell(4e-3), 0.25, {}},
                                   {paper_cell(2.9e-3), 0.02, {}},
                                   {paper_cell(3.3e-3), 0.25, {true, false, true, false}},
                                   {grt::NodeGrid{2, 3, 1e-3, 1e-3}, 0.25, {}}};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& c = cases[k];
    const auto system = paper_like_system<TypeParam>(c.grid, 3, c.cutoff, 2e-5, c.open);
    const auto expected = eigen_solution<TypeParam>(system);
    for (const auto kind : all_kinds) {
      if (k > 0 && (kind == SolverKind::jacobi || kind == SolverKind::gauss_seidel)) continue;
      const auto got = solve_on<TypeParam>(system, settings_for(kind, 1e-13));
      EXPECT_TRUE(got.report.converged()) << got.report.message;
      EXPECT_LE(relative_difference(got.x, expected), 1e-9)
          << grt::to_string(kind) << " on " << c.grid.nx << "x" << c.grid.ny;
    }
  }
}

TEST(Multigrid, LevelsCoarsenOddAndEvenSizesToTheBottomSolve) {
  using Space = grt::test::DefaultSpace;
  const auto system = paper_like_system<Space>(paper_grid, 1);
  grt::Multigrid<Space> mg;
  ASSERT_TRUE(mg.setup(system.op));
  const std::vector<std::pair<int, int>> expected = {{161, 246}, {81, 123}, {41, 62}, {21, 31}};
  ASSERT_EQ(mg.level_count(), int(expected.size()));
  for (int l = 0; l < mg.level_count(); ++l) {
    EXPECT_EQ(mg.level_operator(l).nx, expected[l].first);
    EXPECT_EQ(mg.level_operator(l).ny, expected[l].second);
  }
}

TEST(Multigrid, VCycleReducesTheResidualFivefoldOnThePaperGrid) {
  using Space = grt::test::DefaultSpace;
  for (const double dt_s : {1e-5, 3e-5}) {
    const auto norms = multigrid_history<Space>(paper_like_system<Space>(paper_grid, 1, 0.25, dt_s), 8);
    const double factor = worst_factor(norms, 1);
    EXPECT_LE(factor, 0.2) << "dt " << dt_s;
    RecordProperty("factor_161x246_dt" + std::to_string(dt_s), std::to_string(factor));
  }
}

TEST(Multigrid, VCycleStillConvergesWithAThousandfoldContrast) {
  // Cutoff 0.02 instead of 0.25: κ of the bubbles and the dilute region ×4600 that of the
  // packing, and air pockets that nearly float (storage ≪ conductance). Measured 0.13 here;
  // plain V-cycles degrade on such fields at finer grids, which is what MG-CG is for.
  using Space = grt::test::DefaultSpace;
  const auto norms = multigrid_history<Space>(paper_like_system<Space>(paper_grid, 1, 0.02, 2e-5), 8);
  EXPECT_LE(worst_factor(norms, 1), 0.3);
  RecordProperty("factor_161x246_cutoff0.02", std::to_string(worst_factor(norms, 1)));
}

TEST(MultigridCg, ConvergesWhereNearlyFloatingBubblesSlowTheVCycle) {
  // ρ_c = 0.02: air pockets 4600 times more permeable than the packing, with tiny storage.
  // On this field plain V-cycles need 41 cycles to 1e-10; CG removes the few slow modes.
  using Space = grt::test::DefaultSpace;
  const auto system = paper_like_system<Space>(grt::NodeGrid::for_cell(0.035, 0.022, 0.35e-3), 6, 0.02, 2e-5);
  const auto cg = solve_on<Space>(system, settings_for(SolverKind::multigrid_cg, 1e-10));
  EXPECT_TRUE(cg.report.converged()) << cg.report.message;
  EXPECT_LE(cg.report.iterations, 12);
  auto cycles = settings_for(SolverKind::multigrid, 1e-10);
  cycles.max_iterations = 200;
  RecordProperty("multigrid_cycles", solve_on<Space>(system, cycles).report.iterations);
  RecordProperty("multigrid_cg_iterations", cg.report.iterations);
}

TEST(Multigrid, VCycleReducesTheResidualFivefoldAtFourTimesFiner) {
  using Space = grt::test::DefaultSpace;
  const auto grid = paper_cell(0.35e-3 / 4);  // 641 × 983
  ASSERT_EQ(grid.nx, 641);
  const auto norms = multigrid_history<Space>(paper_like_system<Space>(grid, 1, 0.25, 2e-5), 6);
  EXPECT_LE(worst_factor(norms, 1), 0.2);
  RecordProperty("factor_641x983", std::to_string(worst_factor(norms, 1)));
}

TEST(Multigrid, ConvergesOnAwkwardSizesAndWithOpenWalls) {
  using Space = grt::test::DefaultSpace;
  for (const auto& g : {grt::NodeGrid::for_cell(0.035, 0.022, 0.35e-3), grt::NodeGrid{2, 300, 1e-4, 1e-4},
                        grt::NodeGrid{64, 64, 1e-3, 1e-3}, grt::NodeGrid{4, 40, 1e-3, 1e-3}}) {
    const auto open = paper_like_system<Space>(g, 2, 0.25, 2e-5, {false, true, false, true});
    EXPECT_LE(worst_factor(multigrid_history<Space>(open, 6), 1), 0.2) << g.nx << "x" << g.ny;
  }
}

TYPED_TEST(PressureSolver, AllSolversReachTheSameSolution) {
  // 41 × 62 on the paper cell: Jacobi converges in a few thousand sweeps. A relative residual
  // of 1e-10 bounds the error by ~cond·1e-10 ≲ 1e-7 relative.
  const auto system = paper_like_system<TypeParam>(paper_cell(1.4e-3), 4);
  const auto reference = solve_on<TypeParam>(system, settings_for(SolverKind::multigrid_cg, 1e-14)).x;
  for (const auto kind : all_kinds) {
    const auto got = solve_on<TypeParam>(system, settings_for(kind, 1e-10));
    EXPECT_TRUE(got.report.converged()) << got.report.message;
    EXPECT_LE(got.report.relative_residual, 1e-10);
    EXPECT_LE(relative_difference(got.x, reference), 1e-7) << grt::to_string(kind);
  }
}

TYPED_TEST(PressureSolver, FailuresAreReportedNotAccepted) {
  const auto system = paper_like_system<TypeParam>(paper_cell(1e-3), 5);
  auto limited = settings_for(SolverKind::multigrid, 1e-12);
  limited.max_iterations = 2;
  auto r = solve_on<TypeParam>(system, limited).report;
  EXPECT_EQ(r.status, grt::SolveStatus::iteration_limit);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_NE(r.message.find("iteration limit (2)"), std::string::npos) << r.message;

  r = solve_on<TypeParam>(system, settings_for(SolverKind::multigrid_cg, 1e-19)).report;  // below round-off
  EXPECT_EQ(r.status, grt::SolveStatus::stalled) << r.message;
  EXPECT_NE(r.message.find("stalled"), std::string::npos);
  EXPECT_FALSE(r.converged());

  auto overrelaxed = settings_for(SolverKind::jacobi, 1e-10);
  overrelaxed.jacobi_weight = 2.5;
  r = solve_on<TypeParam>(system, overrelaxed).report;
  EXPECT_EQ(r.status, grt::SolveStatus::diverged) << r.message;

  auto indefinite = system;  // negative storage: not positive definite
  indefinite.op.storage = grt::NodeFieldDouble<typename TypeParam::memory_space>("neg", system.op.ny, system.op.nx);
  Kokkos::deep_copy(indefinite.op.storage, -1e3);
  for (const auto kind : {SolverKind::multigrid, SolverKind::multigrid_cg}) {
    r = solve_on<TypeParam>(indefinite, settings_for(kind, 1e-10)).report;
    EXPECT_EQ(r.status, grt::SolveStatus::breakdown) << r.message;
    EXPECT_NE(r.message.find("positive definite"), std::string::npos);
  }
}

TYPED_TEST(PressureSolver, ZeroRightHandSideGivesZeroAndAConvergedGuessIsKept) {
  auto system = paper_like_system<TypeParam>(paper_cell(2e-3), 6);
  const auto guess = grt::test::random_field(system.op.nx, system.op.ny, -5, 5, 9);
  const auto solution = solve_on<TypeParam>(system, settings_for(SolverKind::multigrid_cg, 1e-12)).x;
  for (const auto kind : all_kinds) {
    const auto again = solve_on<TypeParam>(system, settings_for(kind, 1e-12), solution);
    EXPECT_EQ(again.report.iterations, 0);
    EXPECT_EQ(again.x.values, solution.values);
  }
  Kokkos::deep_copy(system.rhs, 0.0);
  const auto zero = solve_on<TypeParam>(system, settings_for(SolverKind::multigrid, 1e-12), guess);
  EXPECT_TRUE(zero.report.converged());
  EXPECT_EQ(grt::test::max_abs(zero.x), 0.0);
}

namespace {

template <class Space>
std::vector<std::pair<int, double>> observed_checks(const grt::PressureSystem<typename Space::memory_space>& system,
                                                    const grt::SolverSettings& settings, grt::SolveReport& report) {
  std::vector<std::pair<int, double>> checks;
  grt::NodeFieldDouble<typename Space::memory_space> x("x", system.op.ny, system.op.nx);
  grt::PressureLinearSolver<Space> solver(settings);
  report = solver.solve(system.op, system.rhs, x,
                        [&](int iteration, double residual, const auto&) { checks.emplace_back(iteration, residual); });
  return checks;
}

}  // namespace

TYPED_TEST(PressureSolver, ObserverSeesEveryCheck) {
  const auto system = paper_like_system<TypeParam>(paper_cell(1e-3), 7);
  for (const auto kind : all_kinds) {
    grt::SolveReport report;
    const auto checks = observed_checks<TypeParam>(system, settings_for(kind, 1e-8), report);
    ASSERT_FALSE(checks.empty());
    const int interval = grt::SolverSettings::defaults_for(kind).check_interval;
    for (std::size_t k = 0; k < checks.size(); ++k) EXPECT_EQ(checks[k].first, int(k + 1) * interval);
    EXPECT_EQ(checks.back().first, report.iterations);
    EXPECT_LE(checks.back().second, 1e-8);
    if (kind != SolverKind::multigrid_cg) {  // CG reports its recurrence residual to the observer
      EXPECT_EQ(checks.back().second, report.relative_residual);
    }
  }
}

TEST(SolverKind, NamesRoundTrip) {
  for (const auto kind : all_kinds) EXPECT_EQ(grt::solver_kind_from_string(grt::to_string(kind)), kind);
  EXPECT_FALSE(grt::solver_kind_from_string("sor").has_value());
}

namespace {

template <class Space>
std::vector<double> every_solver_on(const grt::NodeGrid& g) {
  const auto system = paper_like_system<Space>(g, 8, 0.25, 2e-5, {false, false, false, true});
  std::vector<double> out;
  for (const auto kind : all_kinds) {
    auto s = settings_for(kind, 1e-12);
    if (kind == SolverKind::jacobi || kind == SolverKind::gauss_seidel) s.max_iterations = 300;
    const auto solved = solve_on<Space>(system, s);
    out.insert(out.end(), solved.x.values.begin(), solved.x.values.end());
    out.push_back(solved.report.relative_residual);
  }
  return out;
}

}  // namespace

TEST(PressureSolverDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  EXPECT_EQ(every_solver_on<grt::test::SerialSpace>(paper_grid), every_solver_on<grt::test::DefaultSpace>(paper_grid));
}

namespace {

/// Solves `system` with MG-CG launched step by step and in one team (rows and the devices'
/// node layout), expecting the same bits and the same report.
template <class Space>
void expect_one_team_is_launched(const grt::PressureSystem<typename Space::memory_space>& system,
                                 grt::SolverSettings settings, const HostField& initial, const char* what) {
  settings.execution = grt::SolveExecution::launches;
  const auto launched = solve_on<Space>(system, settings, initial);
  settings.execution = grt::SolveExecution::one_team;
  for (const auto layout : {grt::TeamLayout::rows, grt::TeamLayout::nodes}) {
    settings.one_team_layout = layout;
    const auto in_team = solve_on<Space>(system, settings, initial);
    const char* name = layout == grt::TeamLayout::rows ? "rows" : "nodes";
    EXPECT_EQ(in_team.x.values, launched.x.values) << what << ", " << name;
    EXPECT_EQ(in_team.report.status, launched.report.status) << what << ", " << name;
    EXPECT_EQ(in_team.report.iterations, launched.report.iterations) << what << ", " << name;
    EXPECT_EQ(in_team.report.relative_residual, launched.report.relative_residual) << what << ", " << name;
    EXPECT_EQ(in_team.report.message, launched.report.message) << what << ", " << name;
  }
}

}  // namespace

TYPED_TEST(PressureSolver, MgCgInOneTeamIsTheLaunchedSolveBitForBit) {
  // One team does the launched solve's operations in its order (the coarsest level repeating
  // Eigen's solve), so every outcome must match exactly: convergence on several levels, on one
  // level (the grid is its own coarsest), with an open wall and on odd sizes; a stall below
  // round-off, the iteration limit, breakdown, a zero right-hand side and a converged guess.
  using Mem = typename TypeParam::memory_space;
  const auto converging = settings_for(SolverKind::multigrid_cg, 1e-10);
  const HostField none;
  expect_one_team_is_launched<TypeParam>(paper_like_system<TypeParam>(paper_cell(1e-3), 11), converging, none,
                                         "three levels");
  expect_one_team_is_launched<TypeParam>(paper_like_system<TypeParam>(paper_cell(4e-3), 12), converging, none,
                                         "one level");
  const auto open = paper_like_system<TypeParam>(grt::NodeGrid::for_cell(0.031, 0.047, 0.7e-3), 13, 0.25, 2e-5,
                                                 {false, false, false, true});
  expect_one_team_is_launched<TypeParam>(open, converging, none, "open wall, odd sizes");
  const auto system = paper_like_system<TypeParam>(paper_cell(1e-3), 14);
  expect_one_team_is_launched<TypeParam>(system, settings_for(SolverKind::multigrid_cg, 1e-19), none, "stall");
  auto limited = converging;
  limited.max_iterations = 2;
  expect_one_team_is_launched<TypeParam>(system, limited, none, "iteration limit");
  auto indefinite = system;
  indefinite.op.storage = grt::NodeFieldDouble<Mem>("negative", system.op.ny, system.op.nx);
  Kokkos::deep_copy(indefinite.op.storage, -1e3);
  expect_one_team_is_launched<TypeParam>(indefinite, converging, none, "breakdown");
  const auto solution = solve_on<TypeParam>(system, converging).x;
  expect_one_team_is_launched<TypeParam>(system, converging, solution, "converged guess");
  auto zero = system;
  zero.rhs = grt::NodeFieldDouble<Mem>("zero", system.op.ny, system.op.nx);
  expect_one_team_is_launched<TypeParam>(
      zero, converging, grt::test::random_field(system.op.nx, system.op.ny, -5, 5, 15), "zero right-hand side");
}

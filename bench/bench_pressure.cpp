// Pressure solver benchmarks, on the default execution space.
//
// 1. Stencil kernels against the triad: operator apply, red–black Gauss–Seidel sweep (five
//    points), four-colour sweep (nine points, the coarse levels), full-weighting and
//    operator-dependent restriction, operator-dependent prolongation, on the node grids that
//    N = 1e4, 1e5, 1e6 grains occupy: the paper cell at the paper's 0.40 nodes per grain
//    (161 × 246 nodes for its 1e5 grains; 51 × 78 and 506 × 777 for 1e4 and 1e6). Bytes are
//    the minimum each kernel must move once (arrays read and written, neighbours from cache).
// 2. Solvers on the paper-like system (tests/pressure_fields.hpp, Δt = 2e-5 s, ρ_c = 0.25) of
//    the paper grid and 2× / 4× finer, from a zero initial guess to a relative residual of
//    1e-10 (BM_Solver/<grid>/<solver>), multigrid setup included; Jacobi and Gauss–Seidel get
//    ~40 s of sweeps at most on the paper grid, ~20 s on the finer ones (with GRT_BENCH_LONG=1
//    only). Printed: the residual and the error (max norm, against a multigrid-CG solution at
//    1e-13) versus wall time, as lines
//      curve <grid> <solver> <seconds> <iterations> <rel_residual> <rel_error>
//    and the time, iterations and error at 1e-6 and at 1e-10 as a line "table ...", also as
//    the counters t_1e-06_s, it_1e-06, t_1e-10_s, it_1e-10 (−1: not reached).
// 3. MG-CG at its default 1e-8 from zero, setup included, with a launch per step or in one
//    team (BM_MgCgExecution/<grid>/<launches|one_team>), on the paper scene's 81 × 98 grid and
//    the three above: on a GPU this says up to which size one team wins
//    (SolverSettings::one_team_max_device_nodes).

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bandwidth.hpp"
#include "bench_options.hpp"
#include "kernels/stencil.hpp"
#include "kernels/stencil_transfer.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "tests/pressure_fields.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;
using Mem = Space::memory_space;
using Field = grt::NodeFieldDouble<Mem>;

/// The paper cell with the paper's node density per grain (161 × 246 nodes for 1e5 grains).
grt::NodeGrid grid_for_grains(double grains) {
  return grt::NodeGrid::for_cell(0.056, 0.086, 0.35e-3 * std::sqrt(1e5 / grains));
}

/// The paper cell at the paper spacing divided by `refinement`.
grt::NodeGrid paper_grid(int refinement) {
  return grt::NodeGrid::for_cell(0.056, 0.086, 0.35e-3 / refinement);
}

std::string grid_name(const grt::NodeGrid& g) {
  return std::to_string(g.nx) + "x" + std::to_string(g.ny);
}

/// A paper-like system with its converged solution, built once per grid.
struct PaperSystem {
  grt::NodeGrid grid;
  grt::PressureSystem<Mem> system;
  Field reference;
};

const PaperSystem& paper_system(const grt::NodeGrid& g) {
  static std::map<std::pair<int, int>, std::unique_ptr<PaperSystem>>* cache = nullptr;
  if (!cache) {
    cache = new std::map<std::pair<int, int>, std::unique_ptr<PaperSystem>>();
    Kokkos::push_finalize_hook([] { cache->clear(); });  // Views must go before Kokkos does
  }
  auto& entry = (*cache)[{g.nx, g.ny}];
  if (!entry) {
    entry = std::make_unique<PaperSystem>();
    entry->grid = g;
    grt::assemble_pressure_system<Space>(g, grt::test::to_device<Mem>(grt::test::paper_like_fields(g, 1)), {}, 2e-5, {},
                                         entry->system);
    entry->reference = Field("reference", g.ny, g.nx);
    auto settings = grt::SolverSettings::defaults_for(grt::SolverKind::multigrid_cg);
    settings.relative_tolerance = 1e-13;
    grt::PressureLinearSolver<Space>(settings).solve(entry->system.op, entry->system.rhs, entry->reference);
  }
  return *entry;
}

double max_abs(const Field& a) {
  double m = 0.0;
  Kokkos::parallel_reduce(
      "bench::max_abs", grt::node_policy<Space>(int(a.extent(0)), int(a.extent(1))),
      KOKKOS_LAMBDA(const int j, const int i, double& v) { v = grt::max_of(v, grt::abs_of(a(j, i))); },
      Kokkos::Max<double>(m));
  return m;
}

double relative_error(const Field& x, const Field& reference) {
  Field d("difference", x.extent(0), x.extent(1));
  Kokkos::deep_copy(d, x);
  grt::node_axpby<Space>(-1.0, reference, 1.0, d);
  return max_abs(d) / max_abs(reference);
}

// ---------------------------------------------------------------------------------------------
// 1. Stencil kernels

/// The level-0 operator of the paper-like system for N grains and its multigrid level 1.
struct KernelSetup {
  grt::StencilOperator<Mem> fine, coarse;
  grt::OperatorTransfer<Mem> transfer;
  Field x, b, y, coarse_field;
};

KernelSetup kernel_setup(double grains) {
  const auto g = grid_for_grains(grains);
  KernelSetup k;
  grt::PressureSystem<Mem> system;
  grt::assemble_pressure_system<Space>(g, grt::test::to_device<Mem>(grt::test::paper_like_fields(g, 1)), {}, 2e-5, {},
                                       system);
  k.fine = system.op;
  k.b = system.rhs;
  k.transfer = grt::OperatorTransfer<Mem>::allocate(g.nx, g.ny, "transfer");
  grt::compute_operator_transfer<Space>(k.fine, k.transfer);
  k.coarse = grt::StencilOperator<Mem>::allocate(k.transfer.ax.coarse_n, k.transfer.ay.coarse_n, true, false, "c");
  grt::coarsen_operator<Space>(k.fine, k.transfer, k.coarse);
  k.x = Field("x", g.ny, g.nx);
  k.y = Field("y", g.ny, g.nx);
  k.coarse_field = Field("coarse", k.coarse.ny, k.coarse.nx);
  Kokkos::deep_copy(k.x, 1.0);
  return k;
}

void label_with_grid(benchmark::State& state, int nx, int ny) {
  state.counters["nodes"] = double(nx) * ny;
  state.SetLabel(std::to_string(nx) + "x" + std::to_string(ny));
}

void BM_StencilApply(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.fine.nx, k.fine.ny);
  grt::bench::run_kernel(state, 40.0 * k.fine.nx * k.fine.ny, [&] { grt::apply_operator<Space>(k.fine, k.x, k.y); });
}

void BM_RedBlackSweep(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.fine.nx, k.fine.ny);
  grt::bench::run_kernel(state, 48.0 * k.fine.nx * k.fine.ny,
                         [&] { grt::gauss_seidel_sweep<Space>(k.fine, k.b, k.x); });
}

void BM_FourColourSweepNinePoint(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.coarse.nx, k.coarse.ny);
  Field b("b", k.coarse.ny, k.coarse.nx);
  grt::bench::run_kernel(state, 64.0 * k.coarse.nx * k.coarse.ny,
                         [&] { grt::gauss_seidel_sweep<Space>(k.coarse, b, k.coarse_field); });
}

void BM_RestrictFullWeighting(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.fine.nx, k.fine.ny);
  grt::bench::run_kernel(state, 8.0 * (k.fine.nx * k.fine.ny + k.coarse.nx * k.coarse.ny),
                         [&] { grt::restrict_full_weighting<Space>(k.x, k.coarse_field); });
}

void BM_RestrictOperatorDependent(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.fine.nx, k.fine.ny);
  // The fine field and its four weights per node, the coarse field written.
  grt::bench::run_kernel(state, 40.0 * k.fine.nx * k.fine.ny + 8.0 * k.coarse.nx * k.coarse.ny,
                         [&] { grt::restrict_transpose<Space>(k.transfer, k.x, k.coarse_field); });
}

void BM_ProlongateOperatorDependent(benchmark::State& state) {
  auto k = kernel_setup(double(state.range(0)));
  label_with_grid(state, k.fine.nx, k.fine.ny);
  // Four weights and the fine field read and written per fine node, the coarse field read.
  grt::bench::run_kernel(state, 48.0 * k.fine.nx * k.fine.ny + 8.0 * k.coarse.nx * k.coarse.ny,
                         [&] { grt::prolongate<Space>(k.transfer, k.coarse_field, k.y, true); });
}

// ---------------------------------------------------------------------------------------------
// 2. Solvers

/// One point of a convergence history; error < 0 where it was not computed.
struct Sample {
  double seconds;
  int iterations;
  double residual;
  double error;
};

/// A solve to a relative residual of 1e-10 from x = 0, recording time, iterations and
/// residual at every residual check, and the error against the reference at geometrically
/// spaced checks and at the first check below 1e-6 and below 1e-10. Time spent on the error is
/// left out; the multigrid setup is in.
std::vector<Sample> history(const PaperSystem& p, grt::PressureLinearSolver<Space>& solver) {
  std::vector<Sample> samples;
  Field x("x", p.grid.ny, p.grid.nx);
  Kokkos::Timer timer;
  double left_out = 0.0;
  int next_error = 1;
  bool below_6 = false, below_10 = false;
  auto observe = [&](int iteration, double residual, const Field& current) {
    Kokkos::fence();
    const double now = timer.seconds() - left_out;
    Kokkos::Timer pause;
    const bool crossing = (!below_6 && residual <= 1e-6) || (!below_10 && residual <= 1e-10);
    double error = -1.0;
    if (crossing || iteration >= next_error) {
      error = relative_error(current, p.reference);
      next_error = std::max(iteration + 1, int(iteration * 1.25));
    }
    below_6 = below_6 || residual <= 1e-6;
    below_10 = below_10 || residual <= 1e-10;
    samples.push_back({now, iteration, residual, error});
    left_out += pause.seconds();
  };
  Kokkos::fence();
  timer.reset();
  solver.solve(p.system.op, p.system.rhs, x, observe);
  return samples;
}

bool relaxation(grt::SolverKind kind) {
  return kind == grt::SolverKind::jacobi || kind == grt::SolverKind::gauss_seidel;
}

/// Settings for `kind` to 1e-10; relaxation is capped at ~budget_s of sweeps (timed here).
grt::SolverSettings settings_for(const PaperSystem& p, grt::SolverKind kind, double budget_s) {
  auto s = grt::SolverSettings::defaults_for(kind);
  s.relative_tolerance = 1e-10;
  if (relaxation(kind)) {
    auto probe = s;
    probe.relative_tolerance = 0.0;
    probe.max_iterations = 200;
    probe.stall_window = 0;
    grt::PressureLinearSolver<Space> solver(probe);
    Field x("x", p.grid.ny, p.grid.nx);
    Kokkos::Timer timer;
    solver.solve(p.system.op, p.system.rhs, x);
    Kokkos::fence();
    s.max_iterations = int(std::min(1e7, budget_s * probe.max_iterations / timer.seconds()));
  }
  return s;
}

/// The first sample at or below `tolerance`, or nullptr.
const Sample* first_below(const std::vector<Sample>& samples, double tolerance) {
  for (const auto& s : samples)
    if (s.residual <= tolerance) return &s;
  return nullptr;
}

void BM_Solver(benchmark::State& state, int refinement, grt::SolverKind kind) {
  const auto& p = paper_system(paper_grid(refinement));
  // Relaxation gets ~40 s of sweeps on the paper grid, where it can finish, ~20 s on finer ones.
  grt::PressureLinearSolver<Space> solver(settings_for(p, kind, refinement == 1 ? 40.0 : 20.0));
  std::vector<Sample> best;
  for (auto _ : state) {
    // A shared machine: neighbours preempt us at random. Multigrid solves take ~0.1 s, so they
    // run ten times (after one that allocates) and each point keeps its fastest time; the
    // runs are bitwise identical, so the points match.
    const int runs = relaxation(kind) ? 1 : 10;
    if (!relaxation(kind)) history(p, solver);
    for (int r = 0; r < runs; ++r) {
      const auto samples = history(p, solver);
      if (best.empty()) best = samples;
      for (std::size_t k = 0; k < best.size() && k < samples.size(); ++k)
        best[k].seconds = std::min(best[k].seconds, samples[k].seconds);
    }
    state.SetIterationTime(best.back().seconds);
  }
  const std::string name = grid_name(p.grid) + " " + grt::to_string(kind);
  for (const auto& s : best)
    if (s.error >= 0.0)
      std::printf("curve %s %.6f %d %.3e %.3e\n", name.c_str(), s.seconds, s.iterations, s.residual, s.error);
  std::printf("table %s", name.c_str());
  for (const double tolerance : {1e-6, 1e-10}) {
    const Sample* s = first_below(best, tolerance);
    if (s)
      std::printf(" | %.4f s %d it err %.1e", s->seconds, s->iterations, s->error);
    else
      std::printf(" | > %.1f s (%d it, residual %.1e)", best.back().seconds, best.back().iterations,
                  best.back().residual);
    char key[32];
    std::snprintf(key, sizeof key, "t_%.0e_s", tolerance);
    state.counters[key] = s ? s->seconds : -1.0;
    std::snprintf(key, sizeof key, "it_%.0e", tolerance);
    state.counters[key] = s ? s->iterations : -1.0;
  }
  std::printf("\n");
  std::fflush(stdout);
  state.counters["final_residual"] = best.back().residual;
}

/// One MG-CG solve to the default 1e-8 from zero, launched step by step or in one team
/// (SolverSettings::execution): on a GPU, where the two cross over is what
/// one_team_max_device_nodes should say.
void BM_MgCgExecution(benchmark::State& state, grt::NodeGrid grid, grt::SolveExecution execution) {
  const auto& p = paper_system(grid);
  auto settings = grt::SolverSettings::defaults_for(grt::SolverKind::multigrid_cg);
  settings.execution = execution;
  grt::PressureLinearSolver<Space> solver(settings);
  Field x("x", grid.ny, grid.nx);
  int iterations = 0;
  for (auto _ : state) {
    Kokkos::deep_copy(x, 0.0);
    iterations = solver.solve(p.system.op, p.system.rhs, x).iterations;
    Kokkos::fence();
  }
  state.counters["iterations"] = iterations;
  label_with_grid(state, grid.nx, grid.ny);
}

const bool registered = [] {
  const std::pair<const char*, void (*)(benchmark::State&)> kernels[] = {
      {"BM_StencilApply", BM_StencilApply},
      {"BM_RedBlackSweep", BM_RedBlackSweep},
      {"BM_FourColourSweepNinePoint", BM_FourColourSweepNinePoint},
      {"BM_RestrictFullWeighting", BM_RestrictFullWeighting},
      {"BM_RestrictOperatorDependent", BM_RestrictOperatorDependent},
      {"BM_ProlongateOperatorDependent", BM_ProlongateOperatorDependent}};
  for (const auto& [name, fn] : kernels)
    benchmark::RegisterBenchmark(name, fn)
        ->Arg(10000)
        ->Arg(100000)
        ->Arg(1000000)
        ->ArgName("grains")
        ->UseManualTime()
        ->Repetitions(5)  // a shared machine: the median of five runs
        ->ReportAggregatesOnly(true)
        ->Unit(benchmark::kMicrosecond);
  using grt::SolverKind;
  for (const int refinement : {1, 2, 4})
    for (const auto kind :
         {SolverKind::jacobi, SolverKind::gauss_seidel, SolverKind::multigrid, SolverKind::multigrid_cg}) {
      if (refinement > 1 && relaxation(kind) && !grt::bench::long_benchmarks()) continue;  // ~20 s each
      const std::string name = "BM_Solver/" + grid_name(paper_grid(refinement)) + "/" + grt::to_string(kind);
      benchmark::RegisterBenchmark(name.c_str(), BM_Solver, refinement, kind)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  const grt::NodeGrid paper_scene_grid = grt::NodeGrid::for_cell(0.028, 0.034, 0.35e-3);  // scenes/prl2007-140um.toml
  for (const auto& grid : {paper_scene_grid, paper_grid(1), paper_grid(2), paper_grid(4)})
    for (const auto execution : {grt::SolveExecution::launches, grt::SolveExecution::one_team}) {
      const std::string name = "BM_MgCgExecution/" + grid_name(grid) + "/" +
                               (execution == grt::SolveExecution::launches ? "launches" : "one_team");
      benchmark::RegisterBenchmark(name.c_str(), BM_MgCgExecution, grid, execution)->Unit(benchmark::kMillisecond);
    }
  return true;
}();

}  // namespace

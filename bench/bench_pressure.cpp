// Pressure solver benchmarks, on the default execution space.
//
// 1. Stencil kernels against the triad: operator apply, red–black Gauss–Seidel sweep (five
//    points), four-colour sweep (nine points, the coarse levels), full-weighting and
//    operator-dependent restriction, operator-dependent prolongation, on the node grids that
//    N = 1e4, 1e5, 1e6 grains occupy: the paper cell at the paper's 0.40 nodes per grain
//    (161 × 246 nodes for its 1e5 grains; 51 × 78 and 506 × 777 for 1e4 and 1e6). Bytes are
//    the minimum each kernel must move once (arrays read and written, neighbours from cache).
// 2. Solvers on the paper-like system (tests/pressure_fields.hpp, Δt = 2e-5 s, ρ_c = 0.25) of
//    the paper grid and 2× / 4× finer, from a zero initial guess:
//    - BM_PressureSolve/<grid>/<solver>/<tolerance>: wall time to the relative residual
//      (multigrid setup included), with counters iterations, rel_residual, rel_error (max-norm
//      error against a multigrid-CG solution at 1e-13) and converged. Jacobi and Gauss–Seidel
//      get at most ~15 s; converged = 0 then says they did not get there.
//    - BM_ConvergenceCurve/<grid>/<solver>: residual and error after growing iteration caps,
//      printed as lines "curve <grid> <solver> <seconds> <iterations> <rel_residual> <rel_error>".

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
#include "kernels/stencil.hpp"
#include "kernels/stencil_transfer.hpp"
#include "solver/pressure_solver.hpp"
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

struct Timed {
  double seconds;
  grt::SolveReport report;
  double error;
};

/// One solve from x = 0 with a solver that has already run once on this system (so that its
/// storage exists, as in a time step; its multigrid setup is redone and timed).
Timed timed_solve(const PaperSystem& p, grt::PressureLinearSolver<Space>& solver) {
  Field x("x", p.grid.ny, p.grid.nx);
  Kokkos::fence();
  Kokkos::Timer timer;
  const auto report = solver.solve(p.system.op, p.system.rhs, x);
  Kokkos::fence();
  const double seconds = timer.seconds();
  return {seconds, report, relative_error(x, p.reference)};
}

bool relaxation(grt::SolverKind kind) {
  return kind == grt::SolverKind::jacobi || kind == grt::SolverKind::gauss_seidel;
}

/// Settings for `kind`; relaxation is capped at ~budget_s of sweeps (timed on this system).
grt::SolverSettings capped_settings(const PaperSystem& p, grt::SolverKind kind, double tolerance, double budget_s) {
  auto s = grt::SolverSettings::defaults_for(kind);
  s.relative_tolerance = tolerance;
  if (relaxation(kind)) {
    auto probe = s;
    probe.relative_tolerance = 0.0;
    probe.max_iterations = 200;
    grt::PressureLinearSolver<Space> solver(probe);
    timed_solve(p, solver);
    const double per_sweep = timed_solve(p, solver).seconds / probe.max_iterations;
    s.max_iterations = int(std::min(1e7, budget_s / per_sweep));
  }
  return s;
}

void BM_PressureSolve(benchmark::State& state, int refinement, grt::SolverKind kind, double tolerance) {
  const auto& p = paper_system(paper_grid(refinement));
  grt::PressureLinearSolver<Space> solver(capped_settings(p, kind, tolerance, 15.0));
  if (!relaxation(kind)) timed_solve(p, solver);  // storage allocated once, as in a time step
  Timed last{};
  for (auto _ : state) {
    last = timed_solve(p, solver);
    state.SetIterationTime(last.seconds);
  }
  state.counters["iterations"] = last.report.iterations;
  state.counters["rel_residual"] = last.report.relative_residual;
  state.counters["rel_error"] = last.error;
  state.counters["converged"] = last.report.converged() ? 1 : 0;
}

void BM_ConvergenceCurve(benchmark::State& state, int refinement, grt::SolverKind kind) {
  const auto& p = paper_system(paper_grid(refinement));
  const std::string name = grid_name(p.grid) + " " + grt::to_string(kind);
  for (auto _ : state) {
    double total = 0.0;
    for (int cap = 1; total < (relaxation(kind) ? 30.0 : 10.0); cap = std::max(cap + 1, int(cap * 1.6))) {
      auto s = grt::SolverSettings::defaults_for(kind);
      s.relative_tolerance = 1e-14;
      s.max_iterations = cap;
      s.check_interval = 1;
      s.stall_window = 0;
      grt::PressureLinearSolver<Space> solver(s);
      const auto r = timed_solve(p, solver);
      total += r.seconds;
      std::printf("curve %s %.6f %d %.3e %.3e\n", name.c_str(), r.seconds, r.report.iterations,
                  r.report.relative_residual, r.error);
      if (r.report.relative_residual < 1e-13 || cap >= 1000000) break;
    }
    std::fflush(stdout);
    state.SetIterationTime(total);
  }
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
  const SolverKind kinds[] = {SolverKind::jacobi, SolverKind::gauss_seidel, SolverKind::multigrid,
                              SolverKind::multigrid_cg};
  for (const int refinement : {1, 2, 4}) {
    const auto g = paper_grid(refinement);
    for (const auto kind : kinds)
      for (const double tolerance : {1e-6, 1e-10}) {
        char name[96];
        std::snprintf(name, sizeof name, "BM_PressureSolve/%s/%s/%.0e", grid_name(g).c_str(), grt::to_string(kind),
                      tolerance);
        auto* b = benchmark::RegisterBenchmark(name, BM_PressureSolve, refinement, kind, tolerance);
        b->UseManualTime()->Unit(benchmark::kMillisecond);
        if (relaxation(kind)) b->Iterations(1);
      }
    for (const auto kind : kinds) {
      const std::string name = "BM_ConvergenceCurve/" + grid_name(g) + "/" + grt::to_string(kind);
      benchmark::RegisterBenchmark(name.c_str(), BM_ConvergenceCurve, refinement, kind)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  return true;
}();

}  // namespace

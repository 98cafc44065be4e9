#pragma once
// Contact problems for the solver benchmarks (grt-bench-contacts): a step's problem from a
// contact problem file (solver/io/contact_problem_file.hpp) solved by every scheme, and the
// piles of the depth benchmark, settled by the solver itself and kept as such files.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "dense_packing.hpp"
#include "solver/model/contact_problem.hpp"

namespace grt::bench {

using Mem = Space::memory_space;

/// A contact solver as the benchmarks name it: a scheme and its settings' variant.
struct SchemeChoice {
  std::string name;  ///< in benchmark names: "apgd", "gauss_seidel", ...
  ProjectionScheme scheme;
  double relaxation = 1.0;  ///< ω of the sweeps
  /// Iterations a benchmark solve may take at most (the sweeps need ~R² on a pile R rows deep:
  /// uncapped, the deep piles would take hours).
  int max_iterations = 2000000;
};

/// Every scheme a contact problem is solved with.
const std::vector<SchemeChoice>& benchmark_schemes();

/// The settings of `problem` with `choice`'s scheme, to a natural residual of tolerance_d mean
/// diameters, with no cap short of max_iterations (or the scheme's own) and no impact rule.
ProjectionSettings solve_settings(const ContactProblem& problem, const SchemeChoice& choice, double tolerance_d,
                                  int max_iterations);

/// Times solves of `problem` from its warm start (the row's time is one solve's wall time) and
/// reports rows, contacts, iterations, products, residual_d, error_d (the largest velocity
/// error against `reference`, a tight solve's velocities, times Δt in d̄; absent if empty) and
/// gap_violation_d.
void run_problem(benchmark::State& state, const DeviceContactProblem<Mem>& problem, const ProjectionSettings& settings,
                 double mean_diameter_m, const Grains<Mem>::Vector& reference);

/// The velocities of a tight solve of `problem` (natural residual 1e-9 d̄), every scheme's
/// reference for error_d: its own solution if that is so tight (the depth piles keep one), else
/// a solve by APGD from its warm start.
Grains<Mem>::Vector reference_velocity(ContactProblem problem);

/// The two states of a depth-benchmark pile.
enum class PileState { rest, landing };
const char* state_name(PileState state);

/// The depth benchmark's pile of `rows` rows, 64 d̄ wide, the paper's grains (140 µm, 10 %
/// polydispersity, 1050 kg/m³): settled by make_packing and turned onto the floor, then
/// - rest: ten steps of Δt = 1e-4 s under gravity, each solved to 1e-5 d̄; the problem of the
///   eleventh, warm-started from the tenth;
/// - landing: every grain moving at 0.3 m/s towards the floor, the first step, cold.
/// Its solution is a tight solve (reference_velocity). Built once and kept in `cache_dir` as
/// depth-v<version>-<rows>-<state>.h5, a contact problem file.
ContactProblem depth_problem(int rows, PileState state, const std::string& cache_dir);

}  // namespace grt::bench

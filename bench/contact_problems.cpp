#include "contact_problems.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "bandwidth.hpp"
#include "kernels/contact_solver.hpp"
#include "kernels/kokkos_compat.hpp"
#include "solver/io/file_io.hpp"
#include "solver/model/host_copy.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"

namespace grt::bench {
namespace {

constexpr int depth_width_d = 64;          ///< the piles' width in mean diameters
constexpr double depth_dt_s = 1e-4;        ///< the paper runs' step in the pile (time.dt_max_s)
constexpr int rest_steps = 10;             ///< steps under gravity before the rest problem's
constexpr double landing_speed_mps = 0.3;  ///< towards the floor
constexpr double step_tolerance_d = 1e-5;  ///< of the steps that make the rest state
/// The tight solve kept as a depth problem's solution, every scheme's reference.
constexpr double reference_tolerance_d = 1e-9;
constexpr int solve_cap = 2000000;
/// Bumped whenever the piles are built differently, so that no older cache is read.
constexpr int depth_cache_version = 4;

/// The scene of a depth pile: the paper's grains in a cell 64 d̄ wide and just tall enough for
/// the placement lattice, gas off, APGD solved to step_tolerance_d; the settling's steps are
/// adaptive, the pile's (stepping_scene) fixed.
Scene depth_scene(int rows) {
  Scene s;
  s.grains.count = std::int64_t(depth_width_d) * rows;
  s.cell.width_m = depth_width_d * s.grains.diameter_m;
  const double largest_m = s.grains.diameter_m * (1.0 + s.grains.polydispersity);
  const PlacementRequest spacing;
  const long lattice_rows = lattice_rows_needed(*s.grains.count, s.cell.width_m, largest_m, spacing.spacing_factor);
  s.cell.height_m = spacing.spacing_factor * largest_m * (1.0 + double(lattice_rows) * std::sqrt(3.0) / 2.0) +
                    4.0 * s.grains.diameter_m;
  s.gas.enabled = false;
  s.time.end_s = 1.0;
  s.contacts.tolerance_d = step_tolerance_d;
  s.contacts.max_iterations = solve_cap;
  s.contacts.impact_max_iterations = solve_cap;
  // The settling of a pile 800 rows deep lands later than the paper's 235 rows, and harder: with
  // the default 0.1 d̄ per step, the landing of 400 rows overlaps by more than 0.2 d̄.
  s.packing.max_time_s = 0.5;
  s.packing.max_displacement_d = 0.05;
  s.analysis.enabled = false;
  validate_scene(s);
  return s;
}

/// The settled packing, at rest against the top wall, turned over onto the floor.
SimulationSnapshot pile_on_floor(const Scene& scene, int rows) {
  std::fprintf(stderr, "depth pile of %d rows: settling %lld grains (kept for later runs)\n", rows,
               static_cast<long long>(*scene.grains.count));
  const PackingResult packing = make_packing<Space>(scene);
  SimulationSnapshot s;
  const std::size_t n = packing.grains.x_m.size();
  for (std::size_t g = 0; g < n; ++g) {
    s.position_m.push_back(Real(packing.grains.x_m[g]));
    s.position_m.push_back(Real(scene.cell.height_m - packing.grains.y_m[g]));
    s.diameter_m.push_back(Real(packing.grains.diameter_m[g]));
  }
  s.velocity_mps.assign(2 * n, Real(0));
  s.next_dt_s = depth_dt_s;
  return s;
}

/// `scene` stepped by depth_dt_s.
Scene stepping_scene(Scene scene) {
  scene.time.dt_mode = TimeStepMode::fixed;
  scene.time.dt_s = depth_dt_s;
  return scene;
}

/// The problem of step `step` of a simulation of `scene` from `start`, by steps of depth_dt_s.
ContactProblem problem_of_step(const Scene& scene, const SimulationSnapshot& start, long step) {
  const Scene stepping = stepping_scene(scene);
  Simulation<Space> sim(stepping, SimulationPhysics::of(stepping), start);
  sim.capture_contact_problems({step});
  while (sim.step() < step) sim.advance();
  return *sim.contact_problem();
}

/// `problem` with its solution replaced by a tight solve from its warm start.
void solve_tightly(ContactProblem& problem) {
  const auto d = to_device<Space>(problem);
  const ProjectionSettings settings =
      solve_settings(problem, benchmark_schemes().front(), reference_tolerance_d, solve_cap);
  ImpulseView<Mem> impulse;
  Grains<Mem>::Vector velocity;
  ContactSolverWorkspace<Mem> workspace;
  const ProjectionReport report = solve_from_warm_start<Space>(d, settings, impulse, velocity, workspace);
  record_solution<Space>(problem, impulse, velocity, report);
  problem.scheme = scheme_name(settings.scheme);
  problem.residual_tolerance_m = settings.residual_tolerance_m;
}

/// Both states' problems of a pile: a settling is the costly part.
std::pair<ContactProblem, ContactProblem> build_depth_problems(int rows) {
  const Scene scene = depth_scene(rows);
  SimulationSnapshot start = pile_on_floor(scene, rows);
  ContactProblem rest = problem_of_step(scene, start, rest_steps + 1);
  for (std::size_t k = 1; k < start.velocity_mps.size(); k += 2) start.velocity_mps[k] = Real(-landing_speed_mps);
  ContactProblem landing = problem_of_step(scene, start, 1);
  solve_tightly(rest);
  solve_tightly(landing);
  return {std::move(rest), std::move(landing)};
}

std::string depth_path(const std::string& cache_dir, int rows, PileState state) {
  return (std::filesystem::path(cache_dir) / ("depth-v" + std::to_string(depth_cache_version) + "-" +
                                              std::to_string(rows) + "-" + state_name(state) + ".h5"))
      .string();
}

/// Writes `problem` to `path` whole or not at all (via a temporary file and a rename).
void keep(const std::string& path, const ContactProblem& problem) {
  const std::string temporary = path + ".tmp";
  write_contact_problem(temporary, problem, true);
  std::filesystem::rename(temporary, path);
}

}  // namespace

const std::vector<SchemeChoice>& benchmark_schemes() {
  static const std::vector<SchemeChoice> schemes = {
      {"apgd", ProjectionScheme::apgd, 1.0},
      {"gauss_seidel", ProjectionScheme::coloured_gauss_seidel, 1.0, 20000},
  };
  return schemes;
}

ProjectionSettings solve_settings(const ContactProblem& problem, const SchemeChoice& choice, double tolerance_d,
                                  int max_iterations) {
  ProjectionSettings s = settings_of(problem);
  s.scheme = choice.scheme;
  s.residual_tolerance_m = tolerance_d * problem.mean_diameter_m;
  s.max_iterations = std::min(max_iterations, choice.max_iterations);
  s.impact_max_iterations = s.max_iterations;
  s.jacobi_relaxation = choice.relaxation;
  s.gauss_seidel_relaxation = choice.relaxation;
  return s;
}

const char* state_name(PileState state) {
  return state == PileState::rest ? "rest" : "landing";
}

ContactProblem depth_problem(int rows, PileState state, const std::string& cache_dir) {
  const std::string path = depth_path(cache_dir, rows, state);
  if (!std::filesystem::exists(path)) {
    const auto [rest, landing] = build_depth_problems(rows);
    std::filesystem::create_directories(cache_dir);
    keep(depth_path(cache_dir, rows, PileState::rest), rest);
    keep(depth_path(cache_dir, rows, PileState::landing), landing);
  }
  return read_contact_problem(path, contact_problem_steps(path).front());
}

Grains<Mem>::Vector reference_velocity(ContactProblem problem) {
  if (!(problem.residual_m <= reference_tolerance_d * problem.mean_diameter_m)) solve_tightly(problem);
  const auto d = to_device<Space>(problem);
  ImpulseView<Mem> impulse("reference_impulse", problem.contact_count());
  from_host_rows(impulse, problem.solution_Ns);
  Grains<Mem>::Vector velocity("reference_velocity", problem.grain_count());
  apply_impulses<Space>(d.contacts, d.inv_mass_per_kg, d.free_velocity_mps, impulse, velocity);
  return velocity;
}

void run_problem(benchmark::State& state, const DeviceContactProblem<Mem>& problem, const ProjectionSettings& settings,
                 double mean_diameter_m, const Grains<Mem>::Vector& reference) {
  const int contacts = problem.contacts.count;
  const int grains = int(problem.free_velocity_mps.extent(0));
  ImpulseView<Mem> impulse;
  Grains<Mem>::Vector velocity;
  ContactSolverWorkspace<Mem> workspace;
  ProjectionReport report;
  const auto solve = [&] { report = solve_from_warm_start<Space>(problem, settings, impulse, velocity, workspace); };
  for (auto _ : state) state.SetIterationTime(fenced_seconds(solve));
  state.counters["contacts"] = contacts;
  state.counters["grains"] = grains;
  state.counters["iterations"] = report.iterations;
  state.counters["products"] = report.products;
  state.counters["converged"] = report.converged;
  state.counters["residual_d"] = report.residual_m / mean_diameter_m;
  state.counters["gap_violation_d"] = report.max_gap_violation_m / mean_diameter_m;
  if (reference.extent(0) == 0) return;
  double largest = 0.0;
  Kokkos::parallel_reduce(
      "bench::velocity_error", Kokkos::RangePolicy<Space>(0, grains),
      KOKKOS_LAMBDA(const int g, double& m) {
        for (int d = 0; d < 2; ++d) m = max_of(m, abs_of(double(velocity(g, d)) - double(reference(g, d))));
      },
      Kokkos::Max<double>(largest));
  state.counters["error_d"] = largest * settings.dt_s / mean_diameter_m;
}

}  // namespace grt::bench

// Contact solvers on whole steps' problems, every scheme from the same warm start:
//
// - ContactDepth/<scheme>/<state>/<rows> (with --contact-depth ROWS,...): the depth benchmark,
//   piles 64 d̄ wide and `rows` rows deep, at rest (warm-started) and landing at 0.3 m/s (cold)
//   (contact_problems.hpp), each solved to a natural residual of 1e-5 d̄. The piles are settled
//   on first use, which takes minutes for the deep ones, and kept in --contact-cache DIR
//   (default: grt-bench-cache in the working directory).
// - ContactProblem/<scheme>/step_<n>/<stop> (with --problem FILE): every step of a contact
//   problem file that `grt-kokkos run --contact-problems` wrote, solved as the run did
//   (`as_run`: its cap and impact rule) and to its tolerance without a cap (`to_tolerance`).
//
// The row's time is the wall time of one solve; counters: rows (depth only), contacts, grains,
// iterations, products (applications of D = J M⁻¹ Jᵀ: a contact pass and a grain gather count
// half each), converged, residual_d, gap_violation_d and error_d (the largest velocity error
// against a solve to 1e-9 d̄, times Δt, in mean diameters).

#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>

#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench_options.hpp"
#include "contact_problems.hpp"

namespace {

using namespace grt::bench;

constexpr double depth_tolerance_d = 1e-5;
constexpr int uncapped = 2000000;

/// A problem on the device with its reference velocities, built on first use.
struct LoadedProblem {
  grt::ContactProblem host;
  grt::DeviceContactProblem<Mem> device;
  grt::Grains<Mem>::Vector reference;
};

std::string cache_dir = "grt-bench-cache";

template <class Load>
const LoadedProblem& loaded(const std::string& key, Load load) {
  static std::map<std::string, std::unique_ptr<LoadedProblem>> problems;
  if (problems.empty()) Kokkos::push_finalize_hook([] { problems.clear(); });  // Views die before Kokkos
  auto& slot = problems[key];
  if (!slot) {
    slot = std::make_unique<LoadedProblem>();
    slot->host = load();
    slot->device = grt::to_device<Space>(slot->host);
    slot->reference = reference_velocity(slot->host);
  }
  return *slot;
}

void register_depth(int rows) {
  for (const PileState state : {PileState::rest, PileState::landing})
    for (const SchemeChoice& choice : benchmark_schemes()) {
      const std::string name = "ContactDepth/" + choice.name + "/" + state_name(state) + "/" + std::to_string(rows);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [=](benchmark::State& s) {
                                     const std::string key = std::to_string(rows) + state_name(state);
                                     const LoadedProblem& p =
                                         loaded(key, [&] { return depth_problem(rows, state, cache_dir); });
                                     const auto settings = solve_settings(p.host, choice, depth_tolerance_d, uncapped);
                                     run_problem(s, p.device, settings, p.host.mean_diameter_m, p.reference);
                                     s.counters["rows"] = rows;
                                   })
          ->Iterations(1)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
}

void register_problem_file(const std::string& path) {
  for (const std::int64_t step : grt::contact_problem_steps(path))
    for (const SchemeChoice& choice : benchmark_schemes())
      for (const bool as_run : {true, false}) {
        const std::string name = "ContactProblem/" + choice.name + "/step_" + std::to_string(step) + "/" +
                                 (as_run ? "as_run" : "to_tolerance");
        benchmark::RegisterBenchmark(
            name.c_str(),
            [=](benchmark::State& s) {
              const LoadedProblem& p =
                  loaded(path + std::to_string(step), [&] { return grt::read_contact_problem(path, step); });
              grt::ProjectionSettings settings =
                  solve_settings(p.host, choice, p.host.residual_tolerance_m / p.host.mean_diameter_m,
                                 as_run ? p.host.max_iterations : uncapped);
              if (as_run) {
                settings.impact_tolerance_m = p.host.impact_tolerance_m;
                settings.impact_max_iterations = p.host.impact_max_iterations;
              }
              run_problem(s, p.device, settings, p.host.mean_diameter_m, p.reference);
              s.counters["run_iterations"] = p.host.iterations;
            })
            ->Iterations(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      }
}

std::vector<int> comma_separated_ints(const std::string& text) {
  std::vector<int> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(std::stoi(item));
  return values;
}

const bool depth_option =
    add_bench_option({"--contact-depth",
                      "ContactDepth rows of piles this many rows deep, e.g. 25,50,100,200,400,800 (the issue's "
                      "depth benchmark; the deep piles take minutes to settle the first time)",
                      [](const std::string& rows) {
                        for (const int r : comma_separated_ints(rows)) register_depth(r);
                      }});
const bool cache_option =
    add_bench_option({"--contact-cache", "where the depth benchmark keeps its settled piles (default grt-bench-cache)",
                      [](const std::string& dir) { cache_dir = dir; }});
const bool problem_option =
    add_bench_option({"--problem",
                      "ContactProblem rows for every step of this contact problem file (grt-kokkos run "
                      "--contact-problems)",
                      register_problem_file});

}  // namespace

// The whole time step, from a settled packing, a fixed number of steps with the gas on and with
// it off, reporting grain-steps/s, the seconds per step of every phase, the contact sweeps per
// step, and Kokkos kernel launches and host–device synchronisations per step (launch_counter.hpp),
// so changes in speed are tracked per phase. With the gas off, the smoothing, pressure and gas
// force rows read 0: skipped work costs nothing.
//
// Scenes: the built-in one (3 600 grains, settled here), and the paper's 140 µm scene (1e5 grains)
// from a packing saved by `grt-kokkos run scenes/prl2007-140um.toml --save-packing FILE` and named
// by the environment variable GRT_BENCH_PAPER_PACKING (settling it takes minutes, so it is not
// done here; without the variable those benchmarks are skipped and say so). Threads: run once
// with OMP_NUM_THREADS=1 and once with 2 for the speed-up. With GRT_BENCH_LAUNCH_LABELS set, each
// benchmark also prints its launches per step by kernel label to stderr.

#include <Kokkos_Core.hpp>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "launch_counter.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;

struct Packed {
  grt::Scene scene;
  grt::PlacedGrains grains;
};

const Packed& builtin_packing() {
  static const Packed packed{grt::default_scene(), grt::make_packing<Space>(grt::default_scene()).grains};
  return packed;
}

/// The paper scene's packing from GRT_BENCH_PAPER_PACKING, or nothing without it.
const std::optional<Packed>& paper_packing() {
  static const std::optional<Packed> packed = []() -> std::optional<Packed> {
    const char* path = std::getenv("GRT_BENCH_PAPER_PACKING");
    if (path == nullptr) return std::nullopt;
    const grt::CheckpointState c = grt::read_checkpoint(path);
    return Packed{grt::parse_scene(c.scene_toml, path), grt::placed_grains(c.position_m, c.diameter_m)};
  }();
  return packed;
}

void print_launches_by_label(const grt::bench::LaunchCounter& counter, long grains, bool gas, double steps) {
  std::fprintf(stderr, "%ld grains, gas %s: launches per step by kernel label\n", grains, gas ? "on" : "off");
  for (const auto& [label, launches] : counter.launches_by_label())
    std::fprintf(stderr, "%8.2f  %s\n", double(launches) / steps, label.c_str());
}

void run_steps(benchmark::State& state, const Packed& packed, bool gas) {
  grt::Scene scene = packed.scene;
  scene.gas.enabled = gas;
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), packed.grains);
  sim.advance();  // the first step has no pressure solve yet: not a typical one
  const double start_s = sim.timer().total_seconds();
  double sweeps = 0.0;
  std::optional<grt::bench::LaunchCounter> counter;
  counter.emplace();
  for (auto _ : state) {
    const double before = sim.timer().total_seconds();
    sweeps += sim.advance().contacts.iterations;
    state.SetIterationTime(sim.timer().total_seconds() - before);
  }
  const grt::bench::LaunchCounts counts = counter->counts();
  const double steps = double(state.iterations());
  if (std::getenv("GRT_BENCH_LAUNCH_LABELS") != nullptr)
    print_launches_by_label(*counter, long(sim.grain_count()), gas, steps);
  counter.reset();
  const double total_s = sim.timer().total_seconds() - start_s;
  state.counters["grains"] = double(sim.grain_count());
  state.counters["grain_steps_per_s"] = double(sim.grain_count()) * steps / total_s;
  state.counters["sweeps_per_step"] = sweeps / steps;
  state.counters["launches_per_step"] = double(counts.launches()) / steps;
  state.counters["syncs_per_step"] = double(counts.synchronisations()) / steps;
  for (const auto& phase : sim.timer().phases())
    state.counters["s_per_step:" + phase.name] = phase.seconds / (steps + 1.0);
}

void BM_BuiltinSceneGasOn(benchmark::State& state) {
  run_steps(state, builtin_packing(), true);
}
void BM_BuiltinSceneGasOff(benchmark::State& state) {
  run_steps(state, builtin_packing(), false);
}

void paper_steps(benchmark::State& state, bool gas) {
  const auto& packed = paper_packing();
  if (!packed) {
    state.SkipWithError("set GRT_BENCH_PAPER_PACKING to a packing of scenes/prl2007-140um.toml");
    for (auto _ : state) {
    }
    return;
  }
  run_steps(state, *packed, gas);
}
void BM_PaperSceneGasOn(benchmark::State& state) {
  paper_steps(state, true);
}
void BM_PaperSceneGasOff(benchmark::State& state) {
  paper_steps(state, false);
}

}  // namespace

BENCHMARK(BM_BuiltinSceneGasOn)->Iterations(300)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuiltinSceneGasOff)->Iterations(300)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSceneGasOn)->Iterations(30)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSceneGasOff)->Iterations(30)->UseManualTime()->Unit(benchmark::kMillisecond);

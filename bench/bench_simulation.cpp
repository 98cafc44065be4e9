// The whole time step of the built-in scene (3 600 grains, 12 mm x 14 mm): from its settled
// packing, a fixed number of steps with the gas on and with it off, reporting grain-steps/s and
// the seconds per step of every phase, so changes in speed are tracked per phase. With the gas
// off, the smoothing, pressure and gas force rows read 0: skipped work costs nothing.

#include <Kokkos_Core.hpp>

#include <benchmark/benchmark.h>

#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"

namespace {

using Space = Kokkos::DefaultExecutionSpace;
constexpr int steps = 300;

const grt::PlacedGrains& builtin_packing() {
  static const grt::PackingResult packing = grt::make_packing<Space>(grt::default_scene());
  return packing.grains;
}

void run_steps(benchmark::State& state, bool gas) {
  const grt::Scene scene = grt::default_scene({gas ? "gas.enabled=true" : "gas.enabled=false"});
  grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), builtin_packing());
  for (auto _ : state) {
    const double before = sim.timer().total_seconds();
    sim.advance();
    state.SetIterationTime(sim.timer().total_seconds() - before);
  }
  const double total_s = sim.timer().total_seconds();
  state.counters["grains"] = double(sim.grain_count());
  state.counters["grain_steps_per_s"] = double(sim.grain_count()) * double(state.iterations()) / total_s;
  for (const auto& phase : sim.timer().phases())
    state.counters["s_per_step:" + phase.name] = phase.seconds / double(state.iterations());
}

void BM_BuiltinSceneGasOn(benchmark::State& state) {
  run_steps(state, true);
}
void BM_BuiltinSceneGasOff(benchmark::State& state) {
  run_steps(state, false);
}

}  // namespace

BENCHMARK(BM_BuiltinSceneGasOn)->Iterations(steps)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuiltinSceneGasOff)->Iterations(steps)->UseManualTime()->Unit(benchmark::kMillisecond);

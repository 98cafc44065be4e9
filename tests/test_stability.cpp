// Stress tests of numerical stability (issue 7): small scenes pushed to extreme time steps,
// densities, fillings, viscosities and permeabilities, and grains placed overlapping. Each case
// either runs a few hundred steps stably — finite state and pressure, grains inside the cell,
// overlaps within contacts.max_overlap_d — or stops with grt::SimulationError (or a scene the
// validation rejects, grt::SceneError). Never NaN without an error, never another exception.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "backends.hpp"
#include "small_scenes.hpp"
#include "solver/model/initial_packing.hpp"
#include "solver/model/simulation.hpp"

namespace {

using Space = grt::test::SerialSpace;
constexpr int steps_per_case = 300;

/// The grains a case starts from.
using GrainsOf = std::function<grt::PlacedGrains(const grt::Scene&)>;

/// The settled packing of the unchanged small scene: the case's settings meet it in the run.
grt::PlacedGrains default_packing(const grt::Scene&) {
  static const grt::PlacedGrains grains = grt::make_packing<Space>(grt::test::small_scene()).grains;
  return grains;
}

/// The case scene's own packing, for cases that change the grains (settled with its settings).
grt::PlacedGrains own_packing(const grt::Scene& scene) {
  return grt::make_packing<Space>(scene).grains;
}

/// The default packing and one more grain of mean diameter under its lowest grain, overlapping
/// it by `overlap_d` diameters and nothing else (below the packing there is only air).
GrainsOf with_overlapping_grain(double overlap_d) {
  return [overlap_d](const grt::Scene& scene) {
    grt::PlacedGrains g = default_packing(scene);
    const auto lowest = std::size_t(std::min_element(g.y_m.begin(), g.y_m.end()) - g.y_m.begin());
    const double d = scene.grains.diameter_m;
    g.x_m.push_back(g.x_m[lowest]);
    g.y_m.push_back(g.y_m[lowest] - (0.5 * (g.diameter_m[lowest] + d) - overlap_d * d));
    g.diameter_m.push_back(d);
    return g;
  };
}

/// What a case must do: run stably, stop with a clear error, or either (where the outcome
/// depends on details of the packing, e.g. at which step a too-long step first overlaps).
enum class Expect { stable, stop, either };

struct StressCase {
  std::string name;
  std::vector<std::string> overrides;  ///< on top of grt::test::small_scene
  Expect expect = Expect::stable;
  GrainsOf grains = default_packing;
};

std::ostream& operator<<(std::ostream& out, const StressCase& c) {
  return out << c.name;
}

/// What a case did.
struct Outcome {
  bool rejected_scene = false;   ///< the scene did not validate (SceneError)
  bool stopped = false;          ///< the run threw SimulationError
  std::string message;           ///< the error's text
  long steps = 0;                ///< steps completed
  std::string broken_invariant;  ///< set if a step passed although its state is broken
};

bool all_finite(const std::vector<grt::Real>& values) {
  for (const grt::Real v : values)
    if (!std::isfinite(double(v))) return false;
  return true;
}

/// What check() should have caught in a step that passed: a non-finite state or pressure, a
/// grain outside the cell, an overlap beyond the scene's bound. Empty if none.
std::string broken_invariant(const grt::Simulation<Space>& sim, const grt::StepReport& r, const grt::Scene& scene) {
  const grt::SimulationSnapshot s = sim.snapshot();
  if (!all_finite(s.position_m) || !all_finite(s.velocity_mps)) return "non-finite grain state";
  for (const double p : s.overpressure_Pa)
    if (!std::isfinite(p)) return "non-finite pressure";
  for (std::size_t k = 0; k + 1 < s.position_m.size(); k += 2) {
    const double x = s.position_m[k], y = s.position_m[k + 1];
    if (x < 0.0 || x > scene.cell.width_m || y < 0.0 || y > scene.cell.height_m) return "grain outside the cell";
  }
  if (r.max_overlap_m > scene.contacts.max_overlap_d * scene.grains.diameter_m) return "overlap beyond the bound";
  return "";
}

Outcome run_case(const StressCase& c) {
  Outcome outcome;
  try {
    const grt::Scene scene = grt::test::small_scene(c.overrides);
    grt::Simulation<Space> sim(scene, grt::SimulationPhysics::of(scene), c.grains(scene));
    for (; outcome.steps < steps_per_case; ++outcome.steps) {
      const grt::StepReport r = sim.advance();
      outcome.broken_invariant = broken_invariant(sim, r, scene);
      if (!outcome.broken_invariant.empty()) break;
    }
  } catch (const grt::SceneError& e) {
    outcome.rejected_scene = true;
    outcome.message = e.what();
  } catch (const grt::SimulationError& e) {
    outcome.stopped = true;
    outcome.message = e.what();
  }
  return outcome;
}

std::string summary(const Outcome& o) {
  if (o.rejected_scene) return "scene rejected: " + o.message;
  if (o.stopped) return "stopped after " + std::to_string(o.steps) + " steps: " + o.message;
  return "ran " + std::to_string(o.steps) + " steps stably";
}

class Stress : public ::testing::TestWithParam<StressCase> {};

// The default adaptive step of these scenes starts at 2e-5 s and grows to dt_max = 1e-4 s.
const std::vector<StressCase> stress_cases = {
    {"FixedStep10x", {"time.dt_mode=fixed", "time.dt_s=2e-4"}, Expect::either},
    {"FixedStep30x", {"time.dt_mode=fixed", "time.dt_s=6e-4"}, Expect::either},
    {"FixedStep100x", {"time.dt_mode=fixed", "time.dt_s=2e-3"}, Expect::either},
    // The displacement bound keeps the adaptive step safe, however large dt_max is ...
    {"AdaptiveHugeMaxStep", {"time.dt_max_s=5e-3"}},
    // ... unless the bound itself allows a diameter per step.
    {"AdaptiveOneDiameterPerStep", {"time.dt_max_s=5e-3", "time.max_displacement_d=1"}, Expect::either},
    {"VeryLightGrains", {"grains.density_kg_m3=1"}},
    {"VeryHeavyGrains", {"grains.density_kg_m3=2e4"}},
    {"VeryDense", {"grains.count=440"}, Expect::stable, own_packing},
    {"VeryDilute", {"grains.count=5"}, Expect::stable, own_packing},
    {"ViscosityTimes1000", {"gas.viscosity_Pa_s=1.8e-2"}},
    {"ViscosityOver1000", {"gas.viscosity_Pa_s=1.8e-8"}},
    {"PermeabilityCutoffLow", {"gas.solid_fraction_cutoff=0.01"}},
    {"KozenyConstantHuge", {"gas.kozeny_constant=1e6"}},
    {"KozenyConstantTiny", {"gas.kozeny_constant=1e-3"}},
    {"OneContactSweep", {"contacts.max_iterations=1"}, Expect::either},
    // One Jacobi sweep cannot reach the tolerance: the pressure solve must stop the run.
    {"PressureSolveNotConverging", {"pressure.method=jacobi", "pressure.max_iterations=1"}, Expect::stop},
    {"GrainOverlappingAnother", {}, Expect::stable, with_overlapping_grain(0.15)},
    // 0.5 d is beyond contacts.max_overlap_d = 0.2 d from the start.
    {"GrainDeepInsideAnother", {}, Expect::stop, with_overlapping_grain(0.5)},
};

}  // namespace

TEST_P(Stress, RunsStablyOrStopsWithAClearError) {
  const Outcome outcome = run_case(GetParam());
  ::testing::Test::RecordProperty("outcome", summary(outcome));
  std::printf("%s: %s\n", GetParam().name.c_str(), summary(outcome).c_str());
  EXPECT_EQ(outcome.broken_invariant, "") << "after step " << outcome.steps + 1;
  EXPECT_FALSE(outcome.rejected_scene) << outcome.message;  // every case is a valid scene
  if (outcome.stopped) {
    EXPECT_NE(outcome.message, "");
  }
  if (GetParam().expect == Expect::stable) {
    EXPECT_FALSE(outcome.stopped) << outcome.message;
  }
  if (GetParam().expect == Expect::stop) {
    EXPECT_TRUE(outcome.stopped);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Stress, ::testing::ValuesIn(stress_cases),
                         [](const ::testing::TestParamInfo<StressCase>& info) { return info.param.name; });

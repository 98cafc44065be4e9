#pragma once
// The initial packing (issue: "turning the cell over"): grains placed loosely on a lattice in
// the upper part of the cell, then settled against the TOP wall under reversed gravity with
// contact dynamics and the gas off: first they fall until they have landed, then they are
// quenched — stopped, and left under gravity for a few steps — until what gravity sets moving in
// those steps is below packing.settled_kinetic_energy_mgd · m̄ g d̄ per grain, i.e. the packing
// holds its weight at rest. The run then flips gravity back and turns the gas
// on, with the grains at rest and P = P₀: the numerical analogue of turning the cell over.

#include <functional>
#include <string>

#include "solver/model/grain_placement.hpp"
#include "solver/model/simulation.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

struct PackingResult {
  PlacedGrains grains;  ///< positions after settling (velocities are zero)
  double settle_time_s = 0.0;
  long steps = 0;
  double final_energy_mgd = 0.0;  ///< mean kinetic energy per grain in units of m̄ g d̄
  bool settled = false;           ///< below the threshold before packing.max_time_s
};

/// Called every few steps while settling (for progress): the last step's report and the mean
/// kinetic energy per grain in m̄ g d̄.
using PackingProgress = std::function<void(const StepReport& last_step, double energy_mgd)>;

/// Called at the start of every quench with the settling simulation: its snapshot() is a state
/// that make_packing can continue from (`quenching_from`), e.g. after the run was killed.
template <class ExecSpace>
using QuenchStart = std::function<void(const Simulation<ExecSpace>& settling)>;

/// The scene of the settling: its own step and contact alert distance ([packing]), a step that
/// grows only after converged contact solves, and Gauss–Seidel contacts (25 sweeps over-relaxed
/// at ω = 1.5, no impact solves past them) whatever the flow's solver. With the flow's larger
/// steps and capped solves (every solve at 1e5 grains), the paper's packing settles loose and
/// uneven (docs/performance.md), and a pile rested so creeps 3× more (StaticPile in
/// tests/test_physics_checks.cpp); settled by APGD with impact solves it crept 0.18 d̄ in 40 ms
/// (docs/performance.md). The landing is an impact through the whole layer, which the
/// sweeps stop within ~200 steps and APGD's 40 iterations (without impact solves) only over
/// thousands (the paper's packing: kinetic energy 6.6 → 2.7 m̄ g d̄ per grain in 700 steps,
/// against 5.8 → 0.014 in 180 with the sweeps). The flow from one packing does not depend on
/// these choices.
Scene settling_scene(const Scene& scene);

/// Places and settles the grains of `scene` (seeded by grains.seed: reproducible). With
/// `quenching_from`, a snapshot that `quench_start` was given, it continues from there, with
/// the same result bit for bit as a settling that was not interrupted.
template <class ExecSpace>
PackingResult make_packing(const Scene& scene, const PackingProgress& progress = {},
                           const QuenchStart<ExecSpace>& quench_start = {},
                           const SimulationSnapshot* quenching_from = nullptr);

}  // namespace grt

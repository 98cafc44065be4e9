#pragma once
// A simulation's snapshot as a checkpoint file's state and back, losslessly: a run restarted
// from the file continues bit for bit.

#include "solver/io/checkpoint.hpp"
#include "solver/model/simulation.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

/// `grid` is the scene's node grid (stored with the gas fields; 0 × 0 with the gas off).
CheckpointState checkpoint_of(const SimulationSnapshot& snapshot, const NodeGrid& grid, const Scene& scene);
SimulationSnapshot snapshot_of(const CheckpointState& checkpoint);

}  // namespace grt

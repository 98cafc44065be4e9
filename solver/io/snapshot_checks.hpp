#pragma once
// A checkpoint or packing file is an input like a scene file: users keep, copy and edit them, and
// the reader (checkpoint.hpp) checks only its format and shapes. Before a run starts from one,
// its values are checked against the scene the run uses, so that a bad file is an error naming
// the file, the dataset or attribute and the first bad index, before any output file exists and
// before a step could fail on it. What is checked: docs/output-format.md (the checkpoint).

#include <string>

#include "solver/io/checkpoint.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

/// What the state of a file starts: a restart continues it and takes its Δt; a packing takes
/// its grains and starts at t = 0 (a saved packing has no Δt: dt_s = 0).
enum class SnapshotUse { restart, packing };

/// Throws FileError "<path>: <dataset or attribute>[first bad index]: <value and what is allowed>"
/// unless: step ≥ 0; time_s finite and ≥ 0; dt_s finite and > 0 (≥ 0 for a packing); last_dt_s
/// finite and ≥ 0; every position, velocity and angular velocity finite; every diameter > 0 and
/// within the scene's polydispersity around its mean; every grain inside the cell, overlapping a
/// wall by at most contacts.max_overlap_d; contact keys strictly increasing, each naming an
/// existing grain and a later grain or a wall; impulses finite and ≥ 0; tangential impulses
/// finite; the gas pressure P₀ + p′ finite and > 0; solid fractions finite and in [0, 1).
void check_snapshot_values(const CheckpointState& state, const Scene& scene, const std::string& path, SnapshotUse use);

}  // namespace grt

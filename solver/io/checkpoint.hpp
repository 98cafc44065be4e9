#pragma once
// A checkpoint: the full state a run needs to continue bit for bit, in its own HDF5 file
// (layout: docs/output-format.md). Written to `path.tmp` and renamed over `path` once complete
// and synced, so `path` always holds the previous or the new checkpoint, never a partial one.
// Values are stored in their own type and read back bitwise identical.

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/types/precision.hpp"

namespace grt {

/// Root attribute checkpoint_format_version of the files written. Version 2 added the grains'
/// angular velocities and the contacts' tangential impulses (friction); a reader also reads
/// version 1, as a state without them (ω = 0, no tangential impulses), and refuses any other.
inline constexpr int checkpoint_format_version = 2;
/// The oldest version a reader accepts.
inline constexpr int oldest_checkpoint_format_version = 1;

struct CheckpointState {
  std::int64_t step = 0;  ///< steps completed
  double time_s = 0.0;
  double dt_s = 0.0;       ///< the step size the run continues with
  double last_dt_s = 0.0;  ///< the step that made the grains' last move (the next gas step spans it)

  std::vector<Real> position_m;    ///< N·2, (x, y) per grain
  std::vector<Real> velocity_mps;  ///< N·2
  std::vector<Real> diameter_m;    ///< N
  /// N (rad/s, counter-clockwise), or empty: every grain without spin (a frictionless run, or a
  /// checkpoint of version 1).
  std::vector<Real> angular_velocity_radps;
  /// N: the number of the grain in each slot of the simulation (its order of the grains in
  /// memory, which sorting changes); empty (a checkpoint of an earlier version): slot g, grain g.
  /// The arrays above, and the contact keys, are by grain number.
  std::vector<std::int32_t> grain_slot_order;

  /// Warm start of the contact solver: one key (the grain pair, as the contact solver encodes
  /// it) per impulse.
  std::vector<std::int64_t> contact_keys;
  std::vector<double> contact_impulses;  ///< N·s, double as the contact solver holds them
  /// One per key (N·s, along t = (−n_y, n_x)), or empty: no tangential impulses (frictionless,
  /// or a checkpoint of version 1).
  std::vector<double> contact_tangential_impulses;
  /// The colour of each contact in the Gauss–Seidel sweeps, which the next colouring starts
  /// from; empty where the scheme has none (or from a checkpoint written before colours were kept).
  std::vector<std::int32_t> contact_colours;

  int grid_nx = 0;
  int grid_ny = 0;
  /// grid_ny·grid_nx, row-major: the pressure unknown exactly as the pressure solver holds it
  /// (store the overpressure if that is what it iterates on; converting would change bits).
  std::vector<double> pressure_pa;
  /// grid_ny·grid_nx: the solid fraction of the last step, the "before" of the next gas step.
  std::vector<Real> solid_fraction;

  std::vector<std::uint64_t> rng_state;  ///< the generator's full state words
  std::string scene_toml;                ///< the resolved scene of the run

  std::size_t grain_count() const { return diameter_m.size(); }
  /// Throws std::invalid_argument naming the first array whose size does not fit the others.
  void validate() const;
};

/// Writes `state` to `path` atomically (via `path.tmp`, synced, then renamed). If anything
/// fails, `path` keeps its previous content, `path.tmp` is removed and FileError is thrown.
void write_checkpoint(const std::string& path, const CheckpointState& state);

/// Reads a checkpoint back. Throws FileError if the file is missing or unreadable, not a
/// checkpoint, of a checkpoint_format_version outside [oldest_checkpoint_format_version,
/// checkpoint_format_version], of another precision, or inconsistent.
CheckpointState read_checkpoint(const std::string& path);

}  // namespace grt

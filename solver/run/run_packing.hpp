#pragma once
// Which packing a run starts from (docs/output-format.md, "The packing file"): a saved packing the
// caller names (--packing), the one an earlier run of a scene that settles the same packing
// saved, or one settled now, continuing a settling that an earlier run was killed in.

#include <optional>
#include <string>

#include "solver/io/checkpoint.hpp"
#include "solver/model/grain_placement.hpp"
#include "solver/run/run_report.hpp"
#include "solver/scene/scene.hpp"

namespace grt {

/// A packing file saved by an earlier run of a scene that settles the same packing (same seed,
/// cell, grains, contacts, time step and packing keys): the settled packing (step 0: grains at
/// rest), or a settling cut short at the start of a quench (step > 0). Settling is deterministic,
/// so using it instead of settling anew changes nothing, bit for bit. None if there is no such
/// file, or it is no checkpoint of such a scene (it is then replaced, with --force only).
std::optional<CheckpointState> saved_packing_of(const std::string& path, const Scene& scene);

/// The packing a run of `scene` starts from: the file `given_path` (--packing) if not empty,
/// which must fit the scene; else the one saved in `packing_path` by an earlier run of this
/// scene; else settled now (continuing a settling saved there, if any) and saved to
/// `packing_path` at once, so that a run killed later keeps it. Says which on `observer`'s log,
/// and reports the settling's progress to it. Throws FileError for a packing file that does not
/// fit, SimulationError if the settling fails.
PlacedGrains packing_for(const Scene& scene, const std::string& given_path, const std::string& packing_path,
                         RunObserver& observer);

}  // namespace grt

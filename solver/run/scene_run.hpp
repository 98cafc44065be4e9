#pragma once
// A whole run, as `grt-kokkos run` does it (docs/architecture.md, "One run"), for any C++ caller:
// the scene resolved and every file it will write checked; the packing it starts from
// (run_packing.hpp) or the state of a checkpoint; the flow's steps with its frames, inline
// analyses and checkpoints; the output closed. On Kokkos' default execution space, which the
// caller has initialised. The header is plain C++.

#include "solver/run/run_options.hpp"
#include "solver/run/run_report.hpp"

namespace grt {

/// Runs `options`, telling `observer` as it goes. Every error ends up in the result, none is
/// thrown: a bad scene, option or file before anything is written (bad_input), a settling or a
/// step that breaks (failed; the output and the last checkpoint stay valid).
RunResult run_scene(const RunOptions& options, RunObserver& observer);

}  // namespace grt

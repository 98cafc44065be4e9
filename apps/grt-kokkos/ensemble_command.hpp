#pragma once
// `grt-kokkos ensemble`: runs the members of an ensemble (ensemble_members.hpp), spread over the
// ranks of an MPI job (member i on rank i mod K) or one after another, each a `run` of its own
// into the ensemble directory; skips members that ran to their end, continues interrupted ones
// from their checkpoints, reports failed ones without stopping the others; then rank 0 writes
// the summary (summary.h5, summary.csv, summary-bands.csv).

#include <string>
#include <vector>

#include "apps/grt-kokkos/ensemble_members.hpp"

namespace grt {

/// Exit codes: 0 every member ran to its end; 2 bad command line, a directory that cannot be
/// made or no usable device; 3 a member failed or (after --summary-only) has not run; 128 +
/// signal when interrupted.
int ensemble_command(const std::vector<std::string>& kokkos_arguments, const EnsembleOptions& options);

}  // namespace grt

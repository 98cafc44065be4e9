#pragma once
// The summary of an ensemble from what is in its directory (member_files.hpp): each member's
// record and output files, read back; nothing is simulated or recomputed that the outputs hold.
// ⟨k⟩ and σ_k come from /analysis of the outputs (or, in an output without it, from its frames,
// as `grt-kokkos analyze` computes them), the gas content from /stats.

#include <string>
#include <vector>

#include "apps/grt-kokkos/ensemble_members.hpp"
#include "solver/io/ensemble_summary_file.hpp"

namespace grt {

/// Every member, whatever became of it, and per scene the spread over its members that ran to
/// their end. A member output that cannot be read makes that member failed, with the reason.
EnsembleSummary summarise_ensemble(const std::vector<EnsembleMember>& members, const std::string& directory);

/// summary.csv: a header line, then one line per member (docs/output-format.md).
std::string members_csv(const EnsembleSummary& summary);
/// summary-bands.csv: a header line, then one line per scene and time of its SceneSummary::time_s.
std::string bands_csv(const EnsembleSummary& summary);

}  // namespace grt

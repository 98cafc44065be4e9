#pragma once
// The summary of an ensemble (`grt-kokkos ensemble`): per member its status, ⟨k⟩(t), σ_k(t),
// onset time, gas-content drift and wall time, and per scene (one size of a scale series) the
// mean and spread of these over the seeds. As plain data, and its HDF5 file, summary.h5
// (layout: docs/output-format.md, "The ensemble summary").

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace grt {

/// Root attribute format_version of summary.h5.
inline constexpr int ensemble_summary_format_version = 1;

inline constexpr double not_measured = std::numeric_limits<double>::quiet_NaN();

/// What became of a member: ran to its end, failed (bad scene or file, or a failed simulation), or
/// has not run to its end yet (never started, or interrupted).
enum class MemberStatus { ok, failed, incomplete };
const char* to_string(MemberStatus status);

struct MemberSummary {
  std::string name;        ///< <scene name>-seed<N>, the stem of its files
  std::string scene_name;  ///< the stem of its scene file, "default" for the built-in scene
  std::string scene_path;  ///< its scene file, empty for the built-in scene
  std::uint64_t seed = 0;
  MemberStatus status = MemberStatus::incomplete;
  int exit_code = -1;                 ///< of its last run (RunExit); -1 if it has not ended
  std::string error;                  ///< why it failed; empty otherwise
  int rank = -1;                      ///< the rank that ran it last; -1 if none
  double wall_time_s = not_measured;  ///< of its last run
  /// What its steps took over all its runs, killed ones included: Σ of /stats/phase_wall_time_s
  /// of its outputs (packing, output and analysis not counted); 0 without output.
  double step_wall_time_s = 0.0;
  double grain_diameter_m = not_measured;   ///< mean diameter of its grains (root attribute of its output)
  double end_time_s = not_measured;         ///< simulated time reached
  double onset_time_s = not_measured;       ///< onset_time_s (solver/analysis/onset.hpp), NaN if none
  double gas_content_drift = not_measured;  ///< max |G(t)/G(0) − 1| over its steps; NaN with the gas off
  std::vector<std::string> outputs;         ///< its output files: the run, then its continuations
  std::vector<double> time_s;               ///< of its analysed frames
  std::vector<double> mean_k_per_m;         ///< ⟨k⟩ at time_s
  std::vector<double> sigma_k_per_m;        ///< σ_k at time_s
};

/// Mean, standard deviation (n − 1 in the denominator; NaN for one value), minimum and maximum of
/// a quantity over the members of a scene, at each time.
struct SpreadSeries {
  std::vector<double> mean, std, min, max;
};

struct SceneSummary {
  std::string name;  ///< MemberSummary::scene_name
  std::string scene_path;
  double grain_diameter_m = not_measured;  ///< the scene's grains.diameter_m; NaN if it does not parse
  int members = 0;
  int members_ok = 0;
  int members_failed = 0;
  std::vector<std::uint64_t> seeds;  ///< of the members that ran to their end: the statistics are over them
  std::vector<double> time_s;        ///< the times every one of those members has
  SpreadSeries mean_k_per_m, sigma_k_per_m;
  double onset_time_s_mean = not_measured;  ///< over the members with an onset
  double onset_time_s_std = not_measured;
  int members_with_onset = 0;
  double gas_content_drift_max = not_measured;  ///< the largest member's
  double wall_time_s_total = not_measured;
  double step_wall_time_s_total = 0.0;  ///< Σ of its members' step_wall_time_s
};

struct EnsembleSummary {
  std::vector<MemberSummary> members;  ///< in member order
  std::vector<SceneSummary> scenes;    ///< in the order of the scene files
};

/// Writes summary.h5 atomically (assembled in memory, written to path.tmp and renamed), replacing
/// an earlier one. Throws FileError.
void write_ensemble_summary(const std::string& path, const EnsembleSummary& summary);

}  // namespace grt

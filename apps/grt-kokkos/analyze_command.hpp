#pragma once
// `grt-kokkos analyze run.h5`: the paper's analysis (docs/analysis.md) of every frame of an
// existing output file, written into the file's /analysis group, replacing one that is there,
// and as two CSV files (docs/output-format.md, "Analysis afterwards").

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/analysis/frame_analysis.hpp"
#include "solver/io/output_file.hpp"

namespace grt {

struct AnalyzeOptions {
  std::string output_path;                    ///< the output file to analyse and to write /analysis into
  std::string csv_path;                       ///< empty: default_csv_path(output_path)
  std::optional<double> interface_threshold;  ///< empty: the scene's analysis.interface_threshold
};

/// The analysis of every frame of an output file, computed before anything is written.
struct OutputAnalysis {
  double interface_threshold = 0.0;
  std::vector<double> k_per_m;     ///< the spectra's wave numbers (1/m)
  std::vector<double> time_s;      ///< of each frame, /time
  std::vector<std::int64_t> step;  ///< of each frame, /step
  std::vector<FrameAnalysis> frames;

  /// One row per frame for AnalysisWriter; they refer to `frames`.
  std::vector<AnalysisRecord> records() const;
};

/// Reads every frame of /fields/solid_fraction and analyses it with one FrameAnalyzer at
/// `interface_threshold`, or, without one, the threshold of the file's scene (root attribute
/// scene, parsed with parse_scene). Reads only. Throws FileError (cannot open, not a grt-kokkos
/// output file, no frames), SceneError (the scene attribute does not parse) or
/// std::invalid_argument (a threshold outside (0, 1), a frame with non-finite values).
OutputAnalysis analyze_output(const std::string& path, std::optional<double> interface_threshold);

/// frame,step,time_s,mean_k_per_m,sigma_k_per_m,interface_peak_k_per_m,mean_k_per_mm,sigma_k_per_mm:
/// a header line, then one line per frame, numbers as %.17g (they read back bit for bit; no
/// structure is "nan").
std::string analysis_csv(const OutputAnalysis& analysis);
/// frame,step,time_s and then one column per wave number, headed by k in 1/m; one line per
/// frame with its interface power spectrum S(k) in m².
std::string interface_spectra_csv(const OutputAnalysis& analysis);
/// run.h5 → run.csv, beside it.
std::string default_csv_path(const std::string& output_path);
/// dir/run.csv → dir/run-interface-spectra.csv.
std::string interface_spectra_csv_path(const std::string& csv_path);

/// Exit codes of analyze_command. On an error in reading or analysing nothing is written; a
/// write that fails leaves that file as it was.
enum AnalyzeExit : int { analyze_ok = 0, analyze_error = 2 };

/// Analyses, writes both CSV files (each atomically), then replaces /analysis in the output
/// file (replace_analysis), and returns the exit code; every error is reported on stderr.
int analyze_command(const AnalyzeOptions& options);

}  // namespace grt

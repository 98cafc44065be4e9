#include "apps/grt-kokkos/analyze_command.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "apps/grt-kokkos/csv_text.hpp"
#include "solver/io/file_io.hpp"
#include "solver/scene/scene.hpp"

namespace grt {
namespace {

namespace fs = std::filesystem;

constexpr double mm_per_m = 1e-3;  // k [1/mm] = k [1/m] × 1e-3, as the figure scripts convert

double resolved_threshold(const OutputReader& reader, std::optional<double> requested) {
  const double threshold =
      requested ? *requested
                : parse_scene(reader.scene_toml(), reader.path() + " (scene)").analysis.interface_threshold;
  if (!(threshold > 0.0 && threshold < 1.0))
    throw std::invalid_argument("interface threshold " + exact(threshold) + " is not in (0, 1)");
  return threshold;
}

FrameAnalysis analyze_frame(FrameAnalyzer& analyzer, const OutputReader& reader, std::size_t frame) {
  const OutputGrid& g = reader.grid();
  try {
    return analyzer.analyze({g.nx, g.ny, g.dx_m, g.dy_m, reader.solid_fraction(frame)});
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(reader.path() + ": frame " + std::to_string(frame) + ": " + error.what());
  }
}

/// The first three columns of both files.
std::string frame_columns(const OutputAnalysis& a, std::size_t frame) {
  return std::to_string(frame) + "," + std::to_string(a.step[frame]) + "," + exact(a.time_s[frame]);
}

void write_text(const std::string& path, const std::string& text) {
  write_file_atomically(path, text.data(), text.size(), Durability::atomic_only);
}

std::string per_mm(double k_per_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g 1/mm", k_per_m * mm_per_m);
  return text;
}

void report(const AnalyzeOptions& o, const OutputAnalysis& a, const std::string& csv_path,
            const std::string& spectra_path) {
  const std::size_t last = a.frames.size() - 1;
  std::fprintf(stderr, "analyze: %s: %zu frames, interface threshold %g (%s)\n", o.output_path.c_str(), a.frames.size(),
               a.interface_threshold, o.interface_threshold ? "--threshold" : "the scene's");
  std::fprintf(stderr, "analyze: <k> = %s at t = %.6g s, %s at t = %.6g s\n",
               per_mm(a.frames.front().solid_fraction_moments.mean_k_per_m).c_str(), a.time_s.front(),
               per_mm(a.frames[last].solid_fraction_moments.mean_k_per_m).c_str(), a.time_s[last]);
  std::fprintf(stderr, "analyze: wrote %s, %s and /analysis of %s\n", csv_path.c_str(), spectra_path.c_str(),
               o.output_path.c_str());
}

}  // namespace

std::vector<AnalysisRecord> OutputAnalysis::records() const {
  std::vector<AnalysisRecord> rows;
  for (std::size_t f = 0; f < frames.size(); ++f) rows.push_back(analysis_record(time_s[f], step[f], frames[f]));
  return rows;
}

OutputAnalysis analyze_output(const std::string& path, std::optional<double> interface_threshold) {
  const OutputReader reader(path);
  if (reader.frame_count() == 0) throw FileError(path + ": has no frames to analyse");
  OutputAnalysis a;
  a.interface_threshold = resolved_threshold(reader, interface_threshold);
  FrameAnalyzer analyzer(reader.grid().nx, reader.grid().dx_m, a.interface_threshold);
  a.k_per_m = analyzer.k_per_m();
  a.time_s = reader.time_s();
  a.step = reader.steps();
  for (std::size_t f = 0; f < reader.frame_count(); ++f) a.frames.push_back(analyze_frame(analyzer, reader, f));
  return a;
}

std::string analysis_csv(const OutputAnalysis& a) {
  std::string text =
      "frame,step,time_s,mean_k_per_m,sigma_k_per_m,interface_peak_k_per_m,mean_k_per_mm,sigma_k_per_mm\n";
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    const SpectrumMoments& rho = a.frames[f].solid_fraction_moments;
    text += frame_columns(a, f) + "," + exact(rho.mean_k_per_m) + "," + exact(rho.sigma_k_per_m) + "," +
            exact(a.frames[f].interface_moments.peak_k_per_m) + "," + exact(rho.mean_k_per_m * mm_per_m) + "," +
            exact(rho.sigma_k_per_m * mm_per_m) + "\n";
  }
  return text;
}

std::string interface_spectra_csv(const OutputAnalysis& a) {
  std::string text = "frame,step,time_s";
  for (double k : a.k_per_m) text += "," + exact(k);
  text += "\n";
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    text += frame_columns(a, f);
    for (double power : a.frames[f].interface_spectrum) text += "," + exact(power);
    text += "\n";
  }
  return text;
}

std::string default_csv_path(const std::string& output_path) {
  return fs::path(output_path).replace_extension(".csv").string();
}

std::string interface_spectra_csv_path(const std::string& csv_path) {
  const fs::path csv(csv_path);
  return (csv.parent_path() / (csv.stem().string() + "-interface-spectra.csv")).string();
}

int analyze_command(const AnalyzeOptions& options) {
  try {
    const OutputAnalysis analysis = analyze_output(options.output_path, options.interface_threshold);
    const std::string csv_path = options.csv_path.empty() ? default_csv_path(options.output_path) : options.csv_path;
    const std::string spectra_path = interface_spectra_csv_path(csv_path);
    write_text(csv_path, analysis_csv(analysis));
    write_text(spectra_path, interface_spectra_csv(analysis));
    replace_analysis(options.output_path, analysis.k_per_m, analysis.interface_threshold, analysis.records());
    report(options, analysis, csv_path, spectra_path);
    return analyze_ok;
  } catch (const SceneError& error) {
    std::fprintf(stderr, "error: %s (give the threshold with --threshold)\n", error.what());
  } catch (const FileError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
  }
  return analyze_error;
}

}  // namespace grt

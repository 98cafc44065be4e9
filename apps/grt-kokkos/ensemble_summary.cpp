#include "apps/grt-kokkos/ensemble_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <optional>

#include "apps/grt-kokkos/analyze_command.hpp"
#include "apps/grt-kokkos/csv_text.hpp"
#include "apps/grt-kokkos/member_files.hpp"
#include "solver/analysis/onset.hpp"
#include "solver/io/cadence.hpp"
#include "solver/io/file_io.hpp"
#include "solver/io/output_file.hpp"

namespace grt {
namespace {

/// The series of one output file, or of a member's parts joined in time.
struct MemberSeries {
  std::vector<double> time_s, mean_k_per_m, sigma_k_per_m;
  std::vector<double> interface_height_m;  ///< rows of `columns`
  std::size_t columns = 0;
  std::vector<double> stats_time_s, gas_content_Pa_m2;
  double dx_m = 0.0;
  double grain_diameter_m = not_measured;
  double end_time_s = not_measured;  ///< of its last frame
  double step_wall_time_s = 0.0;     ///< Σ of /stats/phase_wall_time_s, every row
};

/// The wall time the file's steps took; 0 for an output without phase times.
double step_wall_time_s(const OutputReader& reader) {
  if (!reader.has_dataset("/stats/phase_wall_time_s")) return 0.0;
  double sum_s = 0.0;
  for (double t : reader.doubles("/stats/phase_wall_time_s"))
    if (std::isfinite(t)) sum_s += t;
  return sum_s;
}

/// A series of /analysis, one value per analysed frame.
std::vector<double> analysis_series(const OutputReader& reader, const std::string& name, std::size_t frames) {
  std::vector<std::size_t> shape;
  std::vector<double> values = reader.doubles(name, &shape);
  if (shape.size() != 1 || shape[0] != frames)
    throw FileError(reader.path() + ": " + name + ": expected " + std::to_string(frames) +
                    " values, one per analysed frame of /analysis/time_s");
  return values;
}

/// /analysis of the file if it has one, else the analysis of its frames.
void read_analysis(const OutputReader& reader, MemberSeries& s) {
  if (reader.has_dataset("/analysis/mean_k_per_m")) {
    std::vector<std::size_t> shape;
    s.time_s = reader.doubles("/analysis/time_s", &shape);
    const std::size_t frames = s.time_s.size();
    if (shape.size() != 1) throw FileError(reader.path() + ": /analysis/time_s: expected a 1-D dataset");
    s.mean_k_per_m = analysis_series(reader, "/analysis/mean_k_per_m", frames);
    s.sigma_k_per_m = analysis_series(reader, "/analysis/sigma_k_per_m", frames);
    s.interface_height_m = reader.doubles("/analysis/interface_height_m", &shape);
    if (shape.size() != 2 || shape[0] != frames)
      throw FileError(reader.path() + ": /analysis/interface_height_m: expected (" + std::to_string(frames) +
                      ", columns), one row per analysed frame");
    s.columns = shape[1];
    return;
  }
  const OutputAnalysis a = analyze_output(reader.path(), std::nullopt);
  s.time_s = a.time_s;
  s.columns = std::size_t(reader.grid().nx);
  for (const FrameAnalysis& f : a.frames) {
    s.mean_k_per_m.push_back(f.solid_fraction_moments.mean_k_per_m);
    s.sigma_k_per_m.push_back(f.solid_fraction_moments.sigma_k_per_m);
    s.interface_height_m.insert(s.interface_height_m.end(), f.interface.height_m.begin(), f.interface.height_m.end());
  }
}

MemberSeries read_series(const std::string& path) {
  const OutputReader reader(path);
  MemberSeries s;
  read_analysis(reader, s);
  s.stats_time_s = reader.doubles("/stats/time_s");
  s.gas_content_Pa_m2 = reader.doubles("/stats/gas_content_Pa_m2");
  s.dx_m = reader.grid().dx_m;
  s.grain_diameter_m = reader.grain_diameter_m();
  s.step_wall_time_s = step_wall_time_s(reader);
  const std::vector<double> frame_time_s = reader.time_s();
  if (!frame_time_s.empty()) s.end_time_s = frame_time_s.back();
  return s;
}

/// How many leading values of `time_s` lie before next_time_s's first (all of them if it has none).
std::size_t rows_before(const std::vector<double>& time_s, const std::vector<double>& next_time_s) {
  if (next_time_s.empty()) return time_s.size();
  return std::size_t(std::lower_bound(time_s.begin(), time_s.end(), next_time_s.front()) - time_s.begin());
}

template <class T>
void replace_tail(std::vector<T>& values, std::size_t keep, const std::vector<T>& next) {
  values.resize(std::min(values.size(), keep));
  values.insert(values.end(), next.begin(), next.end());
}

/// `next`, the continuation of a run from its checkpoint, replaces what `all` holds from next's
/// first row on (the rows after that checkpoint of a run killed later). The wall time of the
/// replaced rows was spent all the same, so it stays in the sum.
void append_part(MemberSeries& all, const MemberSeries& next) {
  const std::size_t rows = rows_before(all.time_s, next.time_s);
  replace_tail(all.mean_k_per_m, rows, next.mean_k_per_m);
  replace_tail(all.sigma_k_per_m, rows, next.sigma_k_per_m);
  replace_tail(all.interface_height_m, rows * all.columns, next.interface_height_m);
  replace_tail(all.time_s, rows, next.time_s);
  const std::size_t steps = rows_before(all.stats_time_s, next.stats_time_s);
  replace_tail(all.gas_content_Pa_m2, steps, next.gas_content_Pa_m2);
  replace_tail(all.stats_time_s, steps, next.stats_time_s);
  all.end_time_s = next.end_time_s;
  all.step_wall_time_s += next.step_wall_time_s;
}

/// max |G/G(0) − 1| over the steps; NaN with the gas off (G is NaN then) or without steps.
double gas_content_drift(const std::vector<double>& content) {
  if (content.empty() || !std::isfinite(content.front())) return not_measured;
  double drift = 0.0;
  for (double g : content) drift = std::max(drift, std::fabs(g / content.front() - 1.0));
  return drift;
}

/// Reads the member's parts into `s`.
void add_outputs(MemberSummary& s, const MemberFiles& files) {
  const int parts = files.parts();
  if (parts == 0) return;
  MemberSeries all = read_series(files.output(0));
  for (int part = 1; part < parts; ++part) append_part(all, read_series(files.output(part)));
  for (int part = 0; part < parts; ++part) s.outputs.push_back(std::filesystem::path(files.output(part)).filename());
  s.time_s = all.time_s;
  s.mean_k_per_m = all.mean_k_per_m;
  s.sigma_k_per_m = all.sigma_k_per_m;
  s.grain_diameter_m = all.grain_diameter_m;
  s.end_time_s = all.end_time_s;
  s.step_wall_time_s = all.step_wall_time_s;
  s.gas_content_drift = gas_content_drift(all.gas_content_Pa_m2);
  // One node spacing: the smallest finger the solid fraction resolves (scripts/run_summary.py).
  if (all.columns > 0) s.onset_time_s = onset_time_s(all.time_s, all.interface_height_m, all.columns, all.dx_m);
}

MemberSummary summarise_member(const EnsembleMember& m, const std::string& directory) {
  MemberSummary s;
  s.name = m.name;
  s.scene_name = m.scene_name;
  s.scene_path = m.scene_path;
  s.seed = m.seed;
  const MemberFiles files(directory, m.name);
  try {
    if (const std::optional<MemberRecord> record = read_member_record(files.record())) {
      s.status = record->ok ? MemberStatus::ok : MemberStatus::failed;
      s.exit_code = record->exit_code;
      s.error = record->error;
      s.rank = record->rank;
      s.wall_time_s = record->wall_time_s;
    }
    add_outputs(s, files);
  } catch (const std::exception& error) {  // FileError, or a frame analyze_output refuses
    if (s.status == MemberStatus::ok) s.status = MemberStatus::failed;
    if (s.error.empty()) s.error = std::string("its files cannot be read: ") + error.what();
  }
  return s;
}

using InstantRows = std::map<std::size_t, std::size_t>;  // rows_at_instants (solver/io/cadence.hpp)

/// The instants k at which every one of `members` has an analysed frame.
std::vector<std::size_t> common_instants(const std::vector<InstantRows>& members) {
  std::vector<std::size_t> instants;
  if (members.empty()) return instants;
  for (const auto& [k, row] : members.front())
    if (std::all_of(members.begin(), members.end(), [k = k](const InstantRows& m) { return m.count(k) > 0; }))
      instants.push_back(k);
  return instants;
}

/// Mean, standard deviation (n − 1), minimum and maximum of the finite `values`; NaN for none.
void append_spread(SpreadSeries& spread, const std::vector<double>& values) {
  std::vector<double> finite;
  std::copy_if(values.begin(), values.end(), std::back_inserter(finite), [](double v) { return std::isfinite(v); });
  const double n = double(finite.size());
  double mean = not_measured, std = not_measured, min = not_measured, max = not_measured;
  if (!finite.empty()) {
    mean = 0.0;
    for (double v : finite) mean += v / n;
    double square_sum = 0.0;
    for (double v : finite) square_sum += (v - mean) * (v - mean);
    if (finite.size() > 1) std = std::sqrt(square_sum / (n - 1.0));
    min = *std::min_element(finite.begin(), finite.end());
    max = *std::max_element(finite.begin(), finite.end());
  }
  spread.mean.push_back(mean);
  spread.std.push_back(std);
  spread.min.push_back(min);
  spread.max.push_back(max);
}

/// The spread over `ok` at the instants of the cadence they all have: their analysed times lag
/// those instants by different amounts, so no time need be in every series.
void add_bands(SceneSummary& scene, const std::vector<const MemberSummary*>& ok, double interval_s) {
  std::vector<InstantRows> rows;
  for (const MemberSummary* m : ok) rows.push_back(rows_at_instants(m->time_s, interval_s));
  for (std::size_t k : common_instants(rows)) {
    scene.time_s.push_back(double(k) * interval_s);
    std::vector<double> mean_k, sigma_k;
    for (std::size_t i = 0; i < ok.size(); ++i) {
      mean_k.push_back(ok[i]->mean_k_per_m[rows[i].at(k)]);
      sigma_k.push_back(ok[i]->sigma_k_per_m[rows[i].at(k)]);
    }
    append_spread(scene.mean_k_per_m, mean_k);
    append_spread(scene.sigma_k_per_m, sigma_k);
  }
}

void add_scalars(SceneSummary& scene, const std::vector<const MemberSummary*>& ok) {
  std::vector<double> onsets, drifts;
  for (const MemberSummary* m : ok) {
    onsets.push_back(m->onset_time_s);
    drifts.push_back(m->gas_content_drift);
  }
  SpreadSeries onset, drift;
  append_spread(onset, onsets);
  append_spread(drift, drifts);
  scene.onset_time_s_mean = onset.mean.front();
  scene.onset_time_s_std = onset.std.front();
  scene.members_with_onset =
      int(std::count_if(onsets.begin(), onsets.end(), [](double t) { return std::isfinite(t); }));
  scene.gas_content_drift_max = drift.max.front();
}

/// The member's scene, or none if it does not parse.
std::optional<Scene> parsed_scene(const EnsembleMember& m) {
  try {
    return member_scene(m);
  } catch (const SceneError&) {
    return std::nullopt;
  }
}

/// The time between the analysed frames of the scene's outputs: its analysis cadence, or, with the
/// analysis off (the summary analyses the frames then), its frame interval.
double analysed_interval_s(const Scene& scene) {
  return scene.analysis.enabled ? scene.analysis.interval_s : scene.output.frame_interval_s;
}

SceneSummary summarise_scene(const std::vector<MemberSummary>& members, const EnsembleMember& first) {
  SceneSummary scene;
  scene.name = first.scene_name;
  scene.scene_path = first.scene_path;
  const std::optional<Scene> parsed = parsed_scene(first);
  // The size in a scale series; a member's mean diameter depends on its seed.
  if (parsed) scene.grain_diameter_m = parsed->grains.diameter_m;
  std::vector<const MemberSummary*> ok;
  for (const MemberSummary& m : members) {
    if (m.scene_name != scene.name) continue;
    ++scene.members;
    if (std::isfinite(m.wall_time_s))
      scene.wall_time_s_total = (std::isnan(scene.wall_time_s_total) ? 0.0 : scene.wall_time_s_total) + m.wall_time_s;
    scene.step_wall_time_s_total += m.step_wall_time_s;
    if (m.status == MemberStatus::failed) ++scene.members_failed;
    if (m.status != MemberStatus::ok) continue;
    ++scene.members_ok;
    scene.seeds.push_back(m.seed);
    ok.push_back(&m);
  }
  if (parsed) add_bands(scene, ok, analysed_interval_s(*parsed));
  add_scalars(scene, ok);
  return scene;
}

}  // namespace

EnsembleSummary summarise_ensemble(const std::vector<EnsembleMember>& members, const std::string& directory) {
  EnsembleSummary summary;
  for (const EnsembleMember& m : members) summary.members.push_back(summarise_member(m, directory));
  for (const EnsembleMember& m : members) {
    const bool seen = std::any_of(summary.scenes.begin(), summary.scenes.end(),
                                  [&](const SceneSummary& s) { return s.name == m.scene_name; });
    if (!seen) summary.scenes.push_back(summarise_scene(summary.members, m));
  }
  return summary;
}

std::string members_csv(const EnsembleSummary& summary) {
  std::string text =
      "member,scene,seed,status,exit_code,rank,wall_time_s,step_wall_time_s,grain_diameter_m,end_time_s,onset_time_s,"
      "gas_content_drift,final_mean_k_per_m,final_sigma_k_per_m,error\n";
  for (const MemberSummary& m : summary.members) {
    const bool has_series = !m.mean_k_per_m.empty();
    text += m.name + "," + m.scene_name + "," + std::to_string(m.seed) + "," + to_string(m.status) + "," +
            std::to_string(m.exit_code) + "," + std::to_string(m.rank) + "," + exact(m.wall_time_s) + "," +
            exact(m.step_wall_time_s) + "," + exact(m.grain_diameter_m) + "," + exact(m.end_time_s) + "," +
            exact(m.onset_time_s) + "," + exact(m.gas_content_drift) + "," +
            exact(has_series ? m.mean_k_per_m.back() : not_measured) + "," +
            exact(has_series ? m.sigma_k_per_m.back() : not_measured) + "," + csv_quoted(m.error) + "\n";
  }
  return text;
}

std::string bands_csv(const EnsembleSummary& summary) {
  std::string text =
      "scene,grain_diameter_m,members_ok,time_s,mean_k_per_m_mean,mean_k_per_m_std,mean_k_per_m_min,"
      "mean_k_per_m_max,sigma_k_per_m_mean,sigma_k_per_m_std,sigma_k_per_m_min,sigma_k_per_m_max\n";
  for (const SceneSummary& s : summary.scenes) {
    for (std::size_t t = 0; t < s.time_s.size(); ++t) {
      text += s.name + "," + exact(s.grain_diameter_m) + "," + std::to_string(s.members_ok) + "," + exact(s.time_s[t]);
      for (const SpreadSeries* spread : {&s.mean_k_per_m, &s.sigma_k_per_m})
        text += "," + exact(spread->mean[t]) + "," + exact(spread->std[t]) + "," + exact(spread->min[t]) + "," +
                exact(spread->max[t]);
      text += "\n";
    }
  }
  return text;
}

}  // namespace grt

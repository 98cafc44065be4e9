#include "solver/io/ensemble_summary_file.hpp"

#include "solver/io/build_info.hpp"
#include "solver/io/hdf5_io.hpp"

namespace grt {
namespace {

void write_series(h5::File& file, const std::string& name, const std::vector<double>& values, const std::string& units,
                  const std::string& description) {
  file.write<double>(name, values.data(), {values.size()});
  file.set_attribute(name, "units", units);
  file.set_attribute(name, "description", description);
}

void write_spread(h5::File& file, const std::string& prefix, const SpreadSeries& spread, const std::string& what) {
  write_series(file, prefix + "_mean", spread.mean, "1/m", "mean of " + what + " over the seeds, (time)");
  write_series(file, prefix + "_std", spread.std, "1/m",
               "standard deviation of " + what + " over the seeds (n - 1; NaN for one seed), (time)");
  write_series(file, prefix + "_min", spread.min, "1/m", "smallest " + what + " of the seeds, (time)");
  write_series(file, prefix + "_max", spread.max, "1/m", "largest " + what + " of the seeds, (time)");
}

void write_member(h5::File& file, const MemberSummary& m) {
  const std::string group = "/members/" + m.name;
  file.create_group(group);
  file.set_attribute(group, "scene_name", m.scene_name);
  file.set_attribute(group, "scene_path", m.scene_path);
  file.set_attribute<std::uint64_t>(group, "seed", m.seed);
  file.set_attribute(group, "status", std::string(to_string(m.status)));
  file.set_attribute<std::int32_t>(group, "exit_code", m.exit_code);
  file.set_attribute(group, "error", m.error);
  file.set_attribute<std::int32_t>(group, "rank", m.rank);
  file.set_attribute<double>(group, "wall_time_s", m.wall_time_s);
  file.set_attribute<double>(group, "step_wall_time_s", m.step_wall_time_s);
  file.set_attribute<double>(group, "grain_diameter_m", m.grain_diameter_m);
  file.set_attribute<double>(group, "end_time_s", m.end_time_s);
  file.set_attribute<double>(group, "onset_time_s", m.onset_time_s);
  file.set_attribute<double>(group, "gas_content_drift", m.gas_content_drift);
  file.set_attribute(group, "outputs", m.outputs);
  write_series(file, group + "/time_s", m.time_s, "s", "simulated time of each analysed frame, (time)");
  write_series(file, group + "/mean_k_per_m", m.mean_k_per_m, "1/m", "mean wave number <k> of rho, (time)");
  write_series(file, group + "/sigma_k_per_m", m.sigma_k_per_m, "1/m", "spread sigma_k of the wave number, (time)");
}

void write_scene(h5::File& file, const SceneSummary& s) {
  const std::string group = "/scenes/" + s.name;
  file.create_group(group);
  file.set_attribute(group, "scene_path", s.scene_path);
  file.set_attribute<double>(group, "grain_diameter_m", s.grain_diameter_m);
  file.set_attribute<std::int32_t>(group, "members", s.members);
  file.set_attribute<std::int32_t>(group, "members_ok", s.members_ok);
  file.set_attribute<std::int32_t>(group, "members_failed", s.members_failed);
  file.set_attribute(group, "seeds", s.seeds);
  file.set_attribute<double>(group, "onset_time_s_mean", s.onset_time_s_mean);
  file.set_attribute<double>(group, "onset_time_s_std", s.onset_time_s_std);
  file.set_attribute<std::int32_t>(group, "members_with_onset", s.members_with_onset);
  file.set_attribute<double>(group, "gas_content_drift_max", s.gas_content_drift_max);
  file.set_attribute<double>(group, "wall_time_s_total", s.wall_time_s_total);
  file.set_attribute<double>(group, "step_wall_time_s_total", s.step_wall_time_s_total);
  write_series(file, group + "/time_s", s.time_s, "s", "times every member that ran to its end has, (time)");
  write_spread(file, group + "/mean_k_per_m", s.mean_k_per_m, "<k>");
  write_spread(file, group + "/sigma_k_per_m", s.sigma_k_per_m, "sigma_k");
}

}  // namespace

const char* to_string(MemberStatus status) {
  switch (status) {
    case MemberStatus::ok:
      return "ok";
    case MemberStatus::failed:
      return "failed";
    case MemberStatus::incomplete:
      break;
  }
  return "incomplete";
}

void write_ensemble_summary(const std::string& path, const EnsembleSummary& summary) {
  std::vector<char> bytes;
  {
    h5::File file(path, h5::File::Mode::create_in_memory);
    file.set_attribute("/", "format", std::string("grt-kokkos ensemble summary"));
    file.set_attribute<std::int32_t>("/", "format_version", ensemble_summary_format_version);
    file.set_attribute("/", "program_version", std::string(build::version));
    file.set_attribute("/", "git_revision", std::string(build::git_revision));
    std::vector<std::string> member_names;
    for (const MemberSummary& m : summary.members) member_names.push_back(m.name);
    file.set_attribute("/", "member_names", member_names);
    file.create_group("/members");
    for (const MemberSummary& m : summary.members) write_member(file, m);
    std::vector<std::string> scene_names;
    for (const SceneSummary& s : summary.scenes) scene_names.push_back(s.name);
    file.set_attribute("/", "scene_names", scene_names);
    file.create_group("/scenes");
    for (const SceneSummary& s : summary.scenes) write_scene(file, s);
    bytes = file.image();
    file.close();
  }
  write_file_atomically(path, bytes.data(), bytes.size(), Durability::atomic_only);
}

}  // namespace grt

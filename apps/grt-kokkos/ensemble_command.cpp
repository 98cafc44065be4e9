#include "apps/grt-kokkos/ensemble_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "apps/grt-kokkos/device_module.hpp"
#include "apps/grt-kokkos/ensemble_summary.hpp"
#include "apps/grt-kokkos/member_files.hpp"
#include "apps/grt-kokkos/process_group.hpp"
#include "solver/io/build_info.hpp"
#include "solver/io/ensemble_summary_file.hpp"
#include "solver/io/file_io.hpp"
#include "solver/scene/scene.hpp"

namespace grt {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// One rank's view of the ensemble.
struct Context {
  const EnsembleOptions& options;
  const std::vector<EnsembleMember>& members;
  const ProcessGroup& ranks;
};

void say(const Context& c, const EnsembleMember& m, const std::string& what) {
  std::fprintf(stderr, "ensemble: member %zu of %zu %s (rank %d): %s\n", m.index, c.members.size(), m.name.c_str(),
               c.ranks.rank(), what.c_str());
  std::fflush(stderr);
}

/// A member this call runs: how, and the simulated time at which it has run to its end.
struct MemberRun {
  const EnsembleMember* member = nullptr;
  RunOptions options;
  double end_time_s = 0.0;
  Clock::time_point started;
};

/// How this call runs member m, if at all: afresh, or on from the last checkpoint its files hold
/// (a run that was interrupted, or that ran to an earlier end time than its scene now asks for).
/// Returns none for a member that ran to its end or whose simulation failed in an earlier call,
/// and for one whose scene is refused, which is recorded as failed; `failed` says whether it was.
std::optional<MemberRun> plan_member(const Context& c, const EnsembleMember& m, bool& failed) {
  const MemberFiles files(c.options.directory, m.name);
  failed = false;
  Scene scene;
  try {
    scene = member_scene(m);
  } catch (const SceneError& error) {
    write_member_record(files.record(), {false, run_bad_input, 0.0, 0.0, c.ranks.rank(), error.what()});
    say(c, m, std::string("failed: ") + error.what());
    failed = true;
    return std::nullopt;
  }
  const std::optional<MemberRecord> record = read_member_record(files.record());
  if (record && record->ok && record->end_time_s >= scene.time.end_s * (1.0 - 1e-12)) {
    say(c, m, "ran to its end in an earlier call; skipped");
    return std::nullopt;
  }
  if (record && record->exit_code == run_failed) {
    // The simulation is deterministic: it would fail the same way again.
    say(c, m,
        "its simulation failed in an earlier call (" + record->error + "); skipped (remove " + files.record() +
            " to run it again)");
    failed = true;
    return std::nullopt;
  }
  remove_file_quietly(files.record());  // until this run ends, the member has not
  MemberRun run{&m, {}, scene.time.end_s, {}};
  run.options.overrides = m.overrides;
  run.options.force = true;  // its own files, left by an earlier call that did not finish it
  const int part = record && !record->ok ? -1 : files.last_checkpointed_part();
  if (part >= 0) {
    run.options.restart_path = files.checkpoint(part);
    run.options.output_path = files.output(part + 1);
  } else {
    run.options.scene_path = m.scene_path;
    run.options.output_path = files.output(0);
  }
  files.remove_parts_from(part >= 0 ? part + 1 : 1);
  return run;
}

/// Kokkos' arguments for this rank: in a GPU build with several ranks, the node's GPU of its local
/// rank, unless the command line chose one.
std::vector<std::string> device_arguments(std::vector<std::string> arguments, const ProcessGroup& ranks) {
  const std::string backends = build::kokkos_backends;
  const bool gpu = backends.find("Cuda") != std::string::npos || backends.find("HIP") != std::string::npos ||
                   backends.find("SYCL") != std::string::npos;
  bool chosen = false;
  for (const std::string& a : arguments)
    chosen = chosen || a.rfind("--kokkos-device", 0) == 0 || a.rfind("--kokkos-map-device-id-by", 0) == 0;
  if (gpu && !chosen && ranks.size() > 1)
    arguments.push_back("--kokkos-device-id=" + std::to_string(ranks.local_rank()));
  return arguments;
}

/// Records how a run of a member ended; an interrupted one keeps no record (it is continued).
void record_outcome(const Context& c, const MemberRun& run, const RunOutcome& outcome) {
  const double wall_s = std::chrono::duration<double>(Clock::now() - run.started).count();
  char timing[48];
  std::snprintf(timing, sizeof timing, " (%.1f s wall)", wall_s);
  if (outcome.exit_code > 128) {
    say(c, *run.member, "interrupted" + std::string(timing) + "; the next call continues it");
    return;
  }
  const bool ok = outcome.exit_code == run_ok;
  try {
    write_member_record(MemberFiles(c.options.directory, run.member->name).record(),
                        {ok, outcome.exit_code, run.end_time_s, wall_s, c.ranks.rank(), outcome.error});
  } catch (const FileError& error) {
    say(c, *run.member, std::string("its record cannot be written: ") + error.what());
  }
  say(c, *run.member, (ok ? "ok" : "failed: " + outcome.error) + timing);
}

/// Runs this rank's members: member i on rank i mod K, only member --member if given.
int run_members(const Context& c, const std::vector<std::string>& kokkos_arguments) {
  int code = run_ok;
  std::vector<MemberRun> runs;
  for (const EnsembleMember& m : c.members) {
    if (int(m.index % std::size_t(c.ranks.size())) != c.ranks.rank()) continue;
    if (c.options.member && *c.options.member != m.index) continue;
    bool failed = false;
    if (std::optional<MemberRun> run = plan_member(c, m, failed)) runs.push_back(*run);
    if (failed) code = run_failed;
  }
  if (runs.empty()) return code;
  std::vector<RunOptions> options;
  for (const MemberRun& r : runs) options.push_back(r.options);
  RunListener listener;
  listener.started = [&](std::size_t i) {
    runs[i].started = Clock::now();
    say(c, *runs[i].member,
        runs[i].options.restart_path.empty() ? "started" : "continued from " + runs[i].options.restart_path);
  };
  listener.finished = [&](std::size_t i, const RunOutcome& outcome) {
    record_outcome(c, runs[i], outcome);
    if (outcome.exit_code != run_ok && outcome.exit_code <= 128) code = run_failed;
  };
  const int device_code = run_many_on_device(device_arguments(kokkos_arguments, c.ranks), options, listener);
  return std::max(code, device_code);
}

void print_summary(const EnsembleSummary& s, const std::string& path) {
  std::fprintf(stderr, "ensemble: summary %s (+ summary.csv, summary-bands.csv)\n", path.c_str());
  for (const MemberSummary& m : s.members)
    std::fprintf(stderr, "  %-32s %-10s <k> = %.4g 1/mm at t = %.4g s, onset %.4g s%s%s\n", m.name.c_str(),
                 to_string(m.status), m.mean_k_per_m.empty() ? not_measured : m.mean_k_per_m.back() * 1e-3,
                 m.end_time_s, m.onset_time_s, m.error.empty() ? "" : ": ", m.error.c_str());
  for (const SceneSummary& scene : s.scenes)
    std::fprintf(stderr, "  scene %s: %d of %d members ran to their end, onset %.4g ± %.2g s\n", scene.name.c_str(),
                 scene.members_ok, scene.members, scene.onset_time_s_mean, scene.onset_time_s_std);
}

/// Writes summary.h5, summary.csv and summary-bands.csv from the directory; run_failed unless
/// every member ran to its end.
int write_summary(const Context& c) {
  const EnsembleSummary summary = summarise_ensemble(c.members, c.options.directory);
  const fs::path dir(c.options.directory);
  const std::string path = (dir / "summary.h5").string();
  write_ensemble_summary(path, summary);
  for (const auto& [name, text] :
       {std::pair{"summary.csv", members_csv(summary)}, std::pair{"summary-bands.csv", bands_csv(summary)}})
    write_file_atomically((dir / name).string(), text.data(), text.size(), Durability::atomic_only);
  print_summary(summary, path);
  for (const MemberSummary& m : summary.members)
    if (m.status != MemberStatus::ok) return run_failed;
  return run_ok;
}

std::vector<EnsembleMember> checked_members(const EnsembleOptions& options) {
  std::vector<EnsembleMember> members = ensemble_members(options);
  if (options.member && *options.member >= members.size())
    throw std::invalid_argument("--member " + std::to_string(*options.member) + ": the ensemble has " +
                                std::to_string(members.size()) + " members, 0 to " +
                                std::to_string(members.size() - 1));
  fs::create_directories(options.directory);
  return members;
}

}  // namespace

int ensemble_command(const std::vector<std::string>& kokkos_arguments, const EnsembleOptions& options) {
  const ProcessGroup ranks;
  std::vector<EnsembleMember> members;
  try {
    members = checked_members(options);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return run_bad_input;
  } catch (const fs::filesystem_error& error) {
    std::fprintf(stderr, "error: %s: %s\n", options.directory.c_str(), error.code().message().c_str());
    return run_bad_input;
  }
  const Context c{options, members, ranks};
  if (ranks.rank() == 0) {
    const std::string spread =
        ranks.size() > 1 ? "over " + std::to_string(ranks.size()) + " MPI ranks" : std::string("one after another");
    std::fprintf(stderr, "ensemble: %zu members in %s, %s\n", members.size(), options.directory.c_str(),
                 spread.c_str());
  }
  int code = run_ok;
  try {
    if (!options.summary_only) code = run_members(c, kokkos_arguments);
  } catch (const FileError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    code = run_bad_input;
  }
  code = ranks.max_over_ranks(code);  // every rank has finished its members
  if (code > 128) {
    if (ranks.rank() == 0) std::fprintf(stderr, "ensemble: interrupted; the same command continues it\n");
    return code;
  }
  if (options.member || ranks.rank() != 0) return code;
  try {
    return std::max(code, write_summary(c));
  } catch (const FileError& error) {
    std::fprintf(stderr, "error: the summary: %s\n", error.what());
    return run_bad_input;
  }
}

}  // namespace grt

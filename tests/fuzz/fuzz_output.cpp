// Fuzz target: an output file, read as `grt-kokkos analyze` and the ensemble summary read it.
// The input is the file's bytes.
// - analyze (apps/grt-kokkos/analyze_command.hpp): analyze_output either gives one analysis per
//   frame, from which both CSV files are made, or throws FileError, SceneError or
//   std::invalid_argument, the errors analyze_command reports.
// - the summary (apps/grt-kokkos/ensemble_summary.hpp): the file is the output of the one member
//   of an ensemble of the built-in scene, whose record says it ran to its end; summarise_ensemble
//   throws nothing (an output that cannot be read makes the member failed, with the reason), and
//   the summary is written as `grt-kokkos ensemble` writes it.

#include <filesystem>
#include <stdexcept>

#include "apps/grt-kokkos/analyze_command.hpp"
#include "apps/grt-kokkos/ensemble_members.hpp"
#include "apps/grt-kokkos/ensemble_summary.hpp"
#include "apps/grt-kokkos/member_files.hpp"
#include "fuzz_input.hpp"
#include "solver/io/file_io.hpp"
#include "solver/scene/scene.hpp"

namespace {

/// The ensemble's one member, with a record that says it ran to its end.
const std::vector<grt::EnsembleMember>& ensemble() {
  static const std::vector<grt::EnsembleMember> members = [] {
    grt::EnsembleOptions options;
    options.seeds = {1};
    options.directory = grt::fuzz::scratch().file("");
    auto made = grt::ensemble_members(options);
    grt::MemberRecord record;
    record.ok = true;
    record.exit_code = 0;
    grt::write_member_record(grt::MemberFiles(options.directory, made.front().name).record(), record);
    return made;
  }();
  return members;
}

void analyze(const std::string& path) {
  grt::OutputAnalysis analysis;
  try {
    analysis = grt::analyze_output(path, std::nullopt);
  } catch (const grt::FileError&) {
    return;
  } catch (const grt::SceneError&) {
    return;
  } catch (const std::invalid_argument&) {
    return;
  }
  const std::size_t frames = analysis.frames.size();
  if (frames == 0 || analysis.time_s.size() != frames || analysis.step.size() != frames)
    grt::fuzz::fail("analyze_output gave " + std::to_string(frames) + " frames, " +
                    std::to_string(analysis.time_s.size()) + " times and " + std::to_string(analysis.step.size()) +
                    " steps");
  if (analysis.records().size() != frames) grt::fuzz::fail("analysis records do not match the frames");
  (void)grt::analysis_csv(analysis);
  (void)grt::interface_spectra_csv(analysis);
}

void summarise() {
  const std::string directory = grt::fuzz::scratch().file("");
  const grt::EnsembleSummary summary = grt::summarise_ensemble(ensemble(), directory);
  (void)grt::members_csv(summary);
  (void)grt::bands_csv(summary);
  grt::write_ensemble_summary(grt::fuzz::scratch().file("summary.h5"), summary);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const grt::MemberFiles files(grt::fuzz::scratch().file(""), ensemble().front().name);
  analyze(grt::fuzz::input_file(data, size, std::filesystem::path(files.output(0)).filename().string()));
  summarise();
  return 0;
}

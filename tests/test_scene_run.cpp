// A run through the library (solver/run/scene_run.hpp), without the command line: a small scene
// built in code runs to its end with the frames of its cadence and its end checkpoint, saving its
// packing, which a rerun of the same output reuses; a stop request ends a run with a checkpoint
// that a restart continues to the same end state bit for bit; bad input is a result.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "small_scenes.hpp"
#include "solver/io/checkpoint.hpp"
#include "solver/io/output_file.hpp"
#include "solver/run/scene_run.hpp"
#include "temporary_directory.hpp"

namespace {

namespace fs = std::filesystem;
using grt::RunStage;
using grt::RunStatus;
using grt::test::TemporaryDirectory;

constexpr double end_s = 0.01;
constexpr double frame_interval_s = 0.004;

/// What a run reports, kept; asks the run to stop after `stop_after_steps` steps of the flow.
class Recorder : public grt::RunObserver {
 public:
  void log(const std::string& line) override { lines.push_back(line); }
  void stage_started(RunStage stage, double, double) override { stages.push_back(stage); }
  void progress(const grt::RunProgress& p) override {
    if (p.stage == RunStage::flow) flow_steps.push_back(p.step);
  }
  bool stop_requested() override { return stop_after_steps >= 0 && long(flow_steps.size()) >= stop_after_steps; }

  bool logged(const std::string& start) const {
    for (const std::string& line : lines)
      if (line.rfind(start, 0) == 0) return true;
    return false;
  }

  std::vector<std::string> lines;
  std::vector<RunStage> stages;
  std::vector<long> flow_steps;
  long stop_after_steps = -1;
};

grt::RunOptions small_run(const std::string& output_path) {
  grt::RunOptions options;
  options.scene = grt::test::small_scene(
      {"time.end_s=" + std::to_string(end_s), "output.frame_interval_s=" + std::to_string(frame_interval_s)});
  options.output_path = output_path;
  return options;
}

std::string messages(const Recorder& r, const grt::RunResult& result) {
  std::string text = result.error + "\n";
  for (const std::string& line : r.lines) text += line + "\n";
  return text;
}

bool same_bits(const std::vector<grt::Real>& a, const std::vector<grt::Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(grt::Real)) == 0;
}

TEST(SceneRun, ASceneBuiltInCodeRunsToItsEndWithTheFramesOfItsCadenceAndItsCheckpoint) {
  TemporaryDirectory dir;
  const auto path = [&](const std::string& name) { return dir.file(name); };
  Recorder recorder;
  const grt::RunResult result = grt::run_scene(small_run(path("run.h5")), recorder);
  ASSERT_EQ(result.status, RunStatus::done) << messages(recorder, result);
  ASSERT_TRUE(result.summary.has_value());
  const grt::RunSummary& s = *result.summary;

  EXPECT_EQ(recorder.stages, (std::vector<RunStage>{RunStage::settling, RunStage::flow}));
  EXPECT_TRUE(recorder.logged("packing: settling 150 grains")) << messages(recorder, result);
  EXPECT_TRUE(recorder.logged("packing: saved to " + path("run-packing.ckpt"))) << messages(recorder, result);
  EXPECT_TRUE(fs::exists(path("run-packing.ckpt")));
  // Progress after every step of the flow, the steps counted from 1.
  ASSERT_FALSE(recorder.flow_steps.empty());
  for (std::size_t k = 0; k < recorder.flow_steps.size(); ++k) EXPECT_EQ(recorder.flow_steps[k], long(k + 1));
  EXPECT_EQ(recorder.flow_steps.back(), s.step);
  EXPECT_GE(s.time_s, end_s * (1 - 1e-12));

  // Frames at t = 0, at the first steps that reach 0.004 s and 0.008 s, and the end state.
  const grt::OutputReader output(path("run.h5"));
  const std::vector<double> times = output.time_s();
  ASSERT_EQ(times.size(), 4u);
  EXPECT_EQ(s.frames, 4u);
  EXPECT_EQ(times[0], 0.0);
  for (int k = 1; k <= 2; ++k) {
    EXPECT_GE(times[k], k * frame_interval_s * (1 - 1e-12)) << "frame " << k;
    EXPECT_LT(times[k], k * frame_interval_s + 1e-4) << "frame " << k << ": later than one step (dt_max_s) after";
  }
  EXPECT_EQ(times[3], s.time_s);
  EXPECT_EQ(output.steps().back(), s.step);
  EXPECT_TRUE(output.has_dataset("/analysis/mean_k_per_m"));
  EXPECT_TRUE(fs::exists(s.xdmf_path));

  // The checkpoint is the end state.
  const grt::CheckpointState checkpoint = grt::read_checkpoint(path("run.ckpt"));
  EXPECT_EQ(checkpoint.step, s.step);
  EXPECT_EQ(checkpoint.time_s, s.time_s);
  EXPECT_EQ(checkpoint.grain_count(), 150u);
}

TEST(SceneRun, ARerunReusesThePackingAndAStopRequestLeavesACheckpointThatARestartContinuesBitForBit) {
  TemporaryDirectory dir;
  const auto path = [&](const std::string& name) { return dir.file(name); };
  Recorder first;
  ASSERT_EQ(grt::run_scene(small_run(path("run.h5")), first).status, RunStatus::done);
  const grt::CheckpointState whole = grt::read_checkpoint(path("run.ckpt"));
  const std::vector<double> whole_positions = grt::OutputReader(path("run.h5")).doubles("/particles/position");

  // The same output again: its packing is reused; stopped after 5 steps of the flow.
  Recorder stopping;
  stopping.stop_after_steps = 5;
  grt::RunOptions again = small_run(path("run.h5"));
  again.force = true;
  const grt::RunResult stopped = grt::run_scene(again, stopping);
  ASSERT_EQ(stopped.status, RunStatus::stopped) << messages(stopping, stopped);
  EXPECT_EQ(stopping.stages, std::vector<RunStage>{RunStage::flow}) << "it settled again";
  EXPECT_TRUE(stopping.logged("packing: reusing the settled packing in " + path("run-packing.ckpt")))
      << messages(stopping, stopped);
  EXPECT_EQ(stopped.summary->step, 5);
  EXPECT_LT(stopped.summary->time_s, end_s);
  EXPECT_EQ(grt::read_checkpoint(path("run.ckpt")).step, 5);
  const grt::OutputReader stopped_output(path("run.h5"));
  EXPECT_EQ(stopped_output.steps().back(), 5) << "the last frame is the stop's";
  std::vector<std::size_t> shape;
  const std::vector<double> stopped_positions = stopped_output.doubles("/particles/position", &shape);
  EXPECT_TRUE(std::equal(stopped_positions.begin(), stopped_positions.begin() + long(shape[1] * shape[2]),
                         whole_positions.begin()))
      << "the reused packing gives other grains at t = 0";

  // Continued from the stop's checkpoint, it ends as the whole run did, bit for bit.
  Recorder continuing;
  grt::RunOptions restart;
  restart.restart_path = path("run.ckpt");
  const grt::RunResult continued = grt::run_scene(restart, continuing);
  ASSERT_EQ(continued.status, RunStatus::done) << messages(continuing, continued);
  EXPECT_EQ(continued.summary->output_path, path("run-restart.h5"));
  EXPECT_TRUE(continuing.logged("restart: from " + path("run.ckpt") + " at step 5"));
  const grt::CheckpointState resumed = grt::read_checkpoint(path("run-restart.ckpt"));
  EXPECT_EQ(resumed.step, whole.step);
  EXPECT_EQ(resumed.time_s, whole.time_s);
  EXPECT_TRUE(same_bits(resumed.position_m, whole.position_m));
  EXPECT_TRUE(same_bits(resumed.velocity_mps, whole.velocity_mps));
}

TEST(SceneRun, BadInputIsAResultNamingTheProblemAndWritesNothing) {
  TemporaryDirectory dir;
  Recorder recorder;
  grt::RunOptions unknown_key = small_run(dir.file("run.h5"));
  unknown_key.overrides = {"grains.diamter_m=1e-4"};
  grt::RunResult result = grt::run_scene(unknown_key, recorder);
  EXPECT_EQ(result.status, RunStatus::bad_input);
  EXPECT_NE(result.error.find("grains.diamter_m"), std::string::npos) << result.error;
  EXPECT_FALSE(result.summary.has_value());

  grt::RunOptions no_output = small_run("");
  result = grt::run_scene(no_output, recorder);
  EXPECT_EQ(result.status, RunStatus::bad_input);
  EXPECT_NE(result.error.find("output_path"), std::string::npos) << result.error;

  // a contact problem file holds the frictionless problem: refused before the packing
  grt::RunOptions frictional_problems = small_run(dir.file("run.h5"));
  frictional_problems.overrides = {"contacts.friction=0.3"};
  frictional_problems.contact_problem_steps = {3};
  result = grt::run_scene(frictional_problems, recorder);
  EXPECT_EQ(result.status, RunStatus::bad_input);
  EXPECT_NE(result.error.find("frictionless runs only"), std::string::npos) << result.error;

  EXPECT_TRUE(recorder.stages.empty());
  EXPECT_TRUE(fs::is_empty(fs::path(dir.file("run.h5")).parent_path()));
}

}  // namespace

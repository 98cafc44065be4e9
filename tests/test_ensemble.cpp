// The pieces of `grt-kokkos ensemble` below the command line: which members a command line
// makes (order, names, seeds, what it refuses), a member's record read back, its files and the
// continuations of an interrupted run, and the CSV field of an error. The command itself, over
// MPI ranks and in one process, is checked by tests/ensemble_check.py.

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "apps/grt-kokkos/csv_text.hpp"
#include "apps/grt-kokkos/ensemble_members.hpp"
#include "apps/grt-kokkos/ensemble_summary.hpp"
#include "apps/grt-kokkos/member_files.hpp"
#include "solver/io/file_io.hpp"
#include "solver/io/hdf5_io.hpp"
#include "solver/io/output_file.hpp"
#include "solver/scene/scene.hpp"
#include "temporary_directory.hpp"

namespace {

grt::EnsembleOptions two_scenes_three_seeds() {
  grt::EnsembleOptions o;
  o.scene_paths = {"scenes/glass-070um.toml", "other/glass-140um.toml"};
  o.seeds = {3, 1, 2};
  o.overrides = {"time.end_s=0.01"};
  o.directory = "out";
  return o;
}

void touch(const std::string& path) {
  std::ofstream(path) << "x";
}

TEST(EnsembleMembers, AreScenesTimesSeedsSceneMajorEachWithItsSeedLast) {
  const auto members = grt::ensemble_members(two_scenes_three_seeds());
  ASSERT_EQ(members.size(), 6u);
  EXPECT_EQ(members[1].name, "glass-070um-seed1");
  EXPECT_EQ(members[3].name, "glass-140um-seed3");
  EXPECT_EQ(members[3].scene_path, "other/glass-140um.toml");
  EXPECT_EQ(members[3].scene_name, "glass-140um");
  EXPECT_EQ(members[5].index, 5u);
  EXPECT_EQ(members[5].seed, 2u);
  EXPECT_EQ(members[5].overrides, (std::vector<std::string>{"time.end_s=0.01", "grains.seed=2"}));
}

TEST(EnsembleMembers, WithoutSceneFilesAreOfTheBuiltInScene) {
  grt::EnsembleOptions o;
  o.seeds = {7};
  const auto members = grt::ensemble_members(o);
  ASSERT_EQ(members.size(), 1u);
  EXPECT_EQ(members[0].name, "default-seed7");
  EXPECT_EQ(members[0].scene_path, "");
  EXPECT_EQ(grt::member_scene(members[0]).grains.seed, 7u);
}

TEST(EnsembleMembers, RefuseWhatTheCommandLineCannotMean) {
  grt::EnsembleOptions no_seed = two_scenes_three_seeds();
  no_seed.seeds.clear();
  EXPECT_THROW(grt::ensemble_members(no_seed), std::invalid_argument);
  grt::EnsembleOptions seed_set = two_scenes_three_seeds();
  seed_set.overrides.push_back(" grains.seed = 4");
  EXPECT_THROW(grt::ensemble_members(seed_set), std::invalid_argument);
  grt::EnsembleOptions seed_twice = two_scenes_three_seeds();
  seed_twice.seeds.push_back(1);
  EXPECT_THROW(grt::ensemble_members(seed_twice), std::invalid_argument);
  grt::EnsembleOptions same_stem = two_scenes_three_seeds();
  same_stem.scene_paths.push_back("elsewhere/glass-070um.toml");
  EXPECT_THROW(grt::ensemble_members(same_stem), std::invalid_argument);
}

TEST(MemberRecord, ReadsBackWhatWasWrittenWithTheErrorOnOneLine) {
  const grt::test::TemporaryDirectory dir;
  const grt::MemberRecord written{false, 3, 0.1 + 0.2, 12.5, 1, "the simulation failed\nat step 7"};
  grt::write_member_record(dir.file("m.member"), written);
  const auto read = grt::read_member_record(dir.file("m.member"));
  ASSERT_TRUE(read.has_value());
  EXPECT_FALSE(read->ok);
  EXPECT_EQ(read->exit_code, 3);
  EXPECT_EQ(read->end_time_s, 0.1 + 0.2);  // bit for bit
  EXPECT_EQ(read->wall_time_s, 12.5);
  EXPECT_EQ(read->rank, 1);
  EXPECT_EQ(read->error, "the simulation failed at step 7");
  EXPECT_FALSE(grt::read_member_record(dir.file("none.member")).has_value());
  touch(dir.file("bad.member"));
  EXPECT_THROW(grt::read_member_record(dir.file("bad.member")), grt::FileError);
  // An int that a double does not hold was an undefined cast.
  for (const std::string exit_code : {"1e300", "nan", "2.5", "-3e9"}) {
    std::ofstream(dir.file("huge.member"))
        << "status = ok\nexit_code = " << exit_code << "\nend_time_s = 0.1\nwall_time_s = 1\nrank = 0\nerror = \n";
    EXPECT_THROW(grt::read_member_record(dir.file("huge.member")), grt::FileError) << exit_code;
  }
}

TEST(MemberFiles, FindTheLastCheckpointOfTheContinuationsAndRemoveStaleOnes) {
  const grt::test::TemporaryDirectory dir;
  const grt::MemberFiles files(dir.file(""), "tiny-seed1");
  EXPECT_EQ(files.output(0), dir.file("tiny-seed1.h5"));
  EXPECT_EQ(files.output(2), dir.file("tiny-seed1-resume2.h5"));
  EXPECT_EQ(files.checkpoint(1), dir.file("tiny-seed1-resume1.ckpt"));
  EXPECT_EQ(files.parts(), 0);
  EXPECT_EQ(files.last_checkpointed_part(), -1);
  for (const std::string& path : {files.output(0), files.checkpoint(0), files.output(1), files.output(2)}) touch(path);
  EXPECT_EQ(files.parts(), 3);
  EXPECT_EQ(files.last_checkpointed_part(), 0);  // part 1 was killed before its first checkpoint
  files.remove_parts_from(1);
  EXPECT_EQ(files.parts(), 1);
  EXPECT_EQ(files.last_checkpointed_part(), 0);
}

TEST(EnsembleSummary, AMemberWhoseAnalysisSeriesDoNotMatchFailsNamingTheDataset) {
  // Found by tests/fuzz (fuzz_output): a /analysis/mean_k_per_m shorter than /analysis/time_s
  // was read past its end by the bands of the member's scene.
  const grt::test::TemporaryDirectory dir;
  grt::EnsembleOptions options;
  options.seeds = {1};
  options.directory = dir.file("");
  const std::vector<grt::EnsembleMember> members = grt::ensemble_members(options);
  const grt::MemberFiles files(options.directory, members.front().name);
  {
    grt::OutputSetup setup;
    setup.run.scene_toml = grt::to_toml(grt::member_scene(members.front()));
    setup.grid = {4, 3, 1e-3, 1e-3, 0.0, 0.0};
    const std::vector<grt::Real> diameter_m(2, grt::Real(1e-4));
    setup.grain_diameter_m = diameter_m;
    setup.write_xdmf = false;
    grt::OutputFile out(files.output(0), setup);
    const std::vector<double> k_per_m(2, 1.0), heights_m(4, 1e-3), spectrum(2, 0.0);
    out.start_analysis(k_per_m, 0.3);
    for (int row = 0; row < 3; ++row) out.append_analysis({0.002 * row, row, heights_m, spectrum, 1.0, 2.0, 3.0});
    out.close();
    grt::h5::File file(files.output(0), grt::h5::File::Mode::read_write);
    file.remove("/analysis/mean_k_per_m");
    const std::vector<double> two_values{1.0, 1.0};
    file.write<double>("/analysis/mean_k_per_m", two_values.data(), {2});
    file.close();
  }
  grt::write_member_record(files.record(), {true, 0, 0.15, 1.0, 0, ""});
  const grt::EnsembleSummary summary = grt::summarise_ensemble(members, options.directory);
  ASSERT_EQ(summary.members.size(), 1u);
  EXPECT_EQ(summary.members.front().status, grt::MemberStatus::failed);
  EXPECT_NE(summary.members.front().error.find("/analysis/mean_k_per_m: expected 3 values"), std::string::npos)
      << summary.members.front().error;
  EXPECT_EQ(summary.scenes.front().members_ok, 0);
}

TEST(CsvText, QuotesAFieldWithCommasQuotesAndLineBreaks) {
  EXPECT_EQ(grt::csv_quoted("a, \"b\"\nc"), "\"a, \"\"b\"\" c\"");
  EXPECT_EQ(grt::exact(0.1), "0.10000000000000001");
}

}  // namespace

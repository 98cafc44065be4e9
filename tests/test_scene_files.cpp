// The shipped scenes: the built-in one is scenes/default.toml, the paper's cell, and the scale
// series with equal grain counts and cells proportional to d; docs/scenes.md lists every key.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kernels/node_grid.hpp"
#include "solver/scene/scene.hpp"

namespace {

const std::filesystem::path source_dir = GRT_SOURCE_DIR;

std::string file_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// Height of the settled packing (m): the grains' mean disk area at the settled area fraction.
double packed_height_m(const grt::Scene& scene) {
  const double d = scene.grains.diameter_m, p = scene.grains.polydispersity;
  const double disk_area_m2 = 3.14159265358979 / 4 * d * d * (1 + p * p / 3);
  return double(grt::resolved_grain_count(scene)) * disk_area_m2 /
         (grt::settled_disk_area_fraction * scene.cell.width_m);
}

TEST(SceneFiles, EveryShippedSceneParsesAndRoundTrips) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_dir / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    grt::Scene scene;
    ASSERT_NO_THROW(scene = grt::parse_scene_file(entry.path().string()));
    EXPECT_EQ(grt::parse_scene(grt::to_toml(scene), "to_toml"), scene);
  }
  EXPECT_EQ(files, 9);  // default, paper, 7 of the scale series
}

TEST(SceneFiles, TheBuiltInSceneIsScenesDefaultToml) {
  EXPECT_EQ(grt::default_scene_toml(), file_text(source_dir / "scenes" / "default.toml"));
  EXPECT_EQ(grt::default_scene(), grt::parse_scene_file((source_dir / "scenes" / "default.toml").string()));
}

TEST(SceneFiles, TheBuiltInSceneIsThePaperSceneMadeSmall) {
  const grt::Scene small = grt::default_scene();
  grt::Scene paper = grt::parse_scene_file((source_dir / "scenes" / "prl2007-140um.toml").string());
  EXPECT_LT(small.cell.width_m, paper.cell.width_m);
  paper.cell = small.cell;
  paper.grains.count = small.grains.count;
  paper.time.end_s = small.time.end_s;
  EXPECT_EQ(paper, small) << "the built-in scene should differ from the paper's only in size and duration";

  // docs/scenes.md: ~1-2 µs per grain-step on two cores, so a few thousand grains; the packing
  // fills the top ~40 % so that bubbles have air to rise from and fingers room to fall.
  EXPECT_GE(*small.grains.count, 3000);
  EXPECT_LE(*small.grains.count, 5000);
  const double filled = packed_height_m(small) / small.cell.height_m;
  EXPECT_GT(filled, 0.35);
  EXPECT_LT(filled, 0.45);
}

TEST(SceneFiles, ThePaperSceneIsTheCellOfFigureOne) {
  const grt::Scene paper = grt::parse_scene_file((source_dir / "scenes" / "prl2007-140um.toml").string());
  EXPECT_EQ(paper.cell.width_m, 0.056);
  EXPECT_EQ(paper.cell.height_m, 0.086);
  EXPECT_EQ(paper.grains.diameter_m, 140e-6);
  EXPECT_EQ(paper.grains.density_kg_m3, 1050.0);
  EXPECT_NEAR(double(grt::resolved_grain_count(paper)), 1e5, 1e4);
  const double filled = packed_height_m(paper) / paper.cell.height_m;
  EXPECT_GT(filled, 0.3);
  EXPECT_LT(filled, 0.5);
  // DESIGN.md §2: a grid of 161 × 246 nodes.
  const auto grid = grt::NodeGrid::for_cell(paper.cell.width_m, paper.cell.height_m, grt::grid_spacing_m(paper));
  EXPECT_EQ(grid.nx, 161);
  EXPECT_EQ(grid.ny, 246);
}

TEST(SceneFiles, TheScaleSeriesHasEqualCountsAndCellsProportionalToD) {
  const auto path_of = [](int d_um) {
    char name[32];
    std::snprintf(name, sizeof name, "glass-%03dum.toml", d_um);
    return (source_dir / "scenes" / "scale-series" / name).string();
  };
  const grt::Scene smallest = grt::parse_scene_file(path_of(70));
  EXPECT_EQ(smallest.cell.width_m, 0.028);
  EXPECT_EQ(smallest.cell.height_m, 0.034);
  for (int d_um = 70; d_um <= 490; d_um += 70) {
    SCOPED_TRACE(d_um);
    grt::Scene scene = grt::parse_scene_file(path_of(d_um));
    const double scale = d_um / 70.0;
    EXPECT_NEAR(scene.grains.diameter_m, d_um * 1e-6, 1e-18);
    EXPECT_EQ(scene.grains.density_kg_m3, 2500.0);  // glass
    EXPECT_EQ(*scene.grains.count, *smallest.grains.count);
    // The literals are decimal, so proportional to rounding of the last digit.
    EXPECT_NEAR(scene.cell.width_m / scale, smallest.cell.width_m, 1e-15);
    EXPECT_NEAR(scene.cell.height_m / scale, smallest.cell.height_m, 1e-15);
    const auto grid = grt::NodeGrid::for_cell(scene.cell.width_m, scene.cell.height_m, grt::grid_spacing_m(scene));
    EXPECT_EQ(grid.nx, 161);
    EXPECT_EQ(grid.ny, 195);
    // Nothing else differs: the same physics at every size.
    scene.cell = smallest.cell;
    scene.grains.diameter_m = smallest.grains.diameter_m;
    EXPECT_EQ(scene, smallest);
  }
}

TEST(SceneFiles, TheDocsExampleIsAValidScene) {
  const std::string docs = file_text(source_dir / "docs" / "scenes.md");
  const auto begin = docs.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = docs.find("```", begin + 8);
  const grt::Scene example = grt::parse_scene(docs.substr(begin + 8, end - begin - 8), "docs/scenes.md example");
  EXPECT_EQ(example.grains.filling_height_m, 0.012);
  EXPECT_EQ(example.time.dt_mode, grt::TimeStepMode::fixed);
}

TEST(SceneFiles, DocsListEveryKey) {
  const std::string docs = file_text(source_dir / "docs" / "scenes.md");
  for (const auto& key : grt::scene_keys())
    EXPECT_NE(docs.find("| `" + key + "` |"), std::string::npos) << key << " has no row in docs/scenes.md";
}

}  // namespace

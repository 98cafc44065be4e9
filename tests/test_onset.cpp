// The onset time (solver/analysis/onset.hpp) on interfaces with a known roughness: the RMS
// deviation of a square wave of amplitude a is a, over the interior columns too (an even number of
// them), so the onset is the first frame whose a reaches the amplitude asked for; a flat interface
// never reaches it, and neither does one that is flat but for its two wall columns.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "solver/analysis/onset.hpp"

namespace {

constexpr std::size_t columns = 8;

/// One row per amplitude: y(x) = 5 mm ± a, alternating over the columns.
std::vector<double> square_waves(const std::vector<double>& amplitudes_m) {
  std::vector<double> heights_m;
  for (double a : amplitudes_m)
    for (std::size_t i = 0; i < columns; ++i) heights_m.push_back(5e-3 + (i % 2 == 0 ? a : -a));
  return heights_m;
}

TEST(Onset, RoughnessOfASquareWaveIsItsAmplitude) {
  const std::vector<double> heights_m = square_waves({0.25e-3});
  // To the rounding of 5 mm ± a (a few ulps of 5 mm).
  EXPECT_NEAR(grt::interface_roughness_m(heights_m.data(), columns), 0.25e-3, 1e-17);
}

TEST(Onset, IsTheFirstFrameWhoseRoughnessReachesTheAmplitude) {
  const std::vector<double> time_s = {0.0, 0.01, 0.02, 0.03};
  const std::vector<double> heights_m = square_waves({0.0, 0.1e-3, 0.4e-3, 0.2e-3});
  EXPECT_EQ(grt::onset_time_s(time_s, heights_m, columns, 0.35e-3), 0.02);
  EXPECT_EQ(grt::onset_time_s(time_s, heights_m, columns, 0.09e-3), 0.01);
  EXPECT_TRUE(std::isnan(grt::onset_time_s(time_s, heights_m, columns, 0.5e-3)));
}

TEST(Onset, FlatInterfaceHasNone) {
  EXPECT_TRUE(std::isnan(grt::onset_time_s({0.0, 0.1}, square_waves({0.0, 0.0}), columns, 1e-9)));
}

TEST(Onset, LeavesTheWallColumnsOut) {
  // 70 um seed 3 of the scale series at t = 0: a dilute wall node inside the packing put both
  // wall columns' interface 12 mm above the others'.
  std::vector<double> heights_m = square_waves({0.0, 0.0});
  for (std::size_t row : {0, 1}) heights_m[row * columns] = heights_m[row * columns + columns - 1] = 17e-3;
  EXPECT_TRUE(std::isnan(grt::onset_time_s({0.0, 0.1}, heights_m, columns, 1e-9)));
  heights_m[columns + 1] += 2e-3;  // one interior column of the second frame
  EXPECT_EQ(grt::onset_time_s({0.0, 0.1}, heights_m, columns, 0.5e-3), 0.1);
}

TEST(Onset, RefusesHeightsThatDoNotFitTheFrames) {
  EXPECT_THROW(grt::onset_time_s({0.0, 0.1}, square_waves({0.0}), columns, 1e-3), std::invalid_argument);
  EXPECT_THROW(grt::onset_time_s({0.0}, {}, 0, 1e-3), std::invalid_argument);
  EXPECT_THROW(grt::onset_time_s({0.0}, {5e-3, 5e-3}, 2, 1e-3), std::invalid_argument);
}

}  // namespace

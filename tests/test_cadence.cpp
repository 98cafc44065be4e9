// The instants of a cadence (solver/io/cadence.hpp): a run takes each at the first step that
// reaches it, and a reader finds the row taken for each instant although two runs' rows lag their
// instants by different amounts.

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <vector>

#include "solver/io/cadence.hpp"

namespace {

TEST(Cadence, IsDueAtTheFirstStepThatReachesTheNextMultiple) {
  grt::Cadence every_2ms(0.002, 0.0);
  EXPECT_FALSE(every_2ms.due(0.0019));
  EXPECT_TRUE(every_2ms.due(0.0021));
  every_2ms.advance_past(0.0021);
  EXPECT_FALSE(every_2ms.due(0.0039));
  EXPECT_TRUE(every_2ms.due(0.004));
  // A run continued from t = 0.0053 takes 0.006 next, as the uninterrupted run does.
  EXPECT_FALSE(grt::Cadence(0.002, 0.0053).due(0.0059));
  EXPECT_TRUE(grt::Cadence(0.002, 0.0053).due(0.006));
  EXPECT_FALSE(grt::Cadence(0.0, 0.0).due(1.0));
}

TEST(Cadence, RowsAtInstantsAreTheFirstAtOrAfterEachAndBeforeTheNext) {
  // Two seeds' analysed times for instants 0, 1, 2, 3 of 2 ms: each lags by less than its step,
  // by its own amount; the second skipped instant 2 (a long step) and was continued at 6.5 ms.
  const std::vector<double> seed_a = {0.0, 0.00209684, 0.00409684, 0.0060905};
  const std::vector<double> seed_b = {0.0, 0.0020002, 0.0061, 0.0065};
  using Rows = std::map<std::size_t, std::size_t>;
  EXPECT_EQ(grt::rows_at_instants(seed_a, 0.002), (Rows{{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_EQ(grt::rows_at_instants(seed_b, 0.002), (Rows{{0, 0}, {1, 1}, {3, 2}}));
  // 1008 steps of 1 ms add up to 1.0079999999999998, whose quotient by 2 ms rounds to just
  // below 504: it is instant 504's row all the same, as the run took it for that instant.
  double time_s = 0.0;
  for (int step = 0; step < 1008; ++step) time_s += 0.001;
  EXPECT_EQ(grt::rows_at_instants({0.0, time_s}, 0.002), (Rows{{0, 0}, {504, 1}}));
  EXPECT_TRUE(grt::Cadence(0.002, 1.006).due(time_s));
  EXPECT_TRUE(grt::rows_at_instants({}, 0.002).empty());
}

TEST(Cadence, TimesNoRunHasAreTakenForNoInstant) {
  // Times read from a file may be anything (found by tests/fuzz, fuzz_output): before, -1 and
  // 1e300 s made undefined casts to an index, and 1e300 s an instant table of 5e302 entries.
  constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> times = {0.0, nan, -1.0, inf, -inf, 1e300, 0.0041, 0.0001};
  EXPECT_EQ(grt::rows_at_instants(times, 0.002), (std::map<std::size_t, std::size_t>{{0, 0}, {2, 6}}));
  // A run continued from a checkpoint of any finite time has a next instant.
  EXPECT_TRUE(grt::Cadence(0.002, 1e300).due(1.01e300));
}

}  // namespace

// Progress reporting and phase timing: durations read as a person expects, a phase that never
// ran costs exactly zero, and the ETA is unknown before any rate was measured.

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>

#include "apps/grt-kokkos/interrupt.hpp"
#include "apps/grt-kokkos/progress.hpp"
#include "solver/model/phase_timer.hpp"

TEST(Progress, DurationsAreHumanReadable) {
  EXPECT_EQ(grt::Progress::format_duration(4.25), "4.2s");
  EXPECT_EQ(grt::Progress::format_duration(75), "1m15s");
  EXPECT_EQ(grt::Progress::format_duration(3 * 3600 + 7 * 60 + 5), "3h07m");
  EXPECT_EQ(grt::Progress::format_duration(-1), "--");
}

TEST(Progress, EtaUnknownBeforeFirstRate) {
  std::FILE* sink = std::tmpfile();
  grt::Progress progress(sink, 0.0, 1.0);
  EXPECT_LT(progress.eta_seconds(), 0.0);
  progress.update({1, 0.001, 0.001, 100, 3, 4, ""});
  EXPECT_LT(progress.eta_seconds(), 0.0);  // less than one rate window of wall time has passed
  progress.finish();
  std::fclose(sink);
}

TEST(PhaseTimer, AccumulatesAndReportsSkippedPhasesAsZero) {
  grt::PhaseTimer timer;
  int calls = 0;
  timer.time("contacts", [&] { ++calls; });
  timer.time("contacts", [&] { ++calls; });
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(timer.phases().size(), 1u);
  EXPECT_EQ(timer.phases()[0].calls, 2);
  EXPECT_GE(timer.seconds("contacts"), 0.0);
  EXPECT_EQ(timer.seconds("pressure"), 0.0);
  EXPECT_NE(timer.report().find("contacts"), std::string::npos);
}

TEST(Interrupt, SignalSetsFlagOnly) {
  grt::install_interrupt_handlers();
  EXPECT_FALSE(grt::interrupt_requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(grt::interrupt_requested());
  EXPECT_EQ(grt::interrupt_signal(), SIGTERM);
}

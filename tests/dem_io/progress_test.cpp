// The progress line's time left (dem/io/progress.hpp): to the run's nearer end
// limit, "sooner" while the run may stop at rest, and never a number before the
// pace is measured.

#include "dem/io/progress.hpp"

#include <gtest/gtest.h>

namespace diefill::dem {
namespace {

DemEnd limits(double time, long cycles, bool equilibrium) {
  DemEnd end;
  end.time = time;
  end.cycles = cycles;
  end.equilibrium = equilibrium;
  return end;
}

TEST(TimeLeft, IsTheTimeLimitAtThePaceSoFar) {
  // 0.1 s of 0.4 s in 10 s of run time: 0.3 s more take 30 s.
  EXPECT_EQ(time_left_text(limits(0.4, 0, false), {0.0, 0.1, 0, 1000, 10.0}), "about 30 s");
}

TEST(TimeLeft, TakesTheNearerOfTheTimeAndCycleLimits) {
  // Time limit: 0.3 s more at 0.01 s/s = 30 s; cycle limit: 500 more cycles at 100/s = 5 s.
  EXPECT_EQ(time_left_text(limits(0.4, 1500, false), {0.0, 0.1, 0, 1000, 10.0}), "about 5 s");
}

TEST(TimeLeft, CountsThePaceFromThePaceStart) {
  // From t = 0.2 (a resume, or the start of the last half minute): 0.1 s in 10 s, 0.1 s more take 10 s.
  EXPECT_EQ(time_left_text(limits(0.4, 0, false), {0.2, 0.3, 2000, 3000, 10.0}), "about 10 s");
}

TEST(TimeLeft, SaysSoonerWhileTheRunMayStopAtRest) {
  EXPECT_EQ(time_left_text(limits(0.4, 0, true), {0.0, 0.1, 0, 1000, 10.0}), "about 30 s, sooner if it comes to rest");
}

TEST(TimeLeft, SaysItCannotKnowWithoutALimit) {
  EXPECT_EQ(time_left_text(limits(0, 0, true), {0.0, 0.1, 0, 1000, 10.0}), "unknown (the run ends at rest)");
}

TEST(TimeLeft, GivesNoNumberBeforeThePaceIsMeasured) {
  // Cycle 1 of a 0.4 s run (the 533 s), and too little run time.
  EXPECT_EQ(time_left_text(limits(0.4, 0, false), {0.0, 1e-6, 0, 1, 0.002}), "measuring pace");
  EXPECT_EQ(time_left_text(limits(0.4, 0, false), {0.0, 0.01, 0, 5000, 0.5}), "measuring pace");
}

TEST(TimeLeft, IsNeverNegativeAtTheEnd) {
  // The last step may pass the limit by a fraction of a step.
  EXPECT_EQ(time_left_text(limits(0.4, 0, false), {0.0, 0.4000001, 0, 4000, 40.0}), "<1 s");
}

}  // namespace
}  // namespace diefill::dem

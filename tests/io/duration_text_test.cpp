// io::duration_text: run times in the unit that reads best.

#include "io/duration_text.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace diefill::io {
namespace {

TEST(DurationText, ReadsInTheUnitThatFits) {
  EXPECT_EQ(duration_text(0.3), "<1 s");
  EXPECT_EQ(duration_text(42.4), "42 s");
  EXPECT_EQ(duration_text(720), "12 min");
  EXPECT_EQ(duration_text(3 * 3600 + 5 * 60), "3 h 05 min");
}

TEST(DurationText, SaysWhenItCannotKnow) {
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::quiet_NaN()), "?");
}

}  // namespace
}  // namespace diefill::io

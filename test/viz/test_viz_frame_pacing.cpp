// Dropped-frame counting: intervals built from a known sequence of presents, so the count is
// known without the code's help.

#include "viz/frame_pacing.hpp"

#include <gtest/gtest.h>

namespace forearm::viz {
namespace {

constexpr int64_t kPeriod = 16'666'667;  // 60 Hz

TEST(FramePacing, AnIntervalOfNPeriodsDropsNMinusOneFrames) {
  EXPECT_EQ(frames_dropped_in(kPeriod, kPeriod), 0);
  EXPECT_EQ(frames_dropped_in(kPeriod * 14 / 10, kPeriod), 0);  // late, but within the refresh
  EXPECT_EQ(frames_dropped_in(kPeriod * 16 / 10, kPeriod), 1);
  EXPECT_EQ(frames_dropped_in(2 * kPeriod, kPeriod), 1);
  EXPECT_EQ(frames_dropped_in(5 * kPeriod, kPeriod), 4);
  EXPECT_EQ(frames_dropped_in(0, kPeriod), 0);
  EXPECT_EQ(frames_dropped_in(3 * kPeriod, 0), 0);  // no period: nothing to drop against
}

TEST(FramePacing, CountsOverASequenceOfPresents) {
  FramePacing pacing(kPeriod);
  int64_t t = 1'000'000'000;
  pacing.presented(t);
  // 10 frames on time, one stall of 3 periods (2 dropped), 5 on time, one of 2 (1 dropped).
  for (int i = 0; i < 10; ++i) pacing.presented(t += kPeriod);
  pacing.presented(t += 3 * kPeriod);
  for (int i = 0; i < 5; ++i) pacing.presented(t += kPeriod);
  pacing.presented(t += 2 * kPeriod);
  EXPECT_EQ(pacing.frames_dropped(), 3);
  ASSERT_EQ(pacing.interval_ms().size(), 17u);
  EXPECT_NEAR(pacing.interval_ms()[10], 50.0, 1e-3);
  EXPECT_NEAR(pacing.interval_ms()[0], 16.667, 1e-3);
}

}  // namespace
}  // namespace forearm::viz

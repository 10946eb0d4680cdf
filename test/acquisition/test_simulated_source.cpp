// The simulated source paced in real time: dropped samples leave counter gaps flagged on the
// next sample, and EMG comes with every sample when scripted.
#include "acquisition/simulated_source.hpp"
#include "bus/clock.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

using namespace forearm;

namespace {

TEST(SimulatedSource, DroppedSamplesLeaveFlaggedCounterGaps) {
  SimulatedImuSettings imu;
  imu.rate_hz = 1000;
  SimulatedSourceSettings settings;
  settings.duration_s = 0.4;
  settings.drop_probability = 0.1;
  settings.emg = demo_emg_script();
  SimulatedSource source(imu, settings);
  std::vector<SourceReading> all;
  SourceState state = SourceState::kStreaming;
  while (state != SourceState::kFinished) state = source.read(all, bus::monotonic_ns() + 50000000);
  ASSERT_GT(all.size(), 300u);
  EXPECT_LT(all.size(), 401u);
  int64_t gaps = 0, flagged = 0;
  for (size_t i = 1; i < all.size(); ++i) {
    const bool gap = all[i].imu.counter != all[i - 1].imu.counter + 1;
    gaps += gap;
    const bool flag = all[i].flags & imu_sample_t::FLAG_GAP_BEFORE;
    flagged += flag;
    EXPECT_EQ(gap, flag) << i;
    EXPECT_EQ(all[i].emg_v.size(), 2u);
  }
  EXPECT_EQ(gaps, source.device_gaps());
  EXPECT_GT(gaps, 10);
  EXPECT_EQ(all.front().imu.counter, 0);
}

}  // namespace

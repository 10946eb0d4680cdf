// Static-interval detection against the simulator's script: every true pose found once, each
// detected interval inside a true rest and covering most of it; no initial rest needed; short
// poses and hand tremor; continuous motion gives nothing; the per-sample form agrees with the
// batch form.

#include "calibration/static_detector.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

using namespace forearm;
using forearm::test::CalibrationRecordSettings;
using forearm::test::simulate_calibration;

namespace {

// For each true rest: the detected intervals that overlap it. Checks that every detected
// interval lies inside a true rest (no motion in a pose) and returns the covered share.
struct Match {
  int found = 0, split = 0, outside = 0;
  double min_coverage = 1.0;
};

Match match(const std::vector<StaticInterval>& found, std::vector<std::pair<double, double>> truth,
            double slack_s = 0.12) {
  Match m;
  truth.back().second += 0.5;  // the record holds the last pose 0.5 s longer (calibration_data.hpp)
  std::vector<double> covered(truth.size(), 0.0);
  std::vector<int> hits(truth.size(), 0);
  for (const auto& iv : found) {
    bool inside = false;
    for (size_t i = 0; i < truth.size(); ++i) {
      // A gentle (minimum-jerk) start or end looks still for its first few samples: 0.12 s of
      // slack, about 0.01° of rotation.
      if (iv.start_s >= truth[i].first - slack_s && iv.end_s <= truth[i].second + slack_s) {
        inside = true;
        covered[i] += iv.duration_s();
        ++hits[i];
      }
    }
    if (!inside) ++m.outside;
  }
  for (size_t i = 0; i < truth.size(); ++i) {
    if (hits[i] > 0) ++m.found;
    if (hits[i] > 1) ++m.split;
    m.min_coverage = std::min(m.min_coverage, covered[i] / (truth[i].second - truth[i].first));
  }
  return m;
}

}  // namespace

TEST(StaticDetector, FindsEveryPoseOfACalibrationSequenceWithoutAnInitialRest) {
  CalibrationRecordSettings s;
  s.poses = 20;
  s.hold_s = 3.0;
  const auto rec = simulate_calibration(s);
  const auto truth = static_intervals(rec.motion);
  ASSERT_EQ(truth.size(), 20u);
  ASSERT_EQ(truth.front().first, 0.0);  // the first pose starts at once: no long rest
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  const Match m = match(d.intervals, truth);
  EXPECT_EQ(m.outside, 0) << "an interval includes motion";
  EXPECT_EQ(m.found, 20);
  EXPECT_EQ(m.split, 0);
  EXPECT_EQ(d.intervals.size(), 20u);
  // Half a window is lost at each end, and the gentle start and end of each minimum-jerk move.
  EXPECT_GT(m.min_coverage, 0.75);
  for (const auto& iv : d.intervals) {
    EXPECT_NEAR(iv.mean_accel_m_s2.norm(), kStandardGravity,
                0.15 * kStandardGravity);  // 3 % scale, 0.03 g bias (1σ)
    EXPECT_LT(iv.stillness, 6.0);
    EXPECT_GT(iv.stillness, 0.3);
  }
}

TEST(StaticDetector, ShortPosesAndTremor) {
  CalibrationRecordSettings s;
  s.poses = 15;
  s.hold_s = 1.5;
  s.tremor_rate_rad_s = deg_to_rad(1.7);
  s.tremor_accel_m_s2 = 0.05;
  const auto rec = simulate_calibration(s);
  const auto truth = static_intervals(rec.motion);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  // Against a tremor floor the start of a move hides longer (0.25 s, ~0.05° of rotation).
  const Match m = match(d.intervals, truth, 0.25);
  EXPECT_EQ(m.outside, 0);
  EXPECT_EQ(m.found, 15);
  EXPECT_EQ(m.split, 0);
  // The floor is the tremor's, not the sensor's noise: the threshold adapted.
  const StaticDetection still = detect_static_intervals(simulate_calibration([&] {
                                                          auto q = s;
                                                          q.tremor_rate_rad_s =
                                                              q.tremor_accel_m_s2 = 0;
                                                          return q;
                                                        }())
                                                            .samples,
                                                        {}, 100.0);
  EXPECT_GT(d.floor.gyro_var, 3 * still.floor.gyro_var);
}

TEST(StaticDetector, ContinuousMotionHasNoStaticIntervals) {
  CalibrationRecordSettings s;
  ForearmLikeSettings f;
  f.duration_s = 30;
  f.initial_rest_s = 0.0;
  f.rest_min_s = f.rest_max_s = 0.0;
  f.submovement_min_s = 0.3;
  f.submovement_max_s = 0.6;
  s.motion = forearm_like_motion(f);
  const auto rec = simulate_calibration(s);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  for (const auto& iv : d.intervals) ADD_FAILURE() << "static at " << iv.start_s << "-" << iv.end_s;
}

TEST(StaticDetector, StreamingMatchesBatchAndLearnsItsFloor) {
  CalibrationRecordSettings s;
  s.poses = 12;
  const auto rec = simulate_calibration(s);
  const StaticDetection batch = detect_static_intervals(rec.samples, {}, 100.0);
  // With the same floor the per-sample form gives the same intervals.
  StaticDetector det({}, 100.0, batch.floor);
  std::vector<StaticInterval> streamed;
  for (const auto& x : rec.samples) {
    if (auto iv = det.push(x)) streamed.push_back(*iv);
  }
  if (auto iv = det.finish()) streamed.push_back(*iv);
  ASSERT_EQ(streamed.size(), batch.intervals.size());
  for (size_t i = 0; i < streamed.size(); ++i) {
    EXPECT_EQ(streamed[i].first, batch.intervals[i].first);
    EXPECT_EQ(streamed[i].last, batch.intervals[i].last);
    EXPECT_NEAR((streamed[i].mean_accel_m_s2 - batch.intervals[i].mean_accel_m_s2).norm(), 0.0,
                1e-12);
  }
  // Without a floor it learns one from the first windows (8 s here) and then finds the rest.
  StaticDetector adaptive({}, 100.0);
  int found = 0;
  for (const auto& x : rec.samples) found += adaptive.push(x).has_value();
  found += adaptive.finish().has_value();
  EXPECT_TRUE(adaptive.floor().valid());
  EXPECT_NEAR(adaptive.floor().gyro_var / batch.floor.gyro_var, 1.0, 0.5);
  EXPECT_GE(found, 10);
  EXPECT_LE(found, 12);
}

TEST(StaticDetector, RejectsBadSettings) {
  StaticDetectorSettings s;
  s.window_s = 0;
  EXPECT_THROW(static_window_samples(s, 100.0), std::invalid_argument);
  EXPECT_THROW(static_window_samples({}, 0.0), std::invalid_argument);
  EXPECT_EQ(static_window_samples({}, 100.0), 41);
}

// Static-interval detection against the simulator's script: every true pose found once, each
// detected interval inside a true rest and covering most of it; no initial rest needed; short
// poses and tremor; hand-held poses after a rest on the table, whose tremor has many times the
// variance a noise-floor threshold would allow; a hand that starts to translate without turning
// ends the hold; continuous motion gives nothing; the per-sample form agrees with the batch form.

#include "calibration/static_detector.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
    EXPECT_LE(iv.stillness, 1.0);
    EXPECT_GT(iv.stillness, 0.0);
  }
  // The bias is the simulator's (turn-on ~0.5 °/s per axis); the threshold 1 % of the moves'.
  EXPECT_LT((d.reference.gyro_bias_rad_s - rec.mean_gyro_bias_rad_s).norm(), deg_to_rad(0.02));
  EXPECT_GT(d.reference.move_rate_rad_s, deg_to_rad(60.0));
  EXPECT_DOUBLE_EQ(d.rate_threshold_rad_s,
                   std::max(deg_to_rad(1.0), 0.01 * d.reference.move_rate_rad_s));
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
  const Match m = match(d.intervals, truth);
  EXPECT_EQ(m.outside, 0);
  EXPECT_EQ(m.found, 15);
  EXPECT_EQ(m.split, 0);
}

// Physiological tremor while the poses are held, after the sensor lay on the table: a threshold
// at a multiple of the quietest windows' variance (up to 16×, Tedaldi's search) sees the table,
// and every hand-held pose is far above it (the thesis' gyro noise, ~0.05 °/s per sample), so such
// a variance threshold finds few of them. It judges the rate.
TEST(StaticDetector, HandHeldTremorAfterARestOnTheTable) {
  CalibrationRecordSettings s;
  s.preset = "thesis";
  s.poses = 30;
  s.hold_s = 3.0;
  s.lead_in_s = 20.0;
  s.hand_tremor_rate_rad_s = deg_to_rad(2.0);
  s.hand_tremor_accel_m_s2 = 0.1;
  s.hand_tremor_min_share = 0.9;
  const auto rec = simulate_calibration(s);
  auto truth = static_intervals(rec.motion);
  ASSERT_EQ(truth[0].second, truth[1].first);  // the table rest runs into the first pose
  truth[1].first = truth[0].first;
  truth.erase(truth.begin());
  // The tremor is what a noise-floor threshold refuses: every pose's gyro variance is more
  // than twice 16 times the table's.
  const int w = static_window_samples({}, 100.0);
  // Mean window variance (summed over the axes) over the 2 s from t_s.
  const auto gyro_var = [&](double t_s) {
    double sum = 0;
    for (int k = 0; k < 20; ++k) {
      const ImuSample* x = rec.samples.data() + static_cast<int64_t>(t_s * 100.0) + 10 * k;
      Vec3 m = Vec3::Zero(), m2 = Vec3::Zero();
      for (int i = 0; i < w; ++i) {
        m += x[i].gyro_rad_s / w;
        m2 += x[i].gyro_rad_s.cwiseProduct(x[i].gyro_rad_s) / w;
      }
      sum += (m2 - m.cwiseProduct(m)).sum() / 20;
    }
    return sum;
  };
  const double table = gyro_var(1.0);
  for (size_t i = 1; i < truth.size(); ++i) {
    EXPECT_GT(gyro_var(truth[i].first + 0.3), 32 * table) << "pose " << i;
  }
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  const Match m = match(d.intervals, truth);
  EXPECT_EQ(m.outside, 0);
  EXPECT_EQ(m.found, 30);
  EXPECT_EQ(m.split, 0);
  EXPECT_GT(m.min_coverage, 0.7);
}

// A hand that translates without turning changes the specific force, not the rate: the gravity
// steadiness test ends the hold while the push lasts.
TEST(StaticDetector, AHandStartingToTranslateEndsTheHold) {
  CalibrationRecordSettings s;
  s.poses = 12;
  s.hold_s = 4.0;
  auto rec = simulate_calibration(s);
  const auto truth = static_intervals(rec.motion);
  // One period of a 0.5-s sine of 0.5 m/s² along x in the middle of pose 5: the hand moves by
  // 2 cm and stops.
  const double t0 = 0.5 * (truth[5].first + truth[5].second) - 0.25;
  for (auto& x : rec.samples) {
    const double t = x.device_time_us * 1e-6 - t0;
    if (t >= 0 && t < 0.5) x.accel_m_s2.x() += 0.5 * std::sin(2 * kPi * t / 0.5);
  }
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  EXPECT_EQ(d.intervals.size(), 13u);  // pose 5 in two, before and after the push
  for (const auto& iv : d.intervals) {
    EXPECT_FALSE(iv.start_s < t0 + 0.5 && iv.end_s > t0)
        << "static at " << iv.start_s << "-" << iv.end_s << " through the push at " << t0;
  }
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

TEST(StaticDetector, StreamingMatchesBatchAndLearnsItsReference) {
  CalibrationRecordSettings s;
  s.poses = 12;
  const auto rec = simulate_calibration(s);
  const StaticDetection batch = detect_static_intervals(rec.samples, {}, 100.0);
  // With the same reference the per-sample form gives the same intervals.
  StaticDetector det({}, 100.0, batch.reference);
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
  // Without a reference it learns one from the first windows (8 s here) and then finds the rest.
  StaticDetector adaptive({}, 100.0);
  int found = 0;
  for (const auto& x : rec.samples) found += adaptive.push(x).has_value();
  found += adaptive.finish().has_value();
  EXPECT_TRUE(adaptive.reference().valid());
  EXPECT_LT((adaptive.reference().gyro_bias_rad_s - rec.mean_gyro_bias_rad_s).norm(),
            deg_to_rad(0.05));
  EXPECT_GE(found, 10);
  EXPECT_LE(found, 12);
}

TEST(StaticDetector, RejectsBadSettings) {
  StaticDetectorSettings s;
  s.window_s = 0;
  EXPECT_THROW(static_window_samples(s, 100.0), std::invalid_argument);
  EXPECT_THROW(static_window_samples({}, 0.0), std::invalid_argument);
  EXPECT_EQ(static_window_samples({}, 100.0), 41);
  StaticDetectorSettings r;
  r.rate_fraction = 0;
  EXPECT_THROW(StaticDetector(r, 100.0), std::invalid_argument);
}

// The aided filters on a forearm with a body: the sensor 25 cm from the elbow and the hand
// translating, so the accelerometer sees m/s² of linear acceleration in every fast movement.
// Over 90 s, the 5-s relative drift against the strict exact-integration floor (the same data
// integrated with the true bias removed at every sample) and the absolute tilt, for both noise
// presets, and the same filters with the motion gate and the slow small-error gains off
// (ungated(), below), which follow the linear acceleration; over 10 minutes, the drift targets
// against the causal floor (orientation_sim_data.hpp).
#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

using namespace forearm;

namespace {

std::vector<Quat> track(Filter kind, const OrientationEstimatorSettings& s,
                        const test::SimRecord& r) {
  OrientationEstimatorState st;
  std::vector<Quat> q(r.samples.size());
  q[0] = orientation_restart(kind, s, st, r.samples[0]);
  for (size_t k = 1; k < r.samples.size(); ++k)
    q[k] = orientation_step(kind, s, st, r.samples[k], 1.0 / r.rate_hz);
  return q;
}

// The filters without what keeps them off the linear acceleration: no motion gate, full gains at
// any error, the EKF's measurement noise for a sensor at the rotation centre.
OrientationEstimatorSettings ungated() {
  OrientationEstimatorSettings s;
  s.mahony.kp_small = s.mahony.kp;
  s.mahony.ki_small = s.mahony.ki;
  s.madgwick.small_gradient = 0.0;
  s.ekf.linear_accel_sigma = 0.05;
  for (AccelWeightSettings* a : {&s.madgwick.accel, &s.mahony.accel, &s.ekf.accel}) {
    a->still_rate_rad_s = a->still_accel_m_s2 = std::numeric_limits<double>::infinity();
    a->still_hold_s = 0.0;
  }
  s.ekf.zero_rate_sigma = 0.0;
  return s;
}

// The drift targets (≤ 1.10 x the causal floor, 1.15 x for Madgwick, over 10 min) are bench_drift's
// and the next test's; here 90 s against the strict floor, with room.
TEST(AidedDrift, GatedFiltersStayNearTheFloorWithALeverArmAndTranslation) {
  const double duration_s = 90.0;
  for (const char* preset : {"bmx055", "thesis"}) {
    const test::SimRecord r = test::record(
        test::forearm_sim(preset, 2, duration_s, test::Body::kLeverArmTranslation), duration_s);
    const std::vector<Quat> q_true = test::true_orientations(r);
    const double floor = test::strict_floor_windows(r).rms_deg;
    for (Filter kind : {Filter::kMadgwick, Filter::kMahony, Filter::kEkf}) {
      const std::vector<Quat> gated = track(kind, {}, r), old = track(kind, ungated(), r);
      const double ratio = test::relative_windows(gated, q_true, r.rate_hz).rms_deg / floor;
      const double old_ratio = test::relative_windows(old, q_true, r.rate_hz).rms_deg / floor;
      const double tilt = test::tilt_rms_deg(gated, q_true, r.rate_hz, 10.0);
      std::printf("%s %s: 5-s RMS %.3f x floor (ungated %.2f x), tilt RMS %.3f deg\n", preset,
                  filter_name(kind).c_str(), ratio, old_ratio, tilt);
      // 90 s is short for the bias estimate (bench_drift runs 10 min); the ungated filters, which
      // follow the linear acceleration, must stay far above the floor.
      EXPECT_LT(ratio, kind == Filter::kMadgwick ? 2.6 : 2.0) << preset << " " << filter_name(kind);
      EXPECT_GT(old_ratio, 10.0) << preset << " " << filter_name(kind);
      EXPECT_LT(tilt, 0.5) << preset << " " << filter_name(kind);
    }
  }
}

// The drift targets over the whole 10 minutes, as bench_drift and bench_bias check them: 5-s RMS
// ≤ 1.05 x the causal floor (the true bias of each window's start held over it) for the gyro-only
// path with and without the hold at rest, ≤ 1.10 x for Mahony and the EKF, ≤ 1.15 x for Madgwick;
// lever arm and hand translation, both presets, the benchmarks' three seeds.
TEST(AidedDrift, DriftTargetsHoldAgainstTheCausalFloorOverTenMinutes) {
  const double duration_s = 600.0;
  for (const char* preset : {"bmx055", "thesis"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const test::SimRecord r = test::record(
          test::forearm_sim(preset, seed, duration_s, test::Body::kLeverArmTranslation),
          duration_s);
      const std::vector<Quat> q_true = test::true_orientations(r);
      const double floor = test::causal_floor_windows(r).rms_deg;
      const auto ratio = [&](Filter kind, const OrientationEstimatorSettings& s) {
        return test::relative_windows(track(kind, s, r), q_true, r.rate_hz).rms_deg / floor;
      };
      OrientationEstimatorSettings no_hold;
      no_hold.hold_at_rest = false;
      const double exact = ratio(Filter::kExact, {}), bias_alone = ratio(Filter::kExact, no_hold);
      const double madgwick = ratio(Filter::kMadgwick, {}), mahony = ratio(Filter::kMahony, {}),
                   ekf = ratio(Filter::kEkf, {});
      std::printf(
          "%s seed %d: x causal floor: exact+est %.3f (not held %.3f), madgwick %.3f, "
          "mahony %.3f, ekf %.3f\n",
          preset, int(seed), exact, bias_alone, madgwick, mahony, ekf);
      EXPECT_LE(exact, 1.05) << preset << " seed " << seed;
      EXPECT_LE(bias_alone, 1.05) << preset << " seed " << seed;
      EXPECT_LE(madgwick, 1.15) << preset << " seed " << seed;
      EXPECT_LE(mahony, 1.10) << preset << " seed " << seed;
      EXPECT_LE(ekf, 1.10) << preset << " seed " << seed;
    }
  }
}

}  // namespace

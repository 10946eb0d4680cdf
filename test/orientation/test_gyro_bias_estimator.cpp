// The stillness-based gyro bias estimator against the simulator's true bias: the start-up
// capture within the tolerance that white noise allows (σ_b = ARW/√T), refinement at rests,
// stillness detection that adapts to the noise level (the same settings for the bmx055 and the
// thesis' noise), no detection during motion or a slow steady rotation, and the temperature hook.
#include "orientation/gyro_bias_estimator.hpp"
#include "support/orientation_sim_data.hpp"
#include "support/startup_turn.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace forearm;

namespace {

struct BiasRun {
  GyroBiasState st;
  int64_t used_in_motion = 0;  // used blocks that overlapped any true motion
  int64_t used = 0;
  double rest_s = 0.0;  // true rest time, for the detection rate
};

// Steps the estimator over the record; checks every used block (the one ending a block before
// the current sample) against the true rate.
BiasRun run_estimator(const GyroBiasSettings& s, const test::SimRecord& r,
                      double moving_rad_s = 1e-9) {
  BiasRun out;
  const double dt = 1.0 / r.rate_hz;
  const int64_t block = std::llround(s.block_s / dt);
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const ImuSample& x = r.samples[k];
    const GyroBiasUpdate u =
        gyro_bias_step(s, out.st, x.gyro_rad_s, x.accel_m_s2, x.temperature_c, dt);
    if (r.truth[k].omega_s_rad_s.norm() < 1e-9) out.rest_s += dt;
    if (!u.used) continue;
    ++out.used;
    bool moving = false;
    for (int64_t j = int64_t(k) - 2 * block - 1; j <= int64_t(k) - block + 1; ++j) {
      if (j >= 0 && r.truth[j].omega_s_rad_s.norm() > moving_rad_s) moving = true;
    }
    out.used_in_motion += moving;
  }
  return out;
}

double arw(const SimulatedImuSettings& sim, int axis) {
  return sim.errors.gyro_noise[axis].white_density;
}

TEST(GyroBiasEstimator, StartUpCaptureIsAsGoodAsTheNoiseAllows) {
  for (const char* preset : {"bmx055", "thesis"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const SimulatedImuSettings sim =
          test::calibrated_sim(preset, seed, static_motion(rot_x(0.2), 10.0), false);
      const test::SimRecord r = test::record(sim, 10.0);
      const BiasRun x = run_estimator({}, r);
      ASSERT_TRUE(x.st.estimate.have) << preset;
      const double T = x.st.estimate.still_time_used_s;
      EXPECT_GT(T, 9.0) << preset << ": most of the 10 s of stillness is used";
      for (int i = 0; i < 3; ++i) {
        const double sigma = arw(sim, i) / std::sqrt(T);  // σ_b = ARW/√T
        const double err = x.st.estimate.offset_rad_s[i] - r.truth.back().gyro_bias_rad_s[i];
        EXPECT_LT(std::fabs(err), 4.0 * sigma) << preset << " seed " << seed << " axis " << i;
        // The estimator's own variance says the same.
        EXPECT_NEAR(std::sqrt(x.st.estimate.variance[i]) / sigma, 1.0, 0.25)
            << preset << " axis " << i;
      }
    }
  }
}

// Rests of 1-3 s between movements: the estimate keeps improving with the still time it used,
// never takes a block that touched motion, and finds most of the rest time; the same defaults
// for a noise level 3× apart.
TEST(GyroBiasEstimator, RefinesAtRestsAndNeverDuringMotionForBothNoiseLevels) {
  for (const char* preset : {"bmx055", "thesis"}) {
    const SimulatedImuSettings sim =
        test::calibrated_sim(preset, 7, test::human_forearm_motion(300.0, 7), false);
    const test::SimRecord r = test::record(sim, 300.0);
    const BiasRun x = run_estimator({}, r);
    const double T = x.st.estimate.still_time_used_s;
    std::printf(
        "%s: %lld blocks used, %.1f s of %.1f s of rest, floor sigma %.4f deg/s (ARW*sqrt(rate) "
        "%.4f)\n",
        preset, (long long)x.used, T, x.rest_s, rad_to_deg(std::sqrt(gyro_noise_floor(x.st).x())),
        rad_to_deg(arw(sim, 0) * std::sqrt(r.rate_hz)));
    EXPECT_EQ(x.used_in_motion, 0) << preset;
    EXPECT_GT(T, 0.4 * x.rest_s) << preset;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::sqrt(gyro_noise_floor(x.st)[i]) / (arw(sim, i) * std::sqrt(r.rate_hz)), 1.0,
                  0.15)
          << preset;
      const double err = x.st.estimate.offset_rad_s[i] - r.truth.back().gyro_bias_rad_s[i];
      EXPECT_LT(std::fabs(err), 4.0 * arw(sim, i) / std::sqrt(T)) << preset << " axis " << i;
    }
  }
}

// A steady rotation about the vertical changes neither the accelerometer nor the rate variance:
// only the mean gives it away, and once there is an estimate it must not be taken for bias.
TEST(GyroBiasEstimator, ASlowSteadyRotationIsNotStillness) {
  MotionScript m = static_motion(Quat::Identity(), 3.0);
  m.keyframes.push_back({13.0, deg_to_rad(5.0), 0, 0});  // 0.5 °/s about the (vertical) forearm z
  m.keyframes.push_back({16.0, deg_to_rad(5.0), 0, 0});
  SimulatedImuSettings sim = test::calibrated_sim("bmx055", 2, m, false);
  sim.q_sb = Quat::Identity();
  const test::SimRecord r = test::record(sim, 16.0);
  // Minimum-jerk, peak 0.94 °/s: above 0.2 °/s for 8 of the 10 s. Below the gate (4σ of a block
  // mean, 0.18 °/s for the BMX055) a rotation cannot be told from noise; above it none is used.
  const BiasRun x = run_estimator({}, r, deg_to_rad(0.2));
  EXPECT_EQ(x.used_in_motion, 0);
  EXPECT_GT(x.used, 30);  // the rests before and after
  const Vec3 err = x.st.estimate.offset_rad_s - r.truth.back().gyro_bias_rad_s;
  EXPECT_LT(rad_to_deg(err.cwiseAbs().maxCoeff()), 0.02);
}

// An arm held in the air, on a noiseless sensor: hand tremor (1 °/s) sets the noise floor, and
// the tracker starts during a slow pitch (about a horizontal axis) whose rate, under the 3 °/s a
// turn-on bias may have, is steady enough to look still. Gravity turns in the sensor frame while a
// bias would turn nothing: no block of the turn may be used, and the estimate must stay near the
// true (zero) bias. Without the gravity test a simulated participant's settling arm gave a 1.5 °/s
// "bias" and a drifting cursor.
TEST(GyroBiasEstimator, ASlowTurnOfATremblingArmIsNotTakenForBias) {
  MotionScript m;
  m.name = "settling";
  m.keyframes.push_back({0.0, 0, 0, 0});
  m.keyframes.push_back({1.0, 0, 0, 0});
  m.keyframes.push_back({7.0, 0, deg_to_rad(8.0), 0});  // minimum-jerk, mean 1.3 °/s, peak 2.5 °/s
  m.keyframes.push_back({10.0, 0, deg_to_rad(8.0), 0});
  SimulatedImuSettings sim;
  sim.rate_hz = 100.0;
  sim.seed = 4;
  sim.motion = m;
  apply_imu_preset(sim, "ideal");
  sim.q_sb = Quat::Identity();
  sim.tremor.rate_amplitude_rad_s = deg_to_rad(1.0);
  const test::SimRecord r = test::record(sim, 10.0);
  // The tremor is in the true rate too, so "in motion" is judged from the turn alone.
  GyroBiasSettings s;
  GyroBiasState st;
  double worst_deg_s = 0;
  int used = 0;
  // The tracker starts in the middle of the turn (2.5 s: about 2 °/s), so there is no rest first.
  for (size_t k = 250; k < r.samples.size(); ++k) {
    const ImuSample& x = r.samples[k];
    used += gyro_bias_step(s, st, x.gyro_rad_s, x.accel_m_s2, x.temperature_c, 0.01).used;
    worst_deg_s = std::max(worst_deg_s, rad_to_deg(st.estimate.offset_rad_s.cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(used, 5);  // the rest after it
  // Over the 0.2 s between a block's neighbours the tremor lets the accelerometer resolve some
  // 0.1° of turn: the end of the turn, slower than about 0.5 °/s, still passes; the faster part
  // (which gave 1.5 °/s before the gravity test) must not.
  EXPECT_LT(worst_deg_s, 0.5);
  EXPECT_LT(rad_to_deg(st.estimate.offset_rad_s.cwiseAbs().maxCoeff()), 0.1);  // after the rest
}

// Every rest counts: on a record whose bias is constant (the estimator told so: no random walk),
// the estimate after 10 minutes of forearm-like motion is as good as the mean of all the still
// time it used, σ_b = ARW/√T per axis (T some 80 s of 1-3-s rests), for both noise levels.
TEST(GyroBiasEstimator, PoolsEveryRestToTheWhiteNoiseLimit) {
  GyroBiasSettings s;
  s.bias_random_walk = 0.0;
  double sum2 = 0, worst = 0;
  int n = 0;
  for (const char* preset : {"bmx055", "thesis"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const SimulatedImuSettings sim =
          test::calibrated_sim(preset, seed, test::human_forearm_motion(600.0, seed), false);
      const test::SimRecord r = test::record(sim, 600.0);
      const BiasRun x = run_estimator(s, r);
      const double T = x.st.estimate.still_time_used_s;
      EXPECT_GT(T, 0.6 * x.rest_s) << preset << " seed " << seed;
      for (int i = 0; i < 3; ++i) {
        const double z = (x.st.estimate.offset_rad_s[i] - r.truth.back().gyro_bias_rad_s[i]) /
                         (arw(sim, i) / std::sqrt(T));
        sum2 += z * z;
        worst = std::max(worst, std::fabs(z));
        ++n;
      }
    }
  }
  // 18 standard normal deviates if the pooling is right: RMS near 1 (χ²₁₈: 0.6-1.4 at 99.8 %).
  EXPECT_LT(std::sqrt(sum2 / n), 1.4);
  EXPECT_LT(worst, 4.0);
}

// Gravity from rest to rest: the movements between the rests measure the bias too (two axes at
// a time, the axis along gravity changes with the pose), so on the same constant-bias records the
// error is well below what the rests alone give (the same estimator without the measurement).
TEST(GyroBiasEstimator, GravityFromRestToRestMeasuresTheBiasDuringMovements) {
  GyroBiasSettings with, without;
  with.bias_random_walk = without.bias_random_walk = 0.0;
  without.rest_to_rest_tilt = false;
  double sum2_with = 0, sum2_without = 0, var_with = 0, var_without = 0;
  int64_t tilt_updates = 0, n = 0;
  for (const char* preset : {"bmx055", "thesis"}) {
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      const SimulatedImuSettings sim =
          test::calibrated_sim(preset, seed, test::human_forearm_motion(120.0, seed), false);
      const test::SimRecord r = test::record(sim, 120.0);
      const BiasRun a = run_estimator(with, r), b = run_estimator(without, r);
      tilt_updates += a.st.estimate.tilt_updates;
      EXPECT_EQ(b.st.estimate.tilt_updates, 0);
      for (int i = 0; i < 3; ++i, ++n) {
        const double sigma2 =
            std::pow(arw(sim, i), 2) / b.st.estimate.still_time_used_s;  // rests alone
        const double truth = r.truth.back().gyro_bias_rad_s[i];
        sum2_with += std::pow(a.st.estimate.offset_rad_s[i] - truth, 2) / sigma2;
        sum2_without += std::pow(b.st.estimate.offset_rad_s[i] - truth, 2) / sigma2;
        var_with += a.st.estimate.variance[i] / sigma2;
        var_without += b.st.estimate.variance[i] / sigma2;
      }
    }
  }
  const double rms_with = std::sqrt(sum2_with / n), rms_without = std::sqrt(sum2_without / n);
  std::printf(
      "error / (ARW/sqrt(T_rest)), RMS: %.2f with gravity from rest to rest, %.2f without; "
      "the estimator's own SD %.2f and %.2f\n",
      rms_with, rms_without, std::sqrt(var_with / n), std::sqrt(var_without / n));
  EXPECT_GT(tilt_updates, 16 * 5);                    // most movements give one
  EXPECT_NEAR(std::sqrt(var_without / n), 1.0, 0.1);  // rests alone: σ_b = ARW/√T
  EXPECT_LT(std::sqrt(var_with / n), 0.8);  // what the measurement adds, by the filter's account
  EXPECT_LT(rms_with, 0.85 * rms_without);  // and the errors agree
  EXPECT_LT(rms_with, 1.4 * std::sqrt(var_with / n));  // its account is about right
}

// The arm turns slowly about the vertical while the tracker starts (0.5 °/s during the first
// 2 s): gravity does not turn in the sensor frame and the rate is steady, so the start-up
// estimate is that turn, 0.5 °/s off. The later rests disagree with it and with nothing else:
// they replace it, and from then on the estimate is as good as their still time allows.
TEST(GyroBiasEstimator, RecoversFromAWrongStartUpEstimate) {
  for (const char* preset : {"bmx055", "thesis"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const SimulatedImuSettings sim =
          test::calibrated_sim(preset, seed, test::human_forearm_motion(120.0, seed), false);
      test::SimRecord r = test::record(sim, 120.0);
      test::add_vertical_turn(r, deg_to_rad(0.5), 0.0, 2.0);
      const BiasRun x = run_estimator({}, r);
      EXPECT_EQ(x.st.recovery.recoveries, 1) << preset << " seed " << seed;
      const double T = x.st.estimate.still_time_used_s;
      EXPECT_GT(T, 5.0) << preset << " seed " << seed;
      for (int i = 0; i < 3; ++i) {
        const double err = x.st.estimate.offset_rad_s[i] - r.truth.back().gyro_bias_rad_s[i];
        EXPECT_LT(std::fabs(err), 4.0 * arw(sim, i) / std::sqrt(T))
            << preset << " seed " << seed << " axis " << i;
      }
    }
  }
}

// Recovery must not undo the guard: after a good start, slow steady turns about the vertical at
// separate times (each one looks like a bias, and the second has the first one's rate) are not
// taken while the rests between them agree with the estimate.
TEST(GyroBiasEstimator, SlowTurnsAtSeparateRestsDoNotReplaceAGoodEstimate) {
  MotionScript m = static_motion(Quat::Identity(), 3.0);
  m.keyframes.push_back({5.0, 0, deg_to_rad(30.0), 0});  // a movement: a separate rest after it
  m.keyframes.push_back({15.0, 0, deg_to_rad(30.0), 0});
  m.keyframes.push_back({17.0, 0, 0, 0});
  m.keyframes.push_back({27.0, 0, 0, 0});
  m.keyframes.push_back({29.0, 0, deg_to_rad(-20.0), 0});
  m.keyframes.push_back({40.0, 0, deg_to_rad(-20.0), 0});
  for (const char* preset : {"bmx055", "thesis"}) {
    SimulatedImuSettings sim = test::calibrated_sim(preset, 5, m, false);
    test::SimRecord r = test::record(sim, 40.0);
    // 4 s of turn at each of three rests, the rest's other 6 s still.
    for (double from : {7.0, 19.0, 31.0})
      test::add_vertical_turn(r, deg_to_rad(0.5), from, from + 4.0);
    const BiasRun x = run_estimator({}, r);
    EXPECT_EQ(x.st.recovery.recoveries, 0) << preset;
    const Vec3 err = x.st.estimate.offset_rad_s - r.truth.back().gyro_bias_rad_s;
    EXPECT_LT(rad_to_deg(err.cwiseAbs().maxCoeff()), 0.02) << preset;
  }
}

TEST(GyroBiasEstimator, AppliesTheTemperatureModelAndLearnsTheOffset) {
  GyroBiasSettings s;
  const Vec3 slope(deg_to_rad(0.01), deg_to_rad(-0.02), deg_to_rad(0.005));  // rad/s per K
  s.temperature_bias = [&](double t) { return Vec3(slope * (t - 25.0)); };
  const Vec3 offset(deg_to_rad(0.2), deg_to_rad(0.1), deg_to_rad(-0.3));
  NoiseRng rng(3);
  GyroBiasState st;
  const double sigma = deg_to_rad(0.014) * 10.0;  // BMX055 per-sample σ at 100 Hz
  Vec3 truth = Vec3::Zero();
  double temp = 25.0;
  for (int k = 0; k < 6000; ++k) {
    temp = 25.0 + 10.0 * k / 6000.0;  // a 10 K warm-up over 60 s, still
    truth = offset + slope * (temp - 25.0);
    const Vec3 g = truth + sigma * Vec3(next_normal(rng), next_normal(rng), next_normal(rng));
    gyro_bias_step(s, st, g, Vec3(0, 0, kStandardGravity), temp, 0.01);
  }
  const Vec3 err = gyro_bias(s, st, temp) - truth;
  EXPECT_LT(rad_to_deg(err.cwiseAbs().maxCoeff()), 0.005);
  // Without the model the same data gives a bias that lags the warm-up.
  GyroBiasSettings plain;
  GyroBiasState st2;
  NoiseRng rng2(3);
  for (int k = 0; k < 6000; ++k) {
    const double t = 25.0 + 10.0 * k / 6000.0;
    const Vec3 g = offset + slope * (t - 25.0) +
                   sigma * Vec3(next_normal(rng2), next_normal(rng2), next_normal(rng2));
    gyro_bias_step(plain, st2, g, Vec3(0, 0, kStandardGravity), t, 0.01);
  }
  EXPECT_GT(rad_to_deg((gyro_bias(plain, st2, temp) - truth).cwiseAbs().maxCoeff()), 0.02);
}

TEST(GyroBiasEstimator, DisabledLeavesTheModelOnly) {
  GyroBiasSettings s;
  s.enabled = false;
  GyroBiasState st;
  for (int k = 0; k < 500; ++k)
    gyro_bias_step(s, st, Vec3(0.01, 0, 0), Vec3(0, 0, kStandardGravity), NAN, 0.01);
  EXPECT_EQ(gyro_bias(s, st, NAN), Vec3::Zero());
}

}  // namespace

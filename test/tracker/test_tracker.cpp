// The tracker's logic without a bus: integration into the control law, activation, the safety
// hold, and sequence accounting.
#include "acquisition/simulated_imu.hpp"
#include "tracker/tracker.hpp"
#include "support/imu_samples.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

using test::level_sample;

TEST(Tracker, ConstantRateAboutForearmZDrivesPhi1FromTheActivationSetpoint) {
  TrackerSettings settings;
  settings.filter = Filter::kExact;
  settings.q_sb = axis_angle(Vec3(1, -1, 2), 1.0);
  Tracker tracker(settings);
  const Vec3 omega_s = settings.q_sb * Vec3(0, 0, 0.2);  // 0.2 rad/s about the forearm's z
  double t = 0;
  int64_t k = 0;
  for (; k < 50; ++k) tracker.on_imu(level_sample(k, Vec3::Zero()), k, t += 0.01);
  tracker.activate("test");
  ASSERT_TRUE(tracker.control_active());
  TrackerOutput out;
  for (int i = 0; i < 100; ++i, ++k) out = tracker.on_imu(level_sample(k, omega_s), k, t += 0.01);
  EXPECT_NEAR(out.phi_rad.x(), 5.0 * std::sin(0.2), 1e-9);  // 1 s at 0.2 rad/s
  EXPECT_NEAR(out.phi_rad.y(), 0.0, 1e-9);
  EXPECT_NEAR(tracker.rate_hz(), 100.0, 1e-6);

  // Deactivation holds the set-point; reactivation continues from it (φ0 of eq. 5.21).
  tracker.deactivate("test");
  for (int i = 0; i < 50; ++i, ++k) out = tracker.on_imu(level_sample(k, omega_s), k, t += 0.01);
  EXPECT_NEAR(out.phi_rad.x(), 5.0 * std::sin(0.2), 1e-9);
  tracker.activate("test");
  for (int i = 0; i < 50; ++i, ++k) out = tracker.on_imu(level_sample(k, -omega_s), k, t += 0.01);
  EXPECT_NEAR(out.phi_rad.x(), 5.0 * std::sin(0.2) - 5.0 * std::sin(0.1), 1e-9);
}

TEST(Tracker, ActivationNeedsLiveSamples) {
  Tracker tracker({});
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kActivationRefusedInput);
}

TEST(Tracker, StaleSamplesFreezeTheSetpointAndDeactivate) {
  TrackerSettings settings;
  settings.stale_after_s = 0.05;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0, Vec3::Zero()), 0, 1.00);
  tracker.on_imu(level_sample(1, Vec3(0, 0, 1)), 1, 1.01);
  tracker.activate("test");
  tracker.on_imu(level_sample(2, Vec3(0, 0, 1)), 2, 1.02);
  const Vec2 held = tracker.setpoint();
  EXPECT_FALSE(tracker.check_stale(1.06));
  EXPECT_TRUE(tracker.check_stale(1.08));
  EXPECT_EQ(tracker.state(), TrackerState::kFrozen);
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kImuStale);
  // For people the sentence says how long the silence was and the limit it passed.
  EXPECT_NE(tracker.reason().find("no IMU sample for 60 ms (limit 50 ms)"), std::string::npos)
      << tracker.reason();
  // Samples resume: tracking again, but control stays off until asked for, set-point held.
  const TrackerOutput out = tracker.on_imu(level_sample(3, Vec3(0, 0, 1)), 3, 1.09);
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.phi_rad, held);
}

TEST(Tracker, NonFiniteSamplesAreRejectedAndNeverReachTheOrientation) {
  Tracker tracker({});
  tracker.on_imu(level_sample(0, Vec3::Zero()), 0, 0.0);
  tracker.activate("test");
  ImuSample bad = level_sample(1, Vec3(NAN, 0, 0));
  const TrackerOutput out = tracker.on_imu(bad, 1, 0.01);
  EXPECT_TRUE(out.frozen);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(tracker.rejected(), 1);
  EXPECT_TRUE(out.q_ns.coeffs().allFinite());
  tracker.on_imu(level_sample(2, Vec3(0.1, 0, 0)), 2, 0.02);
  EXPECT_TRUE(tracker.orientation().coeffs().allFinite());
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
}

TEST(Tracker, ImplausibleReadingsAreRejectedLikeNonFiniteOnes) {
  Tracker tracker({});
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("test");
  // 3000 °/s: beyond any wearable gyro's range, so a glitch, not a movement.
  const TrackerOutput out = tracker.on_imu(level_sample(1, Vec3(0, 0, deg_to_rad(3000))), 1, 0.01);
  EXPECT_TRUE(out.frozen);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(tracker.rejected(), 1);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kImuRejected) << tracker.reason();
  EXPECT_NEAR(Quat(tracker.orientation()).angularDistance(Quat::Identity()), 0.0, 1e-12)
      << "the glitch must not reach the orientation";
  ImuSample shock = level_sample(2);
  shock.accel_m_s2 = Vec3(0, 0, 30 * kStandardGravity);
  tracker.on_imu(shock, 2, 0.02);
  EXPECT_EQ(tracker.rejected(), 2);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kImuRejected) << tracker.reason();
  // A fast but possible rotation (1000 °/s) is tracked.
  tracker.on_imu(level_sample(3, Vec3(0, 0, deg_to_rad(1000))), 3, 0.03);
  EXPECT_EQ(tracker.rejected(), 2);
  EXPECT_EQ(tracker.state(), TrackerState::kTracking);
}

TEST(Tracker, SequenceGapsAreCounted) {
  Tracker tracker({});
  for (int64_t seq : {0, 1, 2, 5, 6, 10, 9})
    tracker.on_imu(level_sample(seq, Vec3::Zero()), seq, seq * 0.01);
  EXPECT_EQ(tracker.sequence().received, 7);
  EXPECT_EQ(tracker.sequence().gaps, 2);
  EXPECT_EQ(tracker.sequence().missing, 5);
  EXPECT_EQ(tracker.sequence().out_of_order, 1);
}

// The guided procedures share one path: starting one switches control off and cancels the one
// running (its recording released), a cancel names the procedure it was meant for, and while one
// runs activation is refused.
TEST(Tracker, OneProcedureRunsAtATime) {
  using Procedure = Tracker::Procedure;
  Tracker tracker({});
  for (int64_t k = 0; k < 10; ++k) tracker.on_imu(level_sample(k), k, k * 0.01);
  tracker.activate("test");
  tracker.start(Procedure::kCalibration);
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kCalibrationStarted);
  for (int64_t k = 10; k < 20; ++k) tracker.on_imu(level_sample(k), k, k * 0.01);
  EXPECT_FALSE(tracker.calibration_progress().samples.empty());

  tracker.start(Procedure::kAlignment);
  EXPECT_EQ(tracker.procedure(), Procedure::kAlignment);
  EXPECT_EQ(tracker.state(), TrackerState::kAligning);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kAlignmentStarted);
  EXPECT_TRUE(tracker.calibration_progress().samples.empty());
  tracker.cancel(Procedure::kCalibration, "test");  // not the one running: nothing
  EXPECT_EQ(tracker.procedure(), Procedure::kAlignment);

  tracker.start(Procedure::kEmgAdjustment);
  EXPECT_EQ(tracker.state(), TrackerState::kAdjustingEmg);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kActivationRefusedProcedure);
  EXPECT_EQ(tracker.reason(), "activation refused (test): the sEMG adjustment is running");
  tracker.cancel(Procedure::kEmgAdjustment, "test");
  EXPECT_EQ(tracker.procedure(), Procedure::kNone);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kEmgAdjustmentCancelled);
  EXPECT_EQ(tracker.take_finished(), Procedure::kNone);  // a cancelled procedure has no result
  tracker.activate("test");
  EXPECT_TRUE(tracker.control_active());
}

// The simulator and the tracker together: the scripted sweep about the forearm's z seen through
// a rotated mount gives φ1 = k sin ψ cos θ and φ2 = −k sin θ (closed form for the z-y-x script).
TEST(Tracker, FollowsTheSimulatedDemoMotion) {
  SimulatedImuSettings sim;
  sim.rate_hz = 500;
  sim.q_sb = axis_angle(Vec3(0.2, 1, -0.4), 2.0);
  sim.motion = demo_motion_script(6.0, 1.0);
  SimulatedImu imu(sim);
  for (Filter integrator : {Filter::kEuler, Filter::kExact}) {
    TrackerSettings settings;
    settings.filter = integrator;
    settings.q_sb = sim.q_sb;
    Tracker tracker(settings);
    SimulatedImu fresh(sim);
    double worst = 0;
    for (int64_t k = 0; k <= 3000; ++k) {
      const ImuSample s = fresh.sample(k);
      const TrackerOutput out = tracker.on_imu(s, k, k / 500.0);
      if (k == 250) tracker.activate("test");  // during the rest
      if (k <= 250) continue;
      const ForearmState truth = forearm_motion_at(sim.motion, s.device_time_us * 1e-6);
      const Vec2 expected(5 * std::sin(truth.yaw_rad) * std::cos(truth.pitch_rad),
                          -5 * std::sin(truth.pitch_rad));
      worst = std::max(worst, (out.phi_rad - expected).cwiseAbs().maxCoeff());
    }
    std::printf("%s: worst %.5f deg\n", filter_name(integrator).c_str(), rad_to_deg(worst));
    EXPECT_LT(rad_to_deg(worst), 0.005) << filter_name(integrator);
  }
  (void)imu;
}

}  // namespace

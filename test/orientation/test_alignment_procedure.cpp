// The guided alignment on simulated data: a sensor mounted with an unknown rotation, the forearm
// moved vertical (hand down) and held, then moved horizontal and held — the procedure captures
// both poses and recovers the mounting; holding one pose only never completes it; a pose the
// forearm was already in when the procedure started is not taken.
#include "acquisition/simulated_imu.hpp"
#include "orientation/alignment_procedure.hpp"

#include <gtest/gtest.h>

using namespace forearm;

namespace {

// Forearm hanging (x down): pitch +90° about y turns x to −z. Horizontal: identity (z up).
SimulatedImuSettings two_pose_session(const Quat& q_sb, bool second_pose) {
  SimulatedImuSettings s;
  s.rate_hz = 100;
  s.q_sb = q_sb;
  s.seed = 3;
  apply_imu_preset(s, "bmx055");
  s.tremor.rate_amplitude_rad_s = deg_to_rad(1.0);
  // From the horizontal (where the procedure starts) down, hold, then back to the horizontal.
  const double down = deg_to_rad(90.0);
  s.motion.keyframes = {{0.0, 0, 0, 0}, {0.5, 0, 0, 0}, {1.7, 0, down, 0}, {4.5, 0, down, 0}};
  if (second_pose)
    s.motion.keyframes.insert(s.motion.keyframes.end(), {{6.0, 0, 0, 0}, {9.5, 0, 0, 0}});
  return s;
}

TEST(AlignmentProcedure, RecoversTheMountingFromTheTwoHeldPoses) {
  const Quat q_sb = axis_angle(Vec3(1, 2, -1), 1.3);
  SimulatedImu imu(two_pose_session(q_sb, true));
  AlignmentProcedureSettings settings;
  AlignmentProcedureState st;
  EXPECT_NE(alignment_guidance(st).find("vertical"), std::string::npos);
  AlignmentEvent last = AlignmentEvent::kNone;
  int captured = 0;
  for (int64_t k = 0; k < 1100 && last != AlignmentEvent::kAccepted; ++k) {
    const ImuSample x = imu.sample(k);
    last = alignment_step(settings, st, x.gyro_rad_s, x.accel_m_s2, 0.01);
    captured += last == AlignmentEvent::kPoseCaptured;
    if (captured == 1 && st.poses_captured == 1)
      EXPECT_NE(alignment_guidance(st).find("horizontal"), std::string::npos);
  }
  ASSERT_EQ(last, AlignmentEvent::kAccepted) << st.result.reason;
  EXPECT_EQ(captured, 1);
  // Accelerometer errors (bias ~0.03 g, misalignment) limit the accuracy to about a degree.
  EXPECT_LT(rad_to_deg(angle_between(st.result.q_sb, q_sb)), 3.0);
  EXPECT_NEAR(st.result.axis_angle_deg, 90.0, 5.0);  // uncalibrated: misalignment and scale errors
}

TEST(AlignmentProcedure, OnePoseHeldNeverCompletes) {
  SimulatedImu imu(two_pose_session(Quat::Identity(), false));
  AlignmentProcedureState st;
  for (int64_t k = 0; k < 1100; ++k) {
    const ImuSample x = imu.sample(k);
    EXPECT_NE(alignment_step({}, st, x.gyro_rad_s, x.accel_m_s2, 0.01), AlignmentEvent::kAccepted);
  }
  EXPECT_EQ(st.poses_captured, 1);
}

// A participant who waits in the horizontal (longer than hold_s) before going vertical: the
// horizontal must not be captured as the vertical pose (that would accept a wrong alignment, as
// the two poses are still 90° apart); the vertical the forearm moved into is.
TEST(AlignmentProcedure, APoseHeldBeforeAnyMotionIsNotTaken) {
  const Quat q_sb = axis_angle(Vec3(1, 2, -1), 1.3);
  SimulatedImuSettings s = two_pose_session(q_sb, true);
  for (auto& k : s.motion.keyframes) k.t_s += 3.0;  // 3 s still in the horizontal first
  s.motion.keyframes.insert(s.motion.keyframes.begin(), MotionKeyframe{0.0, 0, 0, 0});
  SimulatedImu imu(s);
  AlignmentProcedureState st;
  AlignmentEvent last = AlignmentEvent::kNone;
  for (int64_t k = 0;
       k < 1400 && last != AlignmentEvent::kAccepted && last != AlignmentEvent::kRefused; ++k) {
    const ImuSample x = imu.sample(k);
    last = alignment_step({}, st, x.gyro_rad_s, x.accel_m_s2, 0.01);
    if (k == 290)
      EXPECT_EQ(st.poses_captured, 0) << "the horizontal held at the start was captured";
  }
  ASSERT_EQ(last, AlignmentEvent::kAccepted) << st.result.reason;
  EXPECT_LT(rad_to_deg(angle_between(st.result.q_sb, q_sb)), 3.0);
}

}  // namespace

#include "tracker/tracker.hpp"

namespace {

// The same session through the tracker: ALIGN_START, the two poses, then the control law uses
// the new A_SB (a rotation about the forearm's z moves φ1 only).
TEST(AlignmentProcedure, TheTrackerAppliesAnAcceptedAlignment) {
  const Quat q_sb = axis_angle(Vec3(0.3, -1, 0.2), 2.0);
  SimulatedImuSettings sim = two_pose_session(q_sb, true);
  sim.errors = {};  // an ideal sensor: the alignment is then exact
  sim.tremor = {};
  SimulatedImu imu(sim);
  TrackerSettings settings;
  settings.filter = Filter::kExact;
  Tracker tracker(settings);
  tracker.on_imu(imu.sample(0), 0, 0.0);
  tracker.start(Tracker::Procedure::kAlignment);
  EXPECT_EQ(tracker.state(), TrackerState::kAligning);
  tracker.activate("test");
  EXPECT_FALSE(tracker.control_active());  // not while aligning
  int64_t k = 1;
  for (; k < 1100 && tracker.procedure() == Tracker::Procedure::kAlignment; ++k)
    tracker.on_imu(imu.sample(k), k, k * 0.01);
  ASSERT_EQ(tracker.procedure(), Tracker::Procedure::kNone);
  ASSERT_EQ(tracker.take_finished(), Tracker::Procedure::kAlignment);
  ASSERT_TRUE(tracker.alignment_result().accepted) << tracker.alignment_result().reason;
  // The still windows take in the slow tail of each movement (below the stillness limit), which
  // costs a few hundredths of a degree even for an ideal sensor.
  EXPECT_LT(rad_to_deg(angle_between(tracker.settings().q_sb, q_sb)), 0.1);
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kAlignmentAccepted);
}

}  // namespace

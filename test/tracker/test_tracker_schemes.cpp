// The tracker's control schemes and prosthesis model: four-channel sEMG velocity control moving
// the joints, a co-contraction toggling the IMU control, and the joint dynamics between the
// control law and the prosthesis.
#include "orientation/four_channel_config.hpp"
#include "tracker/tracker.hpp"
#include "support/imu_samples.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace forearm;

namespace {

using test::level_sample;

// Four-channel settings the control cannot run with are refused when the tracker is made, with the
// field named, rather than driving v_max at any activation (U_high ≤ U_on) or never switching
// (t_s ≤ 0) once samples arrive.
TEST(TrackerSchemes, UnusableFourChannelSettingsAreRefusedAtTheStart) {
  TrackerSettings equal;
  equal.four_channel.u_high_v = equal.four_channel.u_on_v;
  TrackerSettings no_window;
  no_window.four_channel.t_s = 0.0;
  for (const auto& [settings, field] : {std::pair{equal, "u_high_v"}, {no_window, "t_s"}}) {
    try {
      Tracker tracker(settings);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(TrackerSchemes, FourChannelVelocityIntegratesIntoTheJoints) {
  TrackerSettings settings;
  settings.scheme = ControlScheme::kFourChannelEmg;
  settings.estimation.bias.enabled = false;
  settings.four_channel.u_on_v = 0.1;
  settings.four_channel.u_high_v = 0.5;
  settings.four_channel.v_max_rad_s = 1.0;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("test");
  // Channel 1 held at 0.3 V for 1 s after a slow ramp: φ1 grows at 0.5 rad/s.
  double t = 0;
  Tracker::EmgOutput out;
  for (int k = 0; k <= 100; ++k, t += 0.01)
    out = tracker.on_emg(t, std::min(0.3, 0.1 + 0.1 * t), 0.0, t);
  const double after_ramp = out.phi_rad.x();
  t -= 0.01;  // the time of the last sample
  for (int k = 0; k < 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, 0.3, 0.0, t);
  }
  EXPECT_NEAR(out.phi_rad.x() - after_ramp, 0.5 * 1.0, 1e-9);
  EXPECT_EQ(out.phi_rad.y(), 0.0);
  EXPECT_EQ(out.joint, 0);
  // Relax, then a fast contraction on channel 2: flexion, in channel 2's (negative) direction.
  for (int k = 0; k < 10; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, 0.0, 0.0, t);
  }
  const Vec2 held = out.phi_rad;
  for (int k = 0; k < 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, 0.0, k < 30 ? 0.1 + 0.02 * k : 0.3, t);
  }
  EXPECT_EQ(out.joint, 1);
  EXPECT_LT(out.phi_rad.y(), -0.2);
  // Until the rise reached U_high (k = 20) it was a rotation command by the proportional law:
  // Σ_{k=1}^{19} −(0.02 k / 0.4) · 0.01 s = −0.095 rad.
  EXPECT_NEAR(out.phi_rad.x() - held.x(), -0.095, 1e-9);
}

// An EMG channel that was not measured (NaN on EMG, FLAG_CHANNEL_MISSING) moves no joint; the
// other one still does, by its own proportional law.
TEST(TrackerSchemes, AMissingEmgChannelMovesNothingAndTheOtherStillDrives) {
  TrackerSettings settings;
  settings.scheme = ControlScheme::kFourChannelEmg;
  settings.estimation.bias.enabled = false;
  settings.four_channel.u_on_v = 0.1;
  settings.four_channel.u_high_v = 0.5;
  settings.four_channel.v_max_rad_s = 1.0;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("test");
  double t = 0;
  Tracker::EmgOutput out;
  for (int k = 0; k < 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, NAN, NAN, t);
  }
  EXPECT_EQ(out.phi_rad.x(), 0.0);
  EXPECT_EQ(out.phi_rad.y(), 0.0);
  // Channel 2 at 0.3 V after a slow ramp, channel 1 missing: φ1 falls at 0.5 rad/s.
  for (int k = 0; k <= 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, NAN, std::min(0.3, 0.1 + 0.001 * k), t);
  }
  const double after_ramp = out.phi_rad.x();
  for (int k = 0; k < 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, NAN, 0.3, t);
  }
  EXPECT_NEAR(out.phi_rad.x() - after_ramp, -0.5, 1e-9);
  EXPECT_EQ(out.joint, 0);
  EXPECT_TRUE(std::isfinite(out.phi_rad.x()));
}

TEST(TrackerSchemes, SingleDofDisablesTheModeSwitch) {
  TrackerSettings settings;
  settings.scheme = ControlScheme::kFourChannelEmg;
  settings.control.rotation_only = true;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0), 0, 0.0);
  tracker.activate("test");
  Tracker::EmgOutput out;
  double t = 0;
  for (int k = 0; k < 100; ++k) {
    t += 0.01;
    out = tracker.on_emg(t, k < 30 ? 0.1 + 0.03 * k : 0.3, 0.0, t);
  }
  EXPECT_EQ(out.joint, 0);
  EXPECT_GT(out.phi_rad.x(), 0.1);
  EXPECT_EQ(out.phi_rad.y(), 0.0);
}

TEST(TrackerSchemes, InactiveFourChannelControlHoldsTheSetpoint) {
  TrackerSettings settings;
  settings.scheme = ControlScheme::kFourChannelEmg;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0), 0, 0.0);
  Tracker::EmgOutput out;
  for (int k = 0; k < 100; ++k) out = tracker.on_emg(k * 0.01, 0.4, 0.0, k * 0.01);
  EXPECT_EQ(out.phi_rad, Vec2::Zero());
  EXPECT_EQ(out.velocity_rad_s, 0.0);
}

TEST(TrackerSchemes, ACoContractionTogglesTheImuControl) {
  TrackerSettings settings;
  settings.emg_cocontraction_activation = true;
  Tracker tracker(settings);
  tracker.on_imu(level_sample(0), 0, 0.0);
  int changes = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 0.01;
    const bool on = (t > 0.5 && t < 1.0) || (t > 2.5 && t < 3.0);
    changes += tracker.on_emg(t, on ? 0.8 : 0.0, on ? 0.8 : 0.0, t).activation_changed;
    if (k == 150) {
      EXPECT_TRUE(tracker.control_active());
    }
  }
  EXPECT_EQ(changes, 2);
  EXPECT_FALSE(tracker.control_active());
  EXPECT_EQ(tracker.reason_code(), TrackerReason::kDeactivated);
}

TEST(TrackerSchemes, AFirstOrderProsthesisLagsTheControlLaw) {
  TrackerSettings settings;
  settings.estimation.bias.enabled = false;
  settings.filter = Filter::kExact;
  settings.prosthesis.model = JointDynamicsSettings::Model::kFirstOrder;
  settings.prosthesis.time_constant_s = 0.2;
  Tracker tracker(settings);
  int64_t k = 0;
  tracker.on_imu(level_sample(k++), 0, 0.0);
  tracker.activate("test");
  // 0.1 s at 1 rad/s about the forearm's z, then still: the law asks for 5 sin(0.1) at once.
  TrackerOutput out;
  for (int i = 0; i < 10; ++i, ++k)
    out = tracker.on_imu(level_sample(k, Vec3(0, 0, 1.0), 100), k, k * 0.01);
  const double law = 5 * std::sin(0.1);
  EXPECT_LT(out.phi_rad.x(), 0.6 * law);
  for (int i = 0; i < 200; ++i, ++k) out = tracker.on_imu(level_sample(k), k, k * 0.01);
  EXPECT_NEAR(out.phi_rad.x(), law, 1e-3);
}

TEST(TrackerSchemes, EmgConfigFilesAreReadAndBadFieldsNamed) {
  test::TempDir dir("emg-config");
  const std::string good = dir.path() + "/p07.json", bad = dir.path() + "/bad.json";
  std::ofstream(good)
      << R"({"u_on_v": 0.15, "u_high_v": 0.7, "t_s": 0.6, "v_max_deg_s": 120, "second_mode": false})";
  std::ofstream(bad) << R"({"u_on_v": "low"})";
  const FourChannelSettings s = load_four_channel_config(good);
  EXPECT_DOUBLE_EQ(s.u_on_v, 0.15);
  EXPECT_DOUBLE_EQ(s.t_s, 0.6);
  EXPECT_NEAR(s.v_max_rad_s, deg_to_rad(120), 1e-15);
  EXPECT_FALSE(s.second_mode_enabled);
  try {
    load_four_channel_config(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: u_on_v: expected a number"), std::string::npos)
        << e.what();
  }
  std::ofstream(bad) << R"({"u_on_v": 0.5, "u_high_v": 0.2})";
  EXPECT_THROW(load_four_channel_config(bad), std::runtime_error);
}

}  // namespace

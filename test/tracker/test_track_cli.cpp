// forearm-track's options to the tracker node's settings and the offline replay, parsed as the
// app parses them: units converted (degrees and milliseconds to SI), models chosen, the
// calibration file read, and the refused combinations named.

#include "tracker/track_cli.hpp"
#include "common/quaternion.hpp"

#include "calibration/calibration_file.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

using namespace forearm;
using forearm::test::TempDir;

namespace {

TrackCliOptions parse(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-track"};
  TrackCliOptions o;
  add_track_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return o;
}

std::string error_of(const TrackCliOptions& o) {
  try {
    offline_replay_settings(o, tracker_node_settings(o));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TrackCli, DefaultsAreTheThesisTracker) {
  const TrackerNodeSettings s = tracker_node_settings(parse({}));
  EXPECT_EQ(s.tracker.filter, Filter::kEuler);
  EXPECT_TRUE(s.tracker.estimation.bias.enabled);
  EXPECT_EQ(s.tracker.scheme, ControlScheme::kImuOrientation);
  EXPECT_EQ(s.tracker.prosthesis.model, JointDynamicsSettings::Model::kInstantaneous);
  EXPECT_NEAR(s.tracker.control.limits.max_rad.x(), kPi / 2, 1e-12);
  EXPECT_NEAR(s.tracker.control.limits.min_rad.y(), -kPi / 2, 1e-12);
  EXPECT_NEAR(s.tracker.stale_after_s, 0.05, 1e-12);
  EXPECT_NEAR(s.tracker.emg_stale_after_s, 0.1, 1e-12);
  EXPECT_NE(s.startup_note.find("no calibration"), std::string::npos);
  EXPECT_FALSE(offline_replay_settings(parse({}), s).has_value());
}

TEST(TrackCli, OptionsReachTheTrackerInSiUnits) {
  const TrackerNodeSettings s = tracker_node_settings(parse({"--filter",
                                                             "ekf",
                                                             "--no-bias-estimation",
                                                             "--q-sb",
                                                             "0,0,0,1",
                                                             "--joint-limit-deg",
                                                             "45",
                                                             "--stale-ms",
                                                             "20",
                                                             "--emg-stale-ms",
                                                             "250",
                                                             "--gain",
                                                             "7",
                                                             "--rotation-only",
                                                             "--scheme",
                                                             "emg4",
                                                             "--prosthesis",
                                                             "second-order",
                                                             "--prosthesis-hz",
                                                             "2",
                                                             "--prosthesis-max-speed-deg-s",
                                                             "180",
                                                             "--calibration-poses",
                                                             "20",
                                                             "--g",
                                                             "9.81",
                                                             "--duration",
                                                             "3"}));
  EXPECT_EQ(s.tracker.filter, Filter::kEkf);
  EXPECT_FALSE(s.tracker.estimation.bias.enabled);
  EXPECT_DOUBLE_EQ(s.tracker.q_sb.z(), 1.0);
  EXPECT_NEAR(s.tracker.control.limits.max_rad.y(), kPi / 4, 1e-12);
  EXPECT_NEAR(s.tracker.stale_after_s, 0.02, 1e-12);
  EXPECT_NEAR(s.tracker.emg_stale_after_s, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(s.tracker.control.gain, 7.0);
  EXPECT_TRUE(s.tracker.control.rotation_only);
  EXPECT_EQ(s.tracker.scheme, ControlScheme::kFourChannelEmg);
  EXPECT_EQ(s.tracker.prosthesis.model, JointDynamicsSettings::Model::kSecondOrder);
  EXPECT_DOUBLE_EQ(s.tracker.prosthesis.natural_frequency_hz, 2.0);
  EXPECT_NEAR(s.tracker.prosthesis.max_speed_rad_s, kPi, 1e-12);
  const auto& capture = s.tracker.calibration_capture;
  EXPECT_EQ(capture.target_poses, 20);
  EXPECT_GE(capture.max_poses, 20 + 2 * capture.extra_poses_on_failure);
  EXPECT_DOUBLE_EQ(s.tracker.estimation.bias.g, 9.81);  // the live calibration's g
  EXPECT_DOUBLE_EQ(s.duration_s, 3.0);
}

TEST(TrackCli, BiasEstimatorAndHoldAtRestOptionsReachTheEstimator) {
  const OrientationEstimatorSettings defaults;
  const TrackerNodeSettings d = tracker_node_settings(parse({}));
  EXPECT_EQ(d.tracker.estimation.hold_at_rest, defaults.hold_at_rest);
  EXPECT_EQ(d.tracker.estimation.bias.rest_to_rest_tilt, defaults.bias.rest_to_rest_tilt);
  const TrackerNodeSettings s =
      tracker_node_settings(parse({"--no-hold-at-rest", "--hold-sigma", "6",
                                   "--no-rest-to-rest-tilt", "--bias-recover-rests", "5"}));
  EXPECT_FALSE(s.tracker.estimation.hold_at_rest);
  EXPECT_DOUBLE_EQ(s.tracker.estimation.hold_sigma, 6.0);
  EXPECT_FALSE(s.tracker.estimation.bias.rest_to_rest_tilt);
  EXPECT_EQ(s.tracker.estimation.bias.recover_rests, 5);
  EXPECT_THROW(parse({"--bias-recover-rests", "0"}), CLI::ValidationError);
}

TEST(TrackCli, CalibrationFileIsReadAndNamed) {
  TempDir dir("track_cli");
  const std::string path = dir.path() + "/calibration.json";
  ImuCalibration c;
  c.device_serial = "FA055-0042";
  c.poses = 17;
  save_calibration_file(path, c);
  const TrackerNodeSettings s = tracker_node_settings(parse({"--calibration", path}));
  ASSERT_TRUE(s.tracker.calibration.has_value());
  EXPECT_EQ(s.tracker.calibration->device_serial, "FA055-0042");
  EXPECT_EQ(s.tracker.calibration_id, calibration_id(c));
  EXPECT_EQ(s.calibration_file, path);
  EXPECT_NE(s.startup_note.find("device FA055-0042"), std::string::npos) << s.startup_note;
  EXPECT_NE(s.startup_note.find("17 poses"), std::string::npos) << s.startup_note;
}

TEST(TrackCli, ReplayTakesTheTrackerAndItsOptions) {
  TempDir dir("track_cli");
  const std::string in = dir.path() + "/in.csv";
  std::ofstream(in) << "t,ax,ay,az,gx,gy,gz\n";
  const TrackCliOptions o =
      parse({"--replay", in, "--out", "o.csv", "--position", "--no-zupt", "--activate-after", "-1",
             "--gain", "3", "--channel-prefix", "T_"});
  const TrackerNodeSettings s = tracker_node_settings(o);
  const auto r = offline_replay_settings(o, s);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->input, in);
  EXPECT_EQ(r->output, "o.csv");
  EXPECT_TRUE(r->position);
  EXPECT_FALSE(r->position_tracking.zero_velocity_updates);
  EXPECT_DOUBLE_EQ(r->activate_after_s, -1.0);
  EXPECT_DOUBLE_EQ(r->tracker.control.gain, 3.0);
  EXPECT_EQ(r->channel, "T_IMU");
}

TEST(TrackCli, RefusedCombinationsAreNamed) {
  TempDir dir("track_cli");
  const std::string in = dir.path() + "/in.csv";
  std::ofstream(in) << "t,ax,ay,az,gx,gy,gz\n";
  EXPECT_EQ(error_of(parse({"--replay", in})), "--replay needs --out FILE.csv");
  EXPECT_EQ(error_of(parse({"--out", "o.csv"})), "--out is for --replay");
  EXPECT_NE(error_of(parse({"--q-sb", "1,0"})).find("--q-sb"), std::string::npos);
  EXPECT_NE(error_of(parse({"--calibration", dir.path() + "/missing.json"})).find("missing.json"),
            std::string::npos);
}

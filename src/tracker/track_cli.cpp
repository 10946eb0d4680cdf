#include "tracker/track_cli.hpp"

#include "bus/cli.hpp"
#include "bus/parse.hpp"
#include "bus/shutdown.hpp"
#include "calibration/calibration_file.hpp"
#include "orientation/four_channel_config.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace forearm {

void add_track_options(CLI::App& app, TrackCliOptions& o) {
  bus::add_node_options(app, o.node.bus);
  app.add_option("--filter,--integrator", o.filter,
                 "euler (thesis eq. 5.13-5.14) | exact (eq. 3.9-3.12) | madgwick | mahony | ekf "
                 "(accelerometer-aided, thesis §3.4)")
      ->capture_default_str()
      ->check(CLI::IsMember({"euler", "exact", "madgwick", "mahony", "ekf"}));
  app.add_flag("--no-bias-estimation", o.no_bias_estimation,
               "do not estimate the gyro bias from still periods (the thesis' plain integration)");
  OrientationEstimatorSettings& est = o.node.tracker.estimation;
  app.add_flag("!--no-hold-at-rest", est.hold_at_rest,
               "integrate every sample, also those the bias estimator calls still (by default a "
               "still sample within --hold-sigma of the noise floor moves nothing)");
  app.add_option("--hold-sigma", est.hold_sigma,
                 "hold at rest: a still sample's rate, bias removed, within this many sigma of the "
                 "gyro noise floor moves nothing")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("!--no-rest-to-rest-tilt", est.bias.rest_to_rest_tilt,
               "do not measure the gyro bias from the change of gravity between two rests");
  app.add_option("--bias-recover-rests", est.bias.recover_rests,
                 "rests that must agree against the bias estimate before they replace it (a wrong "
                 "start-up estimate)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--replay", o.replay_input,
                 "offline: run the tracker as fast as possible on an lcm-logger log, a CSV "
                 "(t,ax,ay,az,gx,gy,gz) or an XDF file's IMU stream instead of the bus")
      ->check(CLI::ExistingFile);
  bus::add_xdf_options(app, o.xdf_stream, &o.device_profile, "XDF input (--replay)");
  app.add_option("--out", o.replay_output,
                 "with --replay: CSV of t,qw,qx,qy,qz, bias estimates, stillness and set-points");
  app.add_flag("--position", o.position,
               "with --replay: also px_m,py_m,pz_m,zupt, the position by double integration with "
               "zero-velocity updates at rest (thesis §3.5; analysis only, not for control)");
  app.add_flag("--no-zupt", o.no_zupt,
               "with --position: no zero-velocity updates (the plain double integration)");
  app.add_option(
         "--activate-after", o.activate_after_s,
         "with --replay: activate control this many seconds after the first sample (<0: never)")
      ->capture_default_str();
  app.add_option("--gain", o.node.tracker.control.gain, "control gain k of eq. 5.21")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 50.0));
  app.add_option("--q-sb", o.q_sb, "sensor-to-forearm alignment: quaternion w,x,y,z mapping B to S")
      ->capture_default_str();
  app.add_option("--joint-limit-deg", o.limit_deg, "symmetric limit of both wrist joints, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 180.0));
  app.add_option("--stale-ms", o.stale_ms,
                 "freeze the set-point when no IMU sample came for this long (IMU control)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--emg-stale-ms", o.emg_stale_ms,
                 "hold the set-point and switch the four-channel control off when no sEMG sample "
                 "came for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_flag("--rotation-only", o.node.tracker.control.rotation_only,
               "single-DoF: hold flexion at zero");
  app.add_option("--scheme", o.scheme,
                 "control law: imu (orientation, eq. 5.21) | emg4 (four-channel sEMG, §3.2)")
      ->capture_default_str()
      ->check(CLI::IsMember({"imu", "emg4"}));
  app.add_option("--emg-config", o.emg_config,
                 "four-channel parameters of the participant (JSON: u_on_v, u_high_v, t_s, "
                 "v_max_deg_s, second_mode)");
  app.add_option("--emg-config-out", o.node.emg_config_out,
                 "where an accepted sEMG adjustment (CONTROL_CMD EMG_ADJUST_START ... ACCEPT) is "
                 "saved, in the --emg-config format (default: emg-config.json)");
  app.add_option("--emg-adjust-repeats", o.node.tracker.emg_adjustment.repeats,
                 "sEMG adjustment: maximal and moderate contractions asked for per electrode")
      ->capture_default_str()
      ->check(CLI::Range(1, 10));
  app.add_flag(
      "--emg-activation", o.node.tracker.emg_cocontraction_activation,
      "an sEMG co-contraction (both channels above threshold together) toggles the IMU control");
  app.add_option("--prosthesis", o.prosthesis,
                 "joint model: instantaneous (thesis) | first-order | second-order")
      ->capture_default_str()
      ->check(CLI::IsMember({"instantaneous", "first-order", "second-order"}));
  app.add_option("--prosthesis-tau", o.prosthesis_tau_s, "first-order lag time constant, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--prosthesis-hz", o.prosthesis_hz, "second-order natural frequency, Hz")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--prosthesis-max-speed-deg-s", o.prosthesis_max_speed_deg_s,
                 "joint speed limit (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
      "--calibration", o.calibration_in,
      "calibration file (forearm-calibrate --out, or saved by a live capture) applied to every "
      "sample; a device serial other than the samples' is warned about");
  app.add_option("--calibration-out", o.node.calibration_out,
                 "where a live calibration (CALIBRATE_START) is saved (default: "
                 "calibration-<device serial>.json)");
  app.add_option("--calibration-poses", o.node.tracker.calibration_capture.target_poses,
                 "live calibration: distinct static poses to capture before solving")
      ->capture_default_str()
      ->check(CLI::Range(9, 100));
  app.add_option("--calibration-separation-deg",
                 o.node.tracker.calibration_capture.min_separation_deg,
                 "live calibration: a pose closer than this to a captured one does not count")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--g", o.node.tracker.calibration_capture.solve.g,
                 "local gravity for a live calibration, m/s^2")
      ->capture_default_str()
      ->check(CLI::Range(9.7, 9.9));
  app.add_option("--duration", o.node.duration_s, "stop after this many seconds (0: until stopped)")
      ->check(CLI::NonNegativeNumber);
}

TrackerNodeSettings tracker_node_settings(const TrackCliOptions& o) {
  TrackerNodeSettings s = o.node;
  s.tracker.filter = parse_filter(o.filter);
  s.tracker.estimation.bias.enabled = !o.no_bias_estimation;
  s.tracker.q_sb = bus::parse_quaternion(o.q_sb, "--q-sb");
  s.tracker.scheme =
      o.scheme == "emg4" ? ControlScheme::kFourChannelEmg : ControlScheme::kImuOrientation;
  if (!o.emg_config.empty()) s.tracker.four_channel = load_four_channel_config(o.emg_config);
  using Model = JointDynamicsSettings::Model;
  s.tracker.prosthesis.model = o.prosthesis == "first-order"    ? Model::kFirstOrder
                               : o.prosthesis == "second-order" ? Model::kSecondOrder
                                                                : Model::kInstantaneous;
  s.tracker.prosthesis.time_constant_s = o.prosthesis_tau_s;
  s.tracker.prosthesis.natural_frequency_hz = o.prosthesis_hz;
  if (o.prosthesis_max_speed_deg_s > 0)
    s.tracker.prosthesis.max_speed_rad_s = deg_to_rad(o.prosthesis_max_speed_deg_s);
  s.tracker.stale_after_s = o.stale_ms * 1e-3;
  s.tracker.emg_stale_after_s = o.emg_stale_ms * 1e-3;
  auto& capture = s.tracker.calibration_capture;
  capture.max_poses =
      std::max(capture.max_poses, capture.target_poses + 2 * capture.extra_poses_on_failure);
  s.tracker.estimation.bias.g = capture.solve.g;
  if (!o.calibration_in.empty()) {
    const ImuCalibration c = load_calibration_file(o.calibration_in);  // names file and field
    s.tracker.calibration = c;
    s.tracker.calibration_id = calibration_id(c);
    s.calibration_file = o.calibration_in;
    char note[512];
    std::snprintf(note, sizeof note,
                  "calibration %s from %s (device %s, created %s, %d poses, g %.5f m/s^2, "
                  "temperature model %s)",
                  s.tracker.calibration_id.c_str(), o.calibration_in.c_str(),
                  c.device_serial.c_str(), c.created_utc.empty() ? "?" : c.created_utc.c_str(),
                  c.poses, c.g_m_s2, c.temperature.present ? "yes" : "no");
    s.startup_note = note;
  } else {
    s.startup_note = "no calibration (raw samples); --calibration FILE to use one";
  }
  s.tracker.control.limits.min_rad = Vec2::Constant(-deg_to_rad(o.limit_deg));
  s.tracker.control.limits.max_rad = Vec2::Constant(deg_to_rad(o.limit_deg));
  return s;
}

std::optional<OfflineReplaySettings> offline_replay_settings(const TrackCliOptions& o,
                                                             const TrackerNodeSettings& node) {
  if (o.replay_input.empty()) {
    if (!o.replay_output.empty()) throw std::runtime_error("--out is for --replay");
    return std::nullopt;
  }
  if (o.replay_output.empty()) throw std::runtime_error("--replay needs --out FILE.csv");
  OfflineReplaySettings r;
  r.input = o.replay_input;
  r.output = o.replay_output;
  r.tracker = node.tracker;
  r.channel = node.bus.channels().imu();
  r.xdf_stream = o.xdf_stream;
  r.device_profile = o.device_profile;
  r.activate_after_s = o.activate_after_s;
  r.position = o.position;
  r.position_tracking.zero_velocity_updates = !o.no_zupt;
  return r;
}

int run_track(const TrackCliOptions& o) {
  const TrackerNodeSettings s = tracker_node_settings(o);
  if (const auto replay = offline_replay_settings(o, s)) {
    std::fprintf(stderr, "forearm-track: %s\n", s.startup_note.c_str());
    const OfflineReplayReport rep = run_offline_replay(*replay);
    std::printf(
        "forearm-track: replayed %lld samples (%.1f s of data, %lld restarts) in %.2f s with "
        "%s\n",
        (long long)rep.samples, rep.duration_s, (long long)rep.restarts, rep.wall_s,
        o.filter.c_str());
    return 0;
  }
  bus::install_shutdown_handler();
  const TrackerNodeReport r = run_tracker_node(s);
  std::printf("forearm-track: received %lld IMU samples, %lld gaps (%lld missing), %lld rejected\n",
              (long long)r.received, (long long)r.gaps, (long long)r.missing,
              (long long)r.rejected);
  return 0;
}

}  // namespace forearm

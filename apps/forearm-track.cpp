// forearm-track: orientation tracking and the orientation-based control law (thesis §5.3).

#include "bus/cli.hpp"
#include "calibration/calibration_file.hpp"
#include "bus/parse.hpp"
#include "bus/shutdown.hpp"
#include "tracker/offline_replay.hpp"
#include "tracker/control_config.hpp"
#include "tracker/tracker_node.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-track: IMU orientation tracking and wrist set-points (thesis eq. 5.13-5.21)",
      "forearm-track"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --duration 10 &\n"
      "  forearm-track --integrator exact --gain 5\n"
      "  forearm-track --filter ekf --replay session.lcmlog --out orientation.csv\n"
      "  forearm-track --replay lab.xdf --xdf-stream name=ArmIMU --out orientation.csv\n"
      "  forearm-track --calibration calibration-FA055-0042.json\n"
      "  forearm-track --calibration-out today.json --calibration-poses 15   # then "
      "CALIBRATE_START\n"
      "Activate control with a CONTROL_CMD (forearm-viz: click in the window). A CONTROL_CMD\n"
      "CALIBRATE_START (forearm-viz: 'Calibrate' in the operator panel) starts the guided "
      "capture.\n");
  TrackerNodeSettings s;
  std::string integrator = "euler";
  std::string q_sb = "1,0,0,0";
  double limit_deg = 90.0;
  double stale_ms = 50.0;
  bus::add_node_options(app, s.bus);
  std::string replay_input, replay_output;
  double activate_after_s = 2.0;
  bool no_bias_estimation = false;
  app.add_option("--integrator,--filter", integrator,
                 "euler (thesis eq. 5.13-5.14) | exact (eq. 3.9-3.12) | madgwick | mahony | ekf "
                 "(accelerometer-aided, thesis §3.4)")
      ->capture_default_str()
      ->check(CLI::IsMember({"euler", "exact", "madgwick", "mahony", "ekf"}));
  app.add_flag("--no-bias-estimation", no_bias_estimation,
               "do not estimate the gyro bias from still periods (the thesis' plain integration)");
  app.add_option("--replay", replay_input,
                 "offline: run the tracker as fast as possible on an lcm-logger log, a CSV "
                 "(t,ax,ay,az,gx,gy,gz) or an XDF file's IMU stream instead of the bus")
      ->check(CLI::ExistingFile);
  std::string xdf_stream, device_profile;
  bus::add_xdf_options(app, xdf_stream, &device_profile, "XDF input (--replay)");
  app.add_option("--out", replay_output,
                 "with --replay: CSV of t,qw,qx,qy,qz, bias estimates, stillness and set-points");
  bool position = false, no_zupt = false;
  app.add_flag("--position", position,
               "with --replay: also px_m,py_m,pz_m,zupt, the position by double integration with "
               "zero-velocity updates at rest (thesis §3.5; analysis only, not for control)");
  app.add_flag("--no-zupt", no_zupt,
               "with --position: no zero-velocity updates (the plain double integration)");
  app.add_option(
         "--activate-after", activate_after_s,
         "with --replay: activate control this many seconds after the first sample (<0: never)")
      ->capture_default_str();
  app.add_option("--gain", s.tracker.control.gain, "control gain k of eq. 5.21")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 50.0));
  app.add_option("--q-sb", q_sb, "sensor-to-forearm alignment: quaternion w,x,y,z mapping B to S")
      ->capture_default_str();
  app.add_option("--joint-limit-deg", limit_deg, "symmetric limit of both wrist joints, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 180.0));
  app.add_option("--stale-ms", stale_ms,
                 "freeze the set-point when no IMU sample came for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_flag("--rotation-only", s.tracker.control.rotation_only,
               "single-DoF: hold flexion at zero");
  std::string scheme = "imu", emg_config, prosthesis = "instantaneous";
  double prosthesis_tau_s = 0.1, prosthesis_hz = 3.0, prosthesis_max_speed_deg_s = 0.0;
  app.add_option("--scheme", scheme,
                 "control law: imu (orientation, eq. 5.21) | emg4 (four-channel sEMG, §3.2)")
      ->capture_default_str()
      ->check(CLI::IsMember({"imu", "emg4"}));
  app.add_option("--emg-config", emg_config,
                 "four-channel parameters of the participant (JSON: u_on_v, u_high_v, t_s, "
                 "v_max_deg_s, second_mode)");
  app.add_flag(
      "--emg-activation", s.tracker.emg_cocontraction_activation,
      "an sEMG co-contraction (both channels above threshold together) toggles the IMU control");
  app.add_option("--prosthesis", prosthesis,
                 "joint model: instantaneous (thesis) | first-order | second-order")
      ->capture_default_str()
      ->check(CLI::IsMember({"instantaneous", "first-order", "second-order"}));
  app.add_option("--prosthesis-tau", prosthesis_tau_s, "first-order lag time constant, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--prosthesis-hz", prosthesis_hz, "second-order natural frequency, Hz")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--prosthesis-max-speed-deg-s", prosthesis_max_speed_deg_s,
                 "joint speed limit (0: none)")
      ->check(CLI::NonNegativeNumber);
  std::string calibration_in;
  app.add_option(
      "--calibration", calibration_in,
      "calibration file (forearm-calibrate --out, or saved by a live capture) applied to every "
      "sample; a device serial other than the samples' is warned about");
  app.add_option("--calibration-out", s.calibration_out,
                 "where a live calibration (CALIBRATE_START) is saved (default: "
                 "calibration-<device serial>.json)");
  app.add_option("--calibration-poses", s.tracker.calibration_capture.target_poses,
                 "live calibration: distinct static poses to capture before solving")
      ->capture_default_str()
      ->check(CLI::Range(9, 100));
  app.add_option("--calibration-separation-deg", s.tracker.calibration_capture.min_separation_deg,
                 "live calibration: a pose closer than this to a captured one does not count")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  app.add_option("--g", s.tracker.calibration_capture.solve.g,
                 "local gravity for a live calibration, m/s^2")
      ->capture_default_str()
      ->check(CLI::Range(9.7, 9.9));
  app.add_option("--duration", s.duration_s, "stop after this many seconds (0: until stopped)")
      ->check(CLI::NonNegativeNumber);

  return bus::run_main(app, argc, argv, [&] {
    s.tracker.integrator = parse_integrator(integrator);
    s.tracker.estimation.bias.enabled = !no_bias_estimation;
    s.tracker.q_sb = bus::parse_quaternion(q_sb, "--q-sb");
    s.tracker.scheme =
        scheme == "emg4" ? ControlScheme::kFourChannelEmg : ControlScheme::kImuOrientation;
    if (!emg_config.empty()) s.tracker.four_channel = load_four_channel_config(emg_config);
    using Model = JointDynamicsSettings::Model;
    s.tracker.prosthesis.model = prosthesis == "first-order"    ? Model::kFirstOrder
                                 : prosthesis == "second-order" ? Model::kSecondOrder
                                                                : Model::kInstantaneous;
    s.tracker.prosthesis.time_constant_s = prosthesis_tau_s;
    s.tracker.prosthesis.natural_frequency_hz = prosthesis_hz;
    if (prosthesis_max_speed_deg_s > 0)
      s.tracker.prosthesis.max_speed_rad_s = deg_to_rad(prosthesis_max_speed_deg_s);
    s.tracker.stale_after_s = stale_ms * 1e-3;
    auto& capture = s.tracker.calibration_capture;
    capture.max_poses =
        std::max(capture.max_poses, capture.target_poses + 2 * capture.extra_poses_on_failure);
    s.tracker.estimation.bias.g = capture.solve.g;
    if (!calibration_in.empty()) {
      const ImuCalibration c =
          load_calibration_file(calibration_in);  // throws naming file and field
      s.tracker.calibration = c;
      s.tracker.calibration_id = calibration_id(c);
      s.calibration_file = calibration_in;
      char note[512];
      std::snprintf(note, sizeof note,
                    "calibration %s from %s (device %s, created %s, %d poses, g %.5f m/s^2, "
                    "temperature model %s)",
                    s.tracker.calibration_id.c_str(), calibration_in.c_str(),
                    c.device_serial.c_str(), c.created_utc.empty() ? "?" : c.created_utc.c_str(),
                    c.poses, c.g_m_s2, c.temperature.present ? "yes" : "no");
      s.startup_note = note;
    } else {
      s.startup_note = "no calibration (raw samples); --calibration FILE to use one";
    }
    s.tracker.control.limits.min_rad = Vec2::Constant(-deg_to_rad(limit_deg));
    s.tracker.control.limits.max_rad = Vec2::Constant(deg_to_rad(limit_deg));
    if (!replay_input.empty()) {
      if (replay_output.empty()) throw std::runtime_error("--replay needs --out FILE.csv");
      OfflineReplaySettings r;
      r.input = replay_input;
      r.output = replay_output;
      r.tracker = s.tracker;
      r.channel = s.bus.channels().imu();
      r.xdf_stream = xdf_stream;
      r.device_profile = device_profile;
      r.activate_after_s = activate_after_s;
      r.position = position;
      r.position_tracking.zero_velocity_updates = !no_zupt;
      std::fprintf(stderr, "forearm-track: %s\n", s.startup_note.c_str());
      const OfflineReplayReport rep = run_offline_replay(r);
      std::printf(
          "forearm-track: replayed %lld samples (%.1f s of data, %lld restarts) in %.2f s with "
          "%s\n",
          (long long)rep.samples, rep.duration_s, (long long)rep.restarts, rep.wall_s,
          integrator.c_str());
      return 0;
    }
    if (!replay_output.empty()) throw std::runtime_error("--out is for --replay");
    bus::install_shutdown_handler();
    const TrackerNodeReport r = run_tracker_node(s);
    std::printf(
        "forearm-track: received %lld IMU samples, %lld gaps (%lld missing), %lld rejected\n",
        (long long)r.received, (long long)r.gaps, (long long)r.missing, (long long)r.rejected);
    return 0;
  });
}

#include "tools/calibrate_cli.hpp"

#include "bus/cli.hpp"

namespace forearm {

void add_calibrate_options(CLI::App& app, CalibrateCliOptions& o) {
  app.add_option("INPUT", o.input, "lcm-logger log, CSV or XDF file")->required();
  app.add_option("--g", o.g,
                 "local gravity, m/s^2 (default 9.80665; a wrong g ends up in the scale factors)")
      ->check(CLI::Range(9.0, 10.5));
  app.add_option("--out", o.out, "calibration file to write (JSON)");
  app.add_option("--summary", o.summary, "JSON summary to write");
  app.add_option("--serial", o.serial,
                 "device serial for the file (default: the log's device_id, else 'unknown')");
  app.add_option("--channel", o.channel, "IMU channel in an LCM log")->capture_default_str();
  app.add_option("--temperature-sweep", o.sweep,
                 "static record under a temperature sweep (with temp_c): fits the bias-temperature "
                 "polynomial");
  app.add_option("--reference-temp", o.reference_c,
                 "temperature of the calibration, degC (default: the mean of INPUT's temperature)");
  app.add_option("--min-pose", o.min_pose_s, "shortest still period that counts as a pose, s")
      ->check(CLI::Range(0.2, 60.0))
      ->capture_default_str();
  app.add_option("--window", o.window_s, "variance window of the static detector, s")
      ->check(CLI::Range(0.05, 10.0))
      ->capture_default_str();
  app.add_flag("--no-gyro-fit", o.no_gyro_fit,
               "gyro bias only (the record has no rotations between poses)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  bus::add_xdf_options(app, o.xdf_stream, &o.device_profile);
}

CalibrateToolSettings calibrate_tool_settings(const CalibrateCliOptions& o) {
  CalibrateToolSettings t;
  t.input = o.input;
  t.out = o.out;
  t.summary = o.summary;
  t.serial = o.serial;
  t.channel = o.channel;
  t.xdf_stream = o.xdf_stream;
  t.device_profile = o.device_profile;
  t.sweep = o.sweep;
  t.reference_c = o.reference_c;
  t.calibration.g = o.g;
  t.calibration.detector.min_interval_s = o.min_pose_s;
  t.calibration.detector.window_s = o.window_s;
  t.calibration.gyro_fit = !o.no_gyro_fit;
  t.quiet = o.quiet;
  return t;
}

}  // namespace forearm

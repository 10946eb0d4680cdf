#include "tools/lsl_device_cli.hpp"

#include "common/quaternion.hpp"

#include <stdexcept>

namespace forearm {

void add_lsl_device_options(CLI::App& app, LslDeviceCliOptions& o) {
  app.add_option("--type", o.type, "IMU (gx gy gz ax ay az) or EMG (u1 u2)")
      ->capture_default_str()
      ->check(CLI::IsMember({"IMU", "EMG"}));
  app.add_option("--name", o.name, "stream name (default ForearmLslIMU / ForearmLslEMG)");
  app.add_option("--source-id", o.source_id, "stream source_id (default <name>-1)");
  app.add_option("--rate", o.rate_hz, "sampling rate, Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  app.add_flag("--irregular", o.irregular,
               "announce an irregular rate and space the samples unevenly (around --rate)");
  app.add_option("--format", o.format, "channel format")
      ->capture_default_str()
      ->check(CLI::IsMember({"double", "float32"}));
  app.add_option("--chunk", o.chunk, "samples per push")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  app.add_option("--gyro-unit", o.gyro_unit, "rad/s or deg/s")
      ->capture_default_str()
      ->check(CLI::IsMember({"rad/s", "deg/s"}));
  app.add_option("--accel-unit", o.accel_unit, "m/s^2 or g")
      ->capture_default_str()
      ->check(CLI::IsMember({"m/s^2", "g"}));
  app.add_option("--emg-unit", o.emg_unit, "V, mV or uV")
      ->capture_default_str()
      ->check(CLI::IsMember({"V", "mV", "uV"}));
  app.add_flag("--no-metadata", o.no_metadata,
               "announce no channel labels or units (as many device apps do)");
  app.add_option("--emg-signal", o.emg_signal,
                 "envelope (smoothed amplitudes) or raw (sEMG: carrier times envelope)")
      ->capture_default_str()
      ->check(CLI::IsMember({"envelope", "raw"}));
  app.add_option("--replay", o.replay,
                 "stream a recording instead (CSV or LCM log, as forearm-acquire --replay reads)");
  app.add_option("--count", o.count, "stop after this many samples (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stop-after", o.stop_after_s,
                 "close the outlet after this many seconds, once, then restart (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pause", o.pause_s, "with --stop-after: seconds without an outlet")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--restart-source-id", o.restart_source_id,
                 "source_id of the restarted outlet (default <source_id>-restarted)");
  app.add_option("--wait-consumer", o.wait_consumer_s,
                 "before streaming (and after a restart), wait this long for an inlet (0: don't)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--truth", o.truth,
                 "write every sample pushed (run, k, LSL timestamp, values as sent) to this CSV");
  app.add_option("--seed", o.seed, "seed of the irregular spacing")->capture_default_str();
  app.add_flag("--until-unconsumed", o.until_unconsumed,
               "stop when the last inlet that was reading goes away");
}

double si_per_unit(const std::string& unit, const char* what) {
  if (unit == "rad/s" || unit == "m/s^2" || unit == "V") return 1.0;
  if (unit == "deg/s") return kRadPerDeg;
  if (unit == "g") return kStandardGravity;
  if (unit == "mV") return 1e-3;
  if (unit == "uV") return 1e-6;
  throw std::invalid_argument(std::string(what) + ": unit '" + unit +
                              "' is not one of rad/s deg/s m/s^2 g V mV uV");
}

LslDeviceSettings lsl_device_settings(const LslDeviceCliOptions& o) {
  LslDeviceSettings d;
  const bool imu = o.type == "IMU";
  d.signal = imu                     ? LslDeviceSignal::kImu
             : o.emg_signal == "raw" ? LslDeviceSignal::kEmgRaw
                                     : LslDeviceSignal::kEmgEnvelope;
  if (imu) {
    const double gyro = si_per_unit(o.gyro_unit, "--gyro-unit");
    const double accel = si_per_unit(o.accel_unit, "--accel-unit");
    d.si_per_unit = {gyro, gyro, gyro, accel, accel, accel};
  } else {
    const double emg = si_per_unit(o.emg_unit, "--emg-unit");
    d.si_per_unit = {emg, emg};
  }
  lsl::OutletSpec& spec = d.stream;
  spec.name = o.name.empty() ? (imu ? "ForearmLslIMU" : "ForearmLslEMG") : o.name;
  spec.type = o.type;
  spec.source_id = o.source_id.empty() ? spec.name + "-1" : o.source_id;
  spec.nominal_rate_hz = o.irregular ? 0.0 : o.rate_hz;
  spec.format =
      o.format == "float32" ? lsl::ChannelFormat::kFloat32 : lsl::ChannelFormat::kDouble64;
  spec.manufacturer = "forearm (forearm-lsl-device)";
  if (!o.no_metadata) {
    if (imu) {
      for (const char* l : {"gx", "gy", "gz"})
        spec.channels.push_back({l, o.gyro_unit, "AngularVelocity"});
      for (const char* l : {"ax", "ay", "az"})
        spec.channels.push_back({l, o.accel_unit, "Acceleration"});
    } else {
      const std::string type = o.emg_signal == "raw" ? "EMG" : "EMGEnvelope";
      spec.channels = {{"u1", o.emg_unit, type}, {"u2", o.emg_unit, type}};
    }
  } else {
    spec.channels.assign(d.si_per_unit.size(), lsl::ChannelInfo{});
  }
  d.rate_hz = o.rate_hz;
  d.irregular = o.irregular;
  d.chunk = o.chunk;
  d.replay = o.replay;
  d.count = o.count;
  d.duration_s = o.duration_s;
  d.stop_after_s = o.stop_after_s;
  d.pause_s = o.pause_s;
  d.restart_source_id = o.restart_source_id;
  d.wait_consumer_s = o.wait_consumer_s;
  d.truth = o.truth;
  d.seed = o.seed;
  d.until_unconsumed = o.until_unconsumed;
  return d;
}

}  // namespace forearm

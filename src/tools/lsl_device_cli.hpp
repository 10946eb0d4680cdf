#pragma once
// forearm-lsl-device's options and the device they describe (lsl_device.hpp): the stream's name,
// type, format, units and channel metadata as announced. Kept out of the app so the mapping is
// tested directly, without liblsl.

#include "tools/lsl_device.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm {

struct LslDeviceCliOptions {
  std::string type = "IMU";
  std::string name, source_id;
  double rate_hz = 100.0;
  bool irregular = false;
  std::string format = "double";
  int chunk = 1;
  std::string gyro_unit = "deg/s", accel_unit = "g", emg_unit = "mV";
  bool no_metadata = false;
  std::string emg_signal = "envelope";
  std::string replay;
  int64_t count = 0;
  double duration_s = 0.0;
  double stop_after_s = 0.0, pause_s = 2.0;
  std::string restart_source_id;
  double wait_consumer_s = 10.0;
  std::string truth;
  uint64_t seed = 1;
  bool until_unconsumed = false;
};

void add_lsl_device_options(CLI::App& app, LslDeviceCliOptions& options);

// Throws std::invalid_argument naming the option for a unit it does not know.
LslDeviceSettings lsl_device_settings(const LslDeviceCliOptions& options);

// The SI value of one `unit` (rad/s, deg/s, m/s^2, g, V, mV, uV); `what` names the option.
double si_per_unit(const std::string& unit, const char* what);

}  // namespace forearm

#pragma once
// forearm-calibrate's options and the settings of the run they ask for (calibrate_tool.hpp).
// Kept out of the app so the mapping is tested directly.

#include "tools/calibrate_tool.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm {

struct CalibrateCliOptions {
  std::string input, out, summary, serial, channel = "IMU", sweep;
  std::string xdf_stream, device_profile;
  double g = kStandardGravity;
  double reference_c = NAN;
  double min_pose_s = 1.0, window_s = 0.4;
  bool no_gyro_fit = false, quiet = false;
};

// INPUT, --out, --summary and the rest, with forearm-calibrate's help texts and checks.
void add_calibrate_options(CLI::App& app, CalibrateCliOptions& options);

CalibrateToolSettings calibrate_tool_settings(const CalibrateCliOptions& options);

}  // namespace forearm

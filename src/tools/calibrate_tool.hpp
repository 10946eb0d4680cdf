#pragma once
// forearm-calibrate as a library function: reads one recording of static poses joined by
// rotations (lcm-logger log, CSV or XDF), fits the accelerometer and gyro models
// (calibration/imu_calibration.hpp; thesis §5.1, Tedaldi et al. 2014), optionally the
// bias-temperature polynomial from a sweep, writes the calibration file and the summary
// (calibration/calibration_summary.hpp) and prints the result. A tool rather than a node: it
// reads LCM logs but never joins the bus.

#include "calibration/calibrate_imu.hpp"

#include <cmath>
#include <string>

namespace forearm {

struct CalibrateToolSettings {
  std::string input;
  std::string out;                         // calibration file to write ("": none)
  std::string summary;                     // JSON summary to write ("": none)
  std::string serial;                      // "": the recording's device id, else "unknown"
  std::string channel = "IMU";             // IMU channel of an LCM log
  std::string xdf_stream, device_profile;  // XDF input
  std::string sweep;         // static record under a temperature sweep ("": no temperature model)
  double reference_c = NAN;  // the calibration's temperature; NaN: the input's mean
  CalibrationSettings calibration;  // its progress is set by the run
  bool quiet = false;               // no progress on stderr
};

// The whole run; returns the exit code. Throws with a message naming the file or option.
int run_calibrate_tool(const CalibrateToolSettings& settings);

}  // namespace forearm

#pragma once
// forearm-allan as a library function: reads a static IMU record (lcm-logger log, CSV, raw
// float64 or XDF) in passes that fit a memory budget, with progress on stderr; runs the noise
// analysis (noise/noise_analysis.hpp); writes the report (noise/noise_report.hpp) and, through
// scripts/allan_plots.py, its PNG plots; prints the summary. A tool rather than a node: it reads
// LCM logs (bus/imu_log_import.hpp) but never joins the bus.

#include "bus/imu_log_import.hpp"
#include "noise/noise_analysis.hpp"
#include "records/imu_record_files.hpp"
#include "streams/xdf_record.hpp"

#include <string>

namespace forearm {

enum class PlotMode {
  kAuto,  // make the plots when Python with matplotlib is there, else say why not
  kOn,    // a plot failure is an error
  kOff,
};

struct AllanToolSettings {
  std::string input, out_dir;
  NoiseAnalysisSettings analysis;
  RecordReadSettings record;    // CSV, raw and XDF inputs
  XdfStreamSettings xdf;        // XDF inputs: the stream and its device profile
  bus::ImuLogReadSettings log;  // LCM log inputs
  double max_memory_mb = 8192;  // budget for the cumulative sums: more axes take more passes
  PlotMode plots = PlotMode::kAuto;
  std::string plot_script;  // "": found next to the sources or in share/forearm
  std::string python;       // "": /usr/bin/python3, else python3 on PATH
  bool quiet = false;       // no progress
};

// The whole run; returns the exit code. Throws with a message naming the file, option or value.
int run_allan_tool(const AllanToolSettings& settings);

}  // namespace forearm

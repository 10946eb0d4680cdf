#pragma once
// forearm-allan's options and the settings of the analysis they ask for (allan_tool.hpp). Kept
// out of the app so the mapping and its error texts are tested directly.

#include "tools/allan_tool.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm {

struct AllanCliOptions {
  std::string input, out_dir;
  double rate_hz = 0.0;
  int columns = 0;
  std::string taus = "log:100";
  bool non_overlapping = false;
  double confidence = 0.683;
  std::string names, channel = "IMU", bias_bin = "preceding", plots = "auto", plot_script;
  std::string rw_range, rrw_range, python;
  std::string xdf_stream, device_profile;
  double max_memory_mb = 8192;
  bool quiet = false;
};

// INPUT, --out and the rest, with forearm-allan's help texts and checks.
void add_allan_options(CLI::App& app, AllanCliOptions& options);

// The settings the options describe; throws std::invalid_argument naming the option and what
// was expected for values CLI11 cannot check (--taus, --rw-range, --rrw-range).
AllanToolSettings allan_tool_settings(const AllanCliOptions& options);

// "LO:HI" in seconds, 0 < LO <= HI; "" gives none. `what` names the option in the error.
std::optional<TauRange> parse_tau_range(const std::string& text, const std::string& what);

}  // namespace forearm

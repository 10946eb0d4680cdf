#pragma once
// forearm-acquire's options for the simulated source, and the source they describe.

#include "acquisition/sample_source.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace forearm {

struct SimCliOptions {
  double rate_hz = 100.0;
  double duration_s = 0.0;  // forearm-acquire's --duration (AcquireNodeSettings), in simulated time
  std::string preset = "ideal";
  uint64_t seed = 1;
  double g = kStandardGravity;
  std::string q_sb = "1,0,0,0";
  double lever_arm_m = 0.25;    // sensor from the elbow along the forearm axis (B x)
  double translation_m = 0.02;  // forearm motion: the elbow's displacement per submovement
  std::string motion = "demo";
  double motion_duration_s = 8.0;
  double rest_s = 1.5;
  std::string static_q_nb = "1,0,0,0";
  int poses = 50;
  double hold_s = 3.5;
  double tremor_rate_deg_s = 0.0;
  double tremor_accel_m_s2 = 0.0;
  std::string temperature = "constant";
  double temperature_c = 25.0;
  double drop_probability = 0.0;
  double timestamp_jitter_us = 0.0;
  std::string emg;  // "", "demo" or a script file
};

void add_sim_options(CLI::App& app, SimCliOptions& options);

// Throws std::invalid_argument naming the option for values CLI11 cannot check.
std::unique_ptr<SampleSource> make_sim_source(const SimCliOptions& options,
                                              std::string* motion_name);

}  // namespace forearm

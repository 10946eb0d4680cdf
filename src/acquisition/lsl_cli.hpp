#pragma once
// forearm-acquire's LSL options and what they build: which streams (--lsl-imu, --lsl-emg, as
// LSL resolve predicates), the device profile (--device-profile FILE|NAME), how long to wait for
// the streams at start, and --list --source lsl. Kept out of the app so the parsing and the
// error texts are tested directly.

#include "acquisition/lsl_source.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace forearm {

struct LslCliOptions {
  std::string imu_predicate;  // "": the profile's, else type='IMU'; "none": no IMU stream
  std::string emg_predicate;  // "": the profile's if it has an emg part, else no EMG stream
  std::string device_profile;
  double wait_s = 10.0;
  double list_wait_s = 1.0;
};

void add_lsl_options(CLI::App& app, LslCliOptions& options);

// The source settings the options describe; throws std::runtime_error naming the profile file
// and field, or std::invalid_argument naming the option.
LslSourceSettings lsl_source_settings(const LslCliOptions& options);

// The LSL source, with its streams found; throws with a message a person can act on.
std::unique_ptr<SampleSource> make_lsl_source(const LslCliOptions& options);

// Prints every stream visible within --lsl-list-wait: name, type, rate, format, source id,
// host, and each channel's label and unit. Returns the exit code.
int list_lsl_streams(const LslCliOptions& options, std::FILE* out);

}  // namespace forearm

#pragma once
// forearm-acquire's node: publishes what a SampleSource yields on IMU (and IMU_TRUTH, EMG when
// the source has them) and reports on ACQUIRE_STATUS a few times per second and once at the end.
// The sources know nothing of the bus.

#include "acquisition/sample_source.hpp"
#include "bus/node_options.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace forearm {

struct AcquireNodeSettings {
  bus::NodeOptions bus;
  bool publish_truth = true;
  double status_period_s = 0.25;
  std::string motion_name;  // for IMU_TRUTH
  // --duration: the node ends this long after it started, whatever the source (0: when the
  // source finishes or a signal comes). The simulator ends itself instead, by its sample count
  // (simulated time), so forearm-acquire hands it the duration and leaves this 0 for it.
  double duration_s = 0.0;
  // --silent-after: a streaming source that yields nothing for max(silent_after_s, 5 periods of
  // its rate) is reported STATE_DEVICE_LOST "no samples for 0.52 s" until readings come again.
  double silent_after_s = 0.5;
};

// --duration and --silent-after, for every source.
void add_acquire_node_options(CLI::App& app, AcquireNodeSettings& settings);

struct AcquireNodeReport {
  int64_t published = 0;
  int64_t late_wakeups = 0;
  double elapsed_s = 0.0;
};

// Runs until the source finishes or shutdown is requested; throws on a bus failure.
AcquireNodeReport run_acquire_node(const AcquireNodeSettings& settings, SampleSource& source);

}  // namespace forearm

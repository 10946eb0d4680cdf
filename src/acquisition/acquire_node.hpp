#pragma once
// forearm-acquire's node: publishes what a SampleSource yields on IMU (and IMU_TRUTH, EMG when
// the source has them) and reports on ACQUIRE_STATUS a few times per second and once at the end.
// The sources know nothing of the bus.

#include "acquisition/sample_source.hpp"
#include "bus/node_options.hpp"

#include <cstdint>
#include <string>

namespace forearm {

struct AcquireNodeSettings {
  bus::NodeOptions bus;
  bool publish_truth = true;
  double status_period_s = 0.25;
  std::string motion_name;  // for IMU_TRUTH
};

struct AcquireNodeReport {
  int64_t published = 0;
  int64_t late_wakeups = 0;
  double elapsed_s = 0.0;
};

// Runs until the source finishes or shutdown is requested; throws on a bus failure.
AcquireNodeReport run_acquire_node(const AcquireNodeSettings& settings, SampleSource& source);

}  // namespace forearm

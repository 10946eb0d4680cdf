#pragma once
// forearm-acquire's node: paces a sample source on the monotonic clock and publishes IMU,
// IMU_TRUTH and ACQUIRE_STATUS. The source itself (here the simulator) knows nothing of the bus.

#include "acquisition/simulated_imu.hpp"
#include "bus/node_options.hpp"

#include <cstdint>
#include <string>

namespace forearm {

struct AcquireNodeSettings {
  bus::NodeOptions bus;
  SimulatedImuSettings sim;
  double duration_s = 0.0;      // 0: run until SIGINT/SIGTERM
  bool publish_truth = true;
  double status_period_s = 0.25;
};

struct AcquireNodeReport {
  int64_t published = 0;
  int64_t late_wakeups = 0;
  double elapsed_s = 0.0;
};

// Runs until the duration is reached or shutdown is requested; throws on a bus failure.
AcquireNodeReport run_acquire_node(const AcquireNodeSettings& settings);

}  // namespace forearm

#pragma once
// A recorded session decoded into vectors, for tests that check what the nodes did.

#include "bus/channels.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace forearm::test {

struct SessionLog {
  std::vector<imu_sample_t> imu;
  std::vector<emg_sample_t> emg;
  std::vector<setpoint_t> setpoints;
  std::vector<tracker_status_t> tracker_status;
  std::vector<acquire_status_t> acquire_status;
  std::vector<task_state_t> task_state;
  int64_t events = 0;
};

SessionLog read_session_log(const std::string& path, const bus::Channels& channels);

// The one session folder directly under `root` (fails the test if there is not exactly one).
std::filesystem::path only_session_folder(const std::string& root);

}  // namespace forearm::test

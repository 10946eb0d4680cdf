#pragma once
// The lab's own side of the bus during a session: what it listens for (whether the tracker is
// up and tracking; what the sources and the tracker say about the samples, for the manifest)
// and the control commands it sends (ACTIVATE for the scripted run, ALIGN_START, DEACTIVATE
// before the tracker stops). Everything else of the session is decided off the bus.

#include "bus/channels.hpp"
#include "bus/node_options.hpp"
#include "lab/rig_link.hpp"
#include "lab/session_source.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace forearm::lab {

class SessionBus {
 public:
  // Opens the bus; throws std::runtime_error naming the URL (bus::open_lcm).
  explicit SessionBus(const bus::NodeOptions& options);

  lcm::LCM& lcm() { return *lcm_; }
  const bus::Channels& channels() const { return channels_; }

  // Serves the bus: the messages that arrive within `timeout_ms`, or for `seconds`.
  void handle(int timeout_ms) {
    lcm_->handleTimeout(timeout_ms);
    if (rig) rig->tick();
  }
  void pause(double seconds);

  // A CONTROL_CMD from "lab:script" (control_cmd_t::ACTIVATE, ALIGN_START, DEACTIVATE, …).
  void send_command(int8_t command);

  // TRACKER_STATUS of the current tracker: heard at all, and tracking (or active).
  bool tracker_heard() const { return tracker_heard_; }
  bool tracker_tracking() const { return tracker_tracking_; }
  void new_tracker() { tracker_heard_ = tracker_tracking_ = false; }

  // The task runner's last TASK_STATE (the simulated conductor reads it); reset per block.
  const std::optional<task_state_t>& task_state() const { return task_state_; }
  void new_task() { task_state_.reset(); }
  // A task command (bus/task_commands.hpp) from "lab:conductor", the simulated conductor's:
  // setpoint_rad carries a training target's spot.
  void send_task_command(const std::string& argument, double phi1_rad = 0, double phi2_rad = 0);

  // The operator panel's "questionnaire:done" (bus/task_commands.hpp) since the last reset.
  bool questionnaire_done() const { return questionnaire_done_; }
  void reset_questionnaire_done() { questionnaire_done_ = false; }

  // What the sources and the tracker said, for the whole session and for the current block.
  SessionSource session_source, block_source;

  // With the viz on another PC of the rig (LabSettings::rig_remote_viz): the link to its lab,
  // served by handle().
  std::unique_ptr<RigLink> rig;

 private:
  void on_acquire(const lcm::ReceiveBuffer*, const std::string&, const acquire_status_t* m);
  void on_tracker(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m);
  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m);
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m);

  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::optional<task_state_t> task_state_;
  bool tracker_heard_ = false, tracker_tracking_ = false, questionnaire_done_ = false;
  int64_t command_seq_ = 0;
};

}  // namespace forearm::lab

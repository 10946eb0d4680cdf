#pragma once
// The session host's side of a rig across PCs (docs/rig.md): its lab tells the display host's lab
// on LAB_STATUS which session and block run and what that block's viz shows, and hears back
// whether the viz runs, how many of the tracker's set-points arrived, and the newest one echoed.
// From the echo the round trip is measured on this host's clock alone, so the two PCs' clock
// offset drops out: round trip = (arrival here − the set-point's utime) − the time the display
// host held it (its clock). Half of it is the one-way figure, for a symmetric LAN.

#include "bus/channels.hpp"
#include "lab/block_plan.hpp"

#include "forearm/lab_status_t.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace forearm::lab {

// What the display host needs of block `index` (the scripted run: 0, no plan) to start its viz with
// viz_arguments: the block's kind, device and name, and the session's participant.
nlohmann::json rig_block_json(const LabSettings& settings, const BlockPlan* plan, int index);
// The reverse on the display host: its settings for viz_arguments (participant, group,
// simulated participant, questionnaire; the rest as it has them) and the block; false for the
// scripted run (no plan). Throws std::invalid_argument on a malformed block.
bool rig_block_from_json(const nlohmann::json& block, LabSettings& settings, BlockPlan& plan);

// The round trip of one echo, µs, from the session host's clock: arrival − echoed utime −
// the display host's hold time.
inline int64_t rig_round_trip_us(int64_t arrival_utime, int64_t echo_utime, int64_t hold_us) {
  return arrival_utime - echo_utime - hold_us;
}

// The session summary's lines for RigLink::json().
std::string format_rig_lines(const nlohmann::json& link);

class RigLink {
 public:
  RigLink(lcm::LCM& lcm, const bus::Channels& channels, std::string host, std::string display_host);

  // Publishes this lab's status now and then every 0.1 s; call often (SessionBus::handle does).
  void tick();
  void set_session(const std::string& name) { session_ = name; }
  void block(int index, const nlohmann::json& block);
  void end();

  const std::string& display_host() const { return display_host_; }
  bool display_heard() const { return display_.seq >= 0; }
  bool display_shows(int block) const { return display_heard() && display_.viz_block == block; }
  bool display_ended() const {
    return display_heard() && display_.state == lab_status_t::STATE_ENDED;
  }
  // The display's viz of the current block asks the questionnaire (it has a window), so the
  // panel's Done ends the block.
  bool display_asks_questionnaire() const {
    return display_shows(own_.block) && display_.viz_questionnaire;
  }
  // For the manifest and the summary: the display host's counts, the round trips and the
  // latency.json of each block its viz ran ("display_latency", by block index).
  nlohmann::json json() const;

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const lab_status_t* m);
  void publish();

  lcm::LCM& lcm_;
  std::string channel_, host_, display_host_, session_;
  lab_status_t own_{};
  lab_status_t display_{};
  int64_t last_echo_seq_ = -1;
  std::vector<double> round_trip_ms_;
  double next_publish_s_ = 0;
};

}  // namespace forearm::lab

#pragma once
// What the tracker settles during a session, and the lab's part in it.
//  - SettledWatch keeps, as it happens, the accepted sensor-to-forearm alignment (§5.3.2,
//    alignment.json) and the calibration in effect (§5.1, calibration.json) in the session
//    folder, and counts accepted and refused alignments.
//  - AlignmentDriver decides, for an alignment block, when to send ALIGN_START (once the
//    tracker tracks, again after a refusal or a timeout) and when the block is over: accepted,
//    or not accepted after kAttempts attempts. Plain logic over what the watch counted, so it is
//    tested without a tracker.

#include "bus/channels.hpp"

#include "forearm/alignment_t.hpp"
#include "forearm/calibration_t.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace forearm::lab {

// The manifest's (and alignment.json's, calibration.json's) record of one message.
nlohmann::json alignment_json(const alignment_t& m);
nlohmann::json calibration_json(const calibration_t& m);

// An accepted alignment's q_sb_wxyz as the trackers' --q-sb text ("w,x,y,z", 9 decimals).
std::string q_sb_text(const nlohmann::json& alignment);

class SettledWatch {
 public:
  SettledWatch(lcm::LCM& lcm, const bus::Channels& ch, std::filesystem::path dir);
  nlohmann::json alignment, calibration;  // null until one arrives
  std::vector<nlohmann::json> refused_alignments;
  int accepted_count = 0, refused_count = 0;
  std::string last_refusal;

 private:
  void on_alignment(const lcm::ReceiveBuffer*, const std::string&, const alignment_t* m);
  void on_calibration(const lcm::ReceiveBuffer*, const std::string&, const calibration_t* m);
  std::filesystem::path dir_;
};

class AlignmentDriver {
 public:
  static constexpr int kAttempts = 3;
  explicit AlignmentDriver(double attempt_timeout_s) : timeout_s_(attempt_timeout_s) {}

  struct Step {
    int attempt = 0;  // the attempt under way after this step (1 … kAttempts; 0 before the first)
    // When not empty: attempt `ended_attempt` ended unaccepted, and why ("refused: <reason>",
    // "not finished within 120 s").
    std::string ended;
    int ended_attempt = 0;
    bool send_align_start = false;  // attempt `attempt` starts now
    enum class Result { kNone, kAccepted, kNotAccepted } result = Result::kNone;
    // The block's outcome once there is one: "accepted" or "not accepted (<why>)".
    std::string outcome() const;
  };

  // One look at the time `now_s` (monotonic, s) and at what the watch counted; `tracking`:
  // the tracker tracks (it refuses to align before).
  Step step(double now_s, bool tracking, const SettledWatch& settled) {
    return step(now_s, tracking, settled.accepted_count, settled.refused_count,
                settled.last_refusal);
  }
  Step step(double now_s, bool tracking, int accepted_count, int refused_count,
            const std::string& last_refusal);

 private:
  double timeout_s_;
  int attempts_ = 0;
  double deadline_s_ = 0;
  int accepted_before_ = -1, refused_before_ = -1;
};

}  // namespace forearm::lab

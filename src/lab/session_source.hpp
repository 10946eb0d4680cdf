#pragma once
// Where a session's samples come from, said and recorded, so that no session runs on simulated
// data by accident: forearm-acquire's default source is a static simulated forearm, and under a
// real participant nothing would show it. Hence:
//  - choose_session_source: the rule for forearm-lab's --source. A session with a participant
//    (a task or protocol without --simulated-participant) must name its IMU source, by --source
//    or by an --acquire-arg (--source=KIND, or --replay FILE, which is forearm-acquire's replay);
//    otherwise a one-line error before anything starts.
//  - SessionSource: what the session then heard: the source kinds and device ids from
//    ACQUIRE_STATUS, and whether the samples were simulated from TRACKER_STATUS (the tracker
//    hears every sample and reports their FLAG_SIMULATED), for the manifest.

#include "forearm/acquire_status_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace forearm::lab {

// forearm-acquire's --source kinds forearm-lab passes on.
inline constexpr const char* kSourceKinds[] = {"sim", "hid", "serial", "lsl", "replay"};

struct SourceChoice {
  std::string kind;      // sim | hid | lsl | replay
  bool named = false;    // said by --source or --acquire-arg (else the simulator by default)
  bool pass_on = false;  // --source=kind must be added to forearm-acquire's arguments
};

// `source`: forearm-lab's --source ("" when not given); `acquire_args`: the --acquire-arg values
// in order; `participant_present`: a task or protocol session without a simulated participant.
// Throws std::invalid_argument with one line naming the options when the source is missing,
// unknown, given twice differently, or a replay without its recording.
SourceChoice choose_session_source(const std::string& source,
                                   const std::vector<std::string>& acquire_args,
                                   bool participant_present);

// What the sources and the tracker of a session (or of one block) said.
class SessionSource {
 public:
  void on_acquire_status(const acquire_status_t& m);
  void on_tracker_status(const tracker_status_t& m);
  // {"requested", "kind" (the kind heard; several joined by '+'; "none"), "device_ids",
  //  "simulated" (null until the tracker has heard a sample), "imu_simulated", "emg_simulated"}.
  nlohmann::json json(const std::string& requested) const;

 private:
  std::vector<std::string> kinds_, device_ids_;  // in the order first heard
  bool samples_heard_ = false, imu_simulated_ = false, emg_simulated_ = false;
};

}  // namespace forearm::lab

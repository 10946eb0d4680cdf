#pragma once
// How the operator's task buttons travel (operator panel → task runner): control_cmd_t command
// kTaskCommand with the action in `argument`. control_cmd_t has no task commands of its own and 0
// is none of the tracker's, so the tracker ignores these.

#include <cstdint>

namespace forearm::bus {

inline constexpr int8_t kTaskCommand = 0;
inline constexpr const char* kTaskStart = "task:start";
inline constexpr const char* kTaskPause = "task:pause";
inline constexpr const char* kTaskResume = "task:resume";
inline constexpr const char* kTaskAbort = "task:abort";
// The conductor's next training target (forearm-task --training): control_cmd_t.setpoint_rad is
// the spot (cursor) or the start configuration (prosthesis), rad. "Start test" is kTaskStart.
inline constexpr const char* kTrainingTarget = "training:target";
// The operator panel's questionnaire parts after a block are through (forearm-lab ends the block).
inline constexpr const char* kQuestionnaireDone = "questionnaire:done";

}  // namespace forearm::bus

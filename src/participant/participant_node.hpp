#pragma once
// forearm-participant's node: the simulated participant (participant_model/participant_model.hpp)
// on the bus, so that a whole TAC session runs without anyone present. It sees what a person sees:
// TASK_STATE (the target) and SETPOINT (the cursor or the hand); it acts through the device:
//  - mouse: publishes SETPOINT as forearm-viz's mouse would (MODE_MOUSE, source kMouseSource),
//    and obeys the task runner's SET_SETPOINT (a prosthesis trial's start) by moving its cursor;
//  - emg4:  publishes the two EMG envelopes (emg_sample_t) for forearm-track's four-channel
//    control, which turns them into set-points;
//  - imu:   is the IMU: the person's forearm (the intent through their internal model of the
//    control law, participant_imu.hpp, plus tremor) moves forearm-acquire's simulator, published
//    by the acquire node's code (IMU, IMU_TRUTH, ACQUIRE_STATUS), in place of forearm-acquire;
//    the click that starts an attempt is a CONTROL_CMD ACTIVATE (source kClickSource).
//    It also does the tracker's guided sensor-to-forearm alignment when asked (TRACKER_STATUS
//    STATE_ALIGNING after a CONTROL_CMD ALIGN_START from anyone): after a reaction time, a ~1 s
//    minimum-jerk movement to the pose step_done asks for (0: vertical, hand down; 1: horizontal,
//    pointing forward), held with the usual tremor until the tracker asks for the next; then back
//    to neutral. With the sensor unturned the accepted q_sb is the identity. A refused alignment
//    is tried again when the tracker asks again.

#include "bus/node_options.hpp"
#include "orientation/four_channel_control.hpp"
#include "participant_model/participant_settings.hpp"
#include "tac/tac_runner.hpp"

#include <cstdint>
#include <string>

namespace forearm::participant {

inline constexpr const char* kMouseSource = "forearm-participant:mouse";
inline constexpr const char* kEmgDeviceId = "forearm-participant:emg";
inline constexpr const char* kClickSource = "forearm-participant:click";

struct ParticipantNodeSettings {
  bus::NodeOptions bus;
  ParticipantSettings person;
  FourChannelSettings four_channel;  // the control the person is adjusted to (the tracker's)
  TacDevice device = TacDevice::kMouse;
  double day = 1.0;  // training day (learning law)
  uint64_t seed = 1;
  double rate_hz = 200.0;  // model steps (mouse set-points / EMG / IMU samples) per second
  double gain = 5.0;       // imu: the control law's k the person is used to (eq. 5.21)
  std::string imu_preset = "ideal";  // imu: the simulated sensor (forearm-acquire --preset)
  double duration_s = 0.0;           // 0: until SIGINT/SIGTERM or the task runner says done
  bool exit_when_done = true;
};

struct ParticipantNodeReport {
  int64_t steps = 0;
  int64_t published = 0;
  int targets_seen = 0;
};

// Throws std::invalid_argument for an unsupported device or bad settings.
ParticipantNodeReport run_participant_node(const ParticipantNodeSettings& settings);

}  // namespace forearm::participant

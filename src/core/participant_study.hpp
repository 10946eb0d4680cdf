#pragma once
// An in-silico TAC study in one process (issue #8): the simulated participant
// (participant_model.hpp) does a schedule with one device through the real trial state machine
// (tac_trial.hpp) and metrics, with a simple plant per device in place of the nodes:
//  - mouse: the cursor is the intent (relative to the trial's home); the attempt starts with
//           the first movement (TrialConfig::start_on_first_movement), as in the runner.
//  - imu:   the person's click activates control; the intent becomes forearm angles through the
//           person's internal model plus tremor (participant_imu.hpp), and the real control law
//           (orientation_setpoint, eq. 5.17–5.21, clamped) turns them into the set-point. The
//           attempt starts with the activation.
//  - emg4:  the envelopes (participant_emg.hpp) drive the real four_channel_step; its velocity
//           is integrated on its joint, clamped to the joint limits. The attempt starts with the
//           first non-zero velocity (the runner's rule).
// Single-DoF blocks hold φ2 at zero and disable the second mode (§5.5.2). It is meant for
// tests, for piloting a protocol and for the README's figures; the nodes do the same for real.

#include "core/four_channel_control.hpp"
#include "core/orientation_control.hpp"
#include "core/participant_model.hpp"
#include "core/tac_summary.hpp"

#include <vector>

namespace forearm {

struct StudyPlantSettings {
  double sample_rate_hz = 100.0;   // set-points (and the person's steps) per second
  double interval_s = 0.5;         // between trials, as TacRunnerSettings::interval_s
  FourChannelSettings four_channel;
  OrientationControlSettings orientation;  // gain k = 5, joint limits
  MetricsSettings metrics;
};

// One submovement as the person planned it, for Fitts and noise analyses.
struct SubmovementRecord {
  int trial_index = 0;   // into SimulatedBlock::records
  bool primary = true;   // the first of its trial
  double amplitude = 0;  // rad, as planned
  double width = 0;      // 2·radius, rad
  double duration_s = 0;
};

struct SimulatedBlock {
  TacDevice device = TacDevice::imu;
  TacTask task = TacTask::cursor;
  double day = 1;
  std::vector<TacTrialRecord> records;
  std::vector<SubmovementRecord> submovements;
  RunSummary summary;  // all runs together (run = 0)
};

// Throws std::invalid_argument for bad settings or a mouse block of the prosthesis task (not a
// device of that task, Table 5.1).
SimulatedBlock simulate_block(const ParticipantSettings& participant, const StudyPlantSettings& plant,
                              const TacSchedule& schedule, TacDevice device, double day, uint64_t seed);

}  // namespace forearm

#pragma once
// An in-silico TAC study in one process: the simulated participant (participant_model.hpp) does a
// schedule with one device through the real trial state machine (tac_trial.hpp) and metrics, with a
// simple plant per device in place of the nodes:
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
// tests, for piloting a protocol and for docs/study.md's figures; the nodes do the same for real.
//
// simulate_group_study() runs the thesis' design per participant group (§5.5.1, §5.5.2): each
// group's individuals (participant_population.hpp, one per seed) do the two-DoF test on day 1
// (cursor: mouse, IMU, sEMG; prosthesis: IMU, sEMG; Table 5.1) and the single-DoF test on day 2
// (they had done the two-DoF test first), all on the same target lists, and each cell reports the
// thesis' statistic, the mean over participants of each participant's mean. The thesis' figures
// belong to one group each (§6.3.4): the two-DoF sEMG and IMU means to the prosthesis users, the
// single-DoF means to able-bodied participants; the other cells are the model's prediction.

#include "orientation/four_channel_control.hpp"
#include "orientation/orientation_control.hpp"
#include "participant_model/participant_model.hpp"
#include "participant_model/participant_population.hpp"
#include "tac/tac_summary.hpp"

#include <string>
#include <vector>

namespace forearm {

struct StudyPlantSettings {
  double sample_rate_hz = 100.0;  // set-points (and the person's steps) per second
  double interval_s = 0.5;        // between trials, as TacRunnerSettings::interval_s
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
  TacDevice device = TacDevice::kImu;
  TacTask task = TacTask::kCursor;
  double day = 1;
  std::vector<TacTrialRecord> records;
  std::vector<SubmovementRecord> submovements;
  RunSummary summary;  // all runs together (run = 0)
};

// Throws std::invalid_argument for bad settings or a mouse block of the prosthesis task (not a
// device of that task, Table 5.1).
SimulatedBlock simulate_block(const ParticipantSettings& participant,
                              const StudyPlantSettings& plant, const TacSchedule& schedule,
                              TacDevice device, double day, uint64_t seed);

struct GroupStudyDesign {
  int able_bodied = 12;      // §5.5.1
  int prosthesis_users = 5;  // §5.5.1
  int single_dof = 4;        // §5.5.2 (able-bodied only in the thesis); per group here, 0 to skip
  double two_dof_day = 1.0;
  double single_dof_day = 2.0;
  uint64_t schedule_seed = 1;  // the target lists (the same for every device and participant)
  uint64_t seed =
      1000;  // the participants: group g's person i is participant_seed(seed, 1000·g + i)
  PopulationSpread spread;  // between participants (all zero: everyone the population mean)
};

struct GroupStudyCell {
  TacTask task = TacTask::kCursor;
  TacDevice device = TacDevice::kImu;
  ParticipantGroup group = ParticipantGroup::kAbleBodied;
  double day = 1;
  int participants = 0;
  double ct_mean_s = 0;   // mean of the participants' mean completion times
  double ct_sd_s = 0;     // SD of those means (between participants)
  double pe_mean = 0;     // mean of the participants' mean path efficiencies
  double completion = 0;  // mean completion rate
};

// Throws std::invalid_argument for a negative group size (and what simulate_block throws).
std::vector<GroupStudyCell> simulate_group_study(const ParticipantSettings& population,
                                                 const StudyPlantSettings& plant,
                                                 const GroupStudyDesign& design);
// The cell, or nullptr.
const GroupStudyCell* find_cell(const std::vector<GroupStudyCell>& cells, TacTask task,
                                TacDevice device, ParticipantGroup group);

// The cells as CSV (header `task,device,group,day,participants,ct_mean_s,ct_sd_s,pe_mean,
// completion`, task/device/group by their file names, numbers with 17 digits): what
// `forearm-participant --group-study` writes and forearm-report's thesis table reads.
std::string group_study_csv(const std::vector<GroupStudyCell>& cells);

}  // namespace forearm

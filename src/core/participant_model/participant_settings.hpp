#pragma once
// Parameters of the simulated participant (participant_model.hpp), grouped by what they
// describe, and the learning law that turns a training day into effective parameters. Every
// value, its unit and its source are in data/participant/default.json (participant_file.hpp);
// the defaults here are the same numbers, so that code without the file behaves identically.
//
// Which numbers come from where:
//  - Reaction time ~0.25 s, SD 0.05 s: simple visual reaction times (Luce 1986, "Response
//    Times"; Welford 1980). Excluded from CT anyway (§6.3.1: the time before the start is not
//    evaluated), but it paces a session.
//  - Fitts' a, b per device (Fitts 1954; MacKenzie 1992): the mouse from the pointing
//    literature (MacKenzie, Sellen & Buxton 1991: b ≈ 0.1–0.2 s/bit), the IMU slower because the
//    whole forearm moves (§6.3.4), the four-channel control slowest (velocity control, v_max a
//    speed–accuracy compromise, §3.2, §6.3.4). Fitted so that the in-silico group study
//    (participant_study.hpp) gives the thesis' orderings and roughly its means, each for the group
//    it belongs to (§6.3.4: prosthesis users 1.6/4.5 s cursor, 2.3/3.8 s prosthesis, IMU/sEMG;
//    able-bodied 0.7/1.16 s single-DoF); they are calibrations, not measurements.
//  - End-point SD ∝ amplitude (Harris & Wolpert 1998; Schmidt et al. 1979), along > across.
//  - Verification before a correction ~0.2 s: visual feedback loop time (Carlton 1981; Meyer et
//    al. 1988 optimised submovements).
//  - Task factors: the single-DoF task moves one forearm axis (or one muscle pair) and was done
//    by participants who knew both schemes (§5.5.2), the prosthesis task needs the 3-D hand read
//    from a 2-D view (§6.3.4); time and noise factors per task calibrate these to §6.3.4.
//  - Sequential strategy: in the prosthesis task the participants "positioned the two joints
//    sequentially" on the first day (§6.3.4) and learnt simultaneous control within days
//    (Fig. 6.20); a per-trial probability of moving joint by joint models that.
//  - Learning: power law of practice (Newell & Rosenbloom 1981), p(day) = p(1)·day^(−α), for
//    Fitts' a and b, the end-point noise, the sequential probability and the four-channel relax
//    time between the joints; with prior practice E (their general form T = B·(N + E)^(−α)),
//    p = p(1)·(day + E)^(−α).
//  - Groups (§5.5.1): twelve able-bodied participants and five prosthesis users (right hand
//    amputated, Ottobock prostheses worn daily, three of five switching joints with the
//    four-channel control every day; the IMU on the prosthesis, the mouse in the healthy left
//    hand). What differs is a short list (GroupSettings): the prior sEMG practice E (prosthesis
//    users: an assumed 10 session-equivalents, on the flat part of the law; able-bodied: none,
//    day 1 is their first session), the prior IMU practice (none for either: all were novices of
//    the orientation control), and a factor on the mouse's Fitts a, b for the hand holding it
//    (an assumed +15 % for the non-dominant hand). The device parameters (mouse, imu, emg4) and
//    the relax time are those of a novice's first session (E = 0) with the dominant hand. The
//    thesis quotes no able-bodied two-DoF sEMG mean, so E is an assumption and the able-bodied
//    two-DoF sEMG figures are the model's prediction; the file says which value is which.

#include "participant_model/participant_emg.hpp"
#include "participant_model/participant_imu.hpp"
#include "participant_model/participant_submovement.hpp"
#include "tac/tac_runner.hpp"
#include "tac/tac_schedule.hpp"

#include <string>

namespace forearm {

// The thesis' two participant groups (§5.5.1). The names are what forearm-lab and forearm-task
// record as the participant's group.
enum class ParticipantGroup { kAbleBodied, kProsthesisUser };
const char* to_string(ParticipantGroup group);  // "able-bodied" | "prosthesis-user"
// Throws std::invalid_argument naming the accepted names for anything else.
ParticipantGroup parse_participant_group(const std::string& name);

// What distinguishes a group (data/participant/default.json "groups" gives each value's source).
struct GroupSettings {
  double emg4_prior_sessions = 0;  // E of the power law for four-channel control, in sessions
  double imu_prior_sessions = 0;   // E for IMU control
  double mouse_time_factor = 1.0;  // multiplies the mouse's Fitts a and b (the hand holding it)
};

// How one input device moves for this person.
struct DeviceMotorSettings {
  FittsLaw fitts;
  double endpoint_sd_along = 0.08;   // fraction of the amplitude
  double endpoint_sd_across = 0.05;  // fraction of the amplitude
  double duration_sd = 0.1;          // fraction of T (per submovement)
  double min_duration_s = 0.15;      // the shortest submovement
};

// How the person approaches one task (set-point units are what the person sees).
struct TaskStrategySettings {
  double sequential_probability = 0.0;  // day 1; IMU and mouse (four-channel is always sequential)
  double time_factor = 1.0;             // multiplies Fitts' a and b (one axis vs two, a 3-D hand)
  double noise_factor = 1.0;            // multiplies the end-point SDs (e.g. judging a 3-D hand)
  double segment_pause_s = 0.0;         // between the joints of a sequential movement
};

struct LearningSettings {
  double time_exponent = 0.1;        // Fitts' a, b
  double noise_exponent = 0.2;       // end-point SDs
  double sequential_exponent = 1.2;  // sequential probability
};

// Four-channel strategy: what the person does with the joints (the envelopes are participant_emg).
struct FourChannelStrategySettings {
  double peak_speed_fraction = 0.8;  // of v_max: stays below U_high, so no accidental switch
  double relax_s = 2.0;              // relax between the joints (back to rotation); day 1, E = 0
  double skip_fraction = 0.5;        // a joint whose error is below this · radius is left alone
};

struct ParticipantSettings {
  double reaction_time_mean_s = 0.25;
  double reaction_time_sd_s = 0.05;
  double reaction_time_min_s = 0.15;
  double click_to_move_s = 0.1;  // IMU: from the activation click to the forearm moving
  double verification_s = 0.2;   // judging the end point before a correction
  DeviceMotorSettings mouse{{0.25, 0.20}, 0.06, 0.04, 0.1, 0.12};
  DeviceMotorSettings imu{{0.55, 0.50}, 0.08, 0.05, 0.1, 0.15};
  DeviceMotorSettings emg4{{0.70, 0.50}, 0.24, 0.0, 0.1, 0.2};
  TaskStrategySettings cursor{0.05, 1.0, 1.0, 0.1};
  TaskStrategySettings prosthesis{0.7, 1.2, 1.5, 0.4};
  TaskStrategySettings single_dof{0.0, 0.6, 0.7, 0.0};
  LearningSettings learning;
  FourChannelStrategySettings four_channel;
  ParticipantEmgSettings emg;
  ParticipantTremorSettings tremor;
  // The person's group (not in the file: forearm-participant --group), and both groups' settings.
  ParticipantGroup group = ParticipantGroup::kAbleBodied;
  GroupSettings able_bodied{0.0, 0.0, 1.0};
  GroupSettings prosthesis_user{10.0, 0.0, 1.15};
};

const GroupSettings& group_settings(const ParticipantSettings& settings, ParticipantGroup group);
inline const GroupSettings& group_settings(const ParticipantSettings& settings) {
  return group_settings(settings, settings.group);
}

// Throws std::invalid_argument naming the bad field ("participant: imu.fitts_a_s must be >= 0", the
// file's names).
void validate(const ParticipantSettings& settings);

const DeviceMotorSettings& device_motor(const ParticipantSettings& settings, TacDevice device);
const TaskStrategySettings& task_strategy(const ParticipantSettings& settings, TacTask task);

// The parameters in effect on a training day (day ≥ 1; day 1 is the settings as given).
struct EffectiveMotor {
  FittsLaw fitts;
  double endpoint_sd_along = 0;
  double endpoint_sd_across = 0;
  double duration_sd = 0;
  double min_duration_s = 0;
  double sequential_probability = 0;  // 1 for four-channel control
  double segment_pause_s = 0;
  double relax_s = 0;  // four-channel: relaxing between the joints
};
// p(day) = p(1)·day^(−α) (power law of practice). Throws std::invalid_argument for day < 1.
double power_law_of_practice(double value_day1, double exponent, double day);
// The device's prior practice E of the settings' group (0 for the mouse: its parameters are
// already those of a practised user).
double prior_sessions(const ParticipantSettings& settings, TacDevice device);
// On `day` of the study the person has day + E sessions of practice with the device: a, b, the
// end-point SDs and the four-channel relax time follow p(1)·(day + E)^(−α) (relax with the time
// exponent: it is a motor time like a and b), the mouse's a, b also the group's mouse_time_factor.
EffectiveMotor effective_motor(const ParticipantSettings& settings, TacDevice device, TacTask task,
                               double day);

}  // namespace forearm

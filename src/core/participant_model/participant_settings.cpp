#include "participant_model/participant_settings.hpp"

#include "common/enum_names.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {

namespace {

void need(bool ok, const std::string& field, const char* what) {
  if (!ok) throw std::invalid_argument("participant: " + field + " " + what);
}

void validate_motor(const DeviceMotorSettings& m, const std::string& name) {
  need(m.fitts.a_s >= 0.0, name + ".fitts_a_s", "must be >= 0");
  need(m.fitts.b_s_per_bit > 0.0, name + ".fitts_b_s_per_bit", "must be > 0");
  need(m.endpoint_sd_along >= 0.0 && m.endpoint_sd_along < 1.0, name + ".endpoint_sd_along",
       "must be in [0, 1)");
  need(m.endpoint_sd_across >= 0.0 && m.endpoint_sd_across < 1.0, name + ".endpoint_sd_across",
       "must be in [0, 1)");
  need(m.duration_sd >= 0.0 && m.duration_sd < 0.5, name + ".duration_sd", "must be in [0, 0.5)");
  need(m.min_duration_s > 0.0, name + ".min_duration_s", "must be > 0");
}

void validate_task(const TaskStrategySettings& t, const std::string& name) {
  need(t.sequential_probability >= 0.0 && t.sequential_probability <= 1.0,
       name + ".sequential_probability", "must be in [0, 1]");
  need(t.time_factor > 0.0, name + ".time_factor", "must be > 0");
  need(t.noise_factor > 0.0, name + ".noise_factor", "must be > 0");
  need(t.segment_pause_s >= 0.0, name + ".segment_pause_s", "must be >= 0");
}

void validate_group(const GroupSettings& g, const std::string& name) {
  need(g.emg4_prior_sessions >= 0.0, name + ".emg4_prior_sessions", "must be >= 0");
  need(g.imu_prior_sessions >= 0.0, name + ".imu_prior_sessions", "must be >= 0");
  need(g.mouse_time_factor > 0.0, name + ".mouse_time_factor", "must be > 0");
}

}  // namespace

constexpr EnumNames<ParticipantGroup, 2> kParticipantGroupTable{
    {{ParticipantGroup::kAbleBodied, "able-bodied"},
     {ParticipantGroup::kProsthesisUser, "prosthesis-user"}}};

const char* to_string(ParticipantGroup group) { return enum_name(kParticipantGroupTable, group); }

ParticipantGroup parse_participant_group(const std::string& name) {
  if (const std::optional<ParticipantGroup> g = enum_from_name(kParticipantGroupTable, name))
    return *g;
  throw std::invalid_argument("participant group '" + name + "': expected one of " +
                              enum_name_list(kParticipantGroupTable));
}

const GroupSettings& group_settings(const ParticipantSettings& s, ParticipantGroup group) {
  return group == ParticipantGroup::kProsthesisUser ? s.prosthesis_user : s.able_bodied;
}

void validate(const ParticipantSettings& s) {
  need(s.reaction_time_mean_s > 0.0, "reaction_time_mean_s", "must be > 0");
  need(s.reaction_time_sd_s >= 0.0, "reaction_time_sd_s", "must be >= 0");
  need(s.reaction_time_min_s >= 0.0 && s.reaction_time_min_s <= s.reaction_time_mean_s,
       "reaction_time_min_s", "must be in [0, reaction_time_mean_s]");
  need(s.click_to_move_s >= 0.0, "click_to_move_s", "must be >= 0");
  need(s.verification_s > 0.0, "verification_s", "must be > 0");
  validate_motor(s.mouse, "mouse");
  validate_motor(s.imu, "imu");
  validate_motor(s.emg4, "emg4");
  validate_task(s.cursor, "cursor");
  validate_task(s.prosthesis, "prosthesis");
  validate_task(s.single_dof, "single_dof");
  need(s.learning.time_exponent >= 0.0, "learning.time_exponent", "must be >= 0");
  need(s.learning.noise_exponent >= 0.0, "learning.noise_exponent", "must be >= 0");
  need(s.learning.sequential_exponent >= 0.0, "learning.sequential_exponent", "must be >= 0");
  need(s.four_channel.peak_speed_fraction > 0.0 && s.four_channel.peak_speed_fraction < 1.0,
       "four_channel.peak_speed_fraction", "must be in (0, 1) (at 1 the channel reaches U_high)");
  need(s.four_channel.relax_s > 0.0, "four_channel.relax_s", "must be > 0");
  need(s.four_channel.skip_fraction > 0.0 && s.four_channel.skip_fraction < 0.7,
       "four_channel.skip_fraction",
       "must be in (0, 0.7) (above 1/√2 a miss could leave both joints alone)");
  need(s.tremor.rms_rad >= 0.0, "tremor.rms_rad", "must be >= 0");
  need(s.tremor.freq_min_hz > 0.0 && s.tremor.freq_max_hz >= s.tremor.freq_min_hz,
       "tremor.freq_max_hz", "must be >= tremor.freq_min_hz > 0");
  validate(s.emg);  // names its fields "emg.…"
  need(s.group == ParticipantGroup::kAbleBodied || s.group == ParticipantGroup::kProsthesisUser,
       "group", "must be able-bodied or prosthesis-user");
  validate_group(s.able_bodied, "groups.able-bodied");
  validate_group(s.prosthesis_user, "groups.prosthesis-user");
}

const DeviceMotorSettings& device_motor(const ParticipantSettings& s, TacDevice d) {
  switch (d) {
    case TacDevice::kMouse:
      return s.mouse;
    case TacDevice::kEmg4:
      return s.emg4;
    case TacDevice::kImu:
      break;
  }
  return s.imu;
}

const TaskStrategySettings& task_strategy(const ParticipantSettings& s, TacTask t) {
  switch (t) {
    case TacTask::kProsthesis:
      return s.prosthesis;
    case TacTask::kSingleDof:
      return s.single_dof;
    case TacTask::kCursor:
      break;
  }
  return s.cursor;
}

double power_law_of_practice(double value_day1, double exponent, double day) {
  if (!(day >= 1.0)) throw std::invalid_argument("participant: day must be >= 1");
  return value_day1 * std::pow(day, -exponent);
}

double prior_sessions(const ParticipantSettings& s, TacDevice device) {
  const GroupSettings& g = group_settings(s);
  switch (device) {
    case TacDevice::kEmg4:
      return g.emg4_prior_sessions;
    case TacDevice::kImu:
      return g.imu_prior_sessions;
    case TacDevice::kMouse:
      break;
  }
  return 0.0;
}

EffectiveMotor effective_motor(const ParticipantSettings& s, TacDevice device, TacTask task,
                               double day) {
  if (!(day >= 1.0)) throw std::invalid_argument("participant: day must be >= 1");
  const DeviceMotorSettings& m = device_motor(s, device);
  const TaskStrategySettings& t = task_strategy(s, task);
  const LearningSettings& l = s.learning;
  // Newell & Rosenbloom's N + E: the sessions of practice with this device so far.
  const double practice = day + prior_sessions(s, device);
  const double time =
      t.time_factor * (device == TacDevice::kMouse ? group_settings(s).mouse_time_factor : 1.0);
  EffectiveMotor e;
  e.fitts.a_s = time * power_law_of_practice(m.fitts.a_s, l.time_exponent, practice);
  e.fitts.b_s_per_bit =
      time * power_law_of_practice(m.fitts.b_s_per_bit, l.time_exponent, practice);
  e.endpoint_sd_along =
      t.noise_factor * power_law_of_practice(m.endpoint_sd_along, l.noise_exponent, practice);
  e.endpoint_sd_across =
      t.noise_factor * power_law_of_practice(m.endpoint_sd_across, l.noise_exponent, practice);
  e.duration_sd = m.duration_sd;
  e.min_duration_s = m.min_duration_s;
  // Four-channel control moves one joint at a time by construction (§3.2), whatever the day.
  e.sequential_probability =
      device == TacDevice::kEmg4
          ? 1.0
          : power_law_of_practice(t.sequential_probability, l.sequential_exponent, practice);
  e.segment_pause_s = t.segment_pause_s;
  e.relax_s = power_law_of_practice(s.four_channel.relax_s, l.time_exponent, practice);
  return e;
}

}  // namespace forearm

#include "participant_model/participant_study.hpp"

#include "participant_model/participant_random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm {

namespace {

int64_t to_utime(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

// The device between the person and the trial: set-point from intent (see header).
class Plant {
 public:
  Plant(const ParticipantSettings& participant, const StudyPlantSettings& plant, TacDevice device,
        bool single_dof, uint64_t seed)
      : p_(participant), s_(plant), device_(device), single_dof_(single_dof), rng_(seed) {
    s_.four_channel.second_mode_enabled = !single_dof;
    s_.orientation.rotation_only = single_dof;
    tremor_ = tremor_begin(p_.tremor, rng_);
  }

  // A new trial: the set-point at its home (the start configuration, or where it is).
  void begin_trial(const TrialTarget& target, const Vec2& intent) {
    if (target.has_start) phi_ = target.start_rad;
    home_ = phi_;
    intent_at_show_ = intent;
    // Control is off between trials, so the person brings the forearm back to a comfortable
    // pose: the forearm's angles count from the intent at the trial's start.
    forearm_ref_ = intent;
    active_ = false;
    started_ = false;
    fc_ = FourChannelState{};
  }

  bool control_active() const { return active_; }
  const Vec2& setpoint() const { return phi_; }

  // One sample at t with what the person does; returns the attempt-start condition.
  bool step(const ParticipantOutput& out, double t, double dt) {
    switch (device_) {
      case TacDevice::kMouse: {
        phi_ = clamp_to_limits(home_ + out.intent_rad - intent_at_show_, s_.orientation.limits);
        if (single_dof_) phi_.y() = 0.0;
        return false;  // the trial's first-movement rule starts the attempt
      }
      case TacDevice::kImu: {
        const Quat q_now = forearm_now(out.intent_rad, t);
        if (out.click && !active_) {
          active_ = true;
          activation_ = {q_now, phi_};
        }
        if (active_)
          phi_ = orientation_setpoint(s_.orientation, Quat::Identity(), activation_, q_now);
        return active_;
      }
      case TacDevice::kEmg4: {
        const EmgEnvelopes u = emg_envelopes(p_.emg, s_.four_channel, out.emg, rng_);
        const FourChannelOutput o = four_channel_step(s_.four_channel, fc_, t, u.u1_v, u.u2_v);
        if (o.velocity_rad_s != 0.0) started_ = true;
        phi_[o.joint] += o.velocity_rad_s * dt;
        if (single_dof_) phi_.y() = 0.0;
        phi_ = clamp_to_limits(phi_, s_.orientation.limits);
        return started_;
      }
    }
    return false;
  }

 private:
  // The forearm: the intent through the person's internal model, plus tremor; the control law
  // only uses the rotation since activation.
  Quat forearm_now(const Vec2& intent, double t) const {
    ForearmAngles a = forearm_angles_for_intent(intent - forearm_ref_, s_.orientation.gain);
    const ForearmAngles tremor = tremor_at(p_.tremor, tremor_, t);
    a.yaw_rad += tremor.yaw_rad;
    a.pitch_rad += tremor.pitch_rad;
    return forearm_rotation(a);
  }

  const ParticipantSettings& p_;
  StudyPlantSettings s_;
  TacDevice device_;
  bool single_dof_;
  std::mt19937_64 rng_;
  TremorState tremor_;
  Vec2 phi_ = Vec2::Zero();
  Vec2 home_ = Vec2::Zero();
  Vec2 intent_at_show_ = Vec2::Zero();
  Vec2 forearm_ref_ = Vec2::Zero();
  bool active_ = false;
  bool started_ = false;
  Activation activation_;
  FourChannelState fc_;
};

}  // namespace

SimulatedBlock simulate_block(const ParticipantSettings& participant,
                              const StudyPlantSettings& plant_settings, const TacSchedule& schedule,
                              TacDevice device, double day, uint64_t seed) {
  if (!(plant_settings.sample_rate_hz > 0.0))
    throw std::invalid_argument("study: sample_rate_hz must be > 0");
  if (!(plant_settings.interval_s >= 0.0))
    throw std::invalid_argument("study: interval_s must be >= 0");
  validate(plant_settings.four_channel);
  if (!(participant.emg.baseline_v < plant_settings.four_channel.u_on_v))
    throw std::invalid_argument(
        "study: participant emg.baseline_v must be below the control's u_on_v");
  if (device == TacDevice::kMouse && schedule.task == TacTask::kProsthesis)
    throw std::invalid_argument("study: the prosthesis task has no mouse block (Table 5.1)");

  SimulatedBlock block;
  block.device = device;
  block.task = schedule.task;
  block.day = day;
  ParticipantBlock pb;
  pb.device = device;
  pb.task = schedule.task;
  pb.day = day;
  pb.v_max_rad_s = plant_settings.four_channel.v_max_rad_s;
  ParticipantState person = participant_begin(participant, pb, participant_seed(seed, 0));
  Plant plant(participant, plant_settings, device, schedule.task == TacTask::kSingleDof,
              participant_seed(seed, 1));
  const TrialConfig config = trial_config(schedule, plant_settings.metrics,
                                          /*start_on_first_movement=*/device == TacDevice::kMouse);
  const double dt = 1.0 / plant_settings.sample_rate_hz;
  // A hard stop well past the timeout, in case a trial never ends.
  const int max_samples = static_cast<int>(std::ceil((schedule.timeout_s + 5.0) / dt));

  double t = 0.0;
  int64_t key = 0;
  for (size_t r = 0; r < schedule.runs.size(); ++r) {
    for (size_t i = 0; i < schedule.runs[r].targets.size(); ++i) {
      const ScheduledTarget& scheduled = schedule.runs[r].targets[i];
      const TrialTarget target = trial_target(scheduled);
      plant.begin_trial(target, person.intent);
      TrialState trial = trial_begin(to_utime(t));
      ParticipantView view;
      view.target_shown = true;
      view.target_key = ++key;
      view.target = target.circle;
      for (int k = 0; k < max_samples && !trial_finished(trial); ++k) {
        t += dt;
        view.setpoint_rad = plant.setpoint();
        view.control_active = plant.control_active();
        const ParticipantOutput out = participant_step(participant, person, view, t);
        TrialInput input;
        input.start = plant.step(out, t, dt);
        input.utime = to_utime(t);
        input.phi_rad = plant.setpoint();
        trial_step(trial, target, config, input);
      }
      if (!trial_finished(trial)) trial_abort(trial, to_utime(t));
      const int index = static_cast<int>(block.records.size());
      for (size_t m = 0; m < person.movement_durations_s.size(); ++m)
        block.submovements.push_back({index, m == 0, person.movement_amplitudes[m],
                                      2.0 * target.circle.radius, person.movement_durations_s[m]});
      block.records.push_back(make_trial_record(static_cast<int>(r) + 1, static_cast<int>(i) + 1,
                                                scheduled, trial, config));
      // The interval: no target; the person relaxes and waits.
      ParticipantView idle;
      idle.setpoint_rad = plant.setpoint();
      participant_step(participant, person, idle, t);
      t += plant_settings.interval_s;
    }
  }
  block.summary = summarize_runs(block.records).back();
  return block;
}

std::vector<GroupStudyCell> simulate_group_study(const ParticipantSettings& population,
                                                 const StudyPlantSettings& plant,
                                                 const GroupStudyDesign& d) {
  if (d.able_bodied < 0 || d.prosthesis_users < 0 || d.single_dof < 0)
    throw std::invalid_argument("study: group sizes must be >= 0");
  validate(d.spread);
  struct Block {
    TacTask task;
    TacDevice device;
  };
  const Block two_dof[] = {{TacTask::kCursor, TacDevice::kMouse},
                           {TacTask::kCursor, TacDevice::kImu},
                           {TacTask::kCursor, TacDevice::kEmg4},
                           {TacTask::kProsthesis, TacDevice::kImu},
                           {TacTask::kProsthesis, TacDevice::kEmg4}};
  const Block single[] = {{TacTask::kSingleDof, TacDevice::kImu},
                          {TacTask::kSingleDof, TacDevice::kEmg4}};
  const TacSchedule cursor = generate_schedule(cursor_preset(d.schedule_seed));
  const TacSchedule prosthesis = generate_schedule(prosthesis_preset(d.schedule_seed + 1));
  const TacSchedule single_dof = generate_schedule(single_dof_preset(d.schedule_seed + 2));
  auto schedule_of = [&](TacTask t) -> const TacSchedule& {
    return t == TacTask::kProsthesis ? prosthesis : t == TacTask::kSingleDof ? single_dof : cursor;
  };

  std::vector<GroupStudyCell> cells;
  const ParticipantGroup groups[] = {ParticipantGroup::kAbleBodied,
                                     ParticipantGroup::kProsthesisUser};
  for (size_t gi = 0; gi < 2; ++gi) {
    const ParticipantGroup g = groups[gi];
    const int size = g == ParticipantGroup::kAbleBodied ? d.able_bodied : d.prosthesis_users;
    ParticipantSettings group_population = population;
    group_population.group = g;
    auto run = [&](const Block& b, int participants, double day) {
      if (participants == 0) return;
      GroupStudyCell c;
      c.task = b.task;
      c.device = b.device;
      c.group = g;
      c.day = day;
      c.participants = participants;
      std::vector<double> means;
      for (int i = 0; i < participants; ++i) {
        const uint64_t person_seed = participant_seed(d.seed, 1000 * gi + uint64_t(i));
        const ParticipantSettings person =
            individual_participant(group_population, d.spread, person_seed);
        const uint64_t block_seed =
            participant_seed(person_seed, 10 * uint64_t(b.task) + uint64_t(b.device));
        const SimulatedBlock sb =
            simulate_block(person, plant, schedule_of(b.task), b.device, day, block_seed);
        means.push_back(sb.summary.mean_completion_time_s);
        c.pe_mean += sb.summary.mean_path_efficiency / participants;
        c.completion += sb.summary.completion_rate / participants;
      }
      for (double m : means) c.ct_mean_s += m / participants;
      if (participants > 1) {
        double ss = 0;
        for (double m : means) ss += (m - c.ct_mean_s) * (m - c.ct_mean_s);
        c.ct_sd_s = std::sqrt(ss / (participants - 1));
      }
      cells.push_back(c);
    };
    for (const Block& b : two_dof) run(b, size, d.two_dof_day);
    for (const Block& b : single) run(b, std::min(size, d.single_dof), d.single_dof_day);
  }
  return cells;
}

const GroupStudyCell* find_cell(const std::vector<GroupStudyCell>& cells, TacTask task,
                                TacDevice device, ParticipantGroup group) {
  for (const GroupStudyCell& c : cells)
    if (c.task == task && c.device == device && c.group == group) return &c;
  return nullptr;
}

std::string group_study_csv(const std::vector<GroupStudyCell>& cells) {
  std::string out = "task,device,group,day,participants,ct_mean_s,ct_sd_s,pe_mean,completion\n";
  char line[256];
  for (const GroupStudyCell& c : cells) {
    std::snprintf(line, sizeof line, "%s,%s,%s,%.17g,%d,%.17g,%.17g,%.17g,%.17g\n",
                  to_string(c.task), to_string(c.device), to_string(c.group), c.day, c.participants,
                  c.ct_mean_s, c.ct_sd_s, c.pe_mean, c.completion);
    out += line;
  }
  return out;
}

}  // namespace forearm

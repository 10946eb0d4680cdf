#include "participant_model/participant_model.hpp"

#include "common/enum_names.hpp"

#include "participant_model/participant_random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace forearm {

constexpr EnumNames<ParticipantPhase, 6> kParticipantPhaseNames{
    {{ParticipantPhase::kIdle, "idle"},
     {ParticipantPhase::kReacting, "reacting"},
     {ParticipantPhase::kClicking, "clicking"},
     {ParticipantPhase::kMoving, "moving"},
     {ParticipantPhase::kVerifying, "verifying"},
     {ParticipantPhase::kHolding, "holding"}}};

const char* to_string(ParticipantPhase phase) { return enum_name(kParticipantPhaseNames, phase); }

namespace {

Vec2 mask(const Vec2& v, PlanAxis axis) {
  switch (axis) {
    case PlanAxis::kRotation:
      return Vec2(v.x(), 0.0);
    case PlanAxis::kFlexion:
      return Vec2(0.0, v.y());
    case PlanAxis::kBoth:
      break;
  }
  return v;
}

int sign_of(double x) { return x < 0.0 ? -1 : 1; }

void begin_step(const ParticipantSettings& s, ParticipantState& st, const ParticipantView& v,
                double t);

// Aim at the centre from the cursor as seen, and lay out the steps (see header).
void start_plan(const ParticipantSettings& s, ParticipantState& st, const ParticipantView& v,
                double t) {
  ++st.plans;
  st.plan.clear();
  st.plan_index = 0;
  if (inside(v.target, v.setpoint_rad)) {
    st.phase = ParticipantPhase::kHolding;
    return;
  }
  const Vec2 error = v.target.centre - v.setpoint_rad;
  if (!st.sequential) {
    st.plan.push_back({PlanStepKind::kMove, PlanAxis::kBoth, 0.0});
  } else {
    // A joint whose error alone would not take the cursor out of the target is left alone;
    // outside the circle at least one error exceeds r/√2 > skip, so something always moves.
    const double skip = s.four_channel.skip_fraction * v.target.radius;
    const bool rotate = std::abs(error.x()) > skip;
    const bool flex = std::abs(error.y()) > skip;
    const bool emg4 = st.block.device == TacDevice::kEmg4;
    if (rotate) st.plan.push_back({PlanStepKind::kMove, PlanAxis::kRotation, 0.0});
    if (rotate && flex)
      st.plan.push_back(
          emg4 ? PlanStep{PlanStepKind::kRelax, PlanAxis::kBoth, st.motor.relax_s}
               : PlanStep{PlanStepKind::kPause, PlanAxis::kBoth, st.motor.segment_pause_s});
    if (flex) {
      if (emg4)
        st.plan.push_back({PlanStepKind::kSwitchBurst, PlanAxis::kFlexion, s.emg.burst_rise_s});
      st.plan.push_back({PlanStepKind::kMove, PlanAxis::kFlexion, 0.0});
    }
    if (st.plan.empty()) st.plan.push_back({PlanStepKind::kMove, PlanAxis::kBoth, 0.0});
  }
  begin_step(s, st, v, t);
}

void begin_step(const ParticipantSettings& s, ParticipantState& st, const ParticipantView& v,
                double t) {
  while (st.plan_index < st.plan.size()) {
    const PlanStep& step = st.plan[st.plan_index];
    st.step_start_s = t;
    st.phase = ParticipantPhase::kMoving;
    if (step.kind != PlanStepKind::kMove) {
      if (step.kind == PlanStepKind::kSwitchBurst)
        st.direction = sign_of(v.target.centre.y() - v.setpoint_rad.y());
      st.phase_end_s = t + step.duration_s;
      return;
    }
    const Vec2 planned = mask(v.target.centre - v.setpoint_rad, step.axis);
    const double distance = planned.norm();
    if (!(distance > 0.0)) {  // nothing to do on this joint any more
      ++st.plan_index;
      continue;
    }
    const EffectiveMotor& m = st.motor;
    const double n_t = participant_normal(st.rng);
    double duration = fitts_movement_time_s(m.fitts, distance, 2.0 * v.target.radius) *
                      (1.0 + m.duration_sd * n_t);
    duration = std::max(duration, m.min_duration_s);
    const bool emg4 = st.block.device == TacDevice::kEmg4;
    if (emg4) {
      // Velocity control: the peak speed 1.875·D/T must stay below the fraction of v_max the
      // person allows themselves (above U_high the channel would switch the mode, §3.2).
      duration =
          std::max(duration, kMinimumJerkPeakSpeedFactor * distance /
                                 (s.four_channel.peak_speed_fraction * st.block.v_max_rad_s));
    }
    const double n_along = participant_normal(st.rng);
    const double n_across = participant_normal(st.rng);
    // One joint under velocity control cannot stray across: only the along noise applies.
    const double across = emg4 && step.axis != PlanAxis::kBoth ? 0.0 : m.endpoint_sd_across;
    Vec2 displacement = noisy_displacement(planned, m.endpoint_sd_along, across, n_along, n_across);
    if (emg4) displacement = mask(displacement, step.axis);
    st.movement = {t, duration, st.intent, st.intent + displacement};
    st.direction = sign_of(step.axis == PlanAxis::kFlexion ? displacement.y() : displacement.x());
    st.phase_end_s = t + duration;
    ++st.submovements;
    st.movement_durations_s.push_back(duration);
    st.movement_amplitudes.push_back(distance);
    return;
  }
  st.phase = ParticipantPhase::kVerifying;
  st.phase_end_s = t + s.verification_s;
}

void new_target(ParticipantState& st, const ParticipantSettings& s, const ParticipantView& v,
                double t) {
  st.have_target = true;
  st.target_key = v.target_key;
  st.phase = ParticipantPhase::kReacting;
  const double rt = s.reaction_time_mean_s + s.reaction_time_sd_s * participant_normal(st.rng);
  st.phase_end_s = t + std::max(s.reaction_time_min_s, rt);
  st.sequential = participant_uniform(st.rng) < st.motor.sequential_probability;
  st.plan.clear();
  st.plan_index = 0;
  st.submovements = 0;
  st.plans = 0;
  st.movement_durations_s.clear();
  st.movement_amplitudes.clear();
}

}  // namespace

ParticipantState participant_begin(const ParticipantSettings& settings,
                                   const ParticipantBlock& block, uint64_t seed,
                                   const Vec2& intent0) {
  validate(settings);
  if (!(block.v_max_rad_s > 0.0))
    throw std::invalid_argument("participant: block.v_max_rad_s must be > 0");
  ParticipantState st;
  st.block = block;
  st.motor = effective_motor(settings, block.device, block.task, block.day);  // checks the day
  st.rng.seed(seed);
  st.intent = intent0;
  return st;
}

ParticipantOutput participant_step(const ParticipantSettings& s, ParticipantState& st,
                                   const ParticipantView& v, double t) {
  ParticipantOutput out;
  if (!v.target_shown) {
    st.phase = ParticipantPhase::kIdle;
    st.have_target = false;
    st.plan.clear();
  } else if (!st.have_target || v.target_key != st.target_key) {
    new_target(st, s, v, t);
  }

  // Transitions due at t; each one either waits for a later time or moves on, so a few suffice.
  for (int guard = 0; guard < 8; ++guard) {
    const ParticipantPhase before = st.phase;
    const size_t index_before = st.plan_index;
    switch (st.phase) {
      case ParticipantPhase::kIdle:
        break;
      case ParticipantPhase::kReacting:
        if (t < st.phase_end_s) break;
        if (st.block.device == TacDevice::kImu && !v.control_active) {
          out.click = true;
          st.phase = ParticipantPhase::kClicking;
          st.phase_end_s = t + s.click_to_move_s;
        } else {
          start_plan(s, st, v, t);
        }
        break;
      case ParticipantPhase::kClicking:
        if (t >= st.phase_end_s) start_plan(s, st, v, t);
        break;
      case ParticipantPhase::kMoving:
        if (t < st.phase_end_s) break;
        if (st.plan[st.plan_index].kind == PlanStepKind::kMove) st.intent = st.movement.to;
        ++st.plan_index;
        begin_step(s, st, v, t);
        break;
      case ParticipantPhase::kVerifying:
        if (t < st.phase_end_s) break;
        if (inside(v.target, v.setpoint_rad))
          st.phase = ParticipantPhase::kHolding;
        else
          start_plan(s, st, v, t);  // a corrective submovement
        break;
      case ParticipantPhase::kHolding:
        if (!inside(v.target, v.setpoint_rad)) {
          st.phase = ParticipantPhase::kVerifying;
          st.phase_end_s = t + s.verification_s;
        }
        break;
    }
    if (st.phase == before && st.plan_index == index_before) break;
  }

  const bool attempt_under_way = st.phase == ParticipantPhase::kMoving ||
                                 st.phase == ParticipantPhase::kVerifying ||
                                 st.phase == ParticipantPhase::kHolding;
  if (st.block.device == TacDevice::kImu && attempt_under_way && !v.control_active) {
    if (st.control_lost_s < 0) {
      st.control_lost_s = t;
    } else if (t - st.control_lost_s >= kNoticeControlLostS) {
      out.click = true;
      st.control_lost_s = t;  // and again if this one is refused too
    }
  } else {
    st.control_lost_s = -1;
  }

  out.phase = st.phase;
  if (st.phase == ParticipantPhase::kMoving) {
    const PlanStep& step = st.plan[st.plan_index];
    switch (step.kind) {
      case PlanStepKind::kMove: {
        st.intent = submovement_position(st.movement, t);
        out.intent_velocity_rad_s = submovement_velocity(st.movement, t);
        out.emg.mode = EmgMode::kDrive;
        out.emg.joint = step.axis == PlanAxis::kFlexion ? 1 : 0;
        out.emg.direction = st.direction;
        out.emg.speed_rad_s =
            std::abs(step.axis == PlanAxis::kFlexion ? out.intent_velocity_rad_s.y()
                                                     : out.intent_velocity_rad_s.x());
        break;
      }
      case PlanStepKind::kSwitchBurst:
        out.emg.mode = EmgMode::kSwitchBurst;
        out.emg.joint = 1;
        out.emg.direction = st.direction;
        out.emg.elapsed_s = t - st.step_start_s;
        break;
      case PlanStepKind::kPause:
      case PlanStepKind::kRelax:
        break;
    }
  }
  out.intent_rad = st.intent;
  return out;
}

}  // namespace forearm

#include "participant/participant_node.hpp"

#include "acquisition/acquire_node.hpp"
#include "acquisition/simulated_source.hpp"
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "orientation/alignment_procedure.hpp"
#include "participant_model/participant_emg.hpp"
#include "participant_model/participant_imu.hpp"
#include "participant_model/participant_model.hpp"
#include "participant_model/participant_random.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm::participant {
namespace {

// The mouse's reach: the cursor plot's ±90° (viz/input/mouse_input.hpp), the joint limits.
constexpr double kMouseLimitRad = kPi / 2;
constexpr double kRelaxTimeConstantS = 0.4;  // the arm's drift back to neutral between trials
// The guided alignment: a deliberate movement of the whole forearm to the pose asked for.
constexpr double kAlignMoveS = 1.0;
// The tracker's status comes 5 times a second: without one for this long it has stopped asking.
constexpr double kStatusLostS = 1.5;
constexpr int kAlignNone = -1;    // not aligning
constexpr int kAlignNeutral = 2;  // done: back to neutral, then the tasks again

class ParticipantNode {
 public:
  explicit ParticipantNode(const ParticipantNodeSettings& s)
      : s_(s),
        ch_(s.bus.channels()),
        lcm_(bus::open_lcm(s.bus.lcm_url)),
        rng_(s.seed ^ 0x9e3779b97f4a7c15ull) {
    if (!(s.rate_hz >= 20 && s.rate_hz <= 2000))
      throw std::invalid_argument("--rate-hz must be in [20, 2000]");
    validate(s.person);
    bus::subscribe(*lcm_, ch_.task_state(), &ParticipantNode::on_task_state, this);
    bus::subscribe(*lcm_, ch_.setpoint(), &ParticipantNode::on_setpoint, this);
    bus::subscribe(*lcm_, ch_.control_cmd(), &ParticipantNode::on_command, this);
    begin(TacTask::kCursor);
    tremor_ = tremor_begin(s.person.tremor, rng_);
    if (s.device == TacDevice::kImu) {
      bus::subscribe(*lcm_, ch_.tracker_status(), &ParticipantNode::on_tracker_status, this);
      const double tremor = tremor_rate_rms(s.person.tremor, tremor_);
      const double still = AlignmentProcedureSettings{}.still_rms_rad_s;
      if (tremor > 0.8 * still)
        std::fprintf(stderr,
                     "forearm-participant: warning: this person's tremor (%.1f deg/s RMS) is near "
                     "or above the "
                     "guided alignment's stillness limit (%.1f deg/s): the tracker may never "
                     "capture a pose\n",
                     rad_to_deg(tremor), rad_to_deg(still));
    }
  }

  // IMU control: the person's forearm moves a simulated IMU (forearm-acquire's simulator and node,
  // in this process): before each sample the model steps and the forearm's pose is appended to
  // the simulator's motion. The click goes out as a CONTROL_CMD ACTIVATE.
  ParticipantNodeReport run_imu() {
    SimulatedImuSettings imu;
    imu.rate_hz = s_.rate_hz;
    imu.seed = s_.seed;
    apply_imu_preset(imu, s_.imu_preset);
    imu.motion.name = "participant";  // no keyframes yet: the forearm horizontal, at rest
    SimulatedSourceSettings src;
    src.duration_s = s_.duration_s;
    src.before_sample = [this](double t_s, SimulatedImu& sim) { step_forearm(t_s, sim); };
    SimulatedSource source(imu, src);
    AcquireNodeSettings a;
    a.bus = s_.bus;
    a.motion_name = "participant";
    run_acquire_node(a, source);  // until SIGINT/SIGTERM, or the task runner says done (below)
    return report_;
  }

  ParticipantNodeReport run() {
    const int64_t period_ns = std::llround(1e9 / s_.rate_hz);
    const int64_t start_ns = bus::monotonic_ns();
    int64_t next_ns = start_ns;
    while (!bus::shutdown_requested()) {
      const int64_t now_ns = bus::monotonic_ns();
      if (s_.duration_s > 0 && now_ns - start_ns > std::llround(s_.duration_s * 1e9)) break;
      if (s_.exit_when_done && done_) break;
      if (now_ns >= next_ns) {
        step(double(now_ns - start_ns) * 1e-9, now_ns);
        next_ns += period_ns;
        if (next_ns < now_ns) next_ns = now_ns + period_ns;  // fell behind: no burst
      }
      const int64_t wait_ms = std::max<int64_t>(0, (next_ns - bus::monotonic_ns()) / 1000000);
      lcm_->handleTimeout(int(std::min<int64_t>(wait_ms, 5)));
    }
    return report_;
  }

 private:
  void begin(TacTask task) {
    ParticipantBlock b;
    b.device = s_.device;
    b.task = task;
    b.day = s_.day;
    b.v_max_rad_s = s_.four_channel.v_max_rad_s;
    person_ = participant_begin(s_.person, b, s_.seed + uint64_t(blocks_++), person_.intent);
    task_ = task;
  }

  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    if (m->phase == task_state_t::PHASE_DONE) done_ = true;
    if (m->task == "none") return;
    const TacTask task = parse_tac_task(m->task);
    if (task != task_) begin(task);
    const bool shown = m->phase == task_state_t::PHASE_WAITING ||
                       m->phase == task_state_t::PHASE_RUNNING ||
                       m->phase == task_state_t::PHASE_IN_TARGET;
    // A prosthesis trial is shown only once the hand is at its start: before that the person
    // waits. Once there, the trial stays shown while the hand moves away from the start (the
    // person's own movement must not hide it again).
    const int64_t key = int64_t(m->run) * 100000 + m->trial;
    if (key != view_.target_key) {
      view_.target_key = key;
      reached_start_ = false;
    }
    if (task != TacTask::kProsthesis ||
        std::hypot(seen_.x() - m->start_rad[0], seen_.y() - m->start_rad[1]) < 1e-3)
      reached_start_ = true;
    view_.target_shown = shown && reached_start_;
    if (view_.target_shown && key != counted_key_) {
      counted_key_ = key;
      ++report_.targets_seen;
    }
    view_.target = TargetCircle{Vec2(m->target_rad[0], m->target_rad[1]), m->target_radius_rad};
    single_dof_ = task == TacTask::kSingleDof;
  }

  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    // The mouse sees its own cursor; the control schemes see the tracker's set-point.
    const bool mine = m->source == kMouseSource;
    const int8_t mode = s_.device == TacDevice::kEmg4 ? int8_t(setpoint_t::MODE_FOUR_CHANNEL_EMG)
                                                      : int8_t(setpoint_t::MODE_IMU_ORIENTATION);
    if (s_.device == TacDevice::kMouse ? !mine : m->mode != mode) return;
    seen_ = Vec2(m->phi_rad[0], m->phi_rad[1]);
    control_active_ = m->active;
  }

  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    if (m->command != control_cmd_t::SET_SETPOINT || s_.device != TacDevice::kMouse) return;
    const Vec2 start(m->setpoint_rad[0], m->setpoint_rad[1]);
    if (start.allFinite()) offset_ = start - person_.intent;  // like the viz's mouse (viz_node.cpp)
  }

  // The tracker asking for the guided alignment (STATE_ALIGNING, step_done: the pose next).
  void on_tracker_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    tracker_aligning_ = m->state == tracker_status_t::STATE_ALIGNING;
    tracker_align_step_ = std::clamp(int(m->step_done), 0, 1);
    status_t_s_ = now_s_;
  }

  double reaction_time() {
    const ParticipantSettings& p = s_.person;
    return std::max(p.reaction_time_min_s,
                    p.reaction_time_mean_s + p.reaction_time_sd_s * participant_normal(rng_));
  }

  // The guided alignment as a person does it (participant_imu.hpp, alignment_pose): on seeing the
  // tracker ask for a pose, after a reaction time, a minimum-jerk movement of kAlignMoveS to it,
  // then holding it (with the usual tremor, added by the caller) until the tracker asks for the
  // next; when it stops asking (accepted, refused or cancelled), back to neutral the same way.
  // A refused alignment is tried again only when the tracker asks again (a new ALIGN_START).
  // Returns whether the alignment has the forearm (the tasks wait meanwhile).
  bool step_alignment(double t_s) {
    const bool asking = tracker_aligning_ && t_s - status_t_s_ < kStatusLostS;
    const int want = asking                      ? tracker_align_step_
                     : align_goal_ == kAlignNone ? kAlignNone
                                                 : kAlignNeutral;
    if (want != align_goal_) {
      align_goal_ = want;
      align_react_at_s_ = t_s + reaction_time();
      align_moving_ = false;
    }
    if (align_goal_ == kAlignNone) return false;
    if (!align_moving_ && t_s >= align_react_at_s_) {
      align_move_ = ForearmMove{arm_, alignment_pose(align_goal_), t_s, kAlignMoveS};
      align_moving_ = true;
    }
    if (align_moving_) arm_ = forearm_move_at(align_move_, t_s);
    if (align_goal_ == kAlignNeutral && align_moving_ &&
        t_s >= align_move_.start_s + align_move_.duration_s)
      align_goal_ = kAlignNone;  // back at neutral: the tasks may have the forearm again
    driving_ = false;
    return true;
  }

  void step(double t_s, int64_t now_ns) {
    view_.setpoint_rad = seen_;
    view_.control_active = control_active_;
    const ParticipantOutput out = participant_step(s_.person, person_, view_, t_s);
    ++report_.steps;
    if (s_.device == TacDevice::kMouse)
      publish_mouse(out);
    else
      publish_emg(out, now_ns);
  }

  void step_forearm(double t_s, SimulatedImu& sim) {
    now_s_ = t_s;
    while (lcm_->handleTimeout(0) > 0) {}
    if (s_.exit_when_done && done_) bus::shutdown_flag().store(true);  // ends run_acquire_node
    view_.setpoint_rad = seen_;
    view_.control_active = control_active_;
    const ParticipantOutput out = participant_step(s_.person, person_, view_, t_s);
    ++report_.steps;
    const bool aligning = step_alignment(t_s);
    if (out.click && !aligning) publish_click();
    const double dt = last_t_s_ < 0 ? 0.0 : t_s - last_t_s_;
    last_t_s_ = t_s;
    if (aligning) {
      // The alignment has the forearm (step_alignment moved arm_).
    } else if (control_active_ && view_.target_shown) {
      // Control follows the forearm from the activation on (eq. 5.21): the arm moves by the
      // intended change since then, through the person's internal model of the gain.
      if (!driving_) {
        driving_ = true;
        arm_at_activation_ = arm_;
        intent_at_activation_ = out.intent_rad;
      }
      const ForearmAngles d =
          forearm_angles_for_intent(out.intent_rad - intent_at_activation_, s_.gain);
      arm_ = {arm_at_activation_.yaw_rad + d.yaw_rad, arm_at_activation_.pitch_rad + d.pitch_rad};
    } else {
      // Control off (between trials): the arm drifts back towards neutral, as people do,
      // so that the angles do not wander over a session; the set-point does not move.
      driving_ = false;
      const double f = std::exp(-dt / kRelaxTimeConstantS);
      arm_ = {arm_.yaw_rad * f, arm_.pitch_rad * f};
    }
    const ForearmAngles tremor = tremor_at(s_.person.tremor, tremor_, t_s);
    MotionKeyframe k;
    k.t_s = t_s;
    k.yaw_rad = arm_.yaw_rad + tremor.yaw_rad;
    k.pitch_rad = arm_.pitch_rad + tremor.pitch_rad;
    sim.extend_motion(k);
  }

  void publish_click() {
    control_cmd_t c{};
    c.utime = bus::host_utime();
    c.seq = click_seq_++;
    c.command = control_cmd_t::ACTIVATE;
    c.source = kClickSource;
    lcm_->publish(ch_.control_cmd(), &c);
    ++report_.published;
  }

  void publish_mouse(const ParticipantOutput& out) {
    Vec2 phi = (out.intent_rad + offset_).cwiseMax(-kMouseLimitRad).cwiseMin(kMouseLimitRad);
    if (single_dof_) phi.y() = 0;  // as the viz's mouse does (§5.5.2)
    setpoint_t m{};
    m.utime = bus::host_utime();
    m.seq = seq_++;
    m.sample_utime = m.utime;
    m.sample_seq = m.seq;
    m.phi_rad[0] = phi.x();
    m.phi_rad[1] = phi.y();
    m.active = true;
    m.mode = setpoint_t::MODE_MOUSE;
    m.dof = single_dof_ ? int8_t(setpoint_t::DOF_ROTATION_ONLY) : int8_t(setpoint_t::DOF_BOTH);
    m.source = kMouseSource;
    lcm_->publish(ch_.setpoint(), &m);
    seen_ = phi;  // the person sees the cursor move at once
    ++report_.published;
  }

  void publish_emg(const ParticipantOutput& out, int64_t now_ns) {
    const EmgEnvelopes u = emg_envelopes(s_.person.emg, s_.four_channel, out.emg, rng_);
    emg_sample_t m{};
    m.utime = bus::host_utime();
    m.seq = seq_++;
    m.device_time_us = now_ns / 1000;
    m.device_id = kEmgDeviceId;
    m.num_channels = 2;
    m.envelope_v = {u.u1_v, u.u2_v};
    m.flags = emg_sample_t::FLAG_SIMULATED;
    lcm_->publish(ch_.emg(), &m);
    ++report_.published;
  }

  ParticipantNodeSettings s_;
  bus::Channels ch_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::mt19937_64 rng_;
  ParticipantState person_;
  ParticipantView view_;
  TacTask task_ = TacTask::kCursor;
  int blocks_ = 0;
  bool single_dof_ = false;
  bool reached_start_ = false;  // the current trial's hand has been at its start
  int64_t counted_key_ = -1;
  bool done_ = false;
  TremorState tremor_;
  ForearmAngles arm_, arm_at_activation_;
  Vec2 intent_at_activation_ = Vec2::Zero();
  bool driving_ = false;
  // The guided alignment (step_alignment).
  bool tracker_aligning_ = false;
  int tracker_align_step_ = 0;
  double now_s_ = 0.0, status_t_s_ = -1e9;
  int align_goal_ = kAlignNone;
  double align_react_at_s_ = 0.0;
  bool align_moving_ = false;
  ForearmMove align_move_;
  double last_t_s_ = -1.0;
  int64_t click_seq_ = 0;
  Vec2 seen_ = Vec2::Zero();
  Vec2 offset_ = Vec2::Zero();
  bool control_active_ = false;
  int64_t seq_ = 0;
  ParticipantNodeReport report_;
};

}  // namespace

ParticipantNodeReport run_participant_node(const ParticipantNodeSettings& settings) {
  ParticipantNode node(settings);
  return settings.device == TacDevice::kImu ? node.run_imu() : node.run();
}

}  // namespace forearm::participant

#include "task/task_node.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "bus/task_commands.hpp"
#include "task/task_messages.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <cstdio>
#include <stdexcept>

namespace forearm::task {
namespace {

class TaskNode {
 public:
  explicit TaskNode(const TaskNodeSettings& s)
      : settings_(s),
        channels_(s.bus.channels()),
        lcm_(bus::open_lcm(s.bus.lcm_url)),
        runner_(s.schedule, s.runner),
        schedule_id_(schedule_id(s.schedule)),
        info_(with_device(s.info, s.runner.device)),
        writer_(s.results_dir, info_, s.schedule, s.runner.metrics) {
    bus::subscribe(*lcm_, channels_.setpoint(), &TaskNode::on_setpoint, this);
    bus::subscribe(*lcm_, channels_.control_cmd(), &TaskNode::on_command, this);
  }

  TaskNodeReport run() {
    const int64_t start = bus::host_utime();
    const int64_t state_period_us = std::llround(1e6 / settings_.state_rate_hz);
    if (settings_.training) {
      training_writer_.emplace(writer_.dir(), info_, settings_.schedule.task);
      act(runner_.begin_training(start, settings_.training_list));
    } else if (settings_.autostart) {
      act(runner_.start(start));
    }
    int64_t done_since = -1;
    while (!bus::shutdown_requested()) {
      lcm_->handleTimeout(5);
      const int64_t now = bus::host_utime();
      act(runner_.tick(now));
      if (settings_.duration_s > 0 && now - start > std::llround(settings_.duration_s * 1e6)) break;
      if (now - last_state_utime_ >= state_period_us) publish_state(now);
      if (runner_.done()) {
        if (done_since < 0) done_since = now;
        if (now - done_since >= std::llround(settings_.linger_s * 1e6)) break;
      }
    }
    report_.done = runner_.done() && !stopped_early_;
    if (!runner_.done()) act(runner_.abort(bus::host_utime()));
    finish_training();
    publish_state(bus::host_utime());
    report_.results_dir = writer_.dir();
    return report_;
  }

 private:
  static TacSessionInfo with_device(TacSessionInfo info, TacDevice device) {
    info.device = to_string(device);
    return info;
  }

  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    // One device at a time: the mouse's set-points when it is the device, else the tracker's.
    const bool from_mouse = m->mode == setpoint_t::MODE_MOUSE;
    if (from_mouse != (settings_.runner.device == TacDevice::kMouse)) return;
    RunnerSetpoint sp;
    sp.utime = m->utime;
    sp.phi_rad = Vec2(m->phi_rad[0], m->phi_rad[1]);
    sp.active = m->active;
    sp.velocity_rad_s = Vec2(m->velocity_rad_s[0], m->velocity_rad_s[1]);
    act(runner_.on_setpoint(sp));
  }

  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    if (m->command != bus::kTaskCommand) return;
    if (m->argument == bus::kTrainingTarget) {
      const Vec2 at(m->setpoint_rad[0], m->setpoint_rad[1]);
      const bool training = runner_.training();
      act(runner_.place_training_target(at, bus::host_utime()));
      std::fprintf(stderr, "forearm-task: training target at (%.1f°, %.1f°) from %s%s\n",
                   rad_to_deg(at.x()), rad_to_deg(at.y()),
                   m->source.empty() ? "?" : m->source.c_str(),
                   training ? "" : ": ignored, no training now");
      return;
    }
    if (m->argument.rfind("task:", 0) != 0) return;
    try {
      if (m->argument == bus::kTaskAbort && !runner_.done()) stopped_early_ = true;
      act(runner_.command(m->argument, bus::host_utime()));
      std::fprintf(stderr, "forearm-task: %s (from %s)\n", m->argument.c_str(),
                   m->source.empty() ? "?" : m->source.c_str());
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "forearm-task: ignored CONTROL_CMD from %s: %s\n",
                   m->source.empty() ? "?" : m->source.c_str(), e.what());
    }
  }

  void act(RunnerActions a) {
    // Results first: a trial is on disk before anyone hears of it.
    for (const TacTrialRecord& r : a.finished) {
      writer_.append(r);
      count(r);
      trial_result_t msg = trial_result_message(r, info_, settings_.schedule.task, schedule_id_);
      msg.utime = bus::host_utime();
      msg.seq = result_seq_++;
      lcm_->publish(channels_.trial_result(), &msg);
    }
    for (const TacTrialRecord& r : a.training_finished)
      if (training_writer_) training_writer_->append(r);
    if (!runner_.training()) finish_training();
    if (a.rotation_only) {
      control_cmd_t c = command(control_cmd_t::SET_DOF);
      c.dof =
          *a.rotation_only ? int8_t(setpoint_t::DOF_ROTATION_ONLY) : int8_t(setpoint_t::DOF_BOTH);
      lcm_->publish(channels_.control_cmd(), &c);
    }
    if (a.deactivate_control) publish(command(control_cmd_t::DEACTIVATE));
    if (a.move_setpoint) {
      control_cmd_t c = command(control_cmd_t::SET_SETPOINT);
      c.setpoint_rad[0] = a.move_setpoint->x();
      c.setpoint_rad[1] = a.move_setpoint->y();
      publish(c);
    }
    if (a.activate_control) publish(command(control_cmd_t::ACTIVATE));
    if (a.changed) publish_state(bus::host_utime());
  }

  control_cmd_t command(int8_t what) {
    control_cmd_t c{};
    c.utime = bus::host_utime();
    c.seq = command_seq_++;
    c.command = what;
    c.source = kTaskSource;
    return c;
  }
  void publish(const control_cmd_t& c) { lcm_->publish(channels_.control_cmd(), &c); }

  void publish_state(int64_t now) {
    task_state_t m = task_state_message(runner_.view(now), runner_, info_, schedule_id_);
    m.utime = now;
    m.seq = state_seq_++;
    lcm_->publish(channels_.task_state(), &m);
    last_state_utime_ = now;
  }

  // Once the training is over: its tally in <results>/training/training.json (and the report).
  void finish_training() {
    if (!training_writer_ || training_finished_ || runner_.training()) return;
    training_finished_ = true;
    report_.training = runner_.training_tally();
    training_writer_->finish(report_.training);
    std::fprintf(stderr, "forearm-task: training over: targets placed %d, reached %d, %.1f s\n",
                 report_.training.placed, report_.training.reached, report_.training.duration_s());
  }

  void count(const TacTrialRecord& r) {
    ++report_.trials;
    report_.successes += r.outcome == TrialPhase::kSuccess;
    report_.timeouts += r.outcome == TrialPhase::kTimeout;
    report_.aborted += r.outcome == TrialPhase::kAborted;
  }

  TaskNodeSettings settings_;
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
  TacRunner runner_;
  std::string schedule_id_;
  TacSessionInfo info_;
  TacResultsWriter writer_;
  std::optional<TacTrainingWriter> training_writer_;
  bool training_finished_ = false;
  TaskNodeReport report_;
  bool stopped_early_ = false;
  int64_t last_state_utime_ = 0;
  int64_t state_seq_ = 0, result_seq_ = 0, command_seq_ = 0;
};

}  // namespace

TaskNodeReport run_task_node(const TaskNodeSettings& settings) {
  if (!(settings.state_rate_hz > 0)) throw std::runtime_error("--state-rate-hz must be positive");
  TaskNode node(settings);
  return node.run();
}

}  // namespace forearm::task

#include "viz/viz_node.hpp"

#include "bus/lcm_connection.hpp"
#include "bus/message_names.hpp"

#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "common/latency_stats.hpp"
#include "viz/input/mouse_input.hpp"
#include "viz/gl/png_writer.hpp"
#include "viz/scenes/status_overlay.hpp"

#include "forearm/emg_sample_t.hpp"
#include "forearm/questionnaire_answer_t.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace forearm::viz {

namespace {

// A burst larger than this is left for the next frame, so a flood cannot freeze the display.
constexpr int kMaxMessagesPerFrame = 10000;
constexpr int kLeftMouseButton = 0;  // GLFW_MOUSE_BUTTON_LEFT

double ms_between(int64_t from_ns, int64_t to_ns) { return double(to_ns - from_ns) * 1e-6; }

// The participant's GL objects must be made in its context: the operator panel's surface, made
// later by the caller, is the current one.
const GlFunctions& made_current(RenderSurface& surface) {
  surface.make_current();
  return surface.gl();
}

}  // namespace

VizNode::VizNode(lcm::LCM& lcm, bus::Channels channels, RenderSurface& surface,
                 VizNodeOptions options, RenderSurface* panel_surface)
    : lcm_(lcm),
      channels_(std::move(channels)),
      surface_(surface),
      options_(std::move(options)),
      renderer_(made_current(surface)),
      prosthesis_scene_(surface.gl()),
      pacing_(options_.fps > 0.0 ? int64_t(1e9 / options_.fps) : 0) {
  if (!(options_.fps > 0.0)) throw std::runtime_error("--fps must be positive");
  if (!options_.frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options_.frames_dir, ec);
    if (ec || !std::filesystem::is_directory(options_.frames_dir))
      throw std::runtime_error(fmt::format("cannot create --frames-dir '{}': {}",
                                           options_.frames_dir,
                                           ec ? ec.message() : "exists and is not a directory"));
  }
  scene_.target_rad = options_.default_target.centre_rad;
  scene_.target_radius_rad = options_.default_target.radius_rad;
  scene_.mouse_input = prosthesis_.mouse_input = options_.input == InputDevice::kMouse;
  panel_info_.participant_id = options_.participant_id;
  panel_info_.group = options_.group;
  if (panel_surface != nullptr) {
    panel_ = std::make_unique<OperatorPanel>(*panel_surface);
    surface_.make_current();  // the panel made its own context current
    if (!options_.questionnaire.empty()) {
      questionnaire_ = std::make_unique<QuestionnaireForm>(
          load_questionnaire(options_.questionnaire),
          QuestionnaireFormSettings{options_.participant_id, options_.group, options_.block,
                                    options_.questionnaire_out});
      panel_info_.questionnaire = questionnaire_.get();
    }
  }
  events_.reserve(16);
  subscriptions_.push_back(bus::subscribe(lcm_, channels_.setpoint(), &VizNode::on_setpoint, this));
  subscriptions_.push_back(
      bus::subscribe(lcm_, channels_.task_state(), &VizNode::on_task_state, this));
  subscriptions_.push_back(
      bus::subscribe(lcm_, channels_.control_cmd(), &VizNode::on_control_cmd, this));
  subscriptions_.push_back(
      bus::subscribe(lcm_, channels_.tracker_status(), &VizNode::on_tracker_status, this));
  subscriptions_.push_back(
      bus::subscribe(lcm_, channels_.trial_result(), &VizNode::on_trial_result, this));
}

VizNode::~VizNode() {
  for (lcm::Subscription* s : subscriptions_) lcm_.unsubscribe(s);
}

void VizNode::set_phi(const Vec2& phi_rad, bool active, bool frozen) {
  scene_.cursor_rad = prosthesis_.phi_rad = phi_rad;
  scene_.control_active = prosthesis_.control_active = active;
  scene_.frozen = prosthesis_.frozen = frozen;
}

void VizNode::on_setpoint(const lcm::ReceiveBuffer*, const std::string&,
                          const forearm::setpoint_t* msg) {
  ++stats_.setpoints_received;
  // With the mouse as the device the display shows the mouse (already, this frame); a tracker
  // still publishing must not make the cursor jump between the two.
  if (options_.input == InputDevice::kMouse) return;
  const bool mouse = msg->mode == forearm::setpoint_t::MODE_MOUSE;
  if ((options_.show_setpoints == SetpointSource::kTracker && mouse) ||
      (options_.show_setpoints == SetpointSource::kMouse && !mouse))
    return;
  set_phi(Vec2(msg->phi_rad[0], msg->phi_rad[1]), msg->active, msg->frozen);
  setpoint_unshown_ = true;
  unshown_setpoint_utime_ = msg->utime;
  unshown_sample_utime_ = msg->sample_utime;
}

void VizNode::on_task_state(const lcm::ReceiveBuffer*, const std::string&,
                            const forearm::task_state_t* msg) {
  // Cursor: the target circle. Prosthesis: the target configuration (neutral) and tolerance.
  scene_.target_rad = prosthesis_.target_rad = Vec2(msg->target_rad[0], msg->target_rad[1]);
  scene_.target_radius_rad = prosthesis_.tolerance_rad = msg->target_radius_rad;
  // Training between its targets: free control and nothing to reach (§6.3.1).
  scene_.show_target = prosthesis_.show_target =
      !(msg->training && msg->phase == forearm::task_state_t::PHASE_IDLE);
  scene_.status_detail = prosthesis_.status_detail =
      msg->training ? fmt::format("{} training target {}: {} {:.1f} s{}{}", msg->task, msg->trial,
                                  bus::task_phase_name(msg->phase), msg->elapsed_s,
                                  msg->message.empty() ? "" : " - ", msg->message)
                    : fmt::format("{} run {} trial {}/{}: {} {:.1f} s{}{}", msg->task, msg->run,
                                  msg->trial, msg->trials_in_run, bus::task_phase_name(msg->phase),
                                  msg->elapsed_s, msg->message.empty() ? "" : " - ", msg->message);
  task_ = msg->task;
  panel_info_.task = *msg;
  if (questionnaire_ && msg->phase == forearm::task_state_t::PHASE_DONE)
    questionnaire_->block_done();
  ++stats_.task_states_received;
}

void VizNode::on_tracker_status(const lcm::ReceiveBuffer*, const std::string&,
                                const forearm::tracker_status_t* msg) {
  const bool guided = msg->state == forearm::tracker_status_t::STATE_ALIGNING ||
                      msg->state == forearm::tracker_status_t::STATE_CALIBRATING ||
                      msg->state == forearm::tracker_status_t::STATE_ADJUSTING_EMG;
  banner_.clear();
  if (guided) {
    const char* what = msg->state == forearm::tracker_status_t::STATE_ALIGNING      ? "alignment"
                       : msg->state == forearm::tracker_status_t::STATE_CALIBRATING ? "calibration"
                                                                                    : "sEMG";
    banner_ = msg->step_total > 0 ? fmt::format("{} {}/{}: {}", what, msg->step_done,
                                                msg->step_total, msg->guidance)
                                  : fmt::format("{}: {}", what, msg->guidance);
  }
  simulated_text_ = simulated_sensor_text(msg->imu_simulated, msg->emg_simulated);
  panel_info_.tracker = *msg;
  ++stats_.tracker_statuses_received;
}

void VizNode::on_trial_result(const lcm::ReceiveBuffer*, const std::string&,
                              const forearm::trial_result_t* msg) {
  panel_info_.tally.add(*msg);
  ++stats_.trial_results_received;
}

bool VizNode::trial_running() const {
  // In training the conductor places the next target whenever they like: the pointer stays free.
  if (!panel_info_.task || panel_info_.task->training) return false;
  const int8_t phase = panel_info_.task->phase;
  return phase >= forearm::task_state_t::PHASE_WAITING &&
         phase <= forearm::task_state_t::PHASE_TIMEOUT;
}

bool VizNode::showing_prosthesis() const {
  if (options_.scene != SceneChoice::kFromTask) return options_.scene == SceneChoice::kProsthesis;
  return task_ == "prosthesis";
}

void VizNode::on_control_cmd(const lcm::ReceiveBuffer*, const std::string&,
                             const forearm::control_cmd_t* msg) {
  // With the mouse as the device, the task runner's SET_SETPOINT (a prosthesis trial's start)
  // is for us: the pointer keeps moving the hand from there, by the offset this sets.
  if (msg->command == forearm::control_cmd_t::SET_SETPOINT &&
      options_.input == InputDevice::kMouse) {
    const Vec2 start(msg->setpoint_rad[0], msg->setpoint_rad[1]);
    if (start.allFinite()) {
      mouse_offset_rad_ = start - mouse_phi_rad_;
      mouse_seen_ = true;  // publish the start even before the pointer has been in the window
    }
    return;
  }
  // Commands for the tracker (including this node's own clicks, which come back) are not ours.
  if (msg->command != forearm::control_cmd_t::CAPTURE_FRAME) return;
  if (!msg->argument.empty()) {
    pending_captures_.push_back(msg->argument);
    return;
  }
  const std::string dir = options_.frames_dir.empty() ? "." : options_.frames_dir;
  pending_captures_.push_back(fmt::format(
      "{}/capture_{:06d}.png", dir,
      stats_.captures_written + stats_.capture_failures + int64_t(pending_captures_.size())));
}

void VizNode::drain_bus() {
  for (int i = 0; i < kMaxMessagesPerFrame; ++i) {
    const int handled = lcm_.handleTimeout(0);
    if (handled == 0) return;
    if (handled < 0) throw std::runtime_error("receiving from LCM failed");
  }
}

void VizNode::wait_for_bus_until(int64_t deadline_ns) {
  pollfd fd{lcm_.getFileno(), POLLIN, 0};
  for (;;) {
    const int64_t remaining = deadline_ns - bus::monotonic_ns();
    if (remaining <= 0 || bus::shutdown_requested()) return;
    const timespec timeout{time_t(remaining / 1000000000), long(remaining % 1000000000)};
    const int ready = ppoll(&fd, 1, &timeout, nullptr);
    if (ready < 0 && errno != EINTR)
      throw std::runtime_error(fmt::format("waiting for LCM failed: {}", std::strerror(errno)));
    if (ready > 0) drain_bus();
  }
}

void VizNode::publish_command(int8_t command, const char* source, const std::string& argument,
                              const std::optional<Vec2>& setpoint_rad) {
  forearm::control_cmd_t msg{};
  if (setpoint_rad) {
    msg.setpoint_rad[0] = setpoint_rad->x();
    msg.setpoint_rad[1] = setpoint_rad->y();
  }
  msg.utime = bus::host_utime();
  msg.seq = command_seq_++;
  msg.command = command;
  msg.source = source;
  msg.argument = argument;
  lcm_.publish(channels_.control_cmd(), &msg);
  ++stats_.commands_published;
}

void VizNode::publish_questionnaire() {
  const std::vector<std::string>& lines = questionnaire_->lines_written();
  const bool finished = questionnaire_->take_finished();
  // Each answer as it is written; at Done all of them again, ahead of the Done, so that a
  // datagram lost on the LAN is made good before the lab ends the block (it drops repeats).
  for (size_t i = finished ? 0 : answers_published_; i < lines.size(); ++i) {
    forearm::questionnaire_answer_t msg{};
    msg.utime = bus::host_utime();
    msg.seq = int64_t(i);
    msg.line = lines[i];
    lcm_.publish(channels_.questionnaire_answer(), &msg);
  }
  answers_published_ = lines.size();
  if (finished) publish_command(kTaskCommand, kPanelSource, bus::kQuestionnaireDone);
}

void VizNode::hold_participant_pointer() {
  const bool was_released = pointer_hold_.released;
  const bool hold = hold_pointer(pointer_hold_, options_.confine_pointer_in_trial, trial_running(),
                                 std::exchange(pointer_key_presses_, 0));
  surface_.confine_pointer(hold);
  panel_info_.pointer_released = pointer_hold_.released && options_.confine_pointer_in_trial;
  if (pointer_hold_.released != was_released && options_.confine_pointer_in_trial)
    std::fprintf(stderr, "forearm-viz: %s\n",
                 pointer_hold_.released ? "pointer free (F12) until the run's trials end"
                                        : "pointer held in the participant's window again");
}

void VizNode::handle_input() {
  surface_.poll_events(events_);
  const bool mouse = options_.input == InputDevice::kMouse;
  for (const SurfaceEvent& e : events_) {
    if (mouse && e.kind != SurfaceEvent::Kind::kKeyPress &&
        e.kind != SurfaceEvent::Kind::kKeyRelease && e.kind != SurfaceEvent::Kind::kText) {
      // Every pointer event carries the position, so a click without a move counts too.
      mouse_phi_rad_ = mouse_to_phi(e.x_px, e.y_px, surface_.width_px(), surface_.height_px());
      mouse_utime_ = bus::host_utime();
      mouse_seen_ = true;
      continue;  // with the mouse as the device there is nothing to activate
    }
    if (options_.input == InputDevice::kKeyboardEmg) {
      if (e.kind == SurfaceEvent::Kind::kKeyPress) keyboard_emg_.key_pressed(e.key);
      if (e.kind == SurfaceEvent::Kind::kKeyRelease) keyboard_emg_.key_released(e.key);
    }
    if (e.kind == SurfaceEvent::Kind::kKeyPress && e.key == kPointerReleaseKey) {
      ++pointer_key_presses_;
      continue;
    }
    if (e.kind == SurfaceEvent::Kind::kMousePress && e.button == kLeftMouseButton) {
      // Toggle from what the tracker last said, not from a local guess: the set-point's flag
      // is the truth (the tracker may have refused or deactivated on its own).
      // (The int8_t() copies: lcm-gen's constants are declared, never defined, so they must
      // not be bound to references, as a plain ?: would.)
      publish_command(scene_.control_active ? int8_t(forearm::control_cmd_t::DEACTIVATE)
                                            : int8_t(forearm::control_cmd_t::ACTIVATE));
    }
  }
}

void VizNode::publish_mouse_setpoint() {
  if (!mouse_seen_) return;  // no position yet: nothing worth commanding
  const double limit = deg_to_rad(kCursorPlotRangeDeg);  // the joint limits, as mouse_to_phi's
  Vec2 phi = (mouse_phi_rad_ + mouse_offset_rad_).cwiseMax(-limit).cwiseMin(limit);
  const bool single_dof = task_ == "single_dof";
  if (single_dof) phi.y() = 0;  // §5.5.2: the other set-point held at zero
  set_phi(phi, true, false);
  forearm::setpoint_t msg{};
  msg.utime = bus::host_utime();
  msg.seq = setpoint_seq_++;
  msg.sample_utime = mouse_utime_;
  msg.sample_seq = msg.seq;
  msg.phi_rad[0] = phi.x();
  msg.phi_rad[1] = phi.y();
  msg.active = true;
  msg.frozen = false;
  msg.mode = forearm::setpoint_t::MODE_MOUSE;
  msg.dof = single_dof ? int8_t(forearm::setpoint_t::DOF_ROTATION_ONLY)
                       : int8_t(forearm::setpoint_t::DOF_BOTH);  // copies, see handle_input
  msg.source = kMouseSetpointSource;
  lcm_.publish(channels_.setpoint(), &msg);
  ++stats_.mouse_setpoints_published;
}

void VizNode::publish_keyboard_emg(int64_t now_ns) {
  const double dt_s = last_emg_ns_ > 0 ? double(now_ns - last_emg_ns_) * 1e-9 : 0.0;
  last_emg_ns_ = now_ns;
  const auto& u = keyboard_emg_.advance(dt_s);
  forearm::emg_sample_t msg{};
  msg.utime = bus::host_utime();
  msg.seq = emg_seq_++;
  msg.device_time_us = now_ns / 1000;  // the monotonic clock stands in for a device clock
  msg.device_id = kKeyboardEmgDeviceId;
  msg.num_channels = KeyboardEmg::kChannels;
  msg.envelope_v.assign(u.begin(), u.end());
  msg.flags = forearm::emg_sample_t::FLAG_SIMULATED;
  lcm_.publish(channels_.emg(), &msg);
  ++stats_.emg_samples_published;
}

bool VizNode::write_due_frames(int64_t now_ns) {
  const bool periodic_due = !options_.frames_dir.empty() && now_ns >= next_frame_write_ns_;
  if (!periodic_due && pending_captures_.empty()) return false;
  surface_.read_pixels(frame_);
  if (periodic_due) {
    // A failure here is fatal: periodic frames are a headless run's whole output.
    write_png(fmt::format("{}/frame_{:06d}.png", options_.frames_dir, stats_.frames_written),
              frame_);
    ++stats_.frames_written;
    const auto period_ns = int64_t(options_.frame_every_s * 1e9);
    // Keep to the schedule, but after a stall start afresh rather than write a burst.
    next_frame_write_ns_ += period_ns;
    if (next_frame_write_ns_ <= now_ns) next_frame_write_ns_ = now_ns + period_ns;
  }
  for (const std::string& path : pending_captures_) {
    // A capture requested over the bus must not take the participant's display down.
    try {
      write_png(path, frame_);
      ++stats_.captures_written;
    } catch (const std::exception& e) {
      ++stats_.capture_failures;
      std::fprintf(stderr, "forearm-viz: warning: CAPTURE_FRAME: %s\n", e.what());
    }
  }
  pending_captures_.clear();
  return periodic_due;
}

void VizNode::render_participant(int width, int height) {
  batch_.clear();
  if (showing_prosthesis()) {
    prosthesis_scene_.draw_3d(prosthesis_, width, height);
    build_prosthesis_overlay(prosthesis_, width, height, batch_);
    draw_banner(banner_, width, batch_);
    draw_simulated_banner(simulated_text_, width, height, batch_);
    renderer_.draw_overlay(batch_, width, height);
  } else {
    build_cursor_scene(scene_, width, height, batch_);
    draw_banner(banner_, width, batch_);
    draw_simulated_banner(simulated_text_, width, height, batch_);
    renderer_.draw_frame(batch_, width, height, kCursorBackgroundColour);
  }
}

void VizNode::render_panel(int64_t now_ns, bool write_png_frame) {
  const double dt_s = last_panel_ns_ > 0 ? double(now_ns - last_panel_ns_) * 1e-9 : 0.0;
  last_panel_ns_ = now_ns;
  const std::vector<PanelAction> clicked = panel_->frame(panel_info_, dt_s);
  ++stats_.panel_frames_rendered;
  if (write_png_frame) {
    panel_->surface().read_pixels(panel_frame_);
    write_png(fmt::format("{}/panel_{:06d}.png", options_.frames_dir, stats_.frames_written - 1),
              panel_frame_);
    ++stats_.panel_frames_written;
  }
  panel_->surface().present();
  surface_.make_current();
  if (questionnaire_) publish_questionnaire();
  if (const std::optional<Vec2> at = panel_->take_training_target())
    publish_command(kTaskCommand, kPanelSource, bus::kTrainingTarget, at);
  for (PanelAction action : clicked) {
    switch (action) {
      case PanelAction::kAlignStart:
        publish_command(forearm::control_cmd_t::ALIGN_START, kPanelSource);
        break;
      case PanelAction::kCalibrateStart:
        publish_command(forearm::control_cmd_t::CALIBRATE_START, kPanelSource);
        break;
      case PanelAction::kEmgAdjustStart:
        publish_command(forearm::control_cmd_t::EMG_ADJUST_START, kPanelSource);
        break;
      case PanelAction::kEmgAdjustAccept:
        publish_command(forearm::control_cmd_t::EMG_ADJUST_ACCEPT, kPanelSource,
                        emg_accept_argument(panel_->emg_adjustment_edit()));
        break;
      case PanelAction::kEmgAdjustCancel:
        publish_command(forearm::control_cmd_t::EMG_ADJUST_CANCEL, kPanelSource);
        break;
      default:
        publish_command(kTaskCommand, kPanelSource, panel_action_argument(action));
    }
  }
}

void VizNode::step() {
  drain_bus();
  surface_.make_current();
  handle_input();
  hold_participant_pointer();
  if (options_.input == InputDevice::kMouse) publish_mouse_setpoint();
  if (options_.input == InputDevice::kKeyboardEmg) publish_keyboard_emg(bus::monotonic_ns());

  const int64_t start_ns = bus::monotonic_ns();
  const int width = surface_.width_px(), height = surface_.height_px();
  render_participant(width, height);
  surface_.gl().Finish();  // so the time below is the rendering, not just the queuing
  const int64_t end_ns = bus::monotonic_ns();
  const double ms = ms_between(start_ns, end_ns);
  stats_.render_ms_total += ms;
  stats_.render_ms_max = std::max(stats_.render_ms_max, ms);
  ++stats_.frames_rendered;

  const bool wrote_frame = write_due_frames(end_ns);
  surface_.present();
  pacing_.presented(bus::monotonic_ns());
  if (setpoint_unshown_) {
    // Bounded: an hour at 60 fps is 216 000 entries per series.
    constexpr size_t kMaxLatencySamples = 1 << 20;
    const int64_t shown_utime = bus::host_utime();
    if (stats_.setpoint_to_frame_ms.size() < kMaxLatencySamples) {
      stats_.setpoint_to_frame_ms.push_back(double(shown_utime - unshown_setpoint_utime_) * 1e-3);
      if (unshown_sample_utime_ > 0)
        stats_.sample_to_frame_ms.push_back(double(shown_utime - unshown_sample_utime_) * 1e-3);
    }
    setpoint_unshown_ = false;
  }
  if (panel_) render_panel(end_ns, wrote_frame);
}

void VizNode::run() {
  const int64_t period_ns = std::max<int64_t>(int64_t(1e9 / options_.fps), 1);
  const int64_t start_ns = bus::monotonic_ns();
  const int64_t stop_ns =
      options_.duration_s > 0 ? start_ns + int64_t(options_.duration_s * 1e9) : INT64_MAX;
  int64_t deadline_ns = start_ns;
  while (!bus::shutdown_requested() && !surface_.close_requested()) {
    step();
    deadline_ns += period_ns;
    const int64_t now_ns = bus::monotonic_ns();
    if (now_ns > deadline_ns + period_ns) deadline_ns = now_ns;  // fell behind: no catch-up burst
    if (deadline_ns >= stop_ns) {
      wait_for_bus_until(stop_ns);
      break;
    }
    wait_for_bus_until(deadline_ns);
  }
  stats_.elapsed_s = double(bus::monotonic_ns() - start_ns) * 1e-9;
}

std::string VizNode::summary() const {
  std::string text = fmt::format(
      "rendered {} frames in {:.1f} s ({} {}x{}, render mean {:.2f} ms, max {:.2f} ms)",
      stats_.frames_rendered, stats_.elapsed_s, surface_.backend_name(), surface_.width_px(),
      surface_.height_px(), stats_.render_ms_mean(), stats_.render_ms_max);
  if (!options_.frames_dir.empty())
    text += fmt::format(", wrote {} PNG frames to {}", stats_.frames_written, options_.frames_dir);
  if (stats_.captures_written + stats_.capture_failures > 0)
    text +=
        fmt::format(", {} captures ({} failed)", stats_.captures_written, stats_.capture_failures);
  text += fmt::format(", received {} set-points and {} task states, published {} commands",
                      stats_.setpoints_received, stats_.task_states_received,
                      stats_.commands_published);
  if (stats_.mouse_setpoints_published > 0)
    text += fmt::format(", {} mouse set-points", stats_.mouse_setpoints_published);
  if (stats_.emg_samples_published > 0)
    text += fmt::format(", {} keyboard EMG samples", stats_.emg_samples_published);
  if (panel_)
    text += fmt::format(", operator panel {} frames ({} PNG)", stats_.panel_frames_rendered,
                        stats_.panel_frames_written);
  const LatencySummary f = summarize_latencies(pacing_.interval_ms());
  text += fmt::format(
      "; {} dropped frames at {:.0f} fps (frame interval p50 {:.1f} ms, p99 {:.1f} ms, max "
      "{:.1f} ms)",
      pacing_.frames_dropped(), options_.fps, f.p50, f.p99, f.max);
  const LatencySummary l = summarize_latencies(stats_.setpoint_to_frame_ms);
  if (l.count > 0)
    text += fmt::format(
        "; set-point to frame p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms "
        "(frame period {:.1f} ms)",
        l.p50, l.p99, l.max, 1e3 / options_.fps);
  return text;
}

std::string VizNode::latency_json() const {
  const auto ms = [](double v) { return std::round(v * 1e3) / 1e3; };  // µs are noise here
  const auto series = [&](const std::vector<double>& v) {
    const LatencySummary l = summarize_latencies(v);
    return nlohmann::json{
        {"count", l.count}, {"p50_ms", ms(l.p50)}, {"p99_ms", ms(l.p99)}, {"max_ms", ms(l.max)}};
  };
  const nlohmann::json j = {
      {"format", "forearm-viz-latency"},
      {"version", 1},
      {"fps", options_.fps},
      {"frame_period_ms", ms(1e3 / options_.fps)},
      {"backend", surface_.backend_name()},
      {"setpoint_to_frame", series(stats_.setpoint_to_frame_ms)},
      {"sample_to_frame", series(stats_.sample_to_frame_ms)},
      {"frames",
       {{"rendered", stats_.frames_rendered},
        {"dropped", pacing_.frames_dropped()},
        {"refresh_hz", surface_.refresh_hz()},
        {"interval", series(pacing_.interval_ms())}}},
      {"definition",
       "host ms from the newest tracker set-point's publication (setpoint_t.utime) or its input "
       "sample's (sample_utime) to present() of the first frame that shows it; frames.dropped: "
       "refreshes left without a new frame (an interval between presents of n frame periods, "
       "rounded, drops n - 1)"}};
  return j.dump(1) + "\n";
}

}  // namespace forearm::viz

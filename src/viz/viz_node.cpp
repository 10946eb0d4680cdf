#include "viz/viz_node.hpp"

#include "bus/lcm_connection.hpp"

#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "viz/png_writer.hpp"

#include <fmt/format.h>

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace forearm::viz {

namespace {

// A burst larger than this is left for the next frame, so a flood cannot freeze the display.
constexpr int kMaxMessagesPerFrame = 10000;
constexpr int kLeftMouseButton = 0;  // GLFW_MOUSE_BUTTON_LEFT

const char* phase_name(int8_t phase) {
  switch (phase) {
    case forearm::task_state_t::PHASE_IDLE: return "idle";
    case forearm::task_state_t::PHASE_WAITING: return "waiting";
    case forearm::task_state_t::PHASE_RUNNING: return "running";
    case forearm::task_state_t::PHASE_IN_TARGET: return "in target";
    case forearm::task_state_t::PHASE_SUCCESS: return "success";
    case forearm::task_state_t::PHASE_TIMEOUT: return "timeout";
    case forearm::task_state_t::PHASE_BREAK: return "break";
    case forearm::task_state_t::PHASE_DONE: return "done";
    default: return "?";
  }
}

double ms_between(int64_t from_ns, int64_t to_ns) { return double(to_ns - from_ns) * 1e-6; }

}  // namespace

VizNode::VizNode(lcm::LCM& lcm, bus::Channels channels, RenderSurface& surface,
                 VizNodeOptions options)
    : lcm_(lcm),
      channels_(std::move(channels)),
      surface_(surface),
      options_(std::move(options)),
      renderer_(surface.gl()) {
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
  events_.reserve(16);
  subscriptions_.push_back(bus::subscribe(lcm_, channels_.setpoint(), &VizNode::on_setpoint, this));
  subscriptions_.push_back(bus::subscribe(lcm_, channels_.task_state(), &VizNode::on_task_state, this));
  subscriptions_.push_back(
      bus::subscribe(lcm_, channels_.control_cmd(), &VizNode::on_control_cmd, this));
}

VizNode::~VizNode() {
  for (lcm::Subscription* s : subscriptions_) lcm_.unsubscribe(s);
}

void VizNode::on_setpoint(const lcm::ReceiveBuffer*, const std::string&,
                          const forearm::setpoint_t* msg) {
  scene_.cursor_rad = Vec2(msg->phi_rad[0], msg->phi_rad[1]);
  scene_.control_active = msg->active;
  scene_.frozen = msg->frozen;
  ++stats_.setpoints_received;
}

void VizNode::on_task_state(const lcm::ReceiveBuffer*, const std::string&,
                            const forearm::task_state_t* msg) {
  scene_.target_rad = Vec2(msg->target_rad[0], msg->target_rad[1]);
  scene_.target_radius_rad = msg->target_radius_rad;
  scene_.status_detail = fmt::format("{} run {} trial {}/{}: {}", msg->task, msg->run, msg->trial,
                                     msg->trials_in_run, phase_name(msg->phase));
  ++stats_.task_states_received;
}

void VizNode::on_control_cmd(const lcm::ReceiveBuffer*, const std::string&,
                             const forearm::control_cmd_t* msg) {
  // Commands for the tracker (including this node's own clicks, which come back) are not ours.
  if (msg->command != forearm::control_cmd_t::CAPTURE_FRAME) return;
  if (!msg->argument.empty()) {
    pending_captures_.push_back(msg->argument);
    return;
  }
  const std::string dir = options_.frames_dir.empty() ? "." : options_.frames_dir;
  pending_captures_.push_back(fmt::format(
      "{}/capture_{:06d}.png", dir, stats_.captures_written + stats_.capture_failures +
                                        int64_t(pending_captures_.size())));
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

void VizNode::publish_command(int8_t command) {
  forearm::control_cmd_t msg{};
  msg.utime = bus::host_utime();
  msg.seq = command_seq_++;
  msg.command = command;
  msg.source = "viz:click";
  lcm_.publish(channels_.control_cmd(), &msg);
  ++stats_.commands_published;
}

void VizNode::handle_input() {
  surface_.poll_events(events_);
  for (const SurfaceEvent& e : events_) {
    if (e.kind == SurfaceEvent::Kind::MousePress && e.button == kLeftMouseButton) {
      // Toggle from what the tracker last said, not from a local guess: the set-point's flag
      // is the truth (the tracker may have refused or deactivated on its own).
      // (The int8_t() copies: lcm-gen's constants are declared, never defined, so they must
      // not be bound to references, as a plain ?: would.)
      publish_command(scene_.control_active ? int8_t(forearm::control_cmd_t::DEACTIVATE)
                                            : int8_t(forearm::control_cmd_t::ACTIVATE));
    }
  }
}

void VizNode::write_due_frames(int64_t now_ns) {
  const bool periodic_due = !options_.frames_dir.empty() && now_ns >= next_frame_write_ns_;
  if (!periodic_due && pending_captures_.empty()) return;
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
}

void VizNode::step() {
  drain_bus();
  handle_input();

  const int64_t start_ns = bus::monotonic_ns();
  const int width = surface_.width_px(), height = surface_.height_px();
  batch_.clear();
  build_cursor_scene(scene_, width, height, batch_);
  renderer_.draw_frame(batch_, width, height, kCursorBackgroundColour);
  surface_.gl().Finish();  // so the time below is the rendering, not just the queuing
  const int64_t end_ns = bus::monotonic_ns();
  const double ms = ms_between(start_ns, end_ns);
  stats_.render_ms_total += ms;
  stats_.render_ms_max = std::max(stats_.render_ms_max, ms);
  ++stats_.frames_rendered;

  write_due_frames(end_ns);
  surface_.present();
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
    text += fmt::format(", {} captures ({} failed)", stats_.captures_written,
                        stats_.capture_failures);
  text += fmt::format(", received {} set-points and {} task states, published {} commands",
                      stats_.setpoints_received, stats_.task_states_received,
                      stats_.commands_published);
  return text;
}

}  // namespace forearm::viz

#pragma once
// forearm-viz's bus glue: shows the cursor task for the set-points on SETPOINT, takes the
// target from TASK_STATE when a task runner publishes one, turns a left click in the window
// into ACTIVATE/DEACTIVATE on CONTROL_CMD (thesis §5.3.1: control starts with a click in the
// task window), writes frames as PNG when asked (CAPTURE_FRAME) or periodically (headless runs
// and CI). Scenes and rendering stay bus-free; this class only moves data between them.

#include "bus/channels.hpp"
#include "viz/batch2d.hpp"
#include "viz/cursor_scene.hpp"
#include "viz/render_surface.hpp"
#include "viz/renderer2d.hpp"
#include "viz/target_spec.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace forearm::viz {

struct VizNodeOptions {
  double fps = 30.0;
  std::string frames_dir;      // where periodic frames go; "" writes none
  double frame_every_s = 1.0;  // period of the periodic frames; 0 writes every frame
  double duration_s = 0.0;     // stop after this long; 0 runs until stopped
  TargetSpec default_target{Vec2(deg_to_rad(30.0), deg_to_rad(20.0)), deg_to_rad(6.0)};
};

struct VizStats {
  int64_t frames_rendered = 0;
  int64_t frames_written = 0;    // periodic frames in frames_dir
  int64_t captures_written = 0;  // frames written for CAPTURE_FRAME
  int64_t capture_failures = 0;
  int64_t setpoints_received = 0;
  int64_t task_states_received = 0;
  int64_t commands_published = 0;
  double render_ms_total = 0;    // scene build + draw + glFinish, per frame, summed
  double render_ms_max = 0;
  double elapsed_s = 0;          // wall time of run()

  double render_ms_mean() const {
    return frames_rendered > 0 ? render_ms_total / double(frames_rendered) : 0.0;
  }
};

class VizNode {
 public:
  // Subscribes on `lcm`; `lcm` and `surface` must outlive the node. Creates frames_dir if it is
  // given and missing; throws std::runtime_error naming it if that fails.
  VizNode(lcm::LCM& lcm, bus::Channels channels, RenderSurface& surface,
          VizNodeOptions options);
  ~VizNode();
  VizNode(const VizNode&) = delete;
  VizNode& operator=(const VizNode&) = delete;

  // Frames at options.fps until SIGINT/SIGTERM (bus::shutdown_requested()), duration_s, or the
  // window is closed. Between frames it waits on the bus, so messages are handled as they come.
  void run();

  // One frame: handle every pending message and input event, draw, write the PNGs that are
  // due, present. Public so tests can step the node frame by frame.
  void step();

  const VizStats& stats() const { return stats_; }
  const CursorSceneState& scene_state() const { return scene_; }
  // "rendered 30 frames in 1.0 s (…), wrote 2 PNG frames to …, received …": for the exit line.
  std::string summary() const;

 private:
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const forearm::setpoint_t* msg);
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&,
                     const forearm::task_state_t* msg);
  void on_control_cmd(const lcm::ReceiveBuffer*, const std::string&,
                      const forearm::control_cmd_t* msg);

  void drain_bus();
  void wait_for_bus_until(int64_t deadline_ns);
  void handle_input();
  void publish_command(int8_t command);
  void write_due_frames(int64_t now_ns);

  lcm::LCM& lcm_;
  bus::Channels channels_;
  RenderSurface& surface_;
  VizNodeOptions options_;
  Renderer2D renderer_;
  std::vector<lcm::Subscription*> subscriptions_;

  CursorSceneState scene_;
  Batch2D batch_;
  RgbaImage frame_;
  std::vector<SurfaceEvent> events_;
  std::vector<std::string> pending_captures_;  // paths for CAPTURE_FRAME, written next frame

  int64_t next_frame_write_ns_ = 0;  // 0: write the first frame as soon as it is rendered
  int64_t command_seq_ = 0;
  VizStats stats_;
};

}  // namespace forearm::viz

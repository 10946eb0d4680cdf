#pragma once
// forearm-viz's bus glue: shows the task the runner announces on TASK_STATE (task "prosthesis":
// the prosthesis scene, anything else: the cursor scene; --scene forces one) for the set-points
// on SETPOINT; turns a left click in the window into ACTIVATE/DEACTIVATE on CONTROL_CMD (thesis
// §5.3.1: control starts with a click in the task window); shows the tracker's guidance
// (TRACKER_STATUS, while aligning or calibrating) as a banner, and a SIMULATED SENSOR strip
// while TRACKER_STATUS says the samples carry FLAG_SIMULATED (the viz does not subscribe to the
// 1 kHz IMU itself: the tracker hears every sample and reports it); writes frames as PNG when asked
// (CAPTURE_FRAME) or periodically (headless runs and CI).
//
// Input devices (--input): "tracker" (the default: the tracker's set-points, clicks activate),
// "mouse" (§5.5.1: the pointer sets (φ1, φ2) by mouse_input.hpp's mapping; the node publishes
// setpoint_t on SETPOINT every frame once the pointer has been in the window, mode MODE_MOUSE,
// source kMouseSetpointSource, active; it then shows only its own set-points, and in the
// single-DoF task holds φ2 at 0; the task runner's SET_SETPOINT moves the hand to a prosthesis
// trial's start, from where the pointer moves it on), "keyboard-emg" (keyboard_emg.hpp:
// emg_sample_t on EMG every frame, for the tracker's four-channel control; clicks still activate).
//
// With an operator-panel surface, each frame also draws operator_panel and publishes its clicks
// on CONTROL_CMD (source kPanelSource): task buttons as command kTaskCommand with argument
// "task:start" / "task:pause" / "task:resume" / "task:abort" for the task runner; "Align
// sensor" / "Calibrate" as ALIGN_START / CALIBRATE_START for the tracker; a click in the training
// miniature as "training:target" with the spot in setpoint_rad, and Start test as "task:start".
// Periodic frames then include panel_NNNNNN.png next to frame_NNNNNN.png. Between the targets of
// a training phase the participant's view shows no target (free control).
//
// While a test trial runs (TASK_STATE phase waiting … timeout, not training) the participant's
// pointer is confined to the window (RenderSurface::confine_pointer), so a click cannot land on
// the conductor's screen; between runs, in training and when done it is free. The conductor's
// F12 in that window frees it during a run too (pointer_hold.hpp; the panel says "pointer free
// (F12)"). Frames are paced at options.fps (forearm-viz sets it to the monitor's refresh in a
// window), and frames that missed their refresh are counted (frame_pacing.hpp), in the exit
// summary and latency_json().
//
// With a questionnaire (--questionnaire) the panel shows questionnaire_form's parts due for the block (those after it once TASK_STATE says
// PHASE_DONE), writes the answers to --questionnaire-out as they are entered and publishes each
// line on QUESTIONNAIRE_ANSWER (for a session host on another PC), and when the parts after the
// block are through publishes them all again and kTaskCommand "questionnaire:done".
// Scenes and rendering stay bus-free; this class only moves data between them.

#include "bus/channels.hpp"
#include "bus/task_commands.hpp"
#include "viz/gl/batch2d.hpp"
#include "viz/scenes/cursor_scene.hpp"
#include "viz/frame_pacing.hpp"
#include "viz/input/keyboard_emg.hpp"
#include "viz/panel/operator_panel.hpp"
#include "viz/input/pointer_hold.hpp"
#include "viz/panel/questionnaire_form.hpp"
#include "viz/scenes/prosthesis_scene.hpp"
#include "viz/gl/render_surface.hpp"
#include "viz/gl/renderer2d.hpp"
#include "viz/scenes/target_spec.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace forearm::viz {

enum class SceneChoice { kFromTask, kCursor, kProsthesis };
enum class InputDevice { kTracker, kMouse, kKeyboardEmg };
// Whose set-points the display shows (with --input tracker): any, only the tracker's, or only
// mouse set-points from the bus (a simulated participant's mouse, forearm-participant).
enum class SetpointSource { kAny, kTracker, kMouse };

inline constexpr const char* kMouseSetpointSource = "forearm-viz:mouse";
inline constexpr const char* kKeyboardEmgDeviceId = "forearm-viz:keyboard";
inline constexpr const char* kPanelSource = "forearm-viz:panel";
using bus::kTaskCommand;  // bus/task_commands.hpp

struct VizNodeOptions {
  SceneChoice scene = SceneChoice::kFromTask;
  InputDevice input = InputDevice::kTracker;
  SetpointSource show_setpoints = SetpointSource::kAny;
  std::string participant_id;  // shown on the operator panel
  std::string group;
  std::string questionnaire;      // instrument name or file; "" for none (needs the panel)
  std::string questionnaire_out;  // the session's questionnaire.jsonl
  std::string block;              // the protocol block shown, for the questionnaire's parts
  double fps = 30.0;
  std::string frames_dir;      // where periodic frames go; "" writes none
  double frame_every_s = 1.0;  // period of the periodic frames; 0 writes every frame
  double duration_s = 0.0;     // stop after this long; 0 runs until stopped
  bool confine_pointer_in_trial = true;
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
  int64_t tracker_statuses_received = 0;
  int64_t trial_results_received = 0;
  int64_t mouse_setpoints_published = 0;
  int64_t emg_samples_published = 0;
  int64_t panel_frames_rendered = 0;
  int64_t panel_frames_written = 0;
  double render_ms_total = 0;  // scene build + draw + glFinish, per frame, summed
  double render_ms_max = 0;
  double elapsed_s = 0;  // wall time of run()
  // Per frame that showed a new tracker set-point, host ms from that set-point's publication
  // (setpoint_t.utime), and from its input sample's (sample_utime: IMU or EMG, end to end), to
  // the frame's present() returning (with vsync, the buffer swap). The set-point shown is the
  // newest; one that is never shown (a newer one came within the frame) is not counted.
  std::vector<double> setpoint_to_frame_ms;
  std::vector<double> sample_to_frame_ms;

  double render_ms_mean() const {
    return frames_rendered > 0 ? render_ms_total / double(frames_rendered) : 0.0;
  }
};

class VizNode {
 public:
  // Subscribes on `lcm`; `lcm`, `surface` and `panel_surface` must outlive the node. Creates
  // frames_dir if it is given and missing; throws std::runtime_error naming it if that fails.
  // `panel_surface`: where the operator panel goes (a second window or offscreen); none if null.
  VizNode(lcm::LCM& lcm, bus::Channels channels, RenderSurface& surface, VizNodeOptions options,
          RenderSurface* panel_surface = nullptr);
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
  const ProsthesisSceneState& prosthesis_state() const { return prosthesis_; }
  const PanelInfo& panel_info() const { return panel_info_; }
  // The scene the last frame showed.
  bool showing_prosthesis() const;
  // The panel, if there is one (tests find its buttons through it).
  OperatorPanel* panel() { return panel_.get(); }
  const FramePacing& pacing() const { return pacing_; }
  // A trial runs (the last TASK_STATE's phase is waiting, running, in target, success or
  // timeout): the pointer is confined to the participant's window.
  bool trial_running() const;
  // The questionnaire on the panel, if there is one.
  QuestionnaireForm* questionnaire() { return questionnaire_.get(); }
  // "rendered 30 frames in 1.0 s (…), wrote 2 PNG frames to …, received …": for the exit line.
  std::string summary() const;
  // The latency figures above as JSON (ms; p50, p99, max, count) with the frame period, and
  // the frames: rendered, dropped, the interval between presents (p50, p99, max), the refresh.
  std::string latency_json() const;

 private:
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const forearm::setpoint_t* msg);
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&,
                     const forearm::task_state_t* msg);
  void on_control_cmd(const lcm::ReceiveBuffer*, const std::string&,
                      const forearm::control_cmd_t* msg);
  void on_tracker_status(const lcm::ReceiveBuffer*, const std::string&,
                         const forearm::tracker_status_t* msg);
  void on_trial_result(const lcm::ReceiveBuffer*, const std::string&,
                       const forearm::trial_result_t* msg);

  void drain_bus();
  void wait_for_bus_until(int64_t deadline_ns);
  void handle_input();
  void hold_participant_pointer();  // pointer_hold.hpp, with the conductor's F12
  void publish_questionnaire();     // the new answers on the bus, and Done
  void publish_command(int8_t command, const char* source = "viz:click",
                       const std::string& argument = "",
                       const std::optional<Vec2>& setpoint_rad = std::nullopt);
  void set_phi(const Vec2& phi_rad, bool active, bool frozen);
  void publish_mouse_setpoint();
  void publish_keyboard_emg(int64_t now_ns);
  void render_participant(int width, int height);
  void render_panel(int64_t now_ns, bool write_png_frame);
  // Returns whether a periodic frame was written (the panel's is written with it).
  bool write_due_frames(int64_t now_ns);

  lcm::LCM& lcm_;
  bus::Channels channels_;
  RenderSurface& surface_;
  VizNodeOptions options_;
  Renderer2D renderer_;
  ProsthesisScene prosthesis_scene_;
  std::unique_ptr<OperatorPanel> panel_;
  std::unique_ptr<QuestionnaireForm> questionnaire_;
  std::vector<lcm::Subscription*> subscriptions_;

  CursorSceneState scene_;
  ProsthesisSceneState prosthesis_;
  std::string task_;            // TASK_STATE.task, "" until one arrives
  std::string banner_;          // the tracker's guidance while aligning or calibrating
  std::string simulated_text_;  // "SIMULATED SENSOR (…)" while the tracker hears simulated samples
  PanelInfo panel_info_;
  KeyboardEmg keyboard_emg_;
  bool mouse_seen_ = false;               // the pointer has been in the window
  Vec2 mouse_phi_rad_ = Vec2::Zero();     // the pointer's mapping (mouse_input.hpp)
  Vec2 mouse_offset_rad_ = Vec2::Zero();  // added to it since the last SET_SETPOINT
  int64_t mouse_utime_ = 0;               // host time of the last pointer event
  int64_t last_emg_ns_ = 0;
  int64_t last_panel_ns_ = 0;
  int64_t setpoint_seq_ = 0;
  bool setpoint_unshown_ = false;  // a tracker set-point arrived since the last frame
  int64_t unshown_setpoint_utime_ = 0;
  int64_t unshown_sample_utime_ = 0;
  int64_t emg_seq_ = 0;
  Batch2D batch_;
  RgbaImage frame_;
  RgbaImage panel_frame_;
  std::vector<SurfaceEvent> events_;
  std::vector<std::string> pending_captures_;  // paths for CAPTURE_FRAME, written next frame

  int64_t next_frame_write_ns_ = 0;  // 0: write the first frame as soon as it is rendered
  int64_t command_seq_ = 0;
  PointerHold pointer_hold_;
  int pointer_key_presses_ = 0;   // F12 in the participant's window since the last frame
  size_t answers_published_ = 0;  // of questionnaire_->lines_written()
  VizStats stats_;
  FramePacing pacing_;
};

}  // namespace forearm::viz

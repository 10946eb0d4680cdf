#pragma once
// The test conductor's operator panel (Dear ImGui), in its own window or, headless, its own
// offscreen surface, separate from what the participant sees: participant, device, task and
// run; buttons to start, pause, resume and abort the task and to start the tracker's guided
// alignment, calibration and four-channel adjustment (start, accept the proposal, cancel); the
// live trial count and metrics from TRIAL_RESULT; the tracker's status from TRACKER_STATUS
// (rates, gaps, active, reason, calibration and alignment ids, guidance; two sEMG bars with the
// U_on and U_high marks: the envelopes and the thresholds in effect, or proposed, at the status'
// rate), and below the title a SIMULATED SENSOR strip while TRACKER_STATUS says the samples are
// simulated. While an sEMG proposal waits, three fields (U_on, U_high, t_s) prefilled with it
// let the conductor change it before Accept. While TASK_STATE says a training phase runs
// (§6.3.1), a miniature of the participant's plot (training_miniature.hpp) where a click places
// the next training target, and a "Start test" button (task:start) that ends the training. The
// panel only shows and reports clicks; the node turns clicks into CONTROL_CMD.
//
// Input comes as SurfaceEvents from the panel's surface (MouseMove, MousePress, MouseRelease),
// so a test drives the buttons with synthetic events exactly as a GLFW window would.

#include "viz/panel/imgui_renderer.hpp"
#include "viz/gl/render_surface.hpp"
#include "viz/panel/training_miniature.hpp"

#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

struct ImGuiContext;

namespace forearm::viz {

class QuestionnaireForm;

enum class PanelAction {
  kTaskStart,
  kTaskPause,
  kTaskResume,
  kTaskAbort,
  kAlignStart,
  kCalibrateStart,
  kEmgAdjustStart,  // the tracker's four-channel adjustment (EMG_ADJUST_*)
  kEmgAdjustAccept,
  kEmgAdjustCancel,
  kStartTest,  // the training's end: task:start
};
inline constexpr int kPanelActionCount = 10;

// "task:start" (also kStartTest), "task:pause", "task:resume", "task:abort" for the task actions (the
// control_cmd_t argument the task runner acts on); "" for the tracker's own commands.
const char* panel_action_argument(PanelAction action);

// One electrode's bar on the panel, as shares of its length: the bar spans 0 to 1.25 · U_high, so
// that U_high sits at 0.8 and an envelope above it still shows. fill is 0 for NaN (not measured).
struct EmgBar {
  float fill = 0, u_on = 0, u_high = 0;
};
EmgBar emg_bar(double envelope_v, double u_on_v, double u_high_v);

// The conductor's values for a waiting sEMG proposal: shown while TRACKER_STATUS says one waits
// (STATE_ADJUSTING_EMG with every step done; its emg_u_on_v, emg_u_high_v, emg_t_s are then the
// proposal), filled from it when it first shows or changes, and kept while the conductor edits.
struct EmgAdjustmentEdit {
  bool shown = false;
  double u_on_v = 0, u_high_v = 0, t_s = 0;
  void update(const forearm::tracker_status_t& status);

 private:
  double from_[3] = {NAN, NAN, NAN};  // the proposal the fields were filled from
};
// EMG_ADJUST_ACCEPT's argument for the edit: "" while no proposal shows (the tracker then says
// there is nothing to accept), else {"u_on_v":…,"u_high_v":…,"t_s":…} (shortest exact decimals).
// The tracker validates it (orientation/four_channel_config.hpp apply_adjustment_changes).
std::string emg_accept_argument(const EmgAdjustmentEdit& edit);
enum class EmgField { kUOn, kUHigh, kTs };

// Running totals over the finished trials of the session (as TRIAL_RESULT reports them).
struct TrialTally {
  int trials = 0;
  int successes = 0;
  int overshoots = 0;
  double completion_time_sum_s = 0;  // over successful trials
  double path_efficiency_sum = 0;    // over successful trials with a finite PE
  int path_efficiency_count = 0;
  std::string last;  // one line about the latest trial

  void add(const forearm::trial_result_t& result);
  double completion_rate() const { return trials > 0 ? double(successes) / trials : 0.0; }
};

struct PanelInfo {
  std::string participant_id;
  std::string group;
  std::optional<forearm::task_state_t> task;         // the last TASK_STATE
  std::optional<forearm::tracker_status_t> tracker;  // the last TRACKER_STATUS
  TrialTally tally;
  QuestionnaireForm* questionnaire = nullptr;  // drawn while a part is due (questionnaire_form)
  bool pointer_released = false;  // the conductor's F12 freed the pointer (pointer_hold.hpp)
};

class OperatorPanel {
 public:
  // Makes `surface` current and sets up ImGui and its renderer on it; `surface` must outlive
  // the panel.
  explicit OperatorPanel(RenderSurface& surface);
  ~OperatorPanel();
  OperatorPanel(const OperatorPanel&) = delete;
  OperatorPanel& operator=(const OperatorPanel&) = delete;

  // One panel frame: makes the surface current, polls its events, lays out and draws the panel
  // (not presented: the caller may read the pixels first). Returns the buttons clicked.
  std::vector<PanelAction> frame(const PanelInfo& info, double dt_s);

  // Where a button was drawn in the last frame (x0, y0, x1, y1 in framebuffer pixels), for
  // tests that click it; nullopt before the first frame.
  std::optional<std::array<float, 4>> button_rect(PanelAction action) const;
  // The training miniature of the last frame (nullopt when none was drawn), and the target a
  // click in it placed (φ in rad), taken once.
  std::optional<MiniatureRect> training_miniature() const { return miniature_; }
  std::optional<Vec2> take_training_target();

  RenderSurface& surface() { return surface_; }

  // The sEMG proposal's fields as the conductor left them, and where each was drawn in the last
  // frame (nullopt while no proposal shows).
  const EmgAdjustmentEdit& emg_adjustment_edit() const { return emg_edit_; }
  std::optional<std::array<float, 4>> emg_field_rect(EmgField field) const;

 private:
  void feed_input();
  void layout(const PanelInfo& info, std::vector<PanelAction>& clicked);
  bool button(const char* label, PanelAction action);
  void emg_bars(const forearm::tracker_status_t& status);
  void emg_adjustment_fields(const forearm::tracker_status_t& status);
  void training_section(const forearm::task_state_t& task, std::vector<PanelAction>& clicked);

  RenderSurface& surface_;
  ImGuiContext* context_ = nullptr;
  std::optional<ImGuiRenderer> renderer_;
  std::vector<SurfaceEvent> events_;
  std::array<bool, 3> release_next_frame_{};  // a press and release in one poll: see feed_input
  std::vector<int> keys_release_next_frame_;  // likewise for keys (the form's Enter, Backspace)
  std::array<std::optional<std::array<float, 4>>, kPanelActionCount> button_rects_;
  EmgAdjustmentEdit emg_edit_;
  std::array<std::optional<std::array<float, 4>>, 3> emg_field_rects_;
  std::optional<MiniatureRect> miniature_;
  std::optional<Vec2> placed_training_target_;
};

}  // namespace forearm::viz

#include "viz/panel/operator_panel.hpp"

#include "bus/message_names.hpp"
#include "bus/task_commands.hpp"
#include "viz/panel/questionnaire_form.hpp"
#include "viz/scenes/status_overlay.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace forearm::viz {

namespace {

using bus::task_phase_name;
using bus::tracker_state_name;

const char* or_dash(const std::string& s) { return s.empty() ? "-" : s.c_str(); }

// A filled strip the panel's width in the participant view's SIMULATED SENSOR colour, with the
// text in white: the conductor sees at once that no real sensor is connected.
void simulated_banner(const std::string& text) {
  if (text.empty()) return;
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x;
  const float h = ImGui::GetTextLineHeight() + 8.0f;
  const auto c = kSimulatedColour;
  ImGui::GetWindowDrawList()->AddRectFilled(at, ImVec2(at.x + w, at.y + h),
                                            IM_COL32(c.r, c.g, c.b, c.a));
  const std::string line = text + ": no real sensor; the samples carry FLAG_SIMULATED";
  const float text_w = ImGui::CalcTextSize(line.c_str()).x;
  ImGui::SetCursorScreenPos(ImVec2(at.x + std::max(4.0f, (w - text_w) / 2), at.y + 4.0f));
  ImGui::TextColored(ImVec4(1, 1, 1, 1), "%s", line.c_str());
  ImGui::SetCursorScreenPos(ImVec2(at.x, at.y + h + 4.0f));
  ImGui::Dummy(ImVec2(0, 0));
}

}  // namespace

const char* panel_action_argument(PanelAction action) {
  switch (action) {
    case PanelAction::kTaskStart:
    case PanelAction::kStartTest:
      return bus::kTaskStart;
    case PanelAction::kTaskPause:
      return bus::kTaskPause;
    case PanelAction::kTaskResume:
      return bus::kTaskResume;
    case PanelAction::kTaskAbort:
      return bus::kTaskAbort;
    default:
      return "";
  }
}

void TrialTally::add(const forearm::trial_result_t& r) {
  ++trials;
  overshoots += r.overshoots;
  if (r.success) {
    ++successes;
    completion_time_sum_s += r.completion_time_s;
    if (std::isfinite(r.path_efficiency)) {
      path_efficiency_sum += r.path_efficiency;
      ++path_efficiency_count;
    }
  }
  last = fmt::format("run {} trial {}: {}, CT {:.2f} s, PE {:.2f}, {} overshoots", r.run, r.trial,
                     r.success ? "success" : "timeout", r.completion_time_s, r.path_efficiency,
                     r.overshoots);
}

EmgBar emg_bar(double u, double u_on, double u_high) {
  EmgBar b;
  const double full = 1.25 * u_high;
  if (!(full > 0)) return b;
  auto share = [&](double v) {
    return float(std::isfinite(v) ? std::clamp(v / full, 0.0, 1.0) : 0.0);
  };
  b.fill = share(u);
  b.u_on = share(u_on);
  b.u_high = share(u_high);
  return b;
}

void EmgAdjustmentEdit::update(const forearm::tracker_status_t& st) {
  shown = st.state == forearm::tracker_status_t::STATE_ADJUSTING_EMG && st.step_total > 0 &&
          st.step_done >= st.step_total;
  if (!shown) {
    std::fill(std::begin(from_), std::end(from_), NAN);  // the next proposal fills again
    return;
  }
  const double proposal[3] = {st.emg_u_on_v, st.emg_u_high_v, st.emg_t_s};
  if (std::equal(std::begin(proposal), std::end(proposal), std::begin(from_))) return;
  std::copy(std::begin(proposal), std::end(proposal), std::begin(from_));
  u_on_v = proposal[0];
  u_high_v = proposal[1];
  t_s = proposal[2];
}

std::string emg_accept_argument(const EmgAdjustmentEdit& e) {
  if (!e.shown) return "";
  return fmt::format(R"({{"u_on_v":{},"u_high_v":{},"t_s":{}}})", e.u_on_v, e.u_high_v, e.t_s);
}

OperatorPanel::OperatorPanel(RenderSurface& surface) : surface_(surface) {
  surface_.make_current();
  IMGUI_CHECKVERSION();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the lab's working directory
  io.LogFilename = nullptr;
  // The keys a text field needs, as GLFW numbers them (SurfaceEvent::key).
  const std::pair<ImGuiKey_, int> keys[] = {
      {ImGuiKey_Tab, 258},       {ImGuiKey_LeftArrow, 263}, {ImGuiKey_RightArrow, 262},
      {ImGuiKey_Home, 268},      {ImGuiKey_End, 269},       {ImGuiKey_Delete, 261},
      {ImGuiKey_Backspace, 259}, {ImGuiKey_Enter, 257},     {ImGuiKey_KeyPadEnter, 335}};
  for (const auto& [imgui_key, glfw_key] : keys) io.KeyMap[imgui_key] = glfw_key;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0;
  try {
    renderer_.emplace(surface_.gl());
  } catch (...) {
    ImGui::DestroyContext(context_);
    throw;
  }
}

OperatorPanel::~OperatorPanel() {
  surface_.make_current();
  renderer_.reset();
  ImGui::DestroyContext(context_);
}

void OperatorPanel::feed_input() {
  ImGuiIO& io = ImGui::GetIO();
  // ImGui 1.86 samples the button state once per frame, so a press and its release in the same
  // poll would be lost: the release waits for the next frame.
  for (int b = 0; b < 3; ++b) {
    if (release_next_frame_[b]) io.MouseDown[b] = false;
    release_next_frame_[b] = false;
  }
  for (int key : keys_release_next_frame_) io.KeysDown[key] = false;
  keys_release_next_frame_.clear();
  surface_.poll_events(events_);
  std::array<bool, 3> pressed_now{};
  std::vector<int> keys_pressed_now;
  for (const SurfaceEvent& e : events_) {
    const int n_keys = int(sizeof(io.KeysDown) / sizeof(io.KeysDown[0]));
    if (e.kind == SurfaceEvent::Kind::kText) {
      io.AddInputCharacter(e.codepoint);
      continue;
    }
    if (e.kind == SurfaceEvent::Kind::kKeyPress || e.kind == SurfaceEvent::Kind::kKeyRelease) {
      if (e.key < 0 || e.key >= n_keys) continue;
      if (e.kind == SurfaceEvent::Kind::kKeyPress) {
        io.KeysDown[e.key] = true;
        keys_pressed_now.push_back(e.key);
      } else if (std::find(keys_pressed_now.begin(), keys_pressed_now.end(), e.key) !=
                 keys_pressed_now.end()) {
        keys_release_next_frame_.push_back(e.key);
      } else {
        io.KeysDown[e.key] = false;
      }
      continue;
    }
    io.MousePos = ImVec2(float(e.x_px), float(e.y_px));
    if (e.button < 0 || e.button > 2) continue;
    if (e.kind == SurfaceEvent::Kind::kMousePress) {
      io.MouseDown[e.button] = true;
      pressed_now[e.button] = true;
    } else if (e.kind == SurfaceEvent::Kind::kMouseRelease) {
      if (pressed_now[e.button])
        release_next_frame_[e.button] = true;
      else
        io.MouseDown[e.button] = false;
    }
  }
}

bool OperatorPanel::button(const char* label, PanelAction action) {
  const bool clicked = ImGui::Button(label);
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  button_rects_[int(action)] = std::array<float, 4>{a.x, a.y, b.x, b.y};
  return clicked;
}

// One bar per electrode with ticks at U_on and U_high (the adjustment's live view).
void OperatorPanel::emg_bars(const forearm::tracker_status_t& tr) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (int c = 0; c < 2; ++c) {
    const EmgBar b = emg_bar(tr.emg_envelope_v[c], tr.emg_u_on_v, tr.emg_u_high_v);
    const std::string label = fmt::format("E{} {:.3f} V", c + 1, tr.emg_envelope_v[c]);
    ImGui::ProgressBar(b.fill, ImVec2(-1, 0), label.c_str());
    const ImVec2 a = ImGui::GetItemRectMin(), z = ImGui::GetItemRectMax();
    for (const auto& [share, colour] : {std::pair{b.u_on, IM_COL32(255, 255, 255, 255)},
                                        std::pair{b.u_high, IM_COL32(255, 60, 60, 255)}}) {
      const float x = a.x + share * (z.x - a.x);
      draw->AddLine(ImVec2(x, a.y), ImVec2(x, z.y), colour, 2.0f);
    }
  }
  ImGui::Text("U_on %.3f V (white)   U_high %.3f V (red)", tr.emg_u_on_v, tr.emg_u_high_v);
}

// The proposal's values, editable before Accept (the control has one threshold pair, §3.2).
void OperatorPanel::emg_adjustment_fields(const forearm::tracker_status_t& tr) {
  emg_edit_.update(tr);
  emg_field_rects_ = {};
  if (!emg_edit_.shown) return;
  ImGui::Text("proposal (change before Accept):");
  const std::tuple<const char*, double*, const char*, EmgField> fields[] = {
      {"U_on V", &emg_edit_.u_on_v, "%.4f", EmgField::kUOn},
      {"U_high V", &emg_edit_.u_high_v, "%.4f", EmgField::kUHigh},
      {"t_s s", &emg_edit_.t_s, "%.3f", EmgField::kTs}};
  for (const auto& [label, value, format, field] : fields) {
    if (field != EmgField::kUOn) ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::InputDouble(label, value, 0, 0, format);
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    emg_field_rects_[int(field)] = std::array<float, 4>{a.x, a.y, b.x, b.y};
  }
}

// The training: the miniature of the participant's plot with the current target and the cursor;
// a click in it places the next target; Start test ends the training.
void OperatorPanel::training_section(const forearm::task_state_t& t,
                                     std::vector<PanelAction>& clicked) {
  ImGui::Separator();
  ImGui::TextWrapped(
      "TRAINING (not counted): click in the miniature to place the next %s (%d placed), then "
      "Start test",
      t.task == "prosthesis" ? "start configuration" : "target", t.training_targets);
  // Big enough to aim at, small enough to leave the rest of the panel in view.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float side = std::clamp(std::min(avail.x * 0.5f, avail.y * 0.45f), 100.0f, 240.0f);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("training-miniature", ImVec2(side, side));
  const MiniatureRect rect{at.x, at.y, side};
  miniature_ = rect;
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    placed_training_target_ = miniature_to_phi(m.x, m.y, rect);
  }
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(at, ImVec2(at.x + side, at.y + side), IM_COL32(255, 255, 255, 255));
  const auto point = [&](double phi1, double phi2) {
    float x = 0, y = 0;
    phi_to_miniature(Vec2(phi1, phi2), rect, x, y);
    return ImVec2(x, y);
  };
  const double grid_rad = deg_to_rad(30.0);
  for (int k = -2; k <= 2; ++k) {
    const ImU32 c = k == 0 ? IM_COL32(120, 120, 120, 255) : IM_COL32(205, 205, 205, 255);
    draw->AddLine(point(k * grid_rad, -kPi / 2), point(k * grid_rad, kPi / 2), c);
    draw->AddLine(point(-kPi / 2, k * grid_rad), point(kPi / 2, k * grid_rad), c);
  }
  const float px_per_rad = side / float(kPi);
  const bool shown = t.phase != forearm::task_state_t::PHASE_IDLE;
  if (shown && t.task == "prosthesis") {
    draw->AddCircle(point(t.start_rad[0], t.start_rad[1]), 5.0f, IM_COL32(214, 39, 40, 255), 0,
                    2.0f);
    draw->AddCircle(point(0, 0), float(t.target_radius_rad) * px_per_rad,
                    IM_COL32(44, 160, 44, 255), 0, 2.0f);
  } else if (shown) {
    draw->AddCircleFilled(point(t.target_rad[0], t.target_rad[1]),
                          std::max(2.0f, float(t.target_radius_rad) * px_per_rad),
                          IM_COL32(214, 39, 40, 255));
  }
  draw->AddCircleFilled(point(t.cursor_rad[0], t.cursor_rad[1]), 3.0f, IM_COL32(20, 40, 170, 255));
  draw->AddRect(at, ImVec2(at.x + side, at.y + side), IM_COL32(60, 60, 60, 255));
  if (button("Start test", PanelAction::kStartTest)) clicked.push_back(PanelAction::kStartTest);
}

std::optional<Vec2> OperatorPanel::take_training_target() {
  std::optional<Vec2> t = placed_training_target_;
  placed_training_target_.reset();
  return t;
}

void OperatorPanel::layout(const PanelInfo& info, std::vector<PanelAction>& clicked) {
  ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("operator", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("forearm operator panel");
  if (info.tracker)
    simulated_banner(
        simulated_sensor_text(info.tracker->imu_simulated, info.tracker->emg_simulated));
  ImGui::Separator();
  ImGui::Text("participant %s   group %s", or_dash(info.participant_id), or_dash(info.group));
  if (info.questionnaire != nullptr && info.questionnaire->showing()) {
    ImGui::Separator();
    info.questionnaire->draw();
  }
  if (info.task) {
    const forearm::task_state_t& t = *info.task;
    ImGui::Text("device %s   task %s   schedule %s", or_dash(t.device), or_dash(t.task),
                or_dash(t.schedule_id));
    ImGui::Text("run %d   trial %d/%d   %s   %.1f s (dwell %.1f/%.1f s, timeout %.0f s)", t.run,
                t.trial, t.trials_in_run, task_phase_name(t.phase), t.elapsed_s, t.dwell_s,
                t.dwell_required_s, t.timeout_s);
  } else {
    ImGui::TextDisabled("no task runner heard yet (TASK_STATE)");
  }
  if (info.pointer_released) ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "pointer free (F12)");

  // Task buttons: the task runner acts on them (CONTROL_CMD, argument task:*).
  const std::pair<const char*, PanelAction> task_buttons[] = {{"Start", PanelAction::kTaskStart},
                                                              {"Pause", PanelAction::kTaskPause},
                                                              {"Resume", PanelAction::kTaskResume},
                                                              {"Abort", PanelAction::kTaskAbort}};
  for (const auto& [label, action] : task_buttons) {
    if (action != PanelAction::kTaskStart) ImGui::SameLine();
    if (button(label, action)) clicked.push_back(action);
  }
  miniature_.reset();
  if (info.task && info.task->training) training_section(*info.task, clicked);

  ImGui::Separator();
  const TrialTally& s = info.tally;
  ImGui::Text("trials finished %d   successes %d (%.0f %%)   overshoots %d", s.trials, s.successes,
              100.0 * s.completion_rate(), s.overshoots);
  if (s.successes > 0)
    ImGui::Text(
        "mean CT %.2f s   mean PE %.2f (successful trials)", s.completion_time_sum_s / s.successes,
        s.path_efficiency_count > 0 ? s.path_efficiency_sum / s.path_efficiency_count : NAN);
  if (!s.last.empty()) ImGui::TextWrapped("last: %s", s.last.c_str());

  ImGui::Separator();
  if (info.tracker) {
    const forearm::tracker_status_t& tr = *info.tracker;
    ImGui::Text("tracker %s   control %s   filter %s", tracker_state_name(tr.state),
                tr.control_active ? "on" : "off", or_dash(tr.filter));
    ImGui::Text("IMU %.1f Hz   age %.1f ms   received %lld   rejected %lld", tr.imu_rate_hz,
                tr.sample_age_ms, (long long)tr.samples_received, (long long)tr.samples_rejected);
    ImGui::Text("gaps %lld   missing %lld   out of order %lld", (long long)tr.gaps,
                (long long)tr.samples_missing, (long long)tr.samples_out_of_order);
    ImGui::Text("calibration %s   alignment %s",
                tr.calibration_id.empty() ? "none (uncalibrated)" : tr.calibration_id.c_str(),
                tr.alignment_id.empty() ? "default" : tr.alignment_id.c_str());
    if (!tr.reason.empty()) ImGui::TextWrapped("reason: %s", tr.reason.c_str());
    if (tr.step_total > 0 || !tr.guidance.empty())
      ImGui::TextWrapped("step %d/%d: %s", tr.step_done, tr.step_total, or_dash(tr.guidance));
    emg_bars(tr);
    emg_adjustment_fields(tr);
  } else {
    ImGui::TextDisabled("no tracker heard yet (TRACKER_STATUS)");
  }
  if (button("Align sensor", PanelAction::kAlignStart)) clicked.push_back(PanelAction::kAlignStart);
  ImGui::SameLine();
  if (button("Calibrate", PanelAction::kCalibrateStart))
    clicked.push_back(PanelAction::kCalibrateStart);
  const std::pair<const char*, PanelAction> emg_buttons[] = {
      {"Adjust sEMG", PanelAction::kEmgAdjustStart},
      {"Accept sEMG", PanelAction::kEmgAdjustAccept},
      {"Cancel sEMG", PanelAction::kEmgAdjustCancel}};
  for (const auto& [label, action] : emg_buttons) {
    ImGui::SameLine();
    if (button(label, action)) clicked.push_back(action);
  }
  ImGui::End();
}

std::vector<PanelAction> OperatorPanel::frame(const PanelInfo& info, double dt_s) {
  surface_.make_current();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  const int w = surface_.width_px(), h = surface_.height_px();
  io.DisplaySize = ImVec2(float(w), float(h));
  io.DeltaTime = dt_s > 0 ? float(dt_s) : 1.0f / 60.0f;  // ImGui asserts on a zero step
  feed_input();
  std::vector<PanelAction> clicked;
  ImGui::NewFrame();
  layout(info, clicked);
  ImGui::Render();
  renderer_->render(*ImGui::GetDrawData(), w, h);
  return clicked;
}

std::optional<std::array<float, 4>> OperatorPanel::button_rect(PanelAction action) const {
  return button_rects_[int(action)];
}

std::optional<std::array<float, 4>> OperatorPanel::emg_field_rect(EmgField field) const {
  return emg_field_rects_[int(field)];
}

}  // namespace forearm::viz

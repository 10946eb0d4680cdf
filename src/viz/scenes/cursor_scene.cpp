#include "viz/scenes/cursor_scene.hpp"

#include "viz/scenes/status_overlay.hpp"
#include "viz/gl/text2d.hpp"

#include <algorithm>
#include <cmath>

namespace forearm::viz {

namespace {

constexpr float kTickLabelScale = 2.0f;
constexpr float kTitleScale = 2.0f;
constexpr float kTickLabelGapPx = 8.0f;  // plot edge to tick label
constexpr float kTitleGapPx = 10.0f;     // tick labels to axis title
constexpr float kTickLengthPx = 5.0f;
constexpr Rgba8 kTargetEdgeDarken{0, 0, 0, 70};  // a faint edge keeps small targets visible

// The labels of the grid lines, from −90 to 90 in kCursorGridStepDeg (no per-frame formatting).
constexpr const char* kTickLabels[] = {"-90", "-60", "-30", "0", "30", "60", "90"};
constexpr int kTickCount = int(sizeof(kTickLabels) / sizeof(kTickLabels[0]));
static_assert(kTickCount == int(2 * kCursorPlotRangeDeg / kCursorGridStepDeg) + 1,
              "tick labels must match the range and grid step");

float snap(float v) { return std::round(v); }

}  // namespace

bool cursor_in_target(const CursorSceneState& state) {
  return (state.cursor_rad - state.target_rad).norm() <= state.target_radius_rad;
}

CursorLayout CursorLayout::for_frame(int width_px, int height_px) {
  const int avail_w = std::max(width_px - kCursorMarginLeftPx - kCursorMarginRightPx, 1);
  const int avail_h = std::max(height_px - kCursorMarginTopPx - kCursorMarginBottomPx, 1);
  CursorLayout layout;
  layout.side_px = std::min(avail_w, avail_h);
  layout.left_px = kCursorMarginLeftPx + (avail_w - layout.side_px) / 2;
  layout.top_px = kCursorMarginTopPx + (avail_h - layout.side_px) / 2;
  return layout;
}

void CursorLayout::to_pixel(const Vec2& phi_rad, float& x_px, float& y_px) const {
  const double range = 2.0 * kCursorPlotRangeDeg;
  x_px = float(left_px + (rad_to_deg(phi_rad.x()) + kCursorPlotRangeDeg) / range * side_px);
  y_px = float(top_px + (kCursorPlotRangeDeg - rad_to_deg(phi_rad.y())) / range * side_px);
}

void build_cursor_scene(const CursorSceneState& state, int width_px, int height_px, Batch2D& out) {
  const CursorLayout layout = CursorLayout::for_frame(width_px, height_px);
  const float left = float(layout.left_px), top = float(layout.top_px);
  const float side = float(layout.side_px);
  const float right = left + side, bottom = top + side;
  const float cell = side / float(kTickCount - 1);

  // Plot area and grid: grid lines first, so the φ = 0 axes and the frame draw over them.
  out.rect(left, top, right, bottom, kCursorPlotColour);
  for (int i = 1; i < kTickCount - 1; ++i) {
    const float x = snap(left + cell * float(i)), y = snap(top + cell * float(i));
    const bool axis = (i == kTickCount / 2);
    const Rgba8 colour = axis ? kCursorAxisColour : kCursorGridColour;
    out.rect(x - 0.5f, top, x + 0.5f, bottom, colour);
    out.rect(left, y - 0.5f, right, y + 0.5f, colour);
  }
  out.rect(left - 1, top - 1, right + 1, top + 1, kCursorFrameColour);
  out.rect(left - 1, bottom - 1, right + 1, bottom + 1, kCursorFrameColour);
  out.rect(left - 1, top - 1, left + 1, bottom + 1, kCursorFrameColour);
  out.rect(right - 1, top - 1, right + 1, bottom + 1, kCursorFrameColour);

  // Ticks and labels; x labels centred under the tick, y labels right-aligned to the left.
  TextStyle tick_style{kTickLabelScale, kCursorTextColour, TextDirection::kLeftToRight};
  const float label_h = kFontCapHeight * kTickLabelScale;
  float widest_y_label = 0;
  for (int i = 0; i < kTickCount; ++i) {
    const float x = snap(left + cell * float(i));
    const float y = snap(bottom - cell * float(i));  // the y labels count upwards
    out.rect(x - 1, bottom, x + 1, bottom + kTickLengthPx, kCursorFrameColour);
    out.rect(left - kTickLengthPx, y - 1, left, y + 1, kCursorFrameColour);
    const float w = text_width(kTickLabels[i], kTickLabelScale);
    widest_y_label = std::max(widest_y_label, w);
    draw_text(out, snap(x - w / 2), bottom + kTickLabelGapPx, kTickLabels[i], tick_style);
    draw_text(out, snap(left - kTickLabelGapPx - w), snap(y - label_h / 2), kTickLabels[i],
              tick_style);
  }

  // Axis titles: x centred below the x labels, y rotated and centred left of the y labels.
  constexpr const char* kXTitle = "rotation φ1 [deg]";  // UTF-8; text2d draws φ itself
  constexpr const char* kYTitle = "flexion φ2 [deg]";
  TextStyle title_style{kTitleScale, kCursorTextColour, TextDirection::kLeftToRight};
  const float x_title_w = text_width(kXTitle, kTitleScale);
  draw_text(out, snap(left + side / 2 - x_title_w / 2),
            bottom + kTickLabelGapPx + label_h + kTitleGapPx, kXTitle, title_style);
  title_style.direction = TextDirection::kBottomToTop;
  const float y_title_w = text_width(kYTitle, kTitleScale);
  const float y_title_x =
      left - kTickLabelGapPx - widest_y_label - kTitleGapPx - kFontLineHeight * kTitleScale;
  draw_text(out, snap(y_title_x), snap(top + side / 2 + y_title_w / 2), kYTitle, title_style);

  // Target, then the cursor over it. Non-finite input is not drawn (the readout shows it).
  float tx, ty;
  layout.to_pixel(state.target_rad, tx, ty);
  const float radius = float(rad_to_deg(state.target_radius_rad) * layout.px_per_deg());
  if (state.show_target && std::isfinite(tx) && std::isfinite(ty) && std::isfinite(radius) &&
      radius > 0) {
    const Rgba8 fill = cursor_in_target(state) ? kCursorTargetInColour : kCursorTargetOutColour;
    out.disc(tx, ty, radius, fill);
    out.ring(tx, ty, std::max(radius - 1.0f, 0.0f), radius, kTargetEdgeDarken);
  }
  float cx, cy;
  layout.to_pixel(state.cursor_rad, cx, cy);
  if (std::isfinite(cx) && std::isfinite(cy)) {
    cx = std::clamp(cx, left, right);
    cy = std::clamp(cy, top, bottom);
    out.rect(cx - kCursorArmPx, cy - kCursorStrokePx / 2, cx + kCursorArmPx,
             cy + kCursorStrokePx / 2, kCursorColour);
    out.rect(cx - kCursorStrokePx / 2, cy - kCursorArmPx, cx + kCursorStrokePx / 2,
             cy + kCursorArmPx, kCursorColour);
    out.disc(cx, cy, kCursorDotRadiusPx, kCursorColour, 24);
  }

  StatusLines status;
  status.control_active = state.control_active;
  status.frozen = state.frozen;
  status.mouse_input = state.mouse_input;
  status.phi_rad = state.cursor_rad;
  status.detail = state.status_detail;
  draw_status_lines(status, width_px, out);
}

}  // namespace forearm::viz

#pragma once
// The cursor-task scene (thesis Fig. 5.10, §5.4): a square plot of ±90° on both axes, x the
// rotation set-point φ1 (pronation/supination), y the flexion set-point φ2, with a grid every
// 30°, tick labels in degrees and axis titles; the target a filled circle, red, green while the
// cursor is inside; the cursor a dot with a cross; a status line saying whether control is on.
// Plain data in, triangles out: no GL and no bus here, so the geometry is testable anywhere.
//
// Layout, in framebuffer pixels with the origin at the top-left and y down (width W, height H):
//   avail_w = W − kCursorMarginLeftPx − kCursorMarginRightPx
//   avail_h = H − kCursorMarginTopPx − kCursorMarginBottomPx
//   side    = min(avail_w, avail_h)                         (integer pixels)
//   left    = kCursorMarginLeftPx + (avail_w − side) / 2    (integer division: centred in x)
//   top     = kCursorMarginTopPx  + (avail_h − side) / 2
// The plot square is [left, left + side] × [top, top + side]; the point φ = (φ1, φ2) in degrees
// is drawn at
//   x = left + (φ1 + kCursorPlotRangeDeg) / (2 kCursorPlotRangeDeg) · side
//   y = top  + (kCursorPlotRangeDeg − φ2) / (2 kCursorPlotRangeDeg) · side   (flexion up)
// and a radius of r degrees is r · side / (2 kCursorPlotRangeDeg) pixels. At 640 × 480 this is
// a 360-pixel square at (170, 50), 2 pixels per degree.

#include "common/quaternion.hpp"
#include "viz/gl/batch2d.hpp"

#include <string>

namespace forearm::viz {

inline constexpr double kCursorPlotRangeDeg = 90.0;  // the axes span ±this
inline constexpr double kCursorGridStepDeg = 30.0;
inline constexpr int kCursorMarginLeftPx = 90;  // y tick labels and the y title
inline constexpr int kCursorMarginRightPx = 30;
inline constexpr int kCursorMarginTopPx = 50;     // two status lines
inline constexpr int kCursorMarginBottomPx = 70;  // x tick labels and the x title

inline constexpr float kCursorDotRadiusPx = 4.0f;
inline constexpr float kCursorArmPx = 10.0f;  // half-length of the cross
inline constexpr float kCursorStrokePx = 2.0f;

inline constexpr Rgba8 kCursorBackgroundColour{232, 232, 232, 255};  // outside the plot
inline constexpr Rgba8 kCursorPlotColour{255, 255, 255, 255};        // inside the plot
inline constexpr Rgba8 kCursorGridColour{205, 205, 205, 255};
inline constexpr Rgba8 kCursorAxisColour{120, 120, 120, 255};  // φ = 0 lines
inline constexpr Rgba8 kCursorFrameColour{60, 60, 60, 255};
inline constexpr Rgba8 kCursorTextColour{30, 30, 30, 255};
inline constexpr Rgba8 kCursorTargetOutColour{214, 39, 40, 255};  // red
inline constexpr Rgba8 kCursorTargetInColour{44, 160, 44, 255};   // green
inline constexpr Rgba8 kCursorColour{20, 40, 170, 255};           // dark blue

struct CursorSceneState {
  Vec2 cursor_rad = Vec2::Zero();  // (φ1, φ2), the last set-point
  Vec2 target_rad = Vec2(deg_to_rad(30.0), deg_to_rad(20.0));
  double target_radius_rad = deg_to_rad(6.0);
  bool show_target = true;
  bool control_active = false;
  bool frozen = false;        // the set-point is held by the tracker's safety logic
  bool mouse_input = false;   // the viz's mouse drives the set-point (status says so)
  std::string status_detail;  // an optional second status line (e.g. the task's progress)
};

// Whether the cursor is inside the target circle (boundary counts as inside), in φ space.
bool cursor_in_target(const CursorSceneState& state);

// The plot square for a W × H frame, as documented above.
struct CursorLayout {
  int left_px = 0;
  int top_px = 0;
  int side_px = 0;

  static CursorLayout for_frame(int width_px, int height_px);
  double px_per_deg() const { return side_px / (2.0 * kCursorPlotRangeDeg); }
  // φ in rad to pixel coordinates (not clamped).
  void to_pixel(const Vec2& phi_rad, float& x_px, float& y_px) const;
};

// Appends the scene for a W × H frame to `out` (clear it first for a new frame). The cursor is
// clamped to the plot border so a set-point beyond ±90° stays visible. The frame behind the
// batch is to be cleared to kCursorBackgroundColour.
void build_cursor_scene(const CursorSceneState& state, int width_px, int height_px, Batch2D& out);

}  // namespace forearm::viz

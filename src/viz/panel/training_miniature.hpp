#pragma once
// The operator panel's miniature of the participant's view during a training phase (thesis
// §6.3.1: the conductor points at a spot on the participant's screen "with a pencil"; here the
// conductor clicks the spot in the miniature). Plain arithmetic, no GL or ImGui, so the mapping
// is tested on its own.
//
// The miniature is the cursor task's plot square (cursor_scene.hpp) scaled down: a square of
// side_px at (left_px, top_px) in the panel's framebuffer pixels (origin top-left, y down)
// spanning ±kCursorPlotRangeDeg on both axes, φ1 to the right, φ2 up:
//   φ1 = (2 (x − left) / side − 1) · kCursorPlotRangeDeg
//   φ2 = (1 − 2 (y − top) / side) · kCursorPlotRangeDeg          (degrees; clamped to ±90°)
// This is the participant plot's own mapping (CursorLayout::to_pixel, mouse_to_phi) with its
// square in place of the participant's, so a click on a spot of the miniature puts the target on
// the same spot of the participant's plot. The prosthesis task uses the same plane: the click is
// the start configuration (φ1, φ2) the hand is moved to.

#include "common/quaternion.hpp"

namespace forearm::viz {

struct MiniatureRect {
  float left_px = 0, top_px = 0, side_px = 1;
};

// (φ1, φ2) in rad for a click at (x, y), as documented above.
Vec2 miniature_to_phi(double x_px, double y_px, const MiniatureRect& rect);
// Where φ (rad) is drawn in the miniature (not clamped).
void phi_to_miniature(const Vec2& phi_rad, const MiniatureRect& rect, float& x_px, float& y_px);

}  // namespace forearm::viz

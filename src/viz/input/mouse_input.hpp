#pragma once
// The computer mouse as the reference input device (thesis §5.5.1): the pointer's position in
// the participant's window sets (φ1, φ2) directly, with no activation step.
//
// Mapping, in both scenes the same: the square of CursorLayout::for_frame(W, H) (the cursor
// task's plot, see cursor_scene.hpp) spans ±kCursorPlotRangeDeg on both axes:
//   φ1 = (x − (left + side/2)) / px_per_deg          (degrees; right is positive)
//   φ2 = ((top + side/2) − y) / px_per_deg            (up is positive, flexion)
//   px_per_deg = side / (2 kCursorPlotRangeDeg)       (2 px/° at 640 × 480)
// clamped to ±kCursorPlotRangeDeg (the joint limits the set-points must not leave). In the
// cursor task the cursor therefore sits exactly under the pointer.

#include "common/quaternion.hpp"

namespace forearm::viz {

// (φ1, φ2) in rad for the pointer at (x, y) framebuffer pixels (origin top-left) in a W × H frame.
Vec2 mouse_to_phi(double x_px, double y_px, int width_px, int height_px);

}  // namespace forearm::viz

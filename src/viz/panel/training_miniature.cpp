#include "viz/panel/training_miniature.hpp"

#include "viz/scenes/cursor_scene.hpp"

#include <algorithm>

namespace forearm::viz {

Vec2 miniature_to_phi(double x_px, double y_px, const MiniatureRect& r) {
  const double range = kCursorPlotRangeDeg;
  const double side = r.side_px > 0 ? r.side_px : 1.0;
  const double phi1 = (2.0 * (x_px - r.left_px) / side - 1.0) * range;
  const double phi2 = (1.0 - 2.0 * (y_px - r.top_px) / side) * range;
  return Vec2(std::clamp(phi1, -range, range), std::clamp(phi2, -range, range)) * kRadPerDeg;
}

void phi_to_miniature(const Vec2& phi_rad, const MiniatureRect& r, float& x_px, float& y_px) {
  const double range = kCursorPlotRangeDeg;
  const Vec2 deg = phi_rad * kDegPerRad;
  x_px = float(r.left_px + (deg.x() + range) / (2.0 * range) * r.side_px);
  y_px = float(r.top_px + (range - deg.y()) / (2.0 * range) * r.side_px);
}

}  // namespace forearm::viz

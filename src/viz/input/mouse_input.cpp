#include "viz/input/mouse_input.hpp"

#include "viz/scenes/cursor_scene.hpp"

#include <algorithm>

namespace forearm::viz {

Vec2 mouse_to_phi(double x_px, double y_px, int width_px, int height_px) {
  const CursorLayout layout = CursorLayout::for_frame(width_px, height_px);
  const double centre_x = layout.left_px + 0.5 * layout.side_px;
  const double centre_y = layout.top_px + 0.5 * layout.side_px;
  const double ppd = layout.px_per_deg();
  auto limit = [](double deg) {
    return deg_to_rad(std::clamp(deg, -kCursorPlotRangeDeg, kCursorPlotRangeDeg));
  };
  return Vec2(limit((x_px - centre_x) / ppd), limit((centre_y - y_px) / ppd));
}

}  // namespace forearm::viz

#pragma once
// 2-D overlays shared by the participant's scenes: the status lines at the top (control state
// on the left, the set-point readout on the right, the task's progress below) and the guidance
// banner the tracker asks for during alignment and calibration ("hold the forearm vertical…"),
// and the SIMULATED SENSOR strip along the bottom edge and a frame around the view whenever the
// samples the tracker hears are simulated (TRACKER_STATUS imu_simulated / emg_simulated), so
// nobody mistakes a simulated session for a participant's. The strip sits below the cursor
// scene's x title and the prosthesis scene's tolerance square, covering neither.
// Triangles into a Batch2D, so both the cursor and the prosthesis scene draw them the same way.

#include "common/quaternion.hpp"
#include "viz/gl/batch2d.hpp"

#include <string>

namespace forearm::viz {

inline constexpr float kStatusInsetPx = 10.0f;  // from the frame's left/right edge
inline constexpr float kStatusTopPx = 6.0f;
inline constexpr float kStatusLineStepPx = 18.0f;  // two lines fit in a 50-pixel top margin
inline constexpr float kBannerTopPx = 56.0f;       // below the status lines
inline constexpr Rgba8 kBannerFillColour{25, 25, 35, 225};
inline constexpr Rgba8 kBannerTextColour{255, 235, 120, 255};
inline constexpr float kSimulatedStripPx = 18.0f;  // height of the strip at the bottom edge
inline constexpr float kSimulatedFramePx = 3.0f;   // width of the frame around the view
inline constexpr Rgba8 kSimulatedColour{200, 0, 160, 255};  // magenta: no scene uses it
inline constexpr Rgba8 kSimulatedTextColour{255, 255, 255, 255};

struct StatusLines {
  bool control_active = false;
  bool frozen = false;
  bool mouse_input = false;  // the viz's own mouse drives the set-point: clicks do nothing
  Vec2 phi_rad = Vec2::Zero();
  std::string detail;  // the task's progress; "" for none
};

// The first line's words for a state ("control ACTIVE: click to stop", …).
const char* status_text(const StatusLines& status);

void draw_status_lines(const StatusLines& status, int width_px, Batch2D& out);

// A dark box across the frame below the status lines with `text` word-wrapped to fit, centred.
// Nothing for empty text.
void draw_banner(const std::string& text, int width_px, Batch2D& out);

// "SIMULATED SENSOR (IMU)", "(EMG)" or "(IMU, EMG)" for what is simulated; "" when nothing is.
std::string simulated_sensor_text(bool imu_simulated, bool emg_simulated);

// The strip at the bottom edge with `text` centred, and the frame around the view. Nothing for
// empty text.
void draw_simulated_banner(const std::string& text, int width_px, int height_px, Batch2D& out);

}  // namespace forearm::viz

#pragma once
// The window backend: a GLFW window with an OpenGL 3.3 core context on an X display. Reports
// mouse clicks (a click in the task window activates control, thesis §5.3.1), pointer motion
// (the mouse as input device, the operator panel) and keys (keyboard sEMG emulation), and closes
// on the window's close button or Esc. Several windows may be open at once (the participant's
// and the operator panel); GLFW is initialised with the first and terminated with the last.
// For a lab PC with two monitors: a window goes full screen on a chosen monitor (the
// participant's, as the thesis ran the task) or at a position on one (the conductor's panel),
// and can confine the pointer to itself (GLFW 3.3, Debian 12's, has no GLFW_CURSOR_CAPTURED: the
// X11 window underneath is grabbed with XGrabPointer's confine_to, what 3.4's mode does on X11).

#include "viz/gl/render_surface.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>

namespace forearm::viz {

struct WindowSettings {
  int width_px = 640, height_px = 480;  // ignored when full screen (the monitor's mode is used)
  std::string title;
  // Swap on the display's refresh. Only one window of a process should wait for it (the
  // participant's), or each swap waits a refresh and the frame rate halves.
  bool vsync = true;
  int msaa_samples = 4;     // multisampling: smoother circles; 0 draws as OSMesa does
  bool fullscreen = false;  // cover the monitor at its current video mode (no mode switch)
  int monitor = -1;         // index into the connected monitors (glfwGetMonitors); -1: primary
  // Top-left corner relative to the monitor's (screen coordinates); none: the monitor's corner
  // when a monitor is given, else wherever the window system puts it.
  std::optional<std::array<int, 2>> position;
  std::string monitor_option = "--monitor";  // names `monitor` in the error for a missing one
};

// Opens the window and makes its context current. Throws std::runtime_error
// "no display (…): run with --headless to render offscreen with OSMesa" when DISPLAY is unset
// or GLFW cannot open it, and "--monitor 2: only 1 monitor is connected (numbered from 0)" for a monitor that is
// not there, so the caller can print it as one line.
std::unique_ptr<RenderSurface> make_glfw_surface(const WindowSettings& settings);

}  // namespace forearm::viz

#pragma once
// The window backend: a GLFW window with an OpenGL 3.3 core context on an X display. Reports
// mouse clicks (a click in the task window activates control, thesis §5.3.1), pointer motion
// (the mouse as input device, the operator panel) and keys (keyboard sEMG emulation), and closes
// on the window's close button or Esc. Several windows may be open at once (the participant's
// and the operator panel); GLFW is initialised with the first and terminated with the last.

#include "viz/render_surface.hpp"

#include <memory>
#include <string>

namespace forearm::viz {

// Opens the window and makes its context current. Throws std::runtime_error
// "no display (…): run with --headless to render offscreen with OSMesa" when DISPLAY is unset
// or GLFW cannot open it, so the caller can print it as one line.
// `vsync`: swap on the display's refresh. Only one window of a process should wait for it (the
// participant's), or each swap waits a refresh and the frame rate halves.
std::unique_ptr<RenderSurface> make_glfw_surface(int width_px, int height_px,
                                                 const std::string& title, bool vsync = true);

}  // namespace forearm::viz

#pragma once
// The window backend: a GLFW window with an OpenGL 3.3 core context on an X display. Reports
// mouse clicks (a click in the task window activates control, thesis §5.3.1) and closes on
// the window's close button or Esc.

#include "viz/render_surface.hpp"

#include <memory>
#include <string>

namespace forearm::viz {

// Opens the window and makes its context current. Throws std::runtime_error
// "no display (…): run with --headless to render offscreen with OSMesa" when DISPLAY is unset
// or GLFW cannot open it, so the caller can print it as one line.
std::unique_ptr<RenderSurface> make_glfw_surface(int width_px, int height_px,
                                                 const std::string& title);

}  // namespace forearm::viz

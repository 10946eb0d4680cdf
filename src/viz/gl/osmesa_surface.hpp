#pragma once
// The offscreen backend: an OSMesa core-profile context rendering into a buffer in memory
// (llvmpipe), with no display. Used by headless runs, CI and the image tests.

#include "viz/gl/render_surface.hpp"

#include <memory>

namespace forearm::viz {

// Creates a width × height RGBA surface with an OpenGL core context, 3.3 or newer, and makes
// it current on this thread. Throws std::runtime_error with the reason if OSMesa cannot.
std::unique_ptr<RenderSurface> make_osmesa_surface(int width_px, int height_px);

}  // namespace forearm::viz

#include "viz/gl/render_surface.hpp"

namespace forearm::viz {

void RenderSurface::read_pixels(RgbaImage& out) const {
  const GlFunctions& g = gl();
  out.width = width_px();
  out.height = height_px();
  out.rgba.resize(std::size_t(out.width) * out.height * 4);  // keeps capacity between frames
  g.PixelStorei(GL_PACK_ALIGNMENT, 1);
  g.ReadPixels(0, 0, out.width, out.height, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
  check_gl_error(g, "glReadPixels");
}

}  // namespace forearm::viz

#include "viz/gl/osmesa_surface.hpp"

#include <GL/osmesa.h>
#include <fmt/format.h>

#include <stdexcept>
#include <vector>

namespace forearm::viz {

namespace {

void* osmesa_get_proc(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

class OsmesaSurface final : public RenderSurface {
 public:
  OsmesaSurface(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
      throw std::runtime_error(
          fmt::format("offscreen surface size {}x{} out of range (1..16384)", width, height));
    // Core profile, so the shaders and VAOs are checked the same way a window's are.
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error(
          "OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core context "
          "(is libosmesa6 with the llvmpipe driver installed?)");
    buffer_.resize(std::size_t(width) * height * 4);
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error(fmt::format("OSMesaMakeCurrent failed for {}x{}", width, height));
    }
    try {
      gl_ = load_gl_functions(&osmesa_get_proc, "OSMesaGetProcAddress");
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  ~OsmesaSurface() override { OSMesaDestroyContext(context_); }
  OsmesaSurface(const OsmesaSurface&) = delete;
  OsmesaSurface& operator=(const OsmesaSurface&) = delete;

  std::string backend_name() const override { return "osmesa"; }
  const GlFunctions& gl() const override { return gl_; }
  void make_current() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  int width_px() const override { return width_; }
  int height_px() const override { return height_; }
  void poll_events(std::vector<SurfaceEvent>& out) override { out.clear(); }
  bool close_requested() const override { return false; }
  // Nothing is shown, but the frame must be complete before anyone looks at the buffer.
  void present() override { gl_.Finish(); }

 private:
  int width_;
  int height_;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  GlFunctions gl_;
};

}  // namespace

std::unique_ptr<RenderSurface> make_osmesa_surface(int width_px, int height_px) {
  return std::make_unique<OsmesaSurface>(width_px, height_px);
}

}  // namespace forearm::viz

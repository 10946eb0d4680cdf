#pragma once
// An offscreen (OSMesa) surface that reports the input events a test injects, through the same
// poll_events() path a GLFW window uses: clicks, pointer motion, keys.

#include "viz/gl/osmesa_surface.hpp"
#include "viz/gl/render_surface.hpp"

#include <memory>
#include <string>
#include <vector>

namespace forearm::test {

class ScriptedSurface final : public viz::RenderSurface {
 public:
  ScriptedSurface(int w, int h) : inner_(viz::make_osmesa_surface(w, h)) {}

  void inject(viz::SurfaceEvent::Kind kind, double x = 0, double y = 0, int button_or_key = 0) {
    viz::SurfaceEvent e;
    e.kind = kind;
    e.x_px = x;
    e.y_px = y;
    e.button = button_or_key;
    e.key = button_or_key;
    pending_.push_back(e);
  }

  // A left click at (x, y) as ImGui needs it: move, press, release, each followed by one `frame`
  // (ImGui reads the button state once per frame).
  template <typename Frame>
  void click(double x, double y, Frame frame) {
    inject(viz::SurfaceEvent::Kind::kMouseMove, x, y);
    frame();
    inject(viz::SurfaceEvent::Kind::kMousePress, x, y, 0);
    frame();
    inject(viz::SurfaceEvent::Kind::kMouseRelease, x, y, 0);
    frame();
  }

  // One Text event per character, as a window's text input delivers typed text.
  void type_text(const std::string& ascii) {
    for (char c : ascii) {
      viz::SurfaceEvent e;
      e.kind = viz::SurfaceEvent::Kind::kText;
      e.codepoint = static_cast<unsigned char>(c);
      pending_.push_back(e);
    }
  }

  std::string backend_name() const override { return "scripted"; }
  const viz::GlFunctions& gl() const override { return inner_->gl(); }
  void make_current() override { inner_->make_current(); }
  int width_px() const override { return inner_->width_px(); }
  int height_px() const override { return inner_->height_px(); }
  void poll_events(std::vector<viz::SurfaceEvent>& out) override {
    out = pending_;
    pending_.clear();
  }
  bool close_requested() const override { return false; }
  void present() override { inner_->present(); }

 private:
  std::unique_ptr<viz::RenderSurface> inner_;
  std::vector<viz::SurfaceEvent> pending_;
};

}  // namespace forearm::test

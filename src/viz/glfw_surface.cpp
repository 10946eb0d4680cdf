#include "viz/glfw_surface.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#if FOREARM_HAVE_GLFW
// GLFW must not include a GL header: every GL call goes through GlFunctions.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#endif

namespace forearm::viz {

namespace {

constexpr const char* kHeadlessHint = "run with --headless to render offscreen with OSMesa";

}  // namespace

#if FOREARM_HAVE_GLFW

namespace {

// GLFW reports errors through a callback; keep the last one for the exception message
// (and so that GLFW does not print on its own).
std::string& last_glfw_error() {
  static std::string message;
  return message;
}

void on_glfw_error(int code, const char* description) {
  last_glfw_error() = fmt::format("{} (GLFW error 0x{:x})", description ? description : "?", code);
}

void* glfw_get_proc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

// Open windows: glfwTerminate would destroy every window, so only the last one calls it.
int& open_windows() {
  static int count = 0;
  return count;
}

class GlfwSurface final : public RenderSurface {
 public:
  GlfwSurface(int width, int height, const std::string& title, bool vsync) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
      throw std::runtime_error(fmt::format("no display (DISPLAY is not set): {}", kHeadlessHint));
    glfwSetErrorCallback(&on_glfw_error);
    if (!glfwInit())
      throw std::runtime_error(fmt::format("no display (cannot open DISPLAY={}: {}): {}", display,
                                           last_glfw_error(), kHeadlessHint));
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 4);  // smoother circles on screen; offscreen frames go without
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (window_ == nullptr) {
      std::string why = last_glfw_error();
      if (open_windows() == 0) glfwTerminate();
      throw std::runtime_error(fmt::format(
          "cannot open a {}x{} window with an OpenGL 3.3 core context on DISPLAY={}: {}; {}", width,
          height, display, why, kHeadlessHint));
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetMouseButtonCallback(window_, &GlfwSurface::on_mouse_button);
    glfwSetKeyCallback(window_, &GlfwSurface::on_key);
    glfwSetCharCallback(window_, &GlfwSurface::on_char);
    glfwSetCursorPosCallback(window_, &GlfwSurface::on_cursor_pos);
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(vsync ? 1 : 0);  // vsync: tear-free; the node paces frames itself
    try {
      gl_ = load_gl_functions(&glfw_get_proc, "glfwGetProcAddress");
    } catch (...) {
      glfwDestroyWindow(window_);
      if (open_windows() == 0) glfwTerminate();
      throw;
    }
    ++open_windows();
    pending_.reserve(16);
  }

  ~GlfwSurface() override {
    glfwDestroyWindow(window_);
    if (--open_windows() == 0) glfwTerminate();
  }
  GlfwSurface(const GlfwSurface&) = delete;
  GlfwSurface& operator=(const GlfwSurface&) = delete;

  std::string backend_name() const override { return "glfw"; }
  const GlFunctions& gl() const override { return gl_; }
  void make_current() override { glfwMakeContextCurrent(window_); }

  int width_px() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
  }
  int height_px() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
  }

  void poll_events(std::vector<SurfaceEvent>& out) override {
    glfwPollEvents();  // runs the callbacks, which fill pending_
    out.clear();
    out.insert(out.end(), pending_.begin(), pending_.end());
    pending_.clear();
  }

  bool close_requested() const override { return glfwWindowShouldClose(window_) != 0; }
  void present() override { glfwSwapBuffers(window_); }

 private:
  // Cursor position in framebuffer pixels (differs from window coordinates on HiDPI screens).
  void cursor_px(double& x, double& y) const {
    int ww = 0, wh = 0, fw = 0, fh = 0;
    glfwGetCursorPos(window_, &x, &y);
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (ww > 0 && wh > 0) {
      x *= double(fw) / ww;
      y *= double(fh) / wh;
    }
  }

  static void on_mouse_button(GLFWwindow* window, int button, int action, int /*mods*/) {
    auto* self = static_cast<GlfwSurface*>(glfwGetWindowUserPointer(window));
    SurfaceEvent event;
    event.kind =
        action == GLFW_PRESS ? SurfaceEvent::Kind::kMousePress : SurfaceEvent::Kind::kMouseRelease;
    event.button = button;
    self->cursor_px(event.x_px, event.y_px);
    self->pending_.push_back(event);
  }

  static void on_key(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
    if (action == GLFW_REPEAT) return;
    if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) glfwSetWindowShouldClose(window, GLFW_TRUE);
    auto* self = static_cast<GlfwSurface*>(glfwGetWindowUserPointer(window));
    SurfaceEvent event;
    event.kind =
        action == GLFW_PRESS ? SurfaceEvent::Kind::kKeyPress : SurfaceEvent::Kind::kKeyRelease;
    event.key = key;
    self->cursor_px(event.x_px, event.y_px);
    self->pending_.push_back(event);
  }

  static void on_char(GLFWwindow* window, unsigned codepoint) {
    auto* self = static_cast<GlfwSurface*>(glfwGetWindowUserPointer(window));
    SurfaceEvent event;
    event.kind = SurfaceEvent::Kind::kText;
    event.codepoint = codepoint;
    self->cursor_px(event.x_px, event.y_px);
    self->pending_.push_back(event);
  }

  // Window coordinates to framebuffer pixels, like cursor_px().
  static void on_cursor_pos(GLFWwindow* window, double /*x*/, double /*y*/) {
    auto* self = static_cast<GlfwSurface*>(glfwGetWindowUserPointer(window));
    SurfaceEvent event;
    event.kind = SurfaceEvent::Kind::kMouseMove;
    self->cursor_px(event.x_px, event.y_px);
    self->pending_.push_back(event);
  }

  GLFWwindow* window_ = nullptr;
  GlFunctions gl_;
  std::vector<SurfaceEvent> pending_;
};

}  // namespace

std::unique_ptr<RenderSurface> make_glfw_surface(int width_px, int height_px,
                                                 const std::string& title, bool vsync) {
  return std::make_unique<GlfwSurface>(width_px, height_px, title, vsync);
}

#else  // built with FOREARM_GUI=OFF

std::unique_ptr<RenderSurface> make_glfw_surface(int, int, const std::string&, bool) {
  throw std::runtime_error(
      fmt::format("no display (built without GLFW, FOREARM_GUI=OFF): {}", kHeadlessHint));
}

#endif

}  // namespace forearm::viz

#include "viz/gl/glfw_surface.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#if FOREARM_HAVE_GLFW
// GLFW must not include a GL header: every GL call goes through GlFunctions.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
// The X11 window under GLFW's, for XGrabPointer (pointer confinement; see the header).
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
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
  explicit GlfwSurface(const WindowSettings& settings) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
      throw std::runtime_error(fmt::format("no display (DISPLAY is not set): {}", kHeadlessHint));
    glfwSetErrorCallback(&on_glfw_error);
    if (!glfwInit())
      throw std::runtime_error(fmt::format("no display (cannot open DISPLAY={}: {}): {}", display,
                                           last_glfw_error(), kHeadlessHint));
    try {
      open(settings, display);
    } catch (...) {
      if (open_windows() == 0) glfwTerminate();
      throw;
    }
    ++open_windows();
    pending_.reserve(16);
  }

  ~GlfwSurface() override {
    confine_pointer(false);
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

  void confine_pointer(bool on) override {
    if (on == confined_) return;
    Display* x = glfwGetX11Display();
    if (!on) {
      XUngrabPointer(x, CurrentTime);
      XFlush(x);
      confined_ = false;
      return;
    }
    // Fails while the window is not yet mapped (GrabNotViewable) or another client holds a
    // grab: confined_ stays false and the next frame tries again.
    const Window w = glfwGetX11Window(window_);
    const unsigned mask = ButtonPressMask | ButtonReleaseMask | PointerMotionMask;
    confined_ = XGrabPointer(x, w, True, mask, GrabModeAsync, GrabModeAsync, w, None,
                             CurrentTime) == GrabSuccess;
  }
  bool pointer_confined() const override { return confined_; }

  double refresh_hz() const override {
    GLFWmonitor* m = monitor_ != nullptr ? monitor_ : glfwGetPrimaryMonitor();
    const GLFWvidmode* mode = m != nullptr ? glfwGetVideoMode(m) : nullptr;
    return mode != nullptr ? double(mode->refreshRate) : 0.0;
  }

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

  // The monitor `index` names (-1: the primary), or an error naming the option.
  static GLFWmonitor* choose_monitor(int index, const std::string& option) {
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    if (index < 0) {
      GLFWmonitor* primary = glfwGetPrimaryMonitor();
      if (primary == nullptr) throw std::runtime_error("the display reports no monitor");
      return primary;
    }
    if (index >= count)
      throw std::runtime_error(fmt::format("{} {}: only {} monitor{} connected (numbered from 0)",
                                           option, index, count, count == 1 ? " is" : "s are"));
    return monitors[index];
  }

  void open(const WindowSettings& s, const char* display) {
    const bool place = s.fullscreen || s.monitor >= 0 || s.position.has_value();
    GLFWmonitor* monitor = place ? choose_monitor(s.monitor, s.monitor_option) : nullptr;
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, s.msaa_samples);
    int width = s.width_px, height = s.height_px;
    if (s.fullscreen) {
      // The monitor's current mode: a "windowed full screen" that switches no video mode, so
      // the other monitor (the conductor's) is left as it is.
      const GLFWvidmode* mode = glfwGetVideoMode(monitor);
      glfwWindowHint(GLFW_RED_BITS, mode->redBits);
      glfwWindowHint(GLFW_GREEN_BITS, mode->greenBits);
      glfwWindowHint(GLFW_BLUE_BITS, mode->blueBits);
      glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
      width = mode->width;
      height = mode->height;
    } else if (place) {
      glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);  // shown once it is where it belongs
    }
    window_ =
        glfwCreateWindow(width, height, s.title.c_str(), s.fullscreen ? monitor : nullptr, nullptr);
    if (window_ == nullptr)
      throw std::runtime_error(fmt::format(
          "cannot open a {}x{} window with an OpenGL 3.3 core context on DISPLAY={}: {}; {}", width,
          height, display, last_glfw_error(), kHeadlessHint));
    monitor_ = monitor;
    if (place && !s.fullscreen) {
      int mx = 0, my = 0;
      glfwGetMonitorPos(monitor, &mx, &my);
      const std::array<int, 2> at = s.position.value_or(std::array<int, 2>{0, 0});
      glfwSetWindowPos(window_, mx + at[0], my + at[1]);
      glfwShowWindow(window_);
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetMouseButtonCallback(window_, &GlfwSurface::on_mouse_button);
    glfwSetKeyCallback(window_, &GlfwSurface::on_key);
    glfwSetCharCallback(window_, &GlfwSurface::on_char);
    glfwSetCursorPosCallback(window_, &GlfwSurface::on_cursor_pos);
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(s.vsync ? 1 : 0);  // vsync: tear-free, paced at the monitor's refresh
    try {
      gl_ = load_gl_functions(&glfw_get_proc, "glfwGetProcAddress");
    } catch (...) {
      glfwDestroyWindow(window_);
      throw;
    }
  }

  GLFWwindow* window_ = nullptr;
  GLFWmonitor* monitor_ = nullptr;  // the monitor asked for; null: wherever the window is
  bool confined_ = false;
  GlFunctions gl_;
  std::vector<SurfaceEvent> pending_;
};

}  // namespace

std::unique_ptr<RenderSurface> make_glfw_surface(const WindowSettings& settings) {
  return std::make_unique<GlfwSurface>(settings);
}

#else  // built with FOREARM_GUI=OFF

std::unique_ptr<RenderSurface> make_glfw_surface(const WindowSettings&) {
  throw std::runtime_error(
      fmt::format("no display (built without GLFW, FOREARM_GUI=OFF): {}", kHeadlessHint));
}

#endif

}  // namespace forearm::viz

#pragma once
// Where frames are drawn: one interface, two backends. osmesa_surface renders offscreen with
// no display (headless runs, CI, image tests); glfw_surface is a window on an X display and
// reports mouse clicks, because a click in the task window activates control (thesis §5.3.1).
// Scenes and the node only see this interface, so every scene renders the same on both.

#include "viz/gl/gl_functions.hpp"
#include "viz/gl/rgba_image.hpp"

#include <string>
#include <vector>

namespace forearm::viz {

// Input from the surface, in framebuffer pixels with the origin at the top-left (the
// coordinates the scenes are laid out in), so a click can be compared with scene geometry.
// x_px/y_px is the pointer position for every kind. Tests inject these through a wrapping
// surface: the node and the operator panel read them the same way from a window.
struct SurfaceEvent {
  enum class Kind {
    kMousePress,
    kMouseRelease,
    kMouseMove,  // the pointer moved within the window (mouse input, the panel's hover)
    kKeyPress,   // first press only; key repeats are not reported
    kKeyRelease,
    kText,  // a character typed (the window system's text input), for the panel's text fields
  };
  Kind kind = Kind::kMousePress;
  int button = 0;  // for MousePress/MouseRelease: 0 left, 1 right, 2 middle (GLFW numbering)
  int key = 0;     // for KeyPress/KeyRelease: the GLFW key code
  unsigned codepoint = 0;  // for Text: the Unicode code point
  double x_px = 0;
  double y_px = 0;
};

class RenderSurface {
 public:
  virtual ~RenderSurface() = default;

  virtual std::string backend_name() const = 0;  // "osmesa", "glfw"
  virtual const GlFunctions& gl() const = 0;     // the context's functions

  // Makes this surface's context current on the calling thread. A new surface is current; call
  // this before drawing when a process draws into more than one (the operator panel).
  virtual void make_current() {}

  // Current framebuffer size in pixels (a window's can change between frames).
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;

  // Replaces `out` with the input that arrived since the last call (clear + append, so the
  // caller's vector keeps its capacity).
  virtual void poll_events(std::vector<SurfaceEvent>& out) = 0;

  // True once the user closed the window (never for offscreen surfaces).
  virtual bool close_requested() const = 0;

  // Shows the frame just drawn (swap buffers; a no-op offscreen).
  virtual void present() = 0;

  // Keeps the pointer inside the window while on (a trial runs: the participant's clicks and
  // pointer must not leave the task); a no-op offscreen. Idempotent, called every frame.
  virtual void confine_pointer(bool /*on*/) {}
  virtual bool pointer_confined() const { return false; }

  // The refresh rate of the monitor the window is on, Hz; 0 offscreen or when unknown.
  virtual double refresh_hz() const { return 0.0; }

  // Copies the frame drawn so far into `out`, bottom-up. Call after drawing and before
  // present(): a window's back buffer is undefined after a swap.
  void read_pixels(RgbaImage& out) const;
};

}  // namespace forearm::viz

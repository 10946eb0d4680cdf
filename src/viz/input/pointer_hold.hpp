#pragma once
// When forearm-viz holds the participant's pointer in its window (RenderSurface::confine_pointer,
// XGrabPointer in a window). While a trial runs the pointer is held, so that a click cannot land
// on the conductor's screen; but trials follow each other for minutes, and with one mouse the
// conductor could not reach the operator panel's Pause or Abort meanwhile. The conductor's key
// (F12 in the participant's window) frees the pointer and a second press holds it again; the
// release ends when the run's trials do (a break, idle or done phase), so the next run holds the
// pointer again and a forgotten release does not last the session.

namespace forearm::viz {

inline constexpr int kPointerReleaseKey = 301;  // GLFW_KEY_F12, as SurfaceEvent::key numbers it

struct PointerHold {
  bool released = false;  // by the conductor's key, until the run's trials end
};

// One frame: `key_presses` of kPointerReleaseKey since the last frame, `trial_running` as the
// task says (a trial shown, running or just ended; VizNode::trial_running), `confine_in_trial`
// the viz's setting. Returns whether the pointer is held.
inline bool hold_pointer(PointerHold& hold, bool confine_in_trial, bool trial_running,
                         int key_presses) {
  if (!trial_running) {
    hold.released = false;
    return false;
  }
  if (key_presses % 2 == 1) hold.released = !hold.released;
  return confine_in_trial && !hold.released;
}

}  // namespace forearm::viz

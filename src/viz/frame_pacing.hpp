#pragma once
// Dropped frames of a paced display: the node means to show a new frame every period (1/fps; on
// a window the monitor's refresh, with vsync). An interval between two presents of n periods
// (rounded) left n − 1 refreshes without a new frame, so n − 1 frames count as dropped. Intervals
// are kept (bounded) for the frame-time figures (p50, p99, max) the viz reports at exit.

#include <cstdint>
#include <vector>

namespace forearm::viz {

// Frames dropped in one interval between presents, for the given period (both in ns): 0 up to
// 1.5 periods, then round(interval / period) − 1.
int64_t frames_dropped_in(int64_t interval_ns, int64_t period_ns);

class FramePacing {
 public:
  explicit FramePacing(int64_t period_ns) : period_ns_(period_ns) {}

  // A frame was presented at `now_ns` (monotonic). The first one only starts the count.
  void presented(int64_t now_ns);

  int64_t period_ns() const { return period_ns_; }
  int64_t frames_dropped() const { return dropped_; }
  const std::vector<double>& interval_ms() const { return interval_ms_; }

 private:
  int64_t period_ns_;
  int64_t last_ns_ = 0;
  int64_t dropped_ = 0;
  std::vector<double> interval_ms_;
};

}  // namespace forearm::viz

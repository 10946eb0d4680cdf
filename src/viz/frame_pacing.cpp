#include "viz/frame_pacing.hpp"

#include <cmath>

namespace forearm::viz {

int64_t frames_dropped_in(int64_t interval_ns, int64_t period_ns) {
  if (period_ns <= 0 || 2 * interval_ns <= 3 * period_ns) return 0;
  return std::llround(double(interval_ns) / double(period_ns)) - 1;
}

void FramePacing::presented(int64_t now_ns) {
  if (last_ns_ != 0) {
    const int64_t interval_ns = now_ns - last_ns_;
    dropped_ += frames_dropped_in(interval_ns, period_ns_);
    constexpr size_t kMaxIntervals = 1 << 20;  // an hour at 60 fps is 216 000
    if (interval_ms_.size() < kMaxIntervals) interval_ms_.push_back(double(interval_ns) * 1e-6);
  }
  last_ns_ = now_ns;
}

}  // namespace forearm::viz

#include "acquisition/simulated_source.hpp"

#include "bus/clock.hpp"

#include "forearm/imu_sample_t.hpp"

#include <cmath>
#include <limits>

namespace forearm {

SimulatedSource::SimulatedSource(SimulatedImuSettings settings, double duration_s)
    : imu_(std::move(settings)),
      total_(duration_s > 0 ? int64_t(std::floor(duration_s * imu_.settings().rate_hz + 1e-9)) + 1
                            : std::numeric_limits<int64_t>::max()) {}

std::string SimulatedSource::device_id() const { return "sim:" + std::to_string(imu_.settings().seed); }

SourceState SimulatedSource::read(std::vector<SourceReading>& out, int64_t deadline_ns) {
  if (next_ >= total_) return SourceState::kFinished;
  if (start_ns_ < 0) start_ns_ = bus::monotonic_ns();
  const double period_ns = 1e9 / imu_.settings().rate_hz;
  const int64_t due = start_ns_ + int64_t(std::llround(double(next_) * period_ns));
  if (due > deadline_ns) {
    bus::sleep_until_monotonic_ns(deadline_ns);
    return SourceState::kStreaming;
  }
  bus::sleep_until_monotonic_ns(due);
  if (bus::monotonic_ns() - due > int64_t(period_ns)) ++late_;
  SourceReading r;
  r.flags = imu_sample_t::FLAG_SIMULATED;
  r.truth.emplace();
  r.imu = imu_.sample(next_++, &*r.truth);
  out.push_back(std::move(r));
  return next_ >= total_ ? SourceState::kFinished : SourceState::kStreaming;
}

}  // namespace forearm

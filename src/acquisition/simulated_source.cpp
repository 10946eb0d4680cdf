#include "acquisition/simulated_source.hpp"

#include "bus/clock.hpp"

#include "forearm/imu_sample_t.hpp"

#include <cmath>
#include <limits>

namespace forearm {

SimulatedSource::SimulatedSource(SimulatedImuSettings imu, SimulatedSourceSettings settings)
    : imu_(std::move(imu)),
      settings_(std::move(settings)),
      total_(settings_.duration_s > 0
                 ? int64_t(std::floor(settings_.duration_s * imu_.settings().rate_hz + 1e-9)) + 1
                 : std::numeric_limits<int64_t>::max()),
      drop_rng_(imu_.settings().seed + 7) {
  if (settings_.emg) emg_.emplace(*settings_.emg, imu_.settings().seed + 3);
}

std::string SimulatedSource::device_id() const {
  return "sim:" + std::to_string(imu_.settings().seed);
}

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
  const int64_t k = next_++;
  // The first sample is never dropped, so the stream always has a beginning.
  if (k > 0 && settings_.drop_probability > 0 &&
      std::uniform_real_distribution<double>(0, 1)(drop_rng_) < settings_.drop_probability) {
    if (!gap_pending_) ++gaps_;
    gap_pending_ = true;
    return next_ >= total_ ? SourceState::kFinished : SourceState::kStreaming;
  }
  SourceReading r;
  r.truth.emplace();
  if (settings_.before_sample) settings_.before_sample(double(imu_.device_time_us(k)) * 1e-6, imu_);
  r.imu = imu_.sample(k, &*r.truth);
  r.flags = imu_sample_t::FLAG_SIMULATED;
  if (std::isfinite(r.imu.temperature_c)) r.flags |= imu_sample_t::FLAG_TEMPERATURE_VALID;
  if (r.truth->gyro_saturated) r.flags |= imu_sample_t::FLAG_GYRO_SATURATED;
  if (r.truth->accel_saturated) r.flags |= imu_sample_t::FLAG_ACCEL_SATURATED;
  if (gap_pending_) r.flags |= imu_sample_t::FLAG_GAP_BEFORE;
  gap_pending_ = false;
  if (emg_) r.emg_v = emg_->sample(double(r.imu.device_time_us) * 1e-6);
  out.push_back(std::move(r));
  return next_ >= total_ ? SourceState::kFinished : SourceState::kStreaming;
}

}  // namespace forearm

#include "acquisition/acquire_node.hpp"

#include "bus/clock.hpp"
#include "bus/convert.hpp"
#include "bus/shutdown.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/imu_truth_t.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace forearm {
namespace {

class AcquireNode {
 public:
  AcquireNode(const AcquireNodeSettings& s, SampleSource& source)
      : s_(s), ch_(s.bus.channels()), lcm_(bus::open_lcm(s.bus.lcm_url)), source_(source) {
    imu_.device_id = source.device_id();
    truth_.motion = s.motion_name;
    emg_.device_id = source.device_id();
  }

  AcquireNodeReport run() {
    publish_status(acquire_status_t::STATE_STARTING, "starting");
    const int64_t start_ns = bus::monotonic_ns();
    const int64_t status_period_ns = int64_t(s_.status_period_s * 1e9);
    const int64_t end_ns = s_.duration_s > 0 ? start_ns + int64_t(s_.duration_s * 1e9) : INT64_MAX;
    const double rate = source_.rate_hz();
    const int64_t silent_ns =
        int64_t(std::max(s_.silent_after_s, rate > 0 ? 5.0 / rate : 0.0) * 1e9);
    int64_t next_status_ns = start_ns;
    int64_t last_reading_ns = start_ns;
    SourceState state = SourceState::kStreaming;
    bool silent = false, reached_duration = false;
    std::vector<SourceReading> batch;
    while (!bus::shutdown_requested()) {
      batch.clear();
      const int64_t deadline_ns =
          std::min({next_status_ns, bus::monotonic_ns() + 100000000, end_ns});
      SourceState now_state = source_.read(batch, deadline_ns);
      const int64_t now = bus::monotonic_ns();
      for (const SourceReading& r : batch) publish(r);
      if (now_state == SourceState::kFinished) break;
      if (now >= end_ns) {
        reached_duration = true;
        break;
      }
      // A source that says it streams but yields nothing is as good as lost (a board that stopped
      // without a read error): say so, generically, whatever the source.
      if (!batch.empty() || now_state != SourceState::kStreaming) last_reading_ns = now;
      const bool now_silent =
          now_state == SourceState::kStreaming && now - last_reading_ns >= silent_ns;
      if (now_state != state || now_silent != silent || now >= next_status_ns) {
        state = now_state;
        silent = now_silent;
        if (silent) {
          char text[64];
          std::snprintf(text, sizeof text, "no samples for %.2f s",
                        double(now - last_reading_ns) * 1e-9);
          publish_status(acquire_status_t::STATE_DEVICE_LOST, text);
        } else {
          publish_status(state == SourceState::kDeviceLost ? acquire_status_t::STATE_DEVICE_LOST
                                                           : acquire_status_t::STATE_STREAMING,
                         source_.message().empty() ? "streaming" : source_.message());
        }
        next_status_ns = bus::monotonic_ns() + status_period_ns;
      }
    }
    AcquireNodeReport report{published_, source_.late_wakeups(),
                             double(bus::monotonic_ns() - start_ns) * 1e-9};
    // The source's last word (e.g. where a damaged recording stopped) goes into the final status.
    const std::string last = source_.message();
    char reached[64];
    std::snprintf(reached, sizeof reached, "--duration %g s reached", s_.duration_s);
    publish_status(acquire_status_t::STATE_FINISHED, bus::shutdown_requested() ? "stopped by signal"
                                                     : reached_duration        ? reached
                                                     : last.empty()            ? "source finished"
                                                                               : last);
    return report;
  }

 private:
  // One publish path for every reading: its IMU sample (with truth) when it has one, its EMG
  // envelopes when it has them; both on the reading's own device and host times.
  void publish(const SourceReading& r) {
    const int64_t utime = r.host_utime ? *r.host_utime : bus::host_utime();
    if (r.has_imu) publish_imu(r, utime);
    if (!r.emg_v.empty()) {
      emg_.utime = utime;
      emg_.seq = emg_seq_++;
      emg_.device_time_us = r.imu.device_time_us;
      emg_.num_channels = int32_t(r.emg_v.size());
      emg_.envelope_v = r.emg_v;
      emg_.flags = (r.flags & imu_sample_t::FLAG_SIMULATED) ? emg_sample_t::FLAG_SIMULATED : 0;
      if (std::any_of(r.emg_v.begin(), r.emg_v.end(), [](double u) { return std::isnan(u); })) {
        emg_.flags |= emg_sample_t::FLAG_CHANNEL_MISSING;
      }
      lcm_->publish(ch_.emg(), &emg_);
    }
  }

  void publish_imu(const SourceReading& r, int64_t utime) {
    imu_.utime = utime;
    imu_.seq = imu_seq_;
    imu_.device_time_us = r.imu.device_time_us;
    imu_.device_counter = r.imu.counter;
    bus::to_array(r.imu.gyro_rad_s, imu_.gyro_rad_s);
    bus::to_array(r.imu.accel_m_s2, imu_.accel_m_s2);
    imu_.temperature_c = r.imu.temperature_c;
    imu_.flags =
        r.flags | (std::isfinite(r.imu.temperature_c) ? imu_sample_t::FLAG_TEMPERATURE_VALID : 0);
    if (r.mag_ut) {
      bus::to_array(*r.mag_ut, imu_.mag_ut);
      imu_.flags |= imu_sample_t::FLAG_MAG_VALID;
    } else {
      for (auto& m : imu_.mag_ut) m = std::nan("");
    }
    lcm_->publish(ch_.imu(), &imu_);
    if (s_.publish_truth && r.truth) {
      truth_.utime = imu_.utime;
      truth_.seq = imu_seq_;
      truth_.device_time_us = r.imu.device_time_us;
      to_wxyz(r.truth->q_ns, truth_.q_ns);
      to_wxyz(r.truth->q_sb, truth_.q_sb);
      bus::to_array(r.truth->omega_s_rad_s, truth_.omega_s_rad_s);
      bus::to_array(r.truth->specific_force_s_m_s2, truth_.specific_force_s_m_s2);
      bus::to_array(r.truth->gyro_bias_rad_s, truth_.gyro_bias_rad_s);
      bus::to_array(r.truth->accel_bias_m_s2, truth_.accel_bias_m_s2);
      truth_.temperature_c = r.truth->temperature_c;
      lcm_->publish(ch_.imu_truth(), &truth_);
    }
    ++imu_seq_;
    ++published_;
  }

  void publish_status(int8_t state, const std::string& message) {
    acquire_status_t m{};
    m.utime = bus::host_utime();
    m.seq = status_seq_++;
    m.source = source_.kind();
    m.device_id = source_.device_id();
    m.state = state;
    m.rate_hz = source_.rate_hz();
    m.imu_published = published_;
    m.emg_published = emg_seq_;
    m.device_gaps = source_.device_gaps();
    m.late_wakeups = source_.late_wakeups();
    m.message = message;
    lcm_->publish(ch_.acquire_status(), &m);
  }

  AcquireNodeSettings s_;
  bus::Channels ch_;
  std::unique_ptr<lcm::LCM> lcm_;
  SampleSource& source_;
  imu_sample_t imu_{};
  imu_truth_t truth_{};
  emg_sample_t emg_{};
  int64_t imu_seq_ = 0, emg_seq_ = 0, status_seq_ = 0, published_ = 0;
};

}  // namespace

void add_acquire_node_options(CLI::App& app, AcquireNodeSettings& s) {
  app.add_option("--duration", s.duration_s,
                 "stop after this many seconds, whatever the source (0: run until stopped or the "
                 "source ends)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--silent-after", s.silent_after_s,
                 "report the device lost when a streaming source yields nothing this long (at "
                 "least 5 sample periods), s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

AcquireNodeReport run_acquire_node(const AcquireNodeSettings& settings, SampleSource& source) {
  AcquireNode node(settings, source);
  return node.run();
}

}  // namespace forearm

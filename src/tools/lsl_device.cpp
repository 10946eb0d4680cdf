#include "tools/lsl_device.hpp"

#include "acquisition/replay_source.hpp"
#include "bus/shutdown.hpp"
#include "common/quaternion.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

namespace forearm {
namespace {

// One sample's values in SI (rad/s, m/s², V) and its time since the first sample.
struct Frame {
  double t_s;
  std::vector<double> si;
};

// The synthetic IMU: every axis moves, distinct per axis, within a wearable IMU's range.
std::vector<double> synthetic_imu(double t) {
  return {1.2 * std::sin(2 * kPi * 0.7 * t),
          -0.8 * std::sin(2 * kPi * 1.3 * t + 0.4),
          0.5 * std::cos(2 * kPi * 0.3 * t),
          0.9 * std::sin(2 * kPi * 0.5 * t),
          -1.7 + 0.6 * std::cos(2 * kPi * 0.9 * t),
          kStandardGravity + 0.3 * std::sin(2 * kPi * 1.1 * t)};
}

// Envelopes: electrode 1 contracts in the first half of every 4 s, electrode 2 in the second
// half of every other cycle, smoothly (raised cosine), over a 20 mV rest level.
std::vector<double> synthetic_envelope(double t) {
  const double cycle = std::fmod(t, 4.0);
  const auto bump = [](double x) {
    return x > 0 && x < 1 ? 0.5 - 0.5 * std::cos(2 * kPi * x) : 0.0;
  };
  const bool second = int(std::floor(t / 4.0)) % 2 == 1;
  return {0.02 + 0.5 * bump((cycle - 0.5) / 1.5),
          0.02 + (second ? 0.5 * bump((cycle - 2.2) / 1.5) : 0.0)};
}

// Raw sEMG: a 150 Hz carrier whose amplitude is the envelope times π/2 (so a rectify-and-smooth
// envelope gives the synthetic envelope back), plus an electrode offset.
std::vector<double> synthetic_raw(double t) {
  const std::vector<double> e = synthetic_envelope(t);
  const double carrier = std::sin(2 * kPi * 150.0 * t);
  return {0.01 + e[0] * kPi / 2 * carrier, -0.01 + e[1] * kPi / 2 * carrier};
}

std::vector<Frame> recorded_frames(const LslDeviceSettings& o) {
  auto reader = open_replay(o.replay, "IMU");
  std::vector<Frame> frames;
  SourceReading r;
  int64_t t0 = 0;
  while (reader->next(r)) {
    if (frames.empty()) t0 = r.imu.device_time_us;
    Frame f{double(r.imu.device_time_us - t0) * 1e-6, {}};
    if (o.signal != LslDeviceSignal::kImu) {
      if (r.emg_v.size() < 2)
        throw std::runtime_error(o.replay + ": --type EMG needs EMG envelopes in the recording");
      f.si = {r.emg_v[0], r.emg_v[1]};
    } else {
      const Vec3& g = r.imu.gyro_rad_s;
      const Vec3& a = r.imu.accel_m_s2;
      f.si = {g.x(), g.y(), g.z(), a.x(), a.y(), a.z()};
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty()) throw std::runtime_error(o.replay + ": no samples");
  return frames;
}

class Device {
 public:
  explicit Device(const LslDeviceSettings& o)
      : o_(o), spec_(o.stream), scale_(o.si_per_unit), rng_(o.seed) {
    if (!o.replay.empty()) recorded_ = recorded_frames(o);
    if (!o.truth.empty()) {
      truth_ = std::fopen(o.truth.c_str(), "w");
      if (!truth_) throw std::runtime_error(o.truth + ": cannot write the truth file");
      std::fprintf(truth_, "run,k,lsl_t%s\n",
                   o.signal == LslDeviceSignal::kImu ? ",gx,gy,gz,ax,ay,az" : ",u1,u2");
    }
  }
  ~Device() {
    if (truth_) std::fclose(truth_);
  }

  int run() {
    const double period = 1.0 / o_.rate_hz;
    int run_index = 1;
    bool restarted = false;
    auto outlet = open(spec_);
    std::vector<double> v;  // one sample in the stream's units, reused
    double run_start = lsl::local_clock();
    const double first_start = run_start;
    double next_t = 0.0;  // time of the next sample since the run's start
    int64_t k = 0;
    std::vector<double> chunk, stamps;
    std::uniform_real_distribution<double> jitter(0.6, 1.4);
    bool had_consumer = false;
    while (!bus::shutdown_requested()) {
      if (o_.count > 0 && k >= o_.count) break;
      if (o_.until_unconsumed && (k & 63) == 0) {  // the rig that read it has stopped
        if (outlet->has_consumers())
          had_consumer = true;
        else if (had_consumer)
          break;
      }
      if (!recorded_.empty() && size_t(k) >= recorded_.size()) break;
      const double elapsed = lsl::local_clock() - run_start;
      if (o_.duration_s > 0 && lsl::local_clock() - first_start >= o_.duration_s) break;
      if (o_.stop_after_s > 0 && !restarted && elapsed >= o_.stop_after_s) {
        flush(*outlet, chunk, stamps);
        // liblsl sends from a thread of its own, and an inlet whose outlet is gone drops what it
        // has not handed out yet: stay a moment so the last samples pushed are the last received
        // (what is tested is the source's recovery, not liblsl's shutdown).
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
        outlet.reset();  // the device goes away…
        std::printf("forearm-lsl-device: stopped after %lld samples; back in %.1f s\n",
                    (long long)k, o_.pause_s);
        std::fflush(stdout);
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.pause_s));
        lsl::OutletSpec again = spec_;
        again.source_id =
            o_.restart_source_id.empty() ? spec_.source_id + "-restarted" : o_.restart_source_id;
        outlet = open(again);  // …and comes back as a new outlet
        restarted = true;
        ++run_index;
        run_start = lsl::local_clock();
        next_t = 0.0;
        rec_t0_ = recorded_.empty() ? 0.0 : recorded_[size_t(k)].t_s;
        continue;
      }
      // This sample's values and time.
      double t_rel;
      std::vector<double> synthetic;
      if (recorded_.empty()) {
        t_rel = next_t;
        const double t_signal = double(k) * period;
        synthetic = o_.signal == LslDeviceSignal::kImu      ? synthetic_imu(t_signal)
                    : o_.signal == LslDeviceSignal::kEmgRaw ? synthetic_raw(t_signal)
                                                            : synthetic_envelope(t_signal);
        next_t += o_.irregular ? period * jitter(rng_) : period;
      } else {
        t_rel = recorded_[size_t(k)].t_s - rec_t0_;
      }
      const std::vector<double>& si = recorded_.empty() ? synthetic : recorded_[size_t(k)].si;
      const double stamp = run_start + t_rel;
      const double wait = stamp - lsl::local_clock();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      v.resize(si.size());
      for (size_t c = 0; c < si.size(); ++c) {
        v[c] = si[c] / scale_[c];
        if (spec_.format == lsl::ChannelFormat::kFloat32)
          v[c] = double(float(v[c]));  // what goes on the wire
      }
      chunk.insert(chunk.end(), v.begin(), v.end());
      stamps.push_back(stamp);
      if (truth_) {
        std::fprintf(truth_, "%d,%lld,%.17g", run_index, (long long)k, stamp);
        for (double x : v) std::fprintf(truth_, ",%.17g", x);
        std::fprintf(truth_, "\n");
      }
      ++k;
      if (int(stamps.size()) >= o_.chunk) flush(*outlet, chunk, stamps);
    }
    flush(*outlet, chunk, stamps);
    // Let the last chunk leave before the outlet goes (a consumer reads it within milliseconds).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (truth_) {  // a full disk shows in the stream's error flag or at the close
      const bool failed = std::ferror(truth_) != 0;
      const bool closed = std::fclose(truth_) == 0;
      truth_ = nullptr;
      if (failed || !closed) throw std::runtime_error(o_.truth + ": cannot write the truth file");
    }
    std::printf("forearm-lsl-device: streamed %lld samples in %d run%s\n", (long long)k, run_index,
                run_index > 1 ? "s" : "");
    return 0;
  }

 private:
  std::unique_ptr<lsl::Outlet> open(const lsl::OutletSpec& spec) {
    auto outlet = std::make_unique<lsl::Outlet>(spec, o_.chunk > 1 ? o_.chunk : 0);
    std::printf("forearm-lsl-device: streaming '%s' (type %s, source_id %s, %d channels, %s, %s)\n",
                spec.name.c_str(), spec.type.c_str(), spec.source_id.c_str(),
                outlet->channel_count(), lsl::to_string(spec.format).c_str(),
                spec.nominal_rate_hz > 0
                    ? (std::to_string(int(std::lround(spec.nominal_rate_hz))) + " Hz").c_str()
                    : "irregular rate");
    std::fflush(stdout);
    if (o_.wait_consumer_s > 0 && !outlet->wait_for_consumers(o_.wait_consumer_s)) {
      if (o_.until_unconsumed) {
        throw std::runtime_error("no consumer of '" + spec.name + "' within " +
                                 std::to_string(o_.wait_consumer_s) + " s (--until-unconsumed)");
      }
      std::printf("forearm-lsl-device: no consumer within %.1f s; streaming anyway\n",
                  o_.wait_consumer_s);
      std::fflush(stdout);
    }
    return outlet;
  }

  void flush(lsl::Outlet& outlet, std::vector<double>& chunk, std::vector<double>& stamps) {
    outlet.push_chunk(chunk.data(), stamps.data(), stamps.size());
    chunk.clear();
    stamps.clear();
  }

  LslDeviceSettings o_;
  lsl::OutletSpec spec_;
  std::vector<double> scale_;
  std::vector<Frame> recorded_;
  double rec_t0_ = 0.0;
  std::mt19937_64 rng_;
  std::FILE* truth_ = nullptr;
};

}  // namespace

int run_lsl_device(const LslDeviceSettings& settings) {
  Device device(settings);
  return device.run();
}

}  // namespace forearm

#include "calibration/static_detector.hpp"

#include <algorithm>
#include <stdexcept>

namespace forearm {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

int static_window_samples(const StaticDetectorSettings& s, double rate_hz) {
  if (!(rate_hz > 0))
    throw std::invalid_argument("static detector: the sample rate must be positive");
  if (!(s.window_s > 0)) throw std::invalid_argument("static detector: window_s must be positive");
  int n = static_cast<int>(std::lround(s.window_s * rate_hz));
  if (n % 2 == 0) ++n;
  return std::max(3, n);
}

void window_variance(const ImuSample* w, int n, double& accel_var, double& gyro_var) {
  // Deviations from the first sample keep the sums small: a still accelerometer reads ~9.8 m/s²
  // with noise of 1e-2, and the plain sum of squares would lose the noise to rounding.
  const Vec3 ra = w[0].accel_m_s2, rg = w[0].gyro_rad_s;
  Vec3 sa = Vec3::Zero(), sa2 = Vec3::Zero(), sg = Vec3::Zero(), sg2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 da = w[i].accel_m_s2 - ra, dg = w[i].gyro_rad_s - rg;
    sa += da;
    sa2 += da.cwiseProduct(da);
    sg += dg;
    sg2 += dg.cwiseProduct(dg);
  }
  const double inv = 1.0 / n, bessel = double(n) / (n - 1);
  accel_var = ((sa2 * inv) - (sa * inv).cwiseProduct(sa * inv)).sum() * bessel;
  gyro_var = ((sg2 * inv) - (sg * inv).cwiseProduct(sg * inv)).sum() * bessel;
}

StaticNoiseFloor estimate_noise_floor(const std::vector<ImuSample>& samples,
                                      const StaticDetectorSettings& s, double rate_hz) {
  const int w = static_window_samples(s, rate_hz);
  StaticNoiseFloor f;
  if (static_cast<int64_t>(samples.size()) < w) return f;
  std::vector<double> va, vg;
  va.reserve(samples.size());
  vg.reserve(samples.size());
  // Every centred window would be the exact batch statistic; a stride of a quarter window gives
  // the same quantile to within its own scatter at a quarter of the cost.
  const size_t stride = std::max(1, w / 4);
  for (size_t i = 0; i + w <= samples.size(); i += stride) {
    double a, g;
    window_variance(samples.data() + i, w, a, g);
    va.push_back(a);
    vg.push_back(g);
  }
  f.accel_var = quantile(va, s.floor_quantile);
  f.gyro_var = quantile(vg, s.floor_quantile);
  // A perfectly quiet channel (an ideal simulated sensor, a stuck axis) has zero variance;
  // a tiny positive floor keeps the ratio test meaningful.
  f.accel_var = std::max(f.accel_var, 1e-18);
  f.gyro_var = std::max(f.gyro_var, 1e-22);
  return f;
}

StaticDetection detect_static_intervals(const std::vector<ImuSample>& samples,
                                        const StaticDetectorSettings& s, double rate_hz,
                                        StaticNoiseFloor floor) {
  StaticDetection d;
  d.threshold_factor = s.threshold_factor;
  d.floor = floor.valid() ? floor : estimate_noise_floor(samples, s, rate_hz);
  if (!d.floor.valid()) return d;
  StaticDetector det(s, rate_hz, d.floor);
  for (const ImuSample& x : samples) {
    if (auto iv = det.push(x)) d.intervals.push_back(*iv);
  }
  if (auto iv = det.finish()) d.intervals.push_back(*iv);
  return d;
}

StaticDetector::StaticDetector(const StaticDetectorSettings& s, double rate_hz,
                               StaticNoiseFloor floor)
    : settings_(s),
      rate_hz_(rate_hz),
      window_(static_window_samples(s, rate_hz)),
      given_floor_(floor) {
  if (!(s.threshold_factor > 0))
    throw std::invalid_argument("static detector: threshold_factor must be positive");
}

StaticNoiseFloor StaticDetector::floor() const {
  if (given_floor_.valid()) return given_floor_;
  if (static_cast<int>(block_accel_var_.size()) < settings_.min_floor_windows) return {};
  if (cached_blocks_ != block_accel_var_.size()) {
    cached_floor_.accel_var = std::max(1e-18, quantile(block_accel_var_, settings_.floor_quantile));
    cached_floor_.gyro_var = std::max(1e-22, quantile(block_gyro_var_, settings_.floor_quantile));
    cached_blocks_ = block_accel_var_.size();
  }
  return cached_floor_;
}

double StaticDetector::current_run_s() const { return in_run_ ? run_.end_s - run_.start_s : 0.0; }

std::optional<StaticInterval> StaticDetector::push(const ImuSample& x) {
  buffer_.push_back(x);
  ++pushed_;
  if (static_cast<int>(buffer_.size()) > window_) buffer_.pop_front();
  if (static_cast<int>(buffer_.size()) < window_) return std::nullopt;
  // The deque is not contiguous: copy the window (a few dozen samples) for the variance.
  thread_local std::vector<ImuSample> w;
  w.assign(buffer_.begin(), buffer_.end());
  double va, vg;
  window_variance(w.data(), window_, va, vg);
  if (!given_floor_.valid() && pushed_ % window_ == 0) {
    block_accel_var_.push_back(va);
    block_gyro_var_.push_back(vg);
  }
  const int half = window_ / 2;
  const int64_t centre_index = pushed_ - 1 - half;
  const bool was = in_run_;
  judge(w[half], centre_index, va, vg);
  // A non-static verdict leaves the run's sums as they were: close it from them.
  if (was && !in_run_) return close_run();
  return std::nullopt;
}

void StaticDetector::judge(const ImuSample& c, int64_t index, double va, double vg) {
  const StaticNoiseFloor f = floor();
  const double ra = f.valid() ? va / f.accel_var : INFINITY,
               rg = f.valid() ? vg / f.gyro_var : INFINITY;
  const bool quiet = ra <= settings_.threshold_factor && rg <= settings_.threshold_factor &&
                     va <= 3 * settings_.max_accel_std_m_s2 * settings_.max_accel_std_m_s2 &&
                     vg <= 3 * settings_.max_gyro_std_rad_s * settings_.max_gyro_std_rad_s &&
                     c.accel_m_s2.allFinite() && c.gyro_rad_s.allFinite();
  if (!quiet) {
    in_run_ = false;
    return;
  }
  const double t = c.device_time_us * 1e-6;
  if (!in_run_) {
    run_ = Run{};
    run_.first = index;
    run_.start_s = t;
    run_.ref_a = c.accel_m_s2;
    run_.ref_g = c.gyro_rad_s;
    in_run_ = true;
  }
  run_.last = index;
  run_.end_s = t;
  ++run_.n;
  const Vec3 da = c.accel_m_s2 - run_.ref_a, dg = c.gyro_rad_s - run_.ref_g;
  run_.sum_a += da;
  run_.sum_a2 += da.cwiseProduct(da);
  run_.sum_g += dg;
  run_.sum_g2 += dg.cwiseProduct(dg);
  run_.stillness_sum += std::max(ra, rg);
}

std::optional<StaticInterval> StaticDetector::close_run() {
  const Run& r = run_;
  in_run_ = false;
  if (r.n < 2 || r.end_s - r.start_s < settings_.min_interval_s) return std::nullopt;
  StaticInterval iv;
  iv.first = r.first;
  iv.last = r.last;
  iv.start_s = r.start_s;
  iv.end_s = r.end_s;
  iv.samples = r.n;
  const double inv = 1.0 / r.n, bessel = double(r.n) / (r.n - 1);
  const Vec3 ma = r.sum_a * inv, mg = r.sum_g * inv;
  iv.mean_accel_m_s2 = r.ref_a + ma;
  iv.mean_gyro_rad_s = r.ref_g + mg;
  iv.std_accel_m_s2 = ((r.sum_a2 * inv - ma.cwiseProduct(ma)) * bessel).cwiseMax(0.0).cwiseSqrt();
  iv.std_gyro_rad_s = ((r.sum_g2 * inv - mg.cwiseProduct(mg)) * bessel).cwiseMax(0.0).cwiseSqrt();
  iv.stillness = r.stillness_sum * inv;
  return iv;
}

std::optional<StaticInterval> StaticDetector::finish() {
  if (!in_run_) return std::nullopt;
  return close_run();
}

}  // namespace forearm

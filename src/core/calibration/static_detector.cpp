#include "calibration/static_detector.hpp"
#include "common/statistics.hpp"

#include <algorithm>
#include <stdexcept>

namespace forearm {

namespace {

bool within_caps(const StaticWindow& w, const StaticDetectorSettings& s) {
  return w.finite && w.accel_change_m_s2 <= s.max_accel_change_m_s2 &&
         w.accel_var <= s.max_accel_std_m_s2 * s.max_accel_std_m_s2 &&
         w.gyro_var <= s.max_gyro_std_rad_s * s.max_gyro_std_rad_s;
}

// The bias is the per-axis median of the window means where gravity is steady (holds, and the
// rare turn about the vertical, which a median outvotes); the moves' rate a high quantile of
// the mean rates with that bias removed.
StaticReference reference_from(const std::vector<Vec3>& means, const std::vector<char>& steady,
                               const StaticDetectorSettings& s) {
  StaticReference r;
  std::array<std::vector<double>, 3> axis;
  for (size_t i = 0; i < means.size(); ++i) {
    if (!steady[i]) continue;
    for (int k = 0; k < 3; ++k) axis[k].push_back(means[i][k]);
  }
  if (axis[0].empty()) return r;
  for (int k = 0; k < 3; ++k) r.gyro_bias_rad_s[k] = sample_quantile(axis[k], 0.5);
  std::vector<double> rates;
  rates.reserve(means.size());
  for (const Vec3& m : means) rates.push_back((m - r.gyro_bias_rad_s).norm());
  r.move_rate_rad_s = sample_quantile(rates, s.move_rate_quantile);
  return r;
}

}  // namespace

double StaticReference::rate_threshold_rad_s(const StaticDetectorSettings& s) const {
  return std::max(s.min_rate_rad_s, s.rate_fraction * move_rate_rad_s);
}

int static_window_samples(const StaticDetectorSettings& s, double rate_hz) {
  if (!(rate_hz > 0))
    throw std::invalid_argument("static detector: the sample rate must be positive");
  if (!(s.window_s > 0)) throw std::invalid_argument("static detector: window_s must be positive");
  int n = static_cast<int>(std::lround(s.window_s * rate_hz));
  if (n % 2 == 0) ++n;
  return std::max(3, n);
}

StaticWindow static_window(const ImuSample* w, int n) {
  // Deviations from the first sample keep the sums small: a still accelerometer reads ~9.8 m/s²
  // with noise of 1e-2, and the plain sum of squares would lose the noise to rounding.
  const Vec3 ra = w[0].accel_m_s2, rg = w[0].gyro_rad_s;
  Vec3 sa = Vec3::Zero(), sa2 = Vec3::Zero(), sg = Vec3::Zero(), sg2 = Vec3::Zero();
  Vec3 first_half = Vec3::Zero();
  const int half = n / 2;
  StaticWindow out;
  for (int i = 0; i < n; ++i) {
    out.finite = out.finite && w[i].accel_m_s2.allFinite() && w[i].gyro_rad_s.allFinite();
    const Vec3 da = w[i].accel_m_s2 - ra, dg = w[i].gyro_rad_s - rg;
    sa += da;
    sa2 += da.cwiseProduct(da);
    sg += dg;
    sg2 += dg.cwiseProduct(dg);
    if (i == half - 1) first_half = sa;
  }
  const double inv = 1.0 / n, bessel = double(n) / (n - 1);
  out.accel_var = ((sa2 * inv) - (sa * inv).cwiseProduct(sa * inv)).maxCoeff() * bessel;
  out.gyro_var = ((sg2 * inv) - (sg * inv).cwiseProduct(sg * inv)).maxCoeff() * bessel;
  out.mean_gyro_rad_s = rg + sg * inv;
  // The halves leave the centre sample out when n is odd: the same number of samples each.
  const Vec3 second_half = sa - first_half - (w[half].accel_m_s2 - ra) * double(n % 2);
  out.accel_change_m_s2 = ((second_half - first_half) / double(half)).norm();
  return out;
}

StaticReference estimate_static_reference(const std::vector<ImuSample>& samples,
                                          const StaticDetectorSettings& s, double rate_hz) {
  const int w = static_window_samples(s, rate_hz);
  if (static_cast<int64_t>(samples.size()) < w) return {};
  std::vector<Vec3> means;
  std::vector<char> steady;
  // Every centred window would be the exact batch statistic; a stride of a quarter window gives
  // the same median and quantile to within their own scatter at a quarter of the cost.
  const size_t stride = std::max(1, w / 4);
  for (size_t i = 0; i + w <= samples.size(); i += stride) {
    const StaticWindow sw = static_window(samples.data() + i, w);
    if (!sw.finite) continue;
    means.push_back(sw.mean_gyro_rad_s);
    steady.push_back(within_caps(sw, s));
  }
  return reference_from(means, steady, s);
}

StaticDetection detect_static_intervals(const std::vector<ImuSample>& samples,
                                        const StaticDetectorSettings& s, double rate_hz,
                                        StaticReference reference) {
  StaticDetection d;
  d.rate_fraction = s.rate_fraction;
  d.reference = reference.valid() ? reference : estimate_static_reference(samples, s, rate_hz);
  if (!d.reference.valid()) return d;
  d.rate_threshold_rad_s = d.reference.rate_threshold_rad_s(s);
  StaticDetector det(s, rate_hz, d.reference);
  for (const ImuSample& x : samples) {
    if (auto iv = det.push(x)) d.intervals.push_back(*iv);
  }
  if (auto iv = det.finish()) d.intervals.push_back(*iv);
  return d;
}

StaticDetector::StaticDetector(const StaticDetectorSettings& s, double rate_hz,
                               StaticReference reference)
    : settings_(s),
      rate_hz_(rate_hz),
      window_(static_window_samples(s, rate_hz)),
      given_(reference) {
  if (!(s.rate_fraction > 0) || !(s.min_rate_rad_s >= 0))
    throw std::invalid_argument(
        "static detector: rate_fraction must be positive and min_rate_rad_s not negative");
}

StaticReference StaticDetector::reference() const {
  if (given_.valid()) return given_;
  if (static_cast<int>(block_mean_gyro_.size()) < settings_.min_reference_windows) return {};
  if (cached_blocks_ != block_mean_gyro_.size()) {
    cached_ = reference_from(block_mean_gyro_, block_steady_, settings_);
    cached_blocks_ = block_mean_gyro_.size();
  }
  return cached_;
}

double StaticDetector::current_run_s() const {
  if (!in_run_ || run_.samples.size() < 2) return 0.0;
  return (run_.samples.back().device_time_us - run_.samples.front().device_time_us) * 1e-6;
}

std::optional<StaticInterval> StaticDetector::push(const ImuSample& x) {
  buffer_.push_back(x);
  ++pushed_;
  if (static_cast<int>(buffer_.size()) > window_) buffer_.pop_front();
  if (static_cast<int>(buffer_.size()) < window_) return std::nullopt;
  // The deque is not contiguous: copy the window (a few dozen samples) for the statistics.
  thread_local std::vector<ImuSample> w;
  w.assign(buffer_.begin(), buffer_.end());
  const StaticWindow sw = static_window(w.data(), window_);
  if (!given_.valid() && pushed_ % window_ == 0 && sw.finite) {
    block_mean_gyro_.push_back(sw.mean_gyro_rad_s);
    block_steady_.push_back(within_caps(sw, settings_));
  }
  const int half = window_ / 2;
  const int64_t index = pushed_ - 1 - half;
  const ImuSample c = w[half];
  const bool was = in_run_;
  const StaticReference ref = reference();
  const double threshold = ref.valid() ? ref.rate_threshold_rad_s(settings_) : 0.0;
  const double rate = ref.valid() ? (sw.mean_gyro_rad_s - ref.gyro_bias_rad_s).norm() : INFINITY;
  in_run_ = rate <= threshold && within_caps(sw, settings_);
  if (!in_run_) {
    // A non-static verdict leaves the run's sums as they were: close it from them.
    return was ? close_run() : std::nullopt;
  }
  if (!was) {
    run_ = Run{};
    run_.first = index;
  }
  run_.samples.push_back(c);
  run_.rate_share.push_back(threshold > 0 ? rate / threshold : 0.0);
  return std::nullopt;
}

std::optional<StaticInterval> StaticDetector::close_run() {
  in_run_ = false;
  // Every window containing a kept sample passed: half a window off each end.
  const int64_t half = window_ / 2, n = static_cast<int64_t>(run_.samples.size()) - 2 * half;
  if (n < 2) return std::nullopt;
  const ImuSample* x = run_.samples.data() + half;
  const double start_s = x[0].device_time_us * 1e-6, end_s = x[n - 1].device_time_us * 1e-6;
  if (end_s - start_s < settings_.min_interval_s) return std::nullopt;
  StaticInterval iv;
  iv.first = run_.first + half;
  iv.last = iv.first + n - 1;
  iv.start_s = start_s;
  iv.end_s = end_s;
  iv.samples = n;
  // Deviations from the first sample keep the sums small (see static_window()).
  const Vec3 ra = x[0].accel_m_s2, rg = x[0].gyro_rad_s;
  Vec3 sa = Vec3::Zero(), sa2 = Vec3::Zero(), sg = Vec3::Zero(), sg2 = Vec3::Zero();
  double share = 0;
  for (int64_t i = 0; i < n; ++i) {
    const Vec3 da = x[i].accel_m_s2 - ra, dg = x[i].gyro_rad_s - rg;
    sa += da;
    sa2 += da.cwiseProduct(da);
    sg += dg;
    sg2 += dg.cwiseProduct(dg);
    share += run_.rate_share[half + i];
  }
  const double inv = 1.0 / n, bessel = double(n) / (n - 1);
  const Vec3 ma = sa * inv, mg = sg * inv;
  iv.mean_accel_m_s2 = ra + ma;
  iv.mean_gyro_rad_s = rg + mg;
  iv.std_accel_m_s2 = ((sa2 * inv - ma.cwiseProduct(ma)) * bessel).cwiseMax(0.0).cwiseSqrt();
  iv.std_gyro_rad_s = ((sg2 * inv - mg.cwiseProduct(mg)) * bessel).cwiseMax(0.0).cwiseSqrt();
  iv.stillness = share * inv;
  return iv;
}

std::optional<StaticInterval> StaticDetector::finish() {
  if (!in_run_) return std::nullopt;
  return close_run();
}

}  // namespace forearm

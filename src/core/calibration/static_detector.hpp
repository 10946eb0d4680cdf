#pragma once
// Static-interval detection for calibration (thesis §5.1; Tedaldi et al. 2014, ref. [20]).
//
// A hold is told from a move by what a move does, not by how noisy the stillest stretch is: a
// threshold on the window variance relative to the quietest windows (Tedaldi's σ_init, or a low
// quantile of the record's window variances) fails when the sensor lay on a table for a while
// and the poses are hand-held, since physiological tremor (3–12 Hz, ~2 °/s, ~0.1 m/s²) has many
// times the variance of the sensor noise. Each sample is judged over a window centred on it:
//  - rate: the window's mean gyro reading, bias removed, is at most rate_fraction of the moves'
//    rate (a high quantile of the window-mean rates), and at least min_rate_rad_s is allowed. A
//    mean over 0.4 s keeps a tremor oscillation to a fraction of its amplitude while a rotation
//    adds up, so tremor passes and the first degree of a move does not;
//  - gravity steadiness: the mean specific force of the window's first and second halves differ
//    by at most max_accel_change_m_s2 (a tilt of about 1°, or a hand starting to translate);
//  - absolute caps on the per-axis standard deviations within the window;
//  - duration: runs of at least min_interval_s.
// The gyro bias comes from the data too (the per-axis median of the window means where gravity
// is steady), so no initial rest is needed.
//
// Two forms share one classifier: detect_static_intervals() for a whole record, and
// StaticDetector, stepped per sample, for live capture (a node feeds samples as they arrive and
// receives each interval when it ends).

#include "common/imu_sample.hpp"
#include "common/quaternion.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

namespace forearm {

struct StaticDetectorSettings {
  double window_s = 0.4;        // averaging window; short enough for poses of 1.5 s
  double rate_fraction = 0.01;  // static while the mean rate ≤ this share of the moves' rate
  double min_rate_rad_s = deg_to_rad(1.0);  // the rate threshold is never below this
  double move_rate_quantile = 0.99;         // the moves' rate: this quantile of the mean rates
  double max_accel_change_m_s2 = 0.2;       // gravity steadiness within the window
  double min_interval_s = 0.8;              // shorter runs are not poses
  // Absolute caps (per-axis standard deviation within the window): whatever the moves, motion
  // faster than this is never static. Hand tremor (±2 °/s, ±0.1 m/s²) passes.
  double max_gyro_std_rad_s = deg_to_rad(5.0);
  double max_accel_std_m_s2 = 0.3;
  // Streaming only, without a given reference: windows (non-overlapping) needed before the
  // reference is trusted and samples can be called static.
  int min_reference_windows = 20;
};

// What the classifier compares with, learnt from the data: the gyro bias and the moves' rate.
struct StaticReference {
  Vec3 gyro_bias_rad_s = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  double move_rate_rad_s = std::numeric_limits<double>::quiet_NaN();
  bool valid() const { return gyro_bias_rad_s.allFinite() && move_rate_rad_s >= 0; }
  // max(min_rate_rad_s, rate_fraction × move_rate_rad_s)
  double rate_threshold_rad_s(const StaticDetectorSettings& settings) const;
};

struct StaticInterval {
  int64_t first = 0, last = 0;        // sample indices, inclusive
  double start_s = 0.0, end_s = 0.0;  // device times of the first and last sample
  int64_t samples = 0;
  Vec3 mean_accel_m_s2 = Vec3::Zero();
  Vec3 mean_gyro_rad_s = Vec3::Zero();
  Vec3 std_accel_m_s2 = Vec3::Zero();  // per-axis sample standard deviation within the interval
  Vec3 std_gyro_rad_s = Vec3::Zero();
  // Mean over the interval of the window-mean rate (bias removed) / the rate threshold: near 0
  // for a sensor lying on a table, larger for a hand-held pose; at most 1 by construction.
  double stillness = 0.0;
  double duration_s() const { return end_s - start_s; }
};

// Samples per window: round(window_s · rate), made odd so that it centres on a sample (≥ 3).
int static_window_samples(const StaticDetectorSettings& settings, double rate_hz);

// The reference of a record: the gyro bias and the moves' rate from its centred windows.
StaticReference estimate_static_reference(const std::vector<ImuSample>& samples,
                                          const StaticDetectorSettings& settings, double rate_hz);

struct StaticDetection {
  std::vector<StaticInterval> intervals;
  StaticReference reference;
  double rate_fraction = 0.0;
  double rate_threshold_rad_s = 0.0;
};

// The static intervals of a whole record. The reference is estimated from the record unless one
// is given. Samples are in time order; intervals carry indices into `samples`.
StaticDetection detect_static_intervals(const std::vector<ImuSample>& samples,
                                        const StaticDetectorSettings& settings, double rate_hz,
                                        StaticReference reference = {});

// The same classifier stepped per sample. Without a given reference it estimates one as it goes
// (from non-overlapping windows seen so far) and calls nothing static before
// min_reference_windows windows; a live node can pass a reference instead. A sample's verdict is
// known half a window after it arrives.
class StaticDetector {
 public:
  StaticDetector(const StaticDetectorSettings& settings, double rate_hz,
                 StaticReference reference = {});

  // Feeds the next sample (index = number of samples pushed before). Returns an interval when
  // one has just ended.
  std::optional<StaticInterval> push(const ImuSample& sample);
  // Ends the record: returns the interval still open, if long enough.
  std::optional<StaticInterval> finish();

  // Whether the latest judged sample (half a window back) is static, and the current run.
  bool is_static() const { return in_run_; }
  double current_run_s() const;
  StaticReference reference() const;
  int64_t samples_pushed() const { return pushed_; }

 private:
  struct Run {
    int64_t first = 0;  // index of samples.front()
    std::vector<ImuSample> samples;
    std::vector<double> rate_share;  // window-mean rate / threshold, per sample
  };
  std::optional<StaticInterval> close_run();

  StaticDetectorSettings settings_;
  double rate_hz_;
  int window_;
  StaticReference given_;
  std::deque<ImuSample> buffer_;
  int64_t pushed_ = 0;
  std::vector<Vec3> block_mean_gyro_;  // adaptive reference: one per window
  std::vector<char> block_steady_;
  mutable StaticReference cached_;
  mutable size_t cached_blocks_ = 0;
  bool in_run_ = false;
  Run run_;
};

// What the classifier sees of one window of n samples.
struct StaticWindow {
  Vec3 mean_gyro_rad_s = Vec3::Zero();
  double accel_change_m_s2 = 0.0;  // ‖mean of the second half − mean of the first half‖
  double accel_var = 0.0, gyro_var = 0.0;  // largest per-axis variance
  bool finite = true;
};
StaticWindow static_window(const ImuSample* samples, int n);

}  // namespace forearm

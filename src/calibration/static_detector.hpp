#pragma once
// Static-interval detection for calibration (thesis §5.1; Tedaldi et al. 2014, ref. [20]).
//
// Each sample is judged by the variance of the accelerometer and of the gyro over a window
// centred on it (summed over the three axes). It is static when both are at most
// `threshold_factor` times the record's noise floor, and below absolute caps. The floor is not
// taken from an initial rest (Tedaldi's σ_init, which needs a long still period at the start)
// but from the data: a low quantile of the window variances over the whole record, which is the
// noise (or the hand tremor) of the stillest windows wherever they are. Runs of static samples of
// at least `min_interval_s` are the intervals; with a centred window every interval lies half a
// window inside the true rest, which keeps the start of a movement out of the pose's mean.
//
// Two forms share one classifier: detect_static_intervals() for a whole record, and
// StaticDetector, stepped per sample, for live capture (a node feeds samples as they arrive and
// receives each interval when it ends).

#include "common/imu_sample.hpp"
#include "common/quaternion.hpp"

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

namespace forearm {

struct StaticDetectorSettings {
  double window_s = 0.4;          // variance window; short enough for poses of 1.5 s
  double threshold_factor = 6.0;  // static while both variances ≤ factor × noise floor
  double min_interval_s = 1.0;    // shorter runs are not poses
  double floor_quantile = 0.05;   // the noise floor is this quantile of the window variances
  // Absolute caps (per-axis standard deviation within the window): whatever the floor, motion
  // faster than this is never static. Hand tremor (±1.7 °/s, ±0.05 m/s²) passes.
  double max_gyro_std_rad_s = deg_to_rad(5.0);
  double max_accel_std_m_s2 = 0.3;
  // Streaming only, without a given floor: window variances (one per non-overlapping window)
  // needed before the floor is trusted and samples can be called static.
  int min_floor_windows = 20;
};

// Window variances, summed over the three axes, of a still sensor: (m/s²)² and (rad/s)².
struct StaticNoiseFloor {
  double accel_var = std::numeric_limits<double>::quiet_NaN();
  double gyro_var = std::numeric_limits<double>::quiet_NaN();
  bool valid() const { return accel_var > 0 && gyro_var > 0; }
};

struct StaticInterval {
  int64_t first = 0, last = 0;        // sample indices, inclusive
  double start_s = 0.0, end_s = 0.0;  // device times of the first and last sample
  int64_t samples = 0;
  Vec3 mean_accel_m_s2 = Vec3::Zero();
  Vec3 mean_gyro_rad_s = Vec3::Zero();
  Vec3 std_accel_m_s2 = Vec3::Zero();  // per-axis sample standard deviation within the interval
  Vec3 std_gyro_rad_s = Vec3::Zero();
  // Mean over the interval of max(accel var / floor, gyro var / floor): about 1 for a sensor
  // lying on a table, larger for a hand-held pose; at most threshold_factor by construction.
  double stillness = 0.0;
  double duration_s() const { return end_s - start_s; }
};

// Samples per window: round(window_s · rate), made odd so that it centres on a sample (≥ 3).
int static_window_samples(const StaticDetectorSettings& settings, double rate_hz);

// The noise floor of a record: the floor_quantile of its centred-window variances.
StaticNoiseFloor estimate_noise_floor(const std::vector<ImuSample>& samples,
                                      const StaticDetectorSettings& settings, double rate_hz);

struct StaticDetection {
  std::vector<StaticInterval> intervals;
  StaticNoiseFloor floor;
  double threshold_factor = 0.0;
};

// The static intervals of a whole record. The floor is estimated from the record unless one is
// given. Samples are in time order; intervals carry indices into `samples`.
StaticDetection detect_static_intervals(const std::vector<ImuSample>& samples,
                                        const StaticDetectorSettings& settings, double rate_hz,
                                        StaticNoiseFloor floor = {});

// The same classifier stepped per sample. Without a given floor it estimates one as it goes
// (a quantile of the variances of non-overlapping windows seen so far) and calls nothing static
// before min_floor_windows windows; a live node that knows its sensor can pass a floor instead.
// A sample's verdict is known half a window after it arrives.
class StaticDetector {
 public:
  StaticDetector(const StaticDetectorSettings& settings, double rate_hz,
                 StaticNoiseFloor floor = {});

  // Feeds the next sample (index = number of samples pushed before). Returns an interval when
  // one has just ended.
  std::optional<StaticInterval> push(const ImuSample& sample);
  // Ends the record: returns the interval still open, if long enough.
  std::optional<StaticInterval> finish();

  // Whether the latest judged sample (half a window back) is static, and the current run.
  bool is_static() const { return in_run_; }
  double current_run_s() const;
  StaticNoiseFloor floor() const;
  int64_t samples_pushed() const { return pushed_; }

 private:
  struct Run {
    int64_t first = 0, last = 0;
    double start_s = 0, end_s = 0;
    int64_t n = 0;
    Vec3 sum_a = Vec3::Zero(), sum_g = Vec3::Zero();
    Vec3 sum_a2 = Vec3::Zero(), sum_g2 = Vec3::Zero();
    Vec3 ref_a = Vec3::Zero(), ref_g = Vec3::Zero();  // first sample: sums of deviations stay small
    double stillness_sum = 0;
  };
  std::optional<StaticInterval> close_run();
  void judge(const ImuSample& centre, int64_t index, double accel_var, double gyro_var);

  StaticDetectorSettings settings_;
  double rate_hz_;
  int window_;
  StaticNoiseFloor given_floor_;
  std::deque<ImuSample> buffer_;
  int64_t pushed_ = 0;
  std::vector<double> block_accel_var_, block_gyro_var_;  // adaptive floor: one per window
  mutable StaticNoiseFloor cached_floor_;
  mutable size_t cached_blocks_ = 0;
  bool in_run_ = false;
  Run run_;
};

// Window variance (sum over axes) of accel and gyro over buffer[begin, begin + n).
void window_variance(const ImuSample* samples, int n, double& accel_var, double& gyro_var);

}  // namespace forearm

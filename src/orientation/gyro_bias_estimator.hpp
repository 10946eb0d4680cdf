#pragma once
// Gyro bias from stillness: captured in the first still interval after start-up and refined at
// every later one (rests between movements, the dwell of a trial), for the orientation filters
// of orientation_estimator.hpp (thesis §3.4 "the constant bias term can be determined with
// little effort by measuring the sensor output under idle state", eq. 3.7; issue 6).
//
// Stillness detection adapts to the sensor: samples are cut into blocks of block_s; a block is
// still when the per-sample variance of its rate (and of its specific force) is at most
// still_factor times the noise floor, the lowest variance pooled over floor_blocks consecutive
// quiet blocks seen so far, and its mean |a| is close to g. The floor is a pooled estimate (some
// 500 degrees of freedom at 100 Hz), so its low bias from taking the minimum stays small, while a
// block's variance (27 degrees of freedom) stays below 3× the floor with overwhelming
// probability: the same code detects the rests of a BMX055 and of the thesis' quieter sensor.
// A block of motion has a rate variance many times the floor; slow steady rotations, whose
// variance is not raised, are caught by the mean: before the first estimate |mean| must be a
// plausible turn-on bias (max_bias_rad_s), afterwards within gate_sigma standard deviations of
// the current estimate. A still block is used only when both neighbours are still too, so that
// the slow ends of a minimum-jerk movement never leak into the estimate. A turn about a
// horizontal axis also turns gravity in the sensor frame, which a bias does not: a block is not
// used when the mean specific force of its neighbours differs in direction by more than
// gate_sigma times what the accelerometer's noise floor allows. This matters before the first
// estimate, when a slow steady turn (an arm settling at start-up, under 3 °/s) is otherwise a
// plausible bias; a turn about the vertical stays invisible to this test.
//
// The estimate is a per-axis Kalman filter on a random-walk bias: each used block is a
// measurement of variance floor/n; between blocks the variance grows by K² Δt (bias_random_walk,
// from the bias instability of the Allan analysis). With constant bias this is the running
// mean of all still samples, σ_b = ARW/√T_still.
//
// Temperature: when temperature_bias is set (the calibration's b(T), thesis §6.1.4, ref. [31]),
// the estimator learns the offset b − b(T) and reports b(T_now) + offset.

#include "common/quaternion.hpp"

#include <array>
#include <cstdint>
#include <functional>

namespace forearm {

struct GyroBiasSettings {
  bool enabled = true;
  double block_s = 0.1;
  int floor_blocks = 20;      // the noise floor is pooled over this many quiet blocks (≤ 64)
  double still_factor = 3.0;  // still: block variance ≤ still_factor × floor (gyro and accel)
  double max_gyro_std_rad_s = deg_to_rad(1.0);  // a per-sample σ above this is never still
  double max_accel_std_m_s2 = 0.2;
  double max_bias_rad_s = deg_to_rad(3.0);  // before the first estimate: larger means rotate
  double gravity_tolerance = 0.05;          // still: | |ā| − g | ≤ this · g
  double g = kStandardGravity;
  double gate_sigma = 4.0;
  double bias_random_walk = deg_to_rad(2e-4);                  // K, rad/s/√s
  std::function<Vec3(double temperature_c)> temperature_bias;  // optional calibration model b(T)
};

// Lowest pooled per-sample variance of runs of consecutive quiet blocks (per axis; compared by
// the sum over axes). Provisional (from fewer blocks) until one full run was seen.
struct NoiseFloor {
  static constexpr int kMaxBlocks = 64;
  std::array<Vec3, kMaxBlocks> ring{};
  int count = 0, head = 0;
  Vec3 sum = Vec3::Zero();
  Vec3 floor = Vec3::Constant(-1.0);  // < 0: none yet
  bool full = false;
};

struct GyroBiasBlock {
  int64_t n = 0;
  Vec3 gyro_mean = Vec3::Zero(), gyro_var = Vec3::Zero();
  Vec3 accel_mean = Vec3::Zero(), accel_var = Vec3::Zero();
  double temperature_c = 0.0;  // NaN when not every sample had one
  bool still = false;
};

struct GyroBiasState {
  // The estimate: offset from the temperature model (or the bias itself without one).
  Vec3 offset_rad_s = Vec3::Zero();
  Vec3 variance = Vec3::Zero();
  bool have_estimate = false;
  double time_s = 0.0, last_update_s = 0.0;
  // The block being accumulated (sums about its first sample, for numerical stability).
  int64_t n = 0, block_n = 0;
  Vec3 g0 = Vec3::Zero(), g_sum = Vec3::Zero(), g_sq = Vec3::Zero();
  Vec3 a0 = Vec3::Zero(), a_sum = Vec3::Zero(), a_sq = Vec3::Zero();
  double temp_sum = 0.0;
  int64_t temp_n = 0;
  NoiseFloor gyro_floor, accel_floor;
  // The last decided block, used once the block after it is decided too.
  GyroBiasBlock pending;
  bool have_pending = false;
  bool before_pending_still = true;  // at start-up there is no motion before the first block
  Vec3 before_pending_accel = Vec3::Zero();  // mean specific force of the block before `pending`
  bool have_before_pending = false;
  bool still = false;  // the last decided block was still
  int64_t blocks_used = 0;
  double still_time_used_s = 0.0;
};

// A block used this sample: its mean rate (minus the temperature model) and the variance of that
// mean, per axis; a measurement of the bias offset.
struct GyroBiasUpdate {
  bool used = false;
  Vec3 mean_rad_s = Vec3::Zero();
  Vec3 variance = Vec3::Zero();
};

// One sample (rate, specific force, temperature or NaN) of duration dt (the sample convention of
// orientation_integration.hpp). Non-finite input must not reach here.
GyroBiasUpdate gyro_bias_step(const GyroBiasSettings& settings, GyroBiasState& state,
                              const Vec3& gyro_rad_s, const Vec3& accel_m_s2, double temperature_c,
                              double dt);

// A break in the samples (gap, device restart): the current block is dropped and the next still
// interval is treated as starting after motion. The estimate and the floor are kept.
void gyro_bias_break(GyroBiasState& state);

// The model part b(T) (zero without a model or a temperature).
Vec3 gyro_bias_model(const GyroBiasSettings& settings, double temperature_c);

// The bias to subtract now: b(T) + offset; b(T) alone when estimation is off.
Vec3 gyro_bias(const GyroBiasSettings& settings, const GyroBiasState& state, double temperature_c);

// Per-sample rate variance per axis of the current noise floor (negative components: none yet).
inline const Vec3& gyro_noise_floor(const GyroBiasState& state) { return state.gyro_floor.floor; }

}  // namespace forearm

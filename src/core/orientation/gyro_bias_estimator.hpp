#pragma once
// Gyro bias from stillness: captured in the first still interval after start-up and refined at
// every later one (rests between movements, the dwell of a trial), for the orientation filters
// of orientation_estimator.hpp (thesis §3.4 "the constant bias term can be determined with
// little effort by measuring the sensor output under idle state", eq. 3.7).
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
// The estimate is a Kalman filter on a random-walk bias (3×3 covariance): each used block is a
// measurement of variance floor/n; between measurements the variance grows by K² Δt
// (bias_random_walk, from the bias instability of the Allan analysis), which is how fast old rests
// lose weight. With K = 0 this is the mean of all still samples, σ_b = ARW/√T_still.
// Gravity from rest to rest (rest_to_rest_tilt): from the last used block of a rest, the rate with
// the estimate removed is integrated, with its derivative J by the bias error; at the next rest
// the gravity direction predicted from the last one must match the measured one, and the miss is
// a measurement of [up]× J δb: two components of the bias error, also from the time the arm
// moved (the one along gravity stays unseen; it changes with the pose). The accelerometer is read
// at rests only, where there is no linear acceleration.
// Recovery: a used block outside the gate of the estimate (with still neighbours that agree with
// it) goes to a pool of its own. When that pool holds blocks from at least recover_rests rests
// separated by motion, agreeing with each other, and the estimate took fewer rests since the pool
// began, the pool replaces the estimate: a wrong start-up estimate (a slow turn about the vertical,
// which the gravity test cannot see) is undone by the next rests, while a slow turn at one rest,
// or at several rests with agreeing ones between, is not taken.
//
// Temperature: when temperature_bias is set (the calibration's b(T), thesis §6.1.4, ref. [31]),
// the estimator learns the offset b − b(T) and reports b(T_now) + offset.
//
// One step per sample runs these stages (x̄, s² a block's mean and per-sample variance of n
// samples, c = still_factor, k = gate_sigma, K = bias_random_walk, b̂ and P the estimate and its
// covariance, t_u the time of its last update):
//  accumulate:  sums of x − x₀ and (x − x₀)² over the block, x₀ its first sample               (B1)
//               x̄ = x₀ + Σ(x − x₀)/n,  s² = (Σ(x − x₀)² − (Σ(x − x₀))²/n)/(n − 1)              (B2)
//  decide still: σ²_fl = the lowest mean s² of floor_blocks consecutive quiet blocks           (B3)
//               m = ω̄ − b(T̄);  still: Σs²_ω ≤ c Σσ²_fl,ω, Σs²_a ≤ c Σσ²_fl,a,
//               | ‖ā‖ − g | ≤ tol·g, ‖m‖∞ ≤ max_bias                                           (B4)
//               agrees: still and |m − b̂| ≤ k √(σ²_fl,ω/n + diag P + K²(t − t_u))              (B5)
//  use the block (the one before this, when it and both neighbours agree and
//               ∠(ā_before, ā_after) ≤ max(k √(2 σ²_fl,a/n)/g, 10⁻⁶)):                         (B6)
//               P⁻ = P + K²(t − t_u) I,  G = P⁻ (P⁻ + σ²_fl,ω/n)⁻¹,
//               b̂ ← b̂ + G (m − b̂),  P ← (I − G) P⁻                                             (B7)
//               and, with rest_to_rest_tilt, first the gravity of the last rest used,
//               carried by q_a ← q_a Exp(ω̃ dt), J ← R_stepᵀ J − J_r dt, N ← N + σ̄²_fl,ω dt²:
//               û = q_a* u_a,  H = [û]× J,  S = H P⁻ Hᵀ + N (I − ûûᵀ) + σ²_dir I,
//               if (u − û)ᵀ S⁻¹ (u − û) ≤ k²:  G = P⁻ Hᵀ S⁻¹,
//               b̂ ← b̂ + G (u − û),  P ← (I − G H) P⁻                                           (B8)
//  pool rejected (a still block outside the gate whose neighbours agree with it): the
//               same per-axis filter (B7) on a pool of its own, restarted when a block
//               falls outside the pool's gate                                                  (B9)
//  recover:     the pool replaces b̂, P when it spans ≥ recover_rests rests, more than
//               b̂ took since the pool began                                                   (B10)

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
  // Recovery from a wrong estimate (a slow turn about the vertical at start-up looks like bias):
  // still blocks the gate rejects are pooled on their own; when they agree with each other over
  // at least recover_rests separate rests, more than the estimate took since, they replace it.
  int recover_rests = 2;
  int motion_blocks = 3;
  // Gravity from rest to rest: the rate integrated across a movement, with the estimate removed,
  // must bring the last rest's gravity direction onto the next one's; what it misses measures
  // the bias error (two axes: a turn about gravity is not seen), also while the arm moves. The
  // accelerometer is read only at rests, where the arm does not accelerate. tilt_sigma_rad is
  // what calibration leaves between two poses (accelerometer and gyro scale residuals), added
  // to the noise of each such measurement.
  bool rest_to_rest_tilt = true;
  double tilt_sigma_rad = 5e-4;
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
  double temperature_c = 0.0;      // NaN when not every sample had one
  Vec3 rate_rad_s = Vec3::Zero();  // m of (B4): the mean rate minus the temperature model
  bool still = false;              // quiet, |ā| ≈ g and a plausible bias (the gate not asked)
  bool agrees = false;             // still and within the gate of the estimate
  int64_t rest = 0;                // which rest: the count of blocks that were not still before it
};

// A pool of still blocks (per-axis Kalman filter on a random-walk bias).
struct GyroBiasPool {
  Vec3 mean = Vec3::Zero(), variance = Vec3::Zero();
  bool have = false;
  double last_update_s = 0.0, still_time_s = 0.0;
  int64_t rests = 0, last_rest = -1;  // separate rests in the pool
};

// accumulate: the block being summed (about its first sample, for numerical stability), (B1).
struct GyroBiasAccumulator {
  int64_t n = 0, block_n = 0;
  Vec3 g0 = Vec3::Zero(), g_sum = Vec3::Zero(), g_sq = Vec3::Zero();
  Vec3 a0 = Vec3::Zero(), a_sum = Vec3::Zero(), a_sq = Vec3::Zero();
  double temp_sum = 0.0;
  int64_t temp_n = 0;
};

// decide still: the noise floors, and a rest's identity: the count of motions so far, a motion
// being at least motion_blocks consecutive blocks that are not still (one such block can be
// noise, or the step of a turn starting or stopping; a movement of the arm takes many).
struct GyroBiasStillness {
  NoiseFloor gyro_floor, accel_floor;
  int64_t rests = 0, not_still_run = 0;
  bool still = false;  // the last decided block was still and agreed with the estimate
};

// use the block: the last decided block, used once the block after it is decided too, and what
// is kept of the block before it.
struct GyroBiasNeighbours {
  GyroBiasBlock pending;
  bool have_pending = false;
  bool before_still = true;  // at start-up there is no motion before the first block
  bool before_agrees = true;
  Vec3 before_accel = Vec3::Zero();  // mean specific force of the block before `pending`
  Vec3 before_rate = Vec3::Zero();   // and its mean rate (minus the temperature model)
  bool have_before = false;
};

// The estimate: offset from the temperature model (or the bias itself without one), (B7, B8).
struct GyroBiasEstimate {
  Vec3 offset_rad_s = Vec3::Zero();
  Vec3 variance = Vec3::Zero();  // the diagonal of covariance
  Mat3 covariance = Mat3::Zero();
  bool have = false;
  double last_update_s = 0.0;
  int64_t blocks_used = 0, tilt_updates = 0;
  double still_time_used_s = 0.0;  // since the last recovery
};

// Since the last rest used, for (B8): its gravity direction, the rotation integrated with the
// estimate removed (q_a: now to then), its derivative J by the bias error, and its white-noise
// variance N.
struct GyroBiasAnchor {
  bool have = false;
  int64_t rest = -1;
  Vec3 up = Vec3::UnitZ();
  Quat q = Quat::Identity();
  Mat3 jacobian = Mat3::Zero();
  double noise = 0.0;
};

// pool rejected, recover: the still blocks the gate rejected (B9), and the rests the estimate
// took since they began (B10).
struct GyroBiasRecovery {
  GyroBiasPool rejected;
  int64_t rests_since_rejected = 0, last_rest_used = -1;
  int64_t recoveries = 0;
};

struct GyroBiasState {
  double time_s = 0.0;
  GyroBiasAccumulator block;
  GyroBiasStillness stillness;
  GyroBiasNeighbours neighbours;
  GyroBiasEstimate estimate;
  GyroBiasAnchor anchor;
  GyroBiasRecovery recovery;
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
inline const Vec3& gyro_noise_floor(const GyroBiasState& state) {
  return state.stillness.gyro_floor.floor;
}

}  // namespace forearm

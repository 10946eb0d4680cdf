#pragma once
// Seeded generators of the random errors of an inertial sensor, one sample at a time: white
// noise from a noise density (ARW / VRW), rate random walk, bias instability (a flicker floor
// approximated by a sum of first-order Gauss–Markov terms) and quantisation. These are the
// processes that IEEE Std 952-1997 (Annex C) and thesis §3.6, Fig. 3.6 read off an Allan
// deviation plot; tests use them to make records with known parameters, and the sensor
// simulator adds them to the true signal.
//
// Design: plain settings → a precomputed per-rate `NoiseModel` (discrete coefficients) → a
// small per-axis `NoiseState` advanced by `noise_step()`. No allocation and a handful of
// normal draws per sample, so a 12-hour 100 Hz six-axis record takes a few seconds. The random
// generator is our own (xoshiro256++ and the Marsaglia polar method), so a seed gives the same
// record with every compiler and standard library.
//
// Coefficient conventions (IEEE 952 Annex C, two-sided PSD S_Ω(f)):
// white noise    N  [unit·√s]:   S = N²,             σ_A(τ) = N / √τ; sample σ = N / √dt (eq. 6.3)
//   bias instab.   B  [unit]:      S = B² / (2π f),    σ_A plateau = B·√(2 ln 2 / π) ≈ 0.664·B
//   rate rand. walk K [unit/√s]:   S = K² / (2π f)²,   σ_A(τ) = K·√(τ / 3)
//   quantisation   Q  [unit·s]:    σ_A(τ) = √3·Q / τ   (angle / velocity quantisation)
// where "unit" is rad/s for a gyro and m/s² for an accelerometer.

#include <array>
#include <cmath>
#include <cstdint>

namespace forearm {

// xoshiro256++ (Blackman & Vigna) seeded through splitmix64, with normal draws by the polar
// method (the second value of each pair is kept for the next call).
struct NoiseRng {
  NoiseRng() = default;
  explicit NoiseRng(uint64_t seed);  // = make_noise_rng(seed)
  std::array<uint64_t, 4> s{};
  double spare = 0.0;
  bool has_spare = false;
};

NoiseRng make_noise_rng(uint64_t seed);

inline uint64_t next_u64(NoiseRng& r) {
  auto rotl = [](uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const uint64_t result = rotl(r.s[0] + r.s[3], 23) + r.s[0];
  const uint64_t t = r.s[1] << 17;
  r.s[2] ^= r.s[0];
  r.s[3] ^= r.s[1];
  r.s[1] ^= r.s[2];
  r.s[0] ^= r.s[3];
  r.s[2] ^= t;
  r.s[3] = rotl(r.s[3], 45);
  return result;
}

// Uniform in [0, 1) with 53 random bits.
inline double next_uniform(NoiseRng& r) { return (next_u64(r) >> 11) * 0x1.0p-53; }

// Standard normal.
inline double next_normal(NoiseRng& r) {
  if (r.has_spare) {
    r.has_spare = false;
    return r.spare;
  }
  double u, v, s;
  do {
    u = 2.0 * next_uniform(r) - 1.0;
    v = 2.0 * next_uniform(r) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  r.spare = v * f;
  r.has_spare = true;
  return u * f;
}

// The error terms of one sensor axis, in the coefficients above. Zero switches a term off.
struct NoiseSettings {
  double white_density = 0.0;      // N: ARW (rad/√s) or VRW (m/s/√s), = noise density per √Hz
  double bias_instability = 0.0;   // B (IEEE 952 coefficient); the ADEV floor is 0.664·B
  double flicker_tau_min_s = 1.0;  // band of the flicker approximation: Gauss–Markov correlation
  double flicker_tau_max_s = 1e4;  //   times from here to there; the ADEV is flat in ~[2, 0.5]× it
  int flicker_terms_per_decade = 2;
  double rate_random_walk = 0.0;  // K (rad/s/√s or m/s²/√s)
  double quantization = 0.0;      // Q (rad or m/s): angle/velocity quantisation coefficient
  double initial_bias = 0.0;      // constant offset (turn-on bias)
};

// Discrete coefficients of NoiseSettings at one sample period; compute once, share by axes.
struct NoiseModel {
  static constexpr int kMaxMarkovTerms = 32;
  double dt_s = 0.01;
  double white_sigma = 0.0;     // per-sample σ of the white term, N / √dt
  double rrw_step_sigma = 0.0;  // per-sample σ of the random-walk increment, K·√dt
  double quant_lsb = 0.0;       // LSB of the quantised integral, 2√3·Q
  double initial_bias = 0.0;
  int markov_terms = 0;
  std::array<double, kMaxMarkovTerms> markov_phi{};    // exp(−dt / T_i)
  std::array<double, kMaxMarkovTerms> markov_drive{};  // σ_i·√(1 − φ_i²)
  std::array<double, kMaxMarkovTerms> markov_sigma{};  // stationary σ_i of each term
};

// Throws std::invalid_argument for a non-positive rate, negative coefficients or a bad band.
NoiseModel make_noise_model(const NoiseSettings& settings, double rate_hz);

// The state of one axis: the random-walk bias, the Gauss–Markov terms, the last quantisation
// residual.
struct NoiseState {
  double rrw_bias = 0.0;
  std::array<double, NoiseModel::kMaxMarkovTerms> markov{};
  double quant_residual = 0.0;
};

// A state drawn from the stationary distribution of the Gauss–Markov terms (so a record does not
// start with a transient), the random walk at zero.
NoiseState make_noise_state(const NoiseModel& model, NoiseRng& rng);

// One white-noise sample of σ = N/√dt (thesis eq. 6.3).
inline double white_noise_step(double white_sigma, NoiseRng& rng) {
  return white_sigma * next_normal(rng);
}

// Rate random walk: b_{k+1} = b_k + K√dt·n_k; returns the bias during sample k (before the step).
inline double rate_random_walk_step(double& bias, double step_sigma, NoiseRng& rng) {
  const double b = bias;
  bias += step_sigma * next_normal(rng);
  return b;
}

// First-order Gauss–Markov term: x_{k+1} = φ x_k + σ√(1−φ²)·n_k; returns x_k.
inline double gauss_markov_step(double& x, double phi, double drive, NoiseRng& rng) {
  const double v = x;
  x = phi * x + drive * next_normal(rng);
  return v;
}

// Quantisation of a sampled rate as by a sensor whose integral (angle, velocity) is quantised
// with step `lsb`: the output is the change of the quantised integral over the sample, so the
// error is (ε_k − ε_{k−1}) / dt with ε the rounding residual. With a uniform, independent
// residual this is IEEE 952 quantisation noise with Q = lsb / (2√3).
inline double quantization_step(double& residual, double lsb, double dt, NoiseRng& rng) {
  const double e = lsb * (next_uniform(rng) - 0.5);
  const double out = (e - residual) / dt;
  residual = e;
  return out;
}

// Rounding of an output value to its LSB (the ADC), for simulators that quantise the reading.
inline double quantize(double value, double lsb) {
  return lsb > 0.0 ? lsb * std::nearbyint(value / lsb) : value;
}

// The total error of one axis for one sample: bias + white + random walk + flicker + quantisation.
inline double noise_step(const NoiseModel& m, NoiseState& st, NoiseRng& rng) {
  double e = m.initial_bias;
  if (m.white_sigma > 0.0) e += white_noise_step(m.white_sigma, rng);
  if (m.rrw_step_sigma > 0.0) e += rate_random_walk_step(st.rrw_bias, m.rrw_step_sigma, rng);
  for (int i = 0; i < m.markov_terms; ++i) {
    e += gauss_markov_step(st.markov[i], m.markov_phi[i], m.markov_drive[i], rng);
  }
  if (m.quant_lsb > 0.0) e += quantization_step(st.quant_residual, m.quant_lsb, m.dt_s, rng);
  return e;
}

// Closed-form Allan deviation of the model at τ (IEEE 952 Annex C), for tests and for the
// plot's "truth" lines. The flicker term uses the ideal 1/f plateau 0.664·B within its band.
double model_adev(const NoiseSettings& settings, double tau_s);

}  // namespace forearm

#include "noise/noise_processes.hpp"

#include <stdexcept>
#include <string>

namespace forearm {

namespace {

constexpr double kPi = 3.14159265358979323846;

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("noise settings: " + what);
}

// Correlation times of the Gauss–Markov terms that approximate the flicker floor. Terms run from
// a decade below the band to twice its top, so that the ADEV is flat over the whole band.
struct MarkovBand {
  int count = 0;
  double tau0 = 0.0;
  double ratio = 1.0;
};

MarkovBand markov_band(const NoiseSettings& s) {
  MarkovBand b;
  b.ratio = std::pow(10.0, 1.0 / s.flicker_terms_per_decade);
  b.tau0 = s.flicker_tau_min_s / 10.0;
  const double decades = std::log10(2.0 * s.flicker_tau_max_s / b.tau0);
  b.count = 1 + static_cast<int>(std::ceil(decades * s.flicker_terms_per_decade - 1e-9));
  return b;
}

// Variance of each term: the sum of Lorentzians 2σ²T/(1+(2πfT)²), spaced by ln(ratio) in ln T,
// approximates the two-sided flicker PSD B²/(2πf) when σ² = B²·ln(ratio)/π.
double markov_variance(const NoiseSettings& s, const MarkovBand& b) {
  return s.bias_instability * s.bias_instability * std::log(b.ratio) / kPi;
}

}  // namespace

NoiseRng::NoiseRng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& w : s) w = splitmix64(x);
}

NoiseRng make_noise_rng(uint64_t seed) { return NoiseRng(seed); }

NoiseModel make_noise_model(const NoiseSettings& s, double rate_hz) {
  require(rate_hz > 0.0 && std::isfinite(rate_hz), "rate must be positive");
  require(s.white_density >= 0.0, "white_density must be >= 0");
  require(s.bias_instability >= 0.0, "bias_instability must be >= 0");
  require(s.rate_random_walk >= 0.0, "rate_random_walk must be >= 0");
  require(s.quantization >= 0.0, "quantization must be >= 0");
  NoiseModel m;
  m.dt_s = 1.0 / rate_hz;
  m.white_sigma = s.white_density / std::sqrt(m.dt_s);
  m.rrw_step_sigma = s.rate_random_walk * std::sqrt(m.dt_s);
  m.quant_lsb = 2.0 * std::sqrt(3.0) * s.quantization;
  m.initial_bias = s.initial_bias;
  if (s.bias_instability > 0.0) {
    require(s.flicker_terms_per_decade >= 1, "flicker_terms_per_decade must be >= 1");
    require(s.flicker_tau_min_s > 0.0 && s.flicker_tau_max_s > s.flicker_tau_min_s,
            "need 0 < flicker_tau_min_s < flicker_tau_max_s");
    const MarkovBand b = markov_band(s);
    require(b.count <= NoiseModel::kMaxMarkovTerms,
            "flicker band needs " + std::to_string(b.count) + " Gauss-Markov terms, at most " +
                std::to_string(NoiseModel::kMaxMarkovTerms));
    const double sigma = std::sqrt(markov_variance(s, b));
    m.markov_terms = b.count;
    double tau = b.tau0;
    for (int i = 0; i < b.count; ++i, tau *= b.ratio) {
      const double phi = std::exp(-m.dt_s / tau);
      m.markov_phi[i] = phi;
      m.markov_sigma[i] = sigma;
      m.markov_drive[i] = sigma * std::sqrt(1.0 - phi * phi);
    }
  }
  return m;
}

NoiseState make_noise_state(const NoiseModel& model, NoiseRng& rng) {
  NoiseState st;
  for (int i = 0; i < model.markov_terms; ++i)
    st.markov[i] = model.markov_sigma[i] * next_normal(rng);
  if (model.quant_lsb > 0.0) st.quant_residual = model.quant_lsb * (next_uniform(rng) - 0.5);
  return st;
}

double model_adev(const NoiseSettings& s, double tau) {
  double avar = 0.0;
  avar += s.white_density * s.white_density / tau;
  avar += s.rate_random_walk * s.rate_random_walk * tau / 3.0;
  avar += 3.0 * s.quantization * s.quantization / (tau * tau);
  if (s.bias_instability > 0.0) {
    // Exact AVAR of each first-order Gauss–Markov term (variance q², correlation time T):
    // σ²(τ) = (2q²T/τ)·[1 − (T/2τ)(3 − 4e^{−τ/T} + e^{−2τ/T})].
    const MarkovBand b = markov_band(s);
    const double q2 = markov_variance(s, b);
    double T = b.tau0;
    for (int i = 0; i < b.count; ++i, T *= b.ratio) {
      const double r = tau / T;
      const double bracket = 1.0 - (3.0 - 4.0 * std::exp(-r) + std::exp(-2.0 * r)) / (2.0 * r);
      avar += 2.0 * q2 / r * bracket;
    }
  }
  return std::sqrt(avar);
}

}  // namespace forearm

#pragma once
// Bias versus temperature from a static record under a temperature sweep (thesis §6.1.4,
// Fig. 6.6): samples are binned by temperature and each axis averaged per bin; a third-order
// polynomial per axis (the model of thesis ref. [31]) is fitted to the bin means, weighted by the
// samples per bin. Streams: only the per-bin sums are held.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace forearm {

struct TemperatureBiasAccumulator {
  double bin_c = 1.0;
  struct Bin {
    int64_t n = 0;
    double temp_sum = 0.0;
    std::array<double, 6> sum{};  // ax ay az gx gy gz
  };
  std::map<int64_t, Bin> bins;
};

inline void temperature_bias_add(TemperatureBiasAccumulator& acc, double temp_c,
                                 const double values[6]) {
  auto& b = acc.bins[static_cast<int64_t>(std::floor(temp_c / acc.bin_c))];
  ++b.n;
  b.temp_sum += temp_c;
  for (int i = 0; i < 6; ++i) b.sum[i] += values[i];
}

struct TemperatureBiasCurve {
  std::vector<double> temp_c;  // mean temperature of each bin
  std::vector<int64_t> n;
  std::array<std::vector<double>, 6> mean;      // per axis, SI units
  std::array<std::array<double, 4>, 6> poly{};  // c0 + c1·T + c2·T² + c3·T³ (T in °C), per axis
  int poly_order = 0;                           // 3, or less when there are fewer bins
  double span_c = 0.0;
};

TemperatureBiasCurve temperature_bias_finish(const TemperatureBiasAccumulator& acc);

}  // namespace forearm

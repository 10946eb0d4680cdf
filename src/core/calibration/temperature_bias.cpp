#include "calibration/temperature_bias.hpp"

#include <Eigen/Dense>

#include <algorithm>

namespace forearm {

TemperatureBiasCurve temperature_bias_finish(const TemperatureBiasAccumulator& acc) {
  TemperatureBiasCurve c;
  for (const auto& [key, b] : acc.bins) {
    c.temp_c.push_back(b.temp_sum / b.n);
    c.n.push_back(b.n);
    for (int i = 0; i < 6; ++i) c.mean[i].push_back(b.sum[i] / b.n);
  }
  const int bins = static_cast<int>(c.temp_c.size());
  if (bins == 0) return c;
  c.span_c = c.temp_c.back() - c.temp_c.front();
  c.poly_order = std::min(3, bins - 1);
  const int k = c.poly_order + 1;
  Eigen::MatrixXd A(bins, k);
  Eigen::VectorXd w(bins);
  for (int r = 0; r < bins; ++r) {
    double p = 1.0;
    for (int j = 0; j < k; ++j, p *= c.temp_c[r]) A(r, j) = p;
    w[r] = std::sqrt(static_cast<double>(c.n[r]));
  }
  const Eigen::MatrixXd Aw = w.asDiagonal() * A;
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd y(bins);
    for (int r = 0; r < bins; ++r) y[r] = w[r] * c.mean[i][r];
    const Eigen::VectorXd x = Aw.colPivHouseholderQr().solve(y);
    for (int j = 0; j < k; ++j) c.poly[i][j] = x[j];
  }
  return c;
}

}  // namespace forearm

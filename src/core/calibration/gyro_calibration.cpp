#include "calibration/gyro_calibration.hpp"
#include "common/statistics.hpp"

#include "orientation/orientation_integration.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace forearm {

namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// ∂T_g/∂β_l: the signed unit matrices of gyro_misalignment()'s layout
//   [1, −yz, zy; xz, 1, −zx; −xy, yx, 1]  for β = (yz, zy, xz, zx, xy, yx).
struct BetaEntry {
  int row, col;
  double sign;
};
constexpr BetaEntry kBeta[6] = {{0, 1, -1}, {0, 2, 1},  {1, 0, 1},
                                {1, 2, -1}, {2, 0, -1}, {2, 1, 1}};

TriadErrorModel model_from(const double* p, const Vec3& bias) {
  TriadErrorModel m;
  m.misalignment = gyro_misalignment({p[0], p[1], p[2], p[3], p[4], p[5]});
  m.scale = Vec3(p[6], p[7], p[8]);
  m.bias = bias;
  return m;
}

// Integrates one transition with parameters p; optionally the 3×9 Jacobian of u_pred.
Vec3 integrate_transition(const GyroTransition& tr, const Mat3& t, const Vec3& k, const Vec3& bias,
                          Eigen::Matrix<double, 3, 9>* jac) {
  Quat q = Quat::Identity();
  // S = Σ_k R_0k J_r(φ_k) ∂φ_k/∂p: the perturbation of each step carried to the start frame.
  Eigen::Matrix<double, 3, 9> s = Eigen::Matrix<double, 3, 9>::Zero();
  const Mat3 tk = t * k.asDiagonal();
  for (size_t i = 0; i < tr.rates_rad_s.size(); ++i) {
    const double dt = tr.dt_s[i];
    const Vec3 u = tr.rates_rad_s[i] - bias;
    const Vec3 w = tk * u;
    q = integrate_exact(q, w, dt);
    if (jac) {
      const Vec3 phi = w * dt;
      Eigen::Matrix<double, 3, 9> dphi;
      const Vec3 v = k.cwiseProduct(u) * dt;  // K u dt
      for (int l = 0; l < 6; ++l) {
        Vec3 col = Vec3::Zero();
        col[kBeta[l].row] = kBeta[l].sign * v[kBeta[l].col];
        dphi.col(l) = col;
      }
      for (int j = 0; j < 3; ++j) dphi.col(6 + j) = t.col(j) * (u[j] * dt);
      // Right Jacobian of the step to second order; it only steers the iterations, the
      // residual itself is exact.
      const Mat3 jr = Mat3::Identity() - 0.5 * skew(phi);
      s += q.toRotationMatrix() * (jr * dphi);
    }
  }
  const Mat3 r = q.toRotationMatrix();
  const Vec3 pred = r.transpose() * tr.up_from;
  if (jac) *jac = skew(pred) * (r.transpose() * s);
  return pred;
}

class TransitionCost : public ceres::SizedCostFunction<3, 9> {
 public:
  TransitionCost(const GyroTransition* tr, const Vec3& bias, double weight)
      : tr_(tr), bias_(bias), weight_(weight) {}
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const double* p = params[0];
    const Mat3 t = gyro_misalignment({p[0], p[1], p[2], p[3], p[4], p[5]});
    const Vec3 k(p[6], p[7], p[8]);
    Eigen::Matrix<double, 3, 9> j;
    const bool want = jacobians && jacobians[0];
    const Vec3 pred = integrate_transition(*tr_, t, k, bias_, want ? &j : nullptr);
    const Vec3 r = (pred - tr_->up_to) * weight_;
    for (int i = 0; i < 3; ++i) residuals[i] = r[i];
    if (want) {
      Eigen::Map<Eigen::Matrix<double, 3, 9, Eigen::RowMajor>> out(jacobians[0]);
      out = j * weight_;
    }
    return true;
  }

 private:
  const GyroTransition* tr_;
  Vec3 bias_;
  double weight_;
};

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

Vec3 gyro_bias_from_static(const std::vector<StaticInterval>& intervals, Vec3* standard_error) {
  Vec3 sum = Vec3::Zero();
  double n = 0;
  for (const auto& iv : intervals) {
    sum += iv.mean_gyro_rad_s * double(iv.samples);
    n += double(iv.samples);
  }
  if (n == 0) throw CalibrationError("gyro bias: no static intervals");
  const Vec3 mean = sum / n;
  if (standard_error) {
    // The scatter of the interval means about the overall mean, per interval, tells both the
    // white noise and any drift of the bias between poses.
    Vec3 ss = Vec3::Zero();
    for (const auto& iv : intervals) {
      const Vec3 d = iv.mean_gyro_rad_s - mean;
      ss += double(iv.samples) * d.cwiseProduct(d);
    }
    const double m = static_cast<double>(intervals.size());
    *standard_error = Vec3::Constant(NAN);
    if (m > 1) *standard_error = (ss / n * (m / (m - 1)) / m).cwiseSqrt();
  }
  return mean;
}

namespace {

struct Window {
  int64_t k0 = 0, k1 = 0;  // the state moves from sample k0 to k1
  bool motion = false;
};

// The rotation between intervals a and b found in the rates (see gyro_transitions()); false
// when no window is surely motion or the two ends found do not enclose a rotation.
bool motion_window(const std::vector<ImuSample>& samples, const StaticInterval& a,
                   const StaticInterval& b, int64_t reach, const GyroCalibrationSettings& s,
                   Window* w) {
  const int h = std::max(1, s.motion_window_samples / 2);
  const int64_t lo = std::max(a.first, a.last - reach);
  const int64_t hi =
      std::min(std::min(b.last, b.first + reach), static_cast<int64_t>(samples.size()) - 1);
  if (hi - lo < 4 * h + 2) return false;
  // Per-axis variance of the pose's readings; the floor keeps noise-free records (zero
  // variance) testable: any rotation at all is then far above it.
  auto rest_var = [](const StaticInterval& iv) {
    return std::max(1e-12, iv.std_gyro_rad_s.squaredNorm() / 3.0);
  };
  const double var_a = rest_var(a), var_b = rest_var(b);
  auto energy = [&](int64_t centre, const Vec3& mean, double var) {
    double e = 0;
    for (int64_t j = centre - h; j <= centre + h; ++j)
      e += (samples[j].gyro_rad_s - mean).squaredNorm();
    return e / (2 * h + 1) / (3.0 * var);
  };
  auto energy_a = [&](int64_t c) { return energy(c, a.mean_gyro_rad_s, var_a); };
  auto energy_b = [&](int64_t c) { return energy(c, b.mean_gyro_rad_s, var_b); };
  int64_t start = -1, end = -1;
  for (int64_t c = lo + h; c <= hi - h; ++c) {
    if (energy_a(c) > s.motion_enter) {
      start = c;
      break;
    }
  }
  for (int64_t c = hi - h; c >= lo + h; --c) {
    if (energy_b(c) > s.motion_enter) {
      end = c;
      break;
    }
  }
  if (start < 0 || end < start) return false;
  while (start - 1 >= lo + h && energy_a(start - 1) > s.motion_leave) --start;
  while (end + 1 <= hi - h && energy_b(end + 1) > s.motion_leave) ++end;
  // The quiet windows are centred on start − 1 and end + 1; the window spans them but for the
  // first sample (the state before the rotation).
  w->k0 = std::max(lo, start - 1 - h);
  w->k1 = std::min(hi, end + 1 + h);
  w->motion = true;
  return true;
}

}  // namespace

std::vector<GyroTransition> gyro_transitions(const std::vector<ImuSample>& samples,
                                             const std::vector<StaticInterval>& intervals,
                                             const TriadErrorModel& accel,
                                             const GyroCalibrationSettings& s, int* skipped) {
  std::vector<GyroTransition> out;
  int skip = 0;
  const int64_t n_samples = static_cast<int64_t>(samples.size());
  // Median period of the record: the reference for gaps.
  std::vector<double> periods;
  for (size_t i = 1; i < samples.size(); i += std::max<size_t>(1, samples.size() / 2000)) {
    periods.push_back((samples[i].device_time_us - samples[i - 1].device_time_us) * 1e-6);
  }
  const double median_period = periods.empty() ? 0.0 : median(periods);
  // Gyro white noise per sample, from the static intervals (median: robust to a restless pose).
  std::vector<double> gyro_var;
  for (const auto& iv : intervals) gyro_var.push_back(iv.std_gyro_rad_s.squaredNorm() / 3.0);
  const double gyro_sample_var = gyro_var.empty() ? 0.0 : median(gyro_var);
  auto samples_for = [&](double seconds) {
    return median_period > 0 ? static_cast<int64_t>(std::lround(seconds / median_period))
                             : int64_t{0};
  };

  // 1. The integration window of each rotation.
  const size_t m = intervals.size() > 0 ? intervals.size() - 1 : 0;
  std::vector<Window> windows(m);
  for (size_t i = 0; i < m; ++i) {
    const StaticInterval& a = intervals[i];
    const StaticInterval& b = intervals[i + 1];
    Window& w = windows[i];
    if (!(s.trim_to_motion &&
          motion_window(samples, a, b, samples_for(s.motion_search_s), s, &w))) {
      const int64_t margin = samples_for(s.margin_s);
      w.k0 = std::max(a.first, a.last - margin);
      w.k1 = std::min(b.last, b.first + margin);
      w.motion = false;
    }
  }

  // 2. Each pose's gravity direction from its samples outside those windows (all of them if
  // that would leave fewer than half).
  std::vector<Vec3> up(intervals.size());
  std::vector<int64_t> used(intervals.size());
  for (size_t i = 0; i < intervals.size(); ++i) {
    const StaticInterval& iv = intervals[i];
    int64_t r0 = iv.first, r1 = iv.last;
    if (i > 0 && windows[i - 1].motion) r0 = std::max(r0, windows[i - 1].k1);
    if (i < m && windows[i].motion) r1 = std::min(r1, windows[i].k0);
    Vec3 mean = iv.mean_accel_m_s2;
    used[i] = std::max<int64_t>(1, iv.samples);
    if ((r0 != iv.first || r1 != iv.last) && r1 < n_samples && 2 * (r1 - r0 + 1) >= iv.samples) {
      Vec3 sum = Vec3::Zero();
      for (int64_t k = r0; k <= r1; ++k) sum += samples[k].accel_m_s2 - iv.mean_accel_m_s2;
      mean = iv.mean_accel_m_s2 + sum / double(r1 - r0 + 1);
      used[i] = r1 - r0 + 1;
    }
    up[i] = correct(accel, mean).normalized();
  }
  // Per-axis variance of a pose's mean gravity direction.
  auto direction_var = [&](size_t i) {
    const StaticInterval& iv = intervals[i];
    const double g2 = std::max(1e-12, iv.mean_accel_m_s2.squaredNorm());
    return iv.std_accel_m_s2.squaredNorm() / 3.0 / double(used[i]) / g2;
  };

  // 3. The transitions.
  for (size_t i = 0; i < m; ++i) {
    GyroTransition tr;
    tr.from = static_cast<int>(i);
    tr.to = static_cast<int>(i + 1);
    tr.up_from = up[i];
    tr.up_to = up[i + 1];
    tr.rotation_rad = angle_between(tr.up_from, tr.up_to);
    const int64_t k0 = windows[i].k0, k1 = windows[i].k1;
    tr.first_sample = k0;
    tr.last_sample = k1;
    tr.motion_found = windows[i].motion;
    bool gap = k0 >= k1 || k1 >= n_samples;
    // Samples k0+1 … k1 move the state from sample k0 (still in pose a) to k1 (already in b).
    for (int64_t k = k0 + 1; !gap && k <= k1; ++k) {
      const double dt = (samples[k].device_time_us - samples[k - 1].device_time_us) * 1e-6;
      if (!(dt > 0) || (median_period > 0 && dt > s.gap_factor * median_period) ||
          !samples[k].gyro_rad_s.allFinite())
        gap = true;
      tr.rates_rad_s.push_back(samples[k].gyro_rad_s);
      tr.dt_s.push_back(dt);
    }
    if (gap) {
      ++skip;
      continue;
    }
    double duration = 0;
    for (double dt : tr.dt_s) duration += dt;
    // Angle random walk: per-axis angle variance σ_ω² dt T after T seconds.
    const double arw_var = gyro_sample_var * (median_period > 0 ? median_period : 0.0) * duration;
    tr.sigma_rad = std::sqrt(std::max(1e-18, direction_var(i) + direction_var(i + 1) + arw_var));
    out.push_back(std::move(tr));
  }
  if (skipped) *skipped = skip;
  return out;
}

Vec3 predict_up(const GyroTransition& tr, const TriadErrorModel& m) {
  return integrate_transition(tr, m.misalignment, m.scale, m.bias, nullptr);
}

std::vector<double> gyro_angle_errors(const std::vector<GyroTransition>& trs,
                                      const TriadErrorModel& m) {
  std::vector<double> e;
  e.reserve(trs.size());
  for (const auto& tr : trs) e.push_back(angle_between(predict_up(tr, m), tr.up_to));
  return e;
}

GyroCalibration calibrate_gyro(const std::vector<GyroTransition>& trs, const Vec3& bias,
                               const GyroCalibrationSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const int m = static_cast<int>(trs.size());
  if (m < 3) {
    throw CalibrationError(
        "gyro calibration: " + std::to_string(m) +
        " usable rotations between static poses, at least 3 needed (about different axes)");
  }
  if (!bias.allFinite()) throw CalibrationError("gyro calibration: the bias is not finite");
  double p[9] = {0, 0, 0, 0, 0, 0, 1, 1, 1};

  // Conditioning at the start point: rotations about one axis only leave the others' scale and
  // misalignment unseen.
  {
    Eigen::MatrixXd j(3 * m, 9);
    const Mat3 t = Mat3::Identity();
    for (int i = 0; i < m; ++i) {
      Eigen::Matrix<double, 3, 9> ji;
      integrate_transition(trs[i], t, Vec3::Ones(), bias, &ji);
      j.block<3, 9>(3 * i, 0) = ji;
    }
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
    const double cond = sv[0] > 0 ? sv[8] / sv[0] : 0.0;
    if (!(cond >= s.min_conditioning)) {
      std::ostringstream o;
      o.precision(2);
      o << "gyro calibration: the " << m
        << " rotations between poses do not separate the 9 scale and "
        << "misalignment parameters (conditioning " << cond << " < " << s.min_conditioning
        << "): turn the sensor about all three of its axes between poses";
      throw CalibrationError(o.str());
    }
  }

  ceres::Problem problem;
  // Weights 1/σ_i, normalised so that their mean square is 1 (the cost then stays a mean squared
  // direction error), and 1/√(3M) for the number of residuals.
  double mean_inv_var = 0;
  for (const auto& tr : trs) mean_inv_var += 1.0 / (tr.sigma_rad * tr.sigma_rad) / m;
  const double norm = 1.0 / std::sqrt(mean_inv_var * 3.0 * m);
  for (const auto& tr : trs) {
    problem.AddResidualBlock(new TransitionCost(&tr, bias, norm / tr.sigma_rad), nullptr, p);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = s.max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw CalibrationError("gyro calibration: the solver failed: " + summary.message);

  GyroCalibration c;
  c.model = model_from(p, bias);
  for (int i = 0; i < 6; ++i) c.misalignment_rad[i] = p[i];
  c.transitions = m;
  c.cost = 2.0 * summary.final_cost;
  c.iterations = static_cast<int>(summary.iterations.size());
  c.converged = summary.termination_type == ceres::CONVERGENCE;
  c.angle_errors_rad = gyro_angle_errors(trs, c.model);
  double ss = 0;
  for (double e : c.angle_errors_rad) ss += e * e;
  c.residual_rms_rad = std::sqrt(ss / m);

  // Jacobian at the solution: conditioning and the a-posteriori covariance (residual variance
  // per degree of freedom; each transition gives two independent components, the third is
  // along the unit vector and only second order).
  Eigen::MatrixXd j(3 * m, 9);
  for (int i = 0; i < m; ++i) {
    Eigen::Matrix<double, 3, 9> ji;
    integrate_transition(trs[i], c.model.misalignment, c.model.scale, bias, &ji);
    j.block<3, 9>(3 * i, 0) = ji / trs[i].sigma_rad;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  c.conditioning = sv[0] > 0 ? sv[8] / sv[0] : 0.0;
  const int dof = 2 * m - 9;
  if (dof > 0 && sv[8] > 0) {
    double r2 = 0;
    for (const auto& tr : trs)
      r2 += (predict_up(tr, c.model) - tr.up_to).squaredNorm() / (tr.sigma_rad * tr.sigma_rad);
    const double var = r2 / dof;
    const Eigen::MatrixXd v = svd.matrixV();
    const Eigen::MatrixXd cov =
        v * sv.cwiseInverse().cwiseAbs2().asDiagonal() * v.transpose() * var;
    for (int i = 0; i < 6; ++i) c.misalignment_sigma_rad[i] = std::sqrt(cov(i, i));
    for (int i = 0; i < 3; ++i) c.scale_sigma[i] = std::sqrt(cov(6 + i, 6 + i));
  }
  c.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

}  // namespace forearm

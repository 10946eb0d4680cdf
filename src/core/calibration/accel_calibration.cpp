#include "calibration/accel_calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <chrono>
#include <cmath>
#include <sstream>

namespace forearm {

namespace {

// e_i of eq. 5.1/5.2 for one pose mean, times 1/√N so that Ceres' ½Σr² is ½J.
struct MagnitudeResidual {
  Vec3 a;
  double g, weight;
  bool squared;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const T v0 = p[3] * (T(a[0]) - p[6]);
    const T v1 = p[4] * (T(a[1]) - p[7]);
    const T v2 = p[5] * (T(a[2]) - p[8]);
    // T_a of eq. 3.4 applied to K_a (a_m − b_a).
    const T x = v0 - p[0] * v1 + p[1] * v2;
    const T y = v1 - p[2] * v2;
    const T n2 = x * x + y * y + v2 * v2;
    r[0] = squared ? (n2 - T(g * g)) * T(weight) : (ceres::sqrt(n2) - T(g)) * T(weight);
    return true;
  }
};

// The 26 directions of a cube's faces, edges and corners, named by their signed axes.
struct Reference {
  Vec3 up;
  std::string name;
};
const std::vector<Reference>& reference_directions() {
  static const std::vector<Reference> dirs = [] {
    std::vector<Reference> d;
    const char* axis = "xyz";
    // Faces first, then edges, then corners: ties in the suggestions go to the simpler pose.
    for (int nonzero = 1; nonzero <= 3; ++nonzero) {
      for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
          for (int z = -1; z <= 1; ++z) {
            const int c[3] = {x, y, z};
            if (std::abs(x) + std::abs(y) + std::abs(z) != nonzero) continue;
            std::string name;
            for (int i = 0; i < 3; ++i) {
              if (c[i] != 0) name += std::string(c[i] > 0 ? "+" : "-") + axis[i];
            }
            d.push_back({Vec3(x, y, z).normalized(), name});
          }
    }
    return d;
  }();
  return dirs;
}

// One row of the Jacobian of e/g at the ideal sensor for a pose with gravity along u, columns
// (α_yz, α_zy, α_zx, k, b/g): all dimensionless, so singular values compare across columns.
Eigen::Matrix<double, 1, 9> jacobian_row(const Vec3& u) {
  Eigen::Matrix<double, 1, 9> r;
  r << -u.x() * u.y(), u.x() * u.z(), -u.y() * u.z(), u.x() * u.x(), u.y() * u.y(), u.z() * u.z(),
      -u.x(), -u.y(), -u.z();
  return r;
}

double conditioning_of(const std::vector<Vec3>& ups) {
  if (ups.size() < 9) return 0.0;
  Eigen::MatrixXd j(ups.size(), 9);
  for (size_t i = 0; i < ups.size(); ++i) j.row(i) = jacobian_row(ups[i]);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
  return sv[0] > 0 ? sv[8] / sv[0] : 0.0;
}

// D-optimal score log det(JᵀJ + εI): defined for any pose count, so greedy suggestions work
// from the first pose on.
double design_score(const Eigen::Matrix<double, 9, 9>& info) {
  const Eigen::Matrix<double, 9, 9> m = info + 1e-6 * Eigen::Matrix<double, 9, 9>::Identity();
  return Eigen::LDLT<Eigen::Matrix<double, 9, 9>>(m).vectorD().array().log().sum();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

TriadErrorModel accel_model_from_parameters(const double p[9]) {
  TriadErrorModel m;
  m.misalignment = accel_misalignment(p[0], p[1], p[2]);
  m.scale = Vec3(p[3], p[4], p[5]);
  m.bias = Vec3(p[6], p[7], p[8]);
  return m;
}

PoseSetCheck check_accel_poses(const std::vector<Vec3>& means, const AccelCalibrationSettings& s,
                               int suggestions) {
  PoseSetCheck c;
  c.poses = static_cast<int>(means.size());
  std::vector<Vec3> ups;
  for (const Vec3& a : means) {
    if (a.allFinite() && a.norm() > 0) ups.push_back(a.normalized());
  }
  c.conditioning = conditioning_of(ups);
  const auto& refs = reference_directions();
  int covered = 0;
  for (const auto& r : refs) {
    for (const Vec3& u : ups) {
      if (u.dot(r.up) > std::cos(deg_to_rad(45.0))) {
        ++covered;
        break;
      }
    }
  }
  c.coverage = double(covered) / refs.size();
  Eigen::Matrix<double, 9, 9> info = Eigen::Matrix<double, 9, 9>::Zero();
  for (const Vec3& u : ups) info += jacobian_row(u).transpose() * jacobian_row(u);
  std::vector<bool> used(refs.size(), false);
  for (int k = 0; k < suggestions; ++k) {
    double best = -INFINITY;
    int best_i = -1;
    for (size_t i = 0; i < refs.size(); ++i) {
      if (used[i]) continue;
      const auto row = jacobian_row(refs[i].up);
      const double score = design_score(info + row.transpose() * row);
      if (score > best + 1e-9) {
        best = score;
        best_i = static_cast<int>(i);
      }
    }
    if (best_i < 0) break;
    used[best_i] = true;
    info += jacobian_row(refs[best_i].up).transpose() * jacobian_row(refs[best_i].up);
    c.suggested_up.push_back(refs[best_i].up);
    c.suggested_names.push_back(refs[best_i].name);
  }
  const std::string add =
      "add poses pointing " + join(c.suggested_names) + " (the sensor axis that points up)";
  std::ostringstream o;
  if (c.poses < 9) {
    o << "too few poses: " << c.poses << " static pose" << (c.poses == 1 ? "" : "s")
      << ", the 9 accelerometer parameters need at least 9 in different orientations (the thesis "
         "used 50): "
      << add;
  } else if (!(c.conditioning >= s.min_conditioning)) {
    o.precision(2);
    o << "poses too similar: " << c.poses
      << " poses but their gravity directions do not separate the 9 "
      << "parameters (conditioning " << c.conditioning << " < " << s.min_conditioning << ", "
      << std::lround(100 * c.coverage) << "% of directions covered): " << add;
  }
  c.message = o.str();
  c.ok = c.message.empty();
  return c;
}

AccelCalibration calibrate_accel(const std::vector<Vec3>& means,
                                 const AccelCalibrationSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(s.g > 0) || !std::isfinite(s.g))
    throw CalibrationError("accelerometer calibration: g must be positive");
  for (size_t i = 0; i < means.size(); ++i) {
    if (!means[i].allFinite()) {
      throw CalibrationError("accelerometer calibration: pose " + std::to_string(i + 1) +
                             " has a non-finite mean");
    }
  }
  const PoseSetCheck check = check_accel_poses(means, s);
  if (!check.ok) throw CalibrationError(check.message);

  const int n = static_cast<int>(means.size());
  double p[9] = {0, 0, 0, 1, 1, 1, 0, 0, 0};
  ceres::Problem problem;
  const double weight = 1.0 / std::sqrt(double(n));
  for (const Vec3& a : means) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MagnitudeResidual, 1, 9>(
                                 new MagnitudeResidual{a, s.g, weight, s.squared_residual}),
                             nullptr, p);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = s.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  AccelCalibration c;
  c.model = accel_model_from_parameters(p);
  c.misalignment_rad = Vec3(p[0], p[1], p[2]);
  c.poses = n;
  c.g = s.g;
  c.conditioning = check.conditioning;
  c.iterations = static_cast<int>(summary.iterations.size());
  c.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!summary.IsSolutionUsable()) {
    throw CalibrationError("accelerometer calibration: the solver failed: " + summary.message);
  }
  double sum2 = 0;
  for (const Vec3& a : means) {
    const double e = correct(c.model, a).norm() - s.g;
    c.residuals_m_s2.push_back(e);
    sum2 += e * e;
  }
  c.cost = 2.0 * summary.final_cost;
  c.residual_rms_m_s2 = std::sqrt(sum2 / n);
  c.residual_var_per_dof = n > 9 ? sum2 / (n - 9) : NAN;

  if (n > 9) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // never fail: a rank-deficient set was refused above
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, 9, 9, Eigen::RowMajor> cs;
      cov.GetCovarianceBlock(p, p, cs.data());
      // Ceres assumes unit-variance residuals; ours are e_i/√N with variance σ²/N, σ² estimated
      // per degree of freedom from the residuals in the form that was solved (J = Σe²/N).
      const double var_e = c.cost * n / (n - 9);
      c.covariance = cs * (var_e / n);
      for (int i = 0; i < 3; ++i) {
        c.misalignment_sigma_rad[i] = std::sqrt(c.covariance(i, i));
        c.scale_sigma[i] = std::sqrt(c.covariance(3 + i, 3 + i));
        c.bias_sigma_m_s2[i] = std::sqrt(c.covariance(6 + i, 6 + i));
      }
    }
  }
  c.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

double accel_magnitude_mae(const TriadErrorModel& model, const std::vector<Vec3>& means, double g) {
  if (means.empty()) return NAN;
  double sum = 0;
  for (const Vec3& a : means) sum += std::fabs(correct(model, a).norm() - g);
  return sum / means.size();
}

}  // namespace forearm

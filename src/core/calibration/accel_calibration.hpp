#pragma once
// Accelerometer calibration from static poses (thesis §5.1, eq. 5.1–5.3; Tedaldi et al. 2014).
//
// At rest the corrected reading a0 = T_a K_a (a_m − b_a) has the magnitude of gravity in every
// orientation. Over N ≥ 9 pose means a_i the nine parameters (α_yz, α_zy, α_zx, k_x, k_y, k_z,
// b_x, b_y, b_z) minimise J = 1/N Σ e_i², e_i = ‖a0_i‖ − g, solved with Ceres (Levenberg–
// Marquardt from the ideal sensor). The residual is the magnitude error rather than eq. 5.2's
// ‖a0‖² − g² (optional): the same minimiser to first order, but in m/s², so the cost reads as a
// squared error and the residuals compare with eq. 6.1's MAE. Dividing by N (eq. 5.1) makes
// costs of different pose counts comparable (used to pick the detector threshold).
//
// Before solving, the pose set is checked: the nine parameters are only separable when the
// gravity directions spread over the sphere. The Jacobian at the ideal sensor (one row per pose)
// is column-scaled and its smallest/largest singular value ratio is the conditioning; below the
// limit the solve refuses with the directions whose poses would help most.
//
// Uncertainty: Ceres' covariance of the parameters scaled by the residual variance per degree of
// freedom (a posteriori), i.e. the 1σ the pose scatter supports.

#include "common/quaternion.hpp"
#include "calibration/sensor_error_model.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace forearm {

// A calibration that cannot be made from the data given; the message says why and what to do.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AccelCalibrationSettings {
  double g = kStandardGravity;     // local gravity, m/s²; a wrong g ends up in the scale factors
  bool squared_residual = false;   // e_i = ‖a0‖² − g² (eq. 5.2) instead of ‖a0‖ − g
  double min_conditioning = 0.02;  // smallest/largest singular value ratio of the scaled Jacobian
  int max_iterations = 100;
};

struct AccelCalibration {
  TriadErrorModel model;                 // T_a (upper triangular), K_a, b_a (m/s²)
  Vec3 misalignment_rad = Vec3::Zero();  // α_yz, α_zy, α_zx
  // 1σ, a posteriori; NaN when there is no redundancy (N = 9).
  Vec3 misalignment_sigma_rad = Vec3::Constant(NAN);
  Vec3 scale_sigma = Vec3::Constant(NAN);
  Vec3 bias_sigma_m_s2 = Vec3::Constant(NAN);
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Constant(NAN);
  int poses = 0;
  double g = kStandardGravity;
  double cost = 0.0;               // J of eq. 5.1 in the residual's unit squared
  double residual_rms_m_s2 = 0.0;  // RMS of ‖a0_i‖ − g
  double residual_var_per_dof =
      0.0;  // Σ e_i² / (N − 9), (m/s²)²; the threshold search compares these
  std::vector<double> residuals_m_s2;  // ‖a0_i‖ − g per pose
  double conditioning = 0.0;
  int iterations = 0;
  bool converged = false;
  double solve_time_s = 0.0;
};

// The conditioning of a pose set and what would improve it.
struct PoseSetCheck {
  int poses = 0;
  double conditioning = 0.0;       // smallest / largest singular value of the scaled Jacobian
  double coverage = 0.0;           // share of 26 reference directions within 45° of a pose
  std::vector<Vec3> suggested_up;  // unit directions in S that should point up next, best first
  std::vector<std::string> suggested_names;  // the same as "+x", "-y+z", …
  bool ok = false;
  std::string message;  // empty when ok
};

// a0 for the parameter vector order of this file (α_yz, α_zy, α_zx, k, b).
TriadErrorModel accel_model_from_parameters(const double p[9]);

// Conditioning, coverage and suggestions (up to `suggestions` directions, greedily, each the
// one that raises the conditioning most) for pose means in m/s².
PoseSetCheck check_accel_poses(const std::vector<Vec3>& pose_means_m_s2,
                               const AccelCalibrationSettings& settings, int suggestions = 3);

// Solves for T_a, K_a, b_a. Throws CalibrationError when N < 9 or the set is degenerate
// ("… poses too similar: add poses pointing +z, -x …"), or on non-finite input.
AccelCalibration calibrate_accel(const std::vector<Vec3>& pose_means_m_s2,
                                 const AccelCalibrationSettings& settings);

// Mean absolute error of ‖correct(model, a_i)‖ − g over pose means (eq. 6.1), m/s².
double accel_magnitude_mae(const TriadErrorModel& model, const std::vector<Vec3>& pose_means_m_s2,
                           double g);

}  // namespace forearm

#include "calibration/sensor_error_model.hpp"

namespace forearm {

Mat3 accel_misalignment(double alpha_yz, double alpha_zy, double alpha_zx) {
  Mat3 t;
  t << 1.0, -alpha_yz, alpha_zy, 0.0, 1.0, -alpha_zx, 0.0, 0.0, 1.0;
  return t;
}

Mat3 gyro_misalignment(const std::array<double, 6>& b) {
  const double yz = b[0], zy = b[1], xz = b[2], zx = b[3], xy = b[4], yx = b[5];
  Mat3 t;
  t << 1.0, -yz, zy, xz, 1.0, -zx, -xy, yx, 1.0;
  return t;
}

Vec3 distort(const TriadErrorModel& m, const Vec3& true_value) {
  // Solving T K x = a0 keeps the model exact for any T, not only for small angles.
  const Mat3 tk = m.misalignment * m.scale.asDiagonal();
  return tk.partialPivLu().solve(true_value) + m.bias;
}

}  // namespace forearm

#include "calibration/imu_calibration.hpp"

#include "calibration/temperature_bias.hpp"

#include <cmath>
#include <sstream>

namespace forearm {

TemperatureBiasModel temperature_model_from_sweep(const std::vector<ImuSample>& samples,
                                                  double reference_c, double bin_c) {
  if (!std::isfinite(reference_c)) {
    throw CalibrationError(
        "temperature model: no reference temperature (the calibration record has no temperature)");
  }
  TemperatureBiasAccumulator acc;
  acc.bin_c = bin_c;
  for (const ImuSample& s : samples) {
    if (!std::isfinite(s.temperature_c)) continue;
    const double v[6] = {s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z(),
                         s.gyro_rad_s.x(), s.gyro_rad_s.y(), s.gyro_rad_s.z()};
    temperature_bias_add(acc, s.temperature_c, v);
  }
  if (acc.bins.size() < 2) {
    std::ostringstream why;
    why.precision(3);
    why << "temperature model: the sweep has " << acc.bins.size() << " temperature bin(s) of "
        << bin_c << " °C; a bias–temperature fit needs a sweep";
    throw CalibrationError(why.str());
  }
  const TemperatureBiasCurve curve = temperature_bias_finish(acc);
  TemperatureBiasModel m;
  m.present = true;
  m.reference_c = reference_c;
  m.order = curve.poly_order;
  m.span_c = curve.span_c;
  // p(T) = Σ a_j T^j rewritten about T_ref: p(T) − p(T_ref) = Σ_{i≥1} d_i (T − T_ref)^i with
  // d_1 = p'(T_ref), d_2 = p''(T_ref)/2, d_3 = a_3. The constant (gravity's projection for the
  // accelerometer, the turn-on bias for the gyro) drops out: the calibration's b holds it.
  const double r = reference_c;
  for (int axis = 0; axis < 6; ++axis) {
    const auto& a = curve.poly[axis];
    const double d1 = a[1] + 2 * a[2] * r + 3 * a[3] * r * r;
    const double d2 = a[2] + 3 * a[3] * r;
    const double d3 = a[3];
    auto& c = axis < 3 ? m.accel_m_s2 : m.gyro_rad_s;
    const int i = axis % 3;
    c[0][i] = d1;
    c[1][i] = d2;
    c[2][i] = d3;
  }
  return m;
}

ImuSample apply_calibration(const ImuCalibration& c, const ImuSample& raw) {
  ImuSample out = raw;
  TriadErrorModel accel = c.accel, gyro = c.gyro;
  if (c.temperature.present && std::isfinite(raw.temperature_c)) {
    const double dT = raw.temperature_c - c.temperature.reference_c;
    accel.bias += temperature_offset(c.temperature.accel_m_s2, dT);
    gyro.bias += temperature_offset(c.temperature.gyro_rad_s, dT);
  }
  out.accel_m_s2 = correct(accel, raw.accel_m_s2);
  out.gyro_rad_s = correct(gyro, raw.gyro_rad_s);
  return out;
}

ImuSample apply_calibration_except_gyro_temperature(const ImuCalibration& c, const ImuSample& raw) {
  ImuSample out = raw;
  TriadErrorModel accel = c.accel;
  if (c.temperature.present && std::isfinite(raw.temperature_c)) {
    accel.bias +=
        temperature_offset(c.temperature.accel_m_s2, raw.temperature_c - c.temperature.reference_c);
  }
  out.accel_m_s2 = correct(accel, raw.accel_m_s2);
  out.gyro_rad_s = correct(c.gyro, raw.gyro_rad_s);
  return out;
}

Vec3 gyro_temperature_bias(const ImuCalibration& c, double temperature_c) {
  if (!c.temperature.present || !std::isfinite(temperature_c)) return Vec3::Zero();
  const Vec3 offset =
      temperature_offset(c.temperature.gyro_rad_s, temperature_c - c.temperature.reference_c);
  return c.gyro.misalignment * c.gyro.scale.asDiagonal() * offset;
}

}  // namespace forearm

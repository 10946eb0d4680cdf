#include "acquisition/simulated_imu.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {

SimulatedImu::SimulatedImu(SimulatedImuSettings settings)
    : settings_(std::move(settings)), rng_(settings_.seed) {
  if (!(settings_.rate_hz > 0.0)) {
    throw std::invalid_argument("simulated IMU: rate must be positive, got " +
                                std::to_string(settings_.rate_hz));
  }
  settings_.q_sb.normalize();
}

int64_t SimulatedImu::device_time_us(int64_t k) const {
  return static_cast<int64_t>(std::llround(double(k) * 1e6 / settings_.rate_hz));
}

ImuSample SimulatedImu::sample(int64_t k, ImuTruth* truth) {
  ImuSample s;
  s.device_time_us = device_time_us(k);
  s.counter = k;
  const double t = double(s.device_time_us) * 1e-6;
  const double dt = 1.0 / settings_.rate_hz;
  const ForearmState pose = forearm_motion_at(settings_.motion, t);
  const Quat q_ns = pose.q_nb * settings_.q_sb.conjugate();
  const Quat q_ns_before = forearm_motion_at(settings_.motion, t - dt).q_nb * settings_.q_sb.conjugate();
  const Vec3 omega_s = settings_.q_sb * pose.omega_b_rad_s;
  const Eigen::AngleAxisd step(canonical(q_ns_before.conjugate() * q_ns));
  const Vec3 mean_rate_s = step.axis() * (step.angle() / dt);
  const Vec3 f_s = q_ns.conjugate() * Vec3(0, 0, settings_.g);

  // White noise of density N has standard deviation N·√rate per sample.
  const double sqrt_rate = std::sqrt(settings_.rate_hz);
  const double sg = settings_.gyro_noise_density * sqrt_rate;
  const double sa = settings_.accel_noise_density * sqrt_rate;
  s.gyro_rad_s = mean_rate_s;
  s.accel_m_s2 = f_s;
  if (sg > 0) s.gyro_rad_s += sg * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
  if (sa > 0) s.accel_m_s2 += sa * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
  if (truth) {
    truth->q_ns = q_ns;
    truth->q_sb = settings_.q_sb;
    truth->omega_s_rad_s = omega_s;
    truth->specific_force_s_m_s2 = f_s;
  }
  return s;
}

}  // namespace forearm

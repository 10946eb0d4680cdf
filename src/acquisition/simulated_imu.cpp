#include "acquisition/simulated_imu.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace forearm {

double chamber_temperature_c(double t_s) {
  // One cycle in minutes: 20 → 50 (30), hold (60), 50 → −20 (70), hold (60), −20 → 20 (40).
  const double cycle_min = 260.0;
  double m = t_s / 60.0;
  if (m >= 3 * cycle_min) return 20.0;
  m = std::fmod(m, cycle_min);
  if (m < 30) return 20.0 + m;
  if (m < 90) return 50.0;
  if (m < 160) return 50.0 - (m - 90);
  if (m < 220) return -20.0;
  return -20.0 + (m - 220);
}

namespace {

NoiseSettings white(double density) {
  NoiseSettings n;
  n.white_density = density;
  return n;
}

double sign_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::bernoulli_distribution s(0.5);
  return (s(rng) ? 1.0 : -1.0) * u(rng);
}

}  // namespace

ImuErrorSettings imu_preset(const std::string& name, uint64_t seed) {
  ImuErrorSettings e;
  if (name == "ideal") return e;
  if (name != "bmx055" && name != "thesis") {
    throw std::invalid_argument("unknown IMU preset '" + name +
                                "': expected ideal, bmx055 or thesis");
  }
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<double> scale(0.97, 1.03);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double d = deg_to_rad(1.0);
  auto angle = [&] { return sign_uniform(rng, 0.5 * d, 2.0 * d); };
  e.accel.misalignment = accel_misalignment(angle(), angle(), angle());
  e.gyro.misalignment = gyro_misalignment({angle(), angle(), angle(), angle(), angle(), angle()});
  for (int i = 0; i < 3; ++i) {
    e.accel.scale[i] = scale(rng);
    e.gyro.scale[i] = scale(rng);
    e.accel.bias[i] = 0.03 * kStandardGravity * normal(rng);
    e.gyro.bias[i] = sign_uniform(rng, 0.1 * d, 0.5 * d);
  }
  // Bias–temperature characteristic, datasheet-sized (BMX055 TCO: gyro ±0.015 °/s/K, accel
  // ±1 mg/K), with curvature so that a cubic is needed to follow it.
  auto& t = e.temperature;
  t.quantum_c = 0.5;
  for (int i = 0; i < 3; ++i) {
    t.gyro_bias_poly[0][i] = sign_uniform(rng, 0.003 * d, 0.015 * d);
    t.gyro_bias_poly[1][i] = sign_uniform(rng, 2e-5 * d, 2e-4 * d);
    t.gyro_bias_poly[2][i] = sign_uniform(rng, 5e-7 * d, 4e-6 * d);
    t.accel_bias_poly[0][i] = sign_uniform(rng, 2e-4, 1e-3) * kStandardGravity;
    t.accel_bias_poly[1][i] = sign_uniform(rng, 1e-6, 1e-5) * kStandardGravity;
    t.accel_bias_poly[2][i] = sign_uniform(rng, 2e-8, 2e-7) * kStandardGravity;
  }
  if (name == "bmx055") {
    for (int i = 0; i < 3; ++i) {
      e.gyro_noise[i] = white(0.014 * d);  // 0.014 °/s/√Hz
      e.gyro_noise[i].bias_instability = 0.002 * d;
      e.accel_noise[i] = white(150e-6 * kStandardGravity);  // 150 µg/√Hz
      e.accel_noise[i].bias_instability = 20e-6 * kStandardGravity;
    }
  } else {
    const double arw_deg[3] = {0.005, 0.007, 0.0037};  // °/√s (Table 6.1)
    const double vrw[3] = {8.5e-5, 1.3e-4, 4.9e-4};    // m/s/√s (Table 6.3)
    for (int i = 0; i < 3; ++i) {
      e.gyro_noise[i] = white(arw_deg[i] * d);
      e.gyro_noise[i].bias_instability = 0.001 * d / 0.664;  // ADEV floor ~0.001 °/s
      e.accel_noise[i] = white(vrw[i]);
      e.accel_noise[i].bias_instability = 4e-5;
    }
  }
  return e;
}

void apply_imu_preset(SimulatedImuSettings& s, const std::string& name) {
  s.errors = imu_preset(name, s.seed);
  s.saturate = name != "ideal";
  // The BMX055 at its power-on ranges: ±2 g over 12 bits (0.98 mg, below the 1.5 mg noise of a
  // 100 Hz sample), ±500 °/s over 16 bits. The thesis' noise figures were read off the real
  // output, quantisation included, so that preset adds none of its own.
  s.quantize = name == "bmx055";
  if (name == "bmx055") {
    s.accel_range = {2.0 * kStandardGravity, 12};
    s.gyro_range = {deg_to_rad(500.0), 16};
  }
}

SimulatedImu::SimulatedImu(SimulatedImuSettings settings)
    : settings_(std::move(settings)), rng_(make_noise_rng(settings_.seed)) {
  if (!(settings_.rate_hz > 0.0)) {
    throw std::invalid_argument("simulated IMU: rate must be positive, got " +
                                std::to_string(settings_.rate_hz));
  }
  settings_.q_sb.normalize();
  for (int i = 0; i < 3; ++i) {
    gyro_model_[i] = make_noise_model(settings_.errors.gyro_noise[i], settings_.rate_hz);
    accel_model_[i] = make_noise_model(settings_.errors.accel_noise[i], settings_.rate_hz);
    gyro_state_[i] = make_noise_state(gyro_model_[i], rng_);
    accel_state_[i] = make_noise_state(accel_model_[i], rng_);
  }
  const TremorSettings& tr = settings_.tremor;
  if (tr.components > 0 && (tr.rate_amplitude_rad_s > 0 || tr.accel_amplitude_m_s2 > 0)) {
    std::mt19937_64 rng(settings_.seed + 101);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int c = 0; c < tr.components; ++c) {
      TremorComponent t;
      t.axis = Vec3(n(rng), n(rng), n(rng)).normalized();
      t.omega = 2 * kPi * (tr.f_min_hz + (tr.f_max_hz - tr.f_min_hz) * u(rng));
      t.phase = 2 * kPi * u(rng);
      t.angle_amplitude = tr.rate_amplitude_rad_s / tr.components / t.omega;  // peak rate a·ω
      t.accel_direction = Vec3(n(rng), n(rng), n(rng)).normalized();
      t.accel_amplitude = tr.accel_amplitude_m_s2 / tr.components;
      tremor_.push_back(t);
    }
  }
  const auto& temp = settings_.errors.temperature;
  chip_temperature_c_ = temp.profile == TemperatureSettings::Profile::kChamber
                            ? chamber_temperature_c(0.0)
                            : temp.constant_c;
}

int64_t SimulatedImu::device_time_us(int64_t k) const {
  return static_cast<int64_t>(std::llround(double(k) * 1e6 / settings_.rate_hz));
}

SimulatedImu::Pose SimulatedImu::pose_at(double t) const {
  const ForearmState f = forearm_motion_at(settings_.motion, t);
  Pose p{f.q_nb, f.elbow_accel_n_m_s2};
  const Vec3& lever = settings_.lever_arm_b_m;
  if (lever.squaredNorm() > 0.0) {
    // In B, then turned into N: α × r + ω × (ω × r).
    const Vec3& w = f.omega_b_rad_s;
    p.accel_n += f.q_nb * (f.alpha_b_rad_s2.cross(lever) + w.cross(w.cross(lever)));
  }
  if (!tremor_.empty()) {
    Vec3 rotation = Vec3::Zero();
    for (const TremorComponent& c : tremor_) {
      const double s = std::sin(c.omega * t + c.phase);
      rotation += c.angle_amplitude * s * c.axis;
      p.accel_n += c.accel_amplitude * s * c.accel_direction;
    }
    const double angle = rotation.norm();
    if (angle > 0) p.q_nb = p.q_nb * axis_angle(rotation, angle);
  }
  return p;
}

namespace {

double poly(const std::array<Vec3, 3>& c, int axis, double dT) {
  return dT * (c[0][axis] + dT * (c[1][axis] + dT * c[2][axis]));
}

double clamp_reading(double v, const SensorRange& r, bool& saturated) {
  if (v > r.full_scale) {
    saturated = true;
    return r.full_scale;
  }
  if (v < -r.full_scale) {
    saturated = true;
    return -r.full_scale;
  }
  return v;
}

}  // namespace

ImuSample SimulatedImu::sample(int64_t k, ImuTruth* truth) {
  if (k <= last_k_)
    throw std::logic_error("SimulatedImu::sample: samples must be asked for in order");
  const double dt = 1.0 / settings_.rate_hz;
  const double t = double(k) * dt;
  // Skipped indices (dropped by the source) still advance the sequential processes.
  for (int64_t j = last_k_ + 1; j < k; ++j) sample(j);
  last_k_ = k;

  ImuSample s;
  s.counter = k;
  double device_t_us = double(k) * 1e6 / settings_.rate_hz;
  if (settings_.timestamp_jitter_us > 0)
    device_t_us += settings_.timestamp_jitter_us * next_normal(rng_);
  s.device_time_us = static_cast<int64_t>(std::llround(device_t_us));

  const Pose now = pose_at(t), before = pose_at(t - dt);
  const Quat q_sb_conj = settings_.q_sb.conjugate();
  const Quat q_ns = now.q_nb * q_sb_conj;
  const Eigen::AngleAxisd step(canonical((before.q_nb * q_sb_conj).conjugate() * q_ns));
  const Vec3 mean_rate_s = step.axis() * (step.angle() / dt);
  const Vec3 f_s = q_ns.conjugate() * (now.accel_n + Vec3(0, 0, settings_.g));

  // Temperature and the biases it sets.
  const TemperatureSettings& temp = settings_.errors.temperature;
  if (temp.profile == TemperatureSettings::Profile::kChamber) {
    chip_temperature_c_ +=
        (chamber_temperature_c(t) - chip_temperature_c_) * (1.0 - std::exp(-dt / temp.lag_s));
  }
  const double dT = chip_temperature_c_ - temp.reference_c;
  TriadErrorModel gyro = settings_.errors.gyro, accel = settings_.errors.accel;
  Vec3 gyro_noise, accel_noise;
  for (int i = 0; i < 3; ++i) {
    gyro.bias[i] += poly(temp.gyro_bias_poly, i, dT);
    accel.bias[i] += poly(temp.accel_bias_poly, i, dT);
    double gyro_slow = gyro_state_[i].rrw_bias, accel_slow = accel_state_[i].rrw_bias;
    for (int j = 0; j < gyro_model_[i].markov_terms; ++j) gyro_slow += gyro_state_[i].markov[j];
    for (int j = 0; j < accel_model_[i].markov_terms; ++j) accel_slow += accel_state_[i].markov[j];
    if (truth) {
      truth->gyro_bias_rad_s[i] = gyro.bias[i] + gyro_slow;
      truth->accel_bias_m_s2[i] = accel.bias[i] + accel_slow;
    }
    gyro_noise[i] = noise_step(gyro_model_[i], gyro_state_[i], rng_);
    accel_noise[i] = noise_step(accel_model_[i], accel_state_[i], rng_);
  }
  s.gyro_rad_s = distort(gyro, mean_rate_s) + gyro_noise;
  s.accel_m_s2 = distort(accel, f_s) + accel_noise;

  bool gyro_sat = false, accel_sat = false;
  for (int i = 0; i < 3; ++i) {
    if (settings_.saturate) {
      s.gyro_rad_s[i] = clamp_reading(s.gyro_rad_s[i], settings_.gyro_range, gyro_sat);
      s.accel_m_s2[i] = clamp_reading(s.accel_m_s2[i], settings_.accel_range, accel_sat);
    }
    if (settings_.quantize) {
      s.gyro_rad_s[i] = quantize(s.gyro_rad_s[i], settings_.gyro_range.lsb());
      s.accel_m_s2[i] = quantize(s.accel_m_s2[i], settings_.accel_range.lsb());
    }
  }
  s.temperature_c =
      temp.quantum_c > 0 ? quantize(chip_temperature_c_, temp.quantum_c) : chip_temperature_c_;

  if (truth) {
    truth->q_ns = q_ns;
    truth->q_sb = settings_.q_sb;
    // Instantaneous rate: the script's, seen through the tremor rotation, plus the tremor's own.
    const ForearmState script = forearm_motion_at(settings_.motion, t);
    Vec3 rotation = Vec3::Zero(), rotation_rate = Vec3::Zero();
    for (const TremorComponent& c : tremor_) {
      rotation += c.angle_amplitude * std::sin(c.omega * t + c.phase) * c.axis;
      rotation_rate += c.angle_amplitude * c.omega * std::cos(c.omega * t + c.phase) * c.axis;
    }
    const Quat tremor =
        rotation.norm() > 0 ? axis_angle(rotation, rotation.norm()) : Quat::Identity();
    truth->omega_s_rad_s =
        settings_.q_sb * (tremor.conjugate() * script.omega_b_rad_s + rotation_rate);
    truth->specific_force_s_m_s2 = f_s;
    truth->temperature_c = chip_temperature_c_;
    truth->gyro_saturated = gyro_sat;
    truth->accel_saturated = accel_sat;
  }
  return s;
}

}  // namespace forearm

#include "noise/drift_verification.hpp"

#include "orientation/orientation_integration.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

std::string bias_bin_name(BiasBin b) { return b == BiasBin::kPreceding ? "preceding" : "first"; }

BiasBin parse_bias_bin(const std::string& t) {
  if (t == "preceding") return BiasBin::kPreceding;
  if (t == "first") return BiasBin::kFirst;
  throw std::invalid_argument("bias bin '" + t + "': expected 'preceding' or 'first'");
}

Vec3 rotation_vector(const Quat& q_in) {
  const Quat q = canonical(q_in);
  const double v = q.vec().norm();
  if (v < 1e-300) return Vec3::Zero();
  return q.vec() * (2.0 * std::atan2(v, q.w()) / v);
}

int drift_streams_available(int64_t n, double rate_hz, const DriftVerificationSettings& s) {
  const int64_t L = std::llround(s.bin_s * rate_hz);
  if (L < 1) return 0;
  return static_cast<int>(std::max<int64_t>(0, std::min<int64_t>(s.bins, n / L - 1)));
}

namespace {

struct SpreadAccumulator {
  std::vector<std::array<double, 3>> sum, sumsq;
  explicit SpreadAccumulator(int64_t L) : sum(L, {0, 0, 0}), sumsq(L, {0, 0, 0}) {}
  void add(int64_t k, const Vec3& v) {
    for (int a = 0; a < 3; ++a) {
      sum[k][a] += v[a];
      sumsq[k][a] += v[a] * v[a];
    }
  }
  void finish(DriftSpread& out, int streams, double dt) const {
    const int64_t L = static_cast<int64_t>(sum.size());
    out.t_s.resize(L);
    for (int a = 0; a < 3; ++a) {
      out.std[a].resize(L);
      out.rms[a].resize(L);
    }
    for (int64_t k = 0; k < L; ++k) {
      out.t_s[k] = (k + 1) * dt;
      for (int a = 0; a < 3; ++a) {
        const double mean = sum[k][a] / streams;
        const double ms = sumsq[k][a] / streams;
        out.rms[a][k] = std::sqrt(ms);
        out.std[a][k] = streams > 1
                            ? std::sqrt(std::max(0.0, (ms - mean * mean) * streams / (streams - 1)))
                            : 0.0;
      }
    }
  }
};

Vec3 bin_mean(const std::vector<Vec3>& x, int64_t begin, int64_t L) {
  Vec3 m = Vec3::Zero();
  for (int64_t i = begin; i < begin + L; ++i) m += x[i];
  return m / static_cast<double>(L);
}

int64_t check_input(const std::vector<Vec3>& x, double rate_hz, const DriftVerificationSettings& s,
                    int& streams) {
  const int64_t L = std::llround(s.bin_s * rate_hz);
  streams = drift_streams_available(static_cast<int64_t>(x.size()), rate_hz, s);
  if (streams < 2) {
    throw std::invalid_argument("drift verification: " + std::to_string(x.size()) +
                                " samples give fewer than 2 bins of " + std::to_string(s.bin_s) +
                                " s after the bias bin");
  }
  return L;
}

}  // namespace

DriftSpread verify_angle_drift(const std::vector<Vec3>& gyro, double rate_hz,
                               const DriftVerificationSettings& s) {
  int streams = 0;
  const int64_t L = check_input(gyro, rate_hz, s, streams);
  const double dt = 1.0 / rate_hz;
  SpreadAccumulator acc(L);
  DriftSpread out;
  const Vec3 first_bias = bin_mean(gyro, 0, L);
  for (int b = 1; b <= streams; ++b) {
    const int64_t start = b * L;
    const Vec3 bias = s.bias == BiasBin::kPreceding ? bin_mean(gyro, start - L, L) : first_bias;
    Quat q = Quat::Identity();
    for (int64_t k = 0; k < L; ++k) {
      q = integrate_euler(q, gyro[start + k] - bias, dt);
      acc.add(k, rotation_vector(q));
    }
    const Vec3 e = rotation_vector(q);
    out.end.push_back({e.x(), e.y(), e.z()});
  }
  acc.finish(out, streams, dt);
  return out;
}

VelocityPositionSpread verify_velocity_position_drift(const std::vector<Vec3>& accel,
                                                      double rate_hz,
                                                      const DriftVerificationSettings& s) {
  int streams = 0;
  const int64_t L = check_input(accel, rate_hz, s, streams);
  const double dt = 1.0 / rate_hz;
  SpreadAccumulator acc_v(L), acc_s(L);
  VelocityPositionSpread out;
  const Vec3 first_offset = bin_mean(accel, 0, L);
  for (int b = 1; b <= streams; ++b) {
    const int64_t start = b * L;
    const Vec3 offset =
        s.bias == BiasBin::kPreceding ? bin_mean(accel, start - L, L) : first_offset;
    Vec3 v = Vec3::Zero(), p = Vec3::Zero();
    for (int64_t k = 0; k < L; ++k) {
      const Vec3 a = accel[start + k] - offset;
      p += v * dt;  // eq. 5.11 uses the velocity before this sample's update
      v += a * dt;  // eq. 5.10
      acc_v.add(k, v);
      acc_s.add(k, p);
    }
    out.velocity_m_s.end.push_back({v.x(), v.y(), v.z()});
    out.position_m.end.push_back({p.x(), p.y(), p.z()});
  }
  acc_v.finish(out.velocity_m_s, streams, dt);
  acc_s.finish(out.position_m, streams, dt);
  return out;
}

}  // namespace forearm

#include "orientation/gyro_bias_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

namespace {

// Adds a quiet block's per-axis variance to the run; a loud one ends the run.
void floor_add(NoiseFloor& f, const Vec3& var, bool quiet, int pool) {
  if (!quiet) {
    f.count = 0;
    f.head = 0;
    f.sum.setZero();
    return;
  }
  if (f.count == pool) {
    f.sum -= f.ring[f.head];
  } else {
    ++f.count;
  }
  f.ring[f.head] = var;
  f.sum += var;
  f.head = (f.head + 1) % pool;
  const Vec3 pooled = f.sum / double(f.count);
  if (f.count == pool) {
    if (!f.full || pooled.sum() < f.floor.sum()) f.floor = pooled;
    f.full = true;
  } else if (!f.full) {
    f.floor = pooled;  // start-up: the best there is until a full run was seen
  }
}

bool below_floor(const NoiseFloor& f, const Vec3& var, double factor) {
  return f.floor.x() >= 0.0 && var.sum() <= factor * f.floor.sum();
}

}  // namespace

Vec3 gyro_bias_model(const GyroBiasSettings& s, double temperature_c) {
  if (!s.temperature_bias || !std::isfinite(temperature_c)) return Vec3::Zero();
  return s.temperature_bias(temperature_c);
}

Vec3 gyro_bias(const GyroBiasSettings& s, const GyroBiasState& st, double temperature_c) {
  const Vec3 model = gyro_bias_model(s, temperature_c);
  return s.enabled ? Vec3(model + st.offset_rad_s) : model;
}

void gyro_bias_break(GyroBiasState& st) {
  st.n = 0;
  st.have_pending = false;
  st.before_pending_still = false;
  st.have_before_pending = false;
  st.still = false;
}

GyroBiasUpdate gyro_bias_step(const GyroBiasSettings& s, GyroBiasState& st, const Vec3& gyro,
                              const Vec3& accel, double temperature_c, double dt) {
  GyroBiasUpdate out;
  if (!s.enabled) return out;
  st.time_s += dt;
  if (st.n == 0) {
    st.block_n = std::max<int64_t>(4, std::llround(s.block_s / dt));
    st.g0 = gyro;
    st.a0 = accel;
    st.g_sum.setZero();
    st.g_sq.setZero();
    st.a_sum.setZero();
    st.a_sq.setZero();
    st.temp_sum = 0.0;
    st.temp_n = 0;
  }
  const Vec3 dg = gyro - st.g0, da = accel - st.a0;
  st.g_sum += dg;
  st.g_sq += dg.cwiseAbs2();
  st.a_sum += da;
  st.a_sq += da.cwiseAbs2();
  if (std::isfinite(temperature_c)) {
    st.temp_sum += temperature_c;
    ++st.temp_n;
  }
  if (++st.n < st.block_n) return out;

  // The block is complete: its statistics and the stillness decision.
  GyroBiasBlock b;
  const double n = double(st.n);
  b.n = st.n;
  b.gyro_mean = st.g0 + st.g_sum / n;
  b.gyro_var = ((st.g_sq - st.g_sum.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0);
  b.accel_mean = st.a0 + st.a_sum / n;
  b.accel_var = ((st.a_sq - st.a_sum.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0);
  b.temperature_c = st.temp_n == st.n ? st.temp_sum / n : NAN;
  st.n = 0;

  const int pool = std::clamp(s.floor_blocks, 1, NoiseFloor::kMaxBlocks);
  const bool gyro_quiet = b.gyro_var.maxCoeff() <= s.max_gyro_std_rad_s * s.max_gyro_std_rad_s;
  const bool accel_quiet = b.accel_var.maxCoeff() <= s.max_accel_std_m_s2 * s.max_accel_std_m_s2;
  floor_add(st.gyro_floor, b.gyro_var, gyro_quiet && accel_quiet, pool);
  floor_add(st.accel_floor, b.accel_var, gyro_quiet && accel_quiet, pool);
  b.still = gyro_quiet && accel_quiet && below_floor(st.gyro_floor, b.gyro_var, s.still_factor) &&
            below_floor(st.accel_floor, b.accel_var, s.still_factor) &&
            std::fabs(b.accel_mean.norm() - s.g) <= s.gravity_tolerance * s.g;
  if (b.still) {
    const Vec3 m = b.gyro_mean - gyro_bias_model(s, b.temperature_c);
    if (st.have_estimate) {
      const double k2 = s.bias_random_walk * s.bias_random_walk;
      const Vec3 allowed = (st.gyro_floor.floor / n + st.variance +
                            Vec3::Constant(k2 * (st.time_s - st.last_update_s)))
                               .cwiseSqrt() *
                           s.gate_sigma;
      b.still = ((m - st.offset_rad_s).cwiseAbs().array() <= allowed.array()).all();
    } else {
      b.still = m.cwiseAbs().maxCoeff() <= s.max_bias_rad_s;
    }
  }
  st.still = b.still;

  // The pending block is used when it and both its neighbours are still, and gravity did not
  // turn across them (a rotation about a horizontal axis; a bias turns nothing).
  // The very first block has no block before it to compare with: it waits for the next one.
  bool gravity_steady = false;
  if (st.have_before_pending) {
    const double turned = std::atan2(st.before_pending_accel.cross(b.accel_mean).norm(),
                                     st.before_pending_accel.dot(b.accel_mean));
    // Each block mean's direction has a per-axis SD of sqrt(var / n) / g, var the noise floor
    // (the block's own variance until there is one); the difference of two.
    const double var = st.accel_floor.floor.minCoeff() >= 0 ? st.accel_floor.floor.maxCoeff()
                                                            : st.pending.accel_var.maxCoeff();
    const double sd = std::sqrt(2.0 * var / n) / s.g;
    gravity_steady = turned <= std::max(s.gate_sigma * sd, 1e-6);
  }
  if (st.have_pending && st.pending.still && st.before_pending_still && b.still && gravity_steady) {
    const GyroBiasBlock& p = st.pending;
    out.used = true;
    out.mean_rad_s = p.gyro_mean - gyro_bias_model(s, p.temperature_c);
    out.variance = (st.gyro_floor.floor / double(p.n)).cwiseMax(1e-24);  // an ideal sensor has none
    if (!st.have_estimate) {
      st.offset_rad_s = out.mean_rad_s;
      st.variance = out.variance;
      st.have_estimate = true;
    } else {
      const Vec3 prior = st.variance + Vec3::Constant(s.bias_random_walk * s.bias_random_walk *
                                                      (st.time_s - st.last_update_s));
      const Vec3 gain = prior.cwiseQuotient(prior + out.variance);
      st.offset_rad_s += gain.cwiseProduct(out.mean_rad_s - st.offset_rad_s);
      st.variance = (Vec3::Ones() - gain).cwiseProduct(prior);
    }
    st.last_update_s = st.time_s;
    ++st.blocks_used;
    st.still_time_used_s += double(p.n) * dt;
  }
  st.before_pending_still = st.have_pending ? st.pending.still : st.before_pending_still;
  if (st.have_pending) {
    st.before_pending_accel = st.pending.accel_mean;
    st.have_before_pending = true;
  }
  st.pending = b;
  st.have_pending = true;
  return out;
}

}  // namespace forearm

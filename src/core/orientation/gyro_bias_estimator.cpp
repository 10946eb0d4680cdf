#include "orientation/gyro_bias_estimator.hpp"

#include "orientation/orientation_integration.hpp"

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

bool within_gate(const Vec3& diff, const Vec3& variance, double sigmas) {
  return (diff.cwiseAbs().array() <= sigmas * variance.cwiseSqrt().array()).all();
}

// One measurement z of variance r per axis, after the prior's variance grew by `aged`.
void kalman_update(Vec3& mean, Vec3& variance, double aged, const Vec3& z, const Vec3& r) {
  const Vec3 prior = variance + Vec3::Constant(aged);
  const Vec3 gain = prior.cwiseQuotient(prior + r);
  mean += gain.cwiseProduct(z - mean);
  variance = (Vec3::Ones() - gain).cwiseProduct(prior);
}

// The same on the full covariance of the estimate (the rest-to-rest tilt couples the axes).
void block_update(GyroBiasState& st, double aged, const Vec3& z, const Vec3& r) {
  const Mat3 prior = st.covariance + aged * Mat3::Identity();
  const Mat3 gain = prior * (prior + Mat3(r.asDiagonal())).inverse();
  st.offset_rad_s += gain * (z - st.offset_rad_s);
  const Mat3 post = (Mat3::Identity() - gain) * prior;
  st.covariance = 0.5 * (post + post.transpose());
  st.variance = st.covariance.diagonal();
}

// The gravity direction `up` of this rest against the last rest's, carried over by the rate
// integrated since (anchor_q). With δb the bias error, the true rotation is anchor_q·Exp(J δb),
// so up ≈ û + û × (J δb): two components of J δb, the one along û is not seen. Returns false
// when the miss is beyond the gate (e.g. a saturated rate during the movement).
bool tilt_update(const GyroBiasSettings& s, GyroBiasState& st, double aged, const Vec3& up,
                 double direction_var) {
  const Vec3 predicted = st.anchor_q.conjugate() * st.anchor_up;
  Mat3 h;
  for (int i = 0; i < 3; ++i) h.col(i) = predicted.cross(st.anchor_jacobian.col(i));
  const Mat3 noise =
      st.anchor_noise * (Mat3::Identity() - predicted * predicted.transpose()) +
      // (1e-18: an ideal sensor with no calibration residual still gets an invertible system)
      (direction_var + s.tilt_sigma_rad * s.tilt_sigma_rad + 1e-18) * Mat3::Identity();
  const Mat3 prior = st.covariance + aged * Mat3::Identity();
  const Mat3 innovation = h * prior * h.transpose() + noise;
  const Mat3 inv = innovation.inverse();
  const Vec3 miss = up - predicted;
  if (!(miss.dot(inv * miss) <= s.gate_sigma * s.gate_sigma)) return false;
  const Mat3 gain = prior * h.transpose() * inv;
  st.offset_rad_s += gain * miss;
  const Mat3 post = (Mat3::Identity() - gain * h) * prior;
  st.covariance = 0.5 * (post + post.transpose());
  st.variance = st.covariance.diagonal();
  return true;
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
  st.have_anchor = false;
  ++st.rests;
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
  if (st.have_anchor) {
    // J ← R_stepᵀ J − J_r(φ) dt, J_r ≈ I − [φ]×/2 (right Jacobian of the step φ = ω̃ dt).
    const Vec3 w = gyro - gyro_bias(s, st, temperature_c);
    const Quat step = rotation_step(w, dt);
    const Vec3 phi = w * dt;
    Mat3 jr = Mat3::Identity();
    jr(0, 1) = 0.5 * phi.z();
    jr(0, 2) = -0.5 * phi.y();
    jr(1, 0) = -0.5 * phi.z();
    jr(1, 2) = 0.5 * phi.x();
    jr(2, 0) = 0.5 * phi.y();
    jr(2, 1) = -0.5 * phi.x();
    st.anchor_jacobian = step.toRotationMatrix().transpose() * st.anchor_jacobian - jr * dt;
    st.anchor_q = (st.anchor_q * step).normalized();
    st.anchor_noise += st.gyro_floor.floor.cwiseMax(0.0).mean() * dt * dt;
  }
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
  const Vec3 m = b.gyro_mean - gyro_bias_model(s, b.temperature_c);
  b.still = gyro_quiet && accel_quiet && below_floor(st.gyro_floor, b.gyro_var, s.still_factor) &&
            below_floor(st.accel_floor, b.accel_var, s.still_factor) &&
            std::fabs(b.accel_mean.norm() - s.g) <= s.gravity_tolerance * s.g &&
            m.cwiseAbs().maxCoeff() <= s.max_bias_rad_s;
  const double k2 = s.bias_random_walk * s.bias_random_walk;
  const Vec3 block_var = st.gyro_floor.floor.cwiseMax(0.0) / n;
  b.agrees =
      b.still &&
      (!st.have_estimate ||
       within_gate(m - st.offset_rad_s,
                   block_var + st.variance + Vec3::Constant(k2 * (st.time_s - st.last_update_s)),
                   s.gate_sigma));
  st.not_still_run = b.still ? 0 : st.not_still_run + 1;
  if (st.not_still_run == std::max(1, s.motion_blocks)) ++st.rests;
  b.rest = st.rests;
  st.still = b.agrees;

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
    const Vec3 pm = p.gyro_mean - gyro_bias_model(s, p.temperature_c);
    const Vec3 pv = (st.gyro_floor.floor / double(p.n)).cwiseMax(1e-24);  // an ideal sensor: none
    if (p.agrees && st.before_pending_agrees && b.agrees) {
      out.used = true;
      out.mean_rad_s = pm;
      out.variance = pv;
      if (!st.have_estimate) {
        st.offset_rad_s = pm;
        st.variance = pv;
        st.covariance = Mat3(pv.asDiagonal());
        st.have_estimate = true;
      } else {
        const double aged = k2 * (st.time_s - st.last_update_s);
        if (s.rest_to_rest_tilt && st.have_anchor && p.rest != st.anchor_rest) {
          const double dir_var =
              2.0 * st.accel_floor.floor.cwiseMax(0.0).maxCoeff() / (double(p.n) * s.g * s.g);
          if (tilt_update(s, st, aged, p.accel_mean.normalized(), dir_var)) ++st.tilt_updates;
          block_update(st, 0.0, pm, pv);
        } else {
          block_update(st, aged, pm, pv);
        }
      }
      // The next rest is compared with this one (the arm has not moved since this block).
      st.have_anchor = s.rest_to_rest_tilt;
      st.anchor_rest = p.rest;
      st.anchor_up = p.accel_mean.normalized();
      st.anchor_q = Quat::Identity();
      st.anchor_jacobian.setZero();
      st.anchor_noise = 0.0;
      st.last_update_s = st.time_s;
      ++st.blocks_used;
      st.still_time_used_s += double(p.n) * dt;
      if (p.rest != st.last_rest_used) ++st.rests_since_rejected;
      st.last_rest_used = p.rest;
    } else if (!p.agrees && within_gate(st.before_pending_gyro - pm, 2.0 * pv, s.gate_sigma) &&
               within_gate(m - pm, 2.0 * pv, s.gate_sigma)) {
      // Still, steady, but not what the estimate says: evidence that the estimate is wrong, if
      // it recurs at separate rests (a slow turn does not keep the same rate from rest to rest).
      GyroBiasPool& r = st.rejected;
      const double aged = k2 * (st.time_s - r.last_update_s);
      if (r.have &&
          within_gate(pm - r.mean, r.variance + pv + Vec3::Constant(aged), s.gate_sigma)) {
        kalman_update(r.mean, r.variance, aged, pm, pv);
      } else {
        r = GyroBiasPool{};
        r.mean = pm;
        r.variance = pv;
        r.have = true;
        st.rests_since_rejected = 0;
        st.last_rest_used = -1;  // the estimate's current rest counts again, as the pool's does
      }
      r.last_update_s = st.time_s;
      r.still_time_s += double(p.n) * dt;
      if (p.rest != r.last_rest) ++r.rests;
      r.last_rest = p.rest;
      if (r.rests >= std::max(1, s.recover_rests) && r.rests > st.rests_since_rejected) {
        st.offset_rad_s = r.mean;
        st.variance = r.variance;
        st.covariance = Mat3(r.variance.asDiagonal());
        st.have_anchor = false;
        st.last_update_s = r.last_update_s;
        st.still_time_used_s = r.still_time_s;
        st.last_rest_used = r.last_rest;
        st.rests_since_rejected = 0;
        ++st.recoveries;
        out.used = true;  // the filters that take used blocks as measurements see the new value
        out.mean_rad_s = r.mean;
        out.variance = r.variance;
        r = GyroBiasPool{};
      }
    }
  }
  st.before_pending_still = st.have_pending ? st.pending.still : st.before_pending_still;
  st.before_pending_agrees = st.have_pending ? st.pending.agrees : st.before_pending_agrees;
  if (st.have_pending) {
    st.before_pending_accel = st.pending.accel_mean;
    st.before_pending_gyro = st.pending.gyro_mean - gyro_bias_model(s, st.pending.temperature_c);
    st.have_before_pending = true;
  }
  st.pending = b;
  st.have_pending = true;
  return out;
}

}  // namespace forearm

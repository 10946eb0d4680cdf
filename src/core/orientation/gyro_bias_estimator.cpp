#include "orientation/gyro_bias_estimator.hpp"

#include "orientation/orientation_integration.hpp"

#include <algorithm>
#include <cmath>

namespace forearm {

// The stages of gyro_bias_step, each on its part of GyroBiasState, implement (B1)–(B10) of the
// header; the step runs them in order.
namespace {

// Adds a quiet block's per-axis variance to the run; a loud one ends the run (B3).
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

bool below_floor(const NoiseFloor& f, const Vec3& var, double factor) {
  return f.floor.x() >= 0.0 && var.sum() <= factor * f.floor.sum();
}

// One measurement z of variance r per axis, after the prior's variance grew by `aged` (B7, B9).
void kalman_update(Vec3& mean, Vec3& variance, double aged, const Vec3& z, const Vec3& r) {
  const Vec3 prior = variance + Vec3::Constant(aged);
  const Vec3 gain = prior.cwiseQuotient(prior + r);
  mean += gain.cwiseProduct(z - mean);
  variance = (Vec3::Ones() - gain).cwiseProduct(prior);
}

// The same on the full covariance of the estimate (the rest-to-rest tilt couples the axes), (B7).
void block_update(GyroBiasEstimate& e, double aged, const Vec3& z, const Vec3& r) {
  const Mat3 prior = e.covariance + aged * Mat3::Identity();
  const Mat3 gain = prior * (prior + Mat3(r.asDiagonal())).inverse();
  e.offset_rad_s += gain * (z - e.offset_rad_s);
  const Mat3 post = (Mat3::Identity() - gain) * prior;
  e.covariance = 0.5 * (post + post.transpose());
  e.variance = e.covariance.diagonal();
}

// The gravity direction `up` of this rest against the last rest's, carried over by the rate
// integrated since (a.q), (B8). With δb the bias error, the true rotation is a.q·Exp(J δb), so
// up ≈ û + û × (J δb): two components of J δb, the one along û is not seen. Returns false when
// the miss is beyond the gate (e.g. a saturated rate during the movement).
bool tilt_update(const GyroBiasSettings& s, const GyroBiasAnchor& a, GyroBiasEstimate& e,
                 double aged, const Vec3& up, double direction_var) {
  const Vec3 predicted = a.q.conjugate() * a.up;
  Mat3 h;
  for (int i = 0; i < 3; ++i) h.col(i) = predicted.cross(a.jacobian.col(i));
  const Mat3 noise =
      a.noise * (Mat3::Identity() - predicted * predicted.transpose()) +
      // (1e-18: an ideal sensor with no calibration residual still gets an invertible system)
      (direction_var + s.tilt_sigma_rad * s.tilt_sigma_rad + 1e-18) * Mat3::Identity();
  const Mat3 prior = e.covariance + aged * Mat3::Identity();
  const Mat3 innovation = h * prior * h.transpose() + noise;
  const Mat3 inv = innovation.inverse();
  const Vec3 miss = up - predicted;
  if (!(miss.dot(inv * miss) <= s.gate_sigma * s.gate_sigma)) return false;
  const Mat3 gain = prior * h.transpose() * inv;
  e.offset_rad_s += gain * miss;
  const Mat3 post = (Mat3::Identity() - gain * h) * prior;
  e.covariance = 0.5 * (post + post.transpose());
  e.variance = e.covariance.diagonal();
  return true;
}

// The rotation since the last rest used, with the estimate removed (w = ω − b̂), and what it
// owes to the bias error: J ← R_stepᵀ J − J_r(φ) dt, J_r ≈ I − [φ]×/2 (right Jacobian of the
// step φ = w dt), (B8).
void carry_anchor(GyroBiasAnchor& a, const Vec3& w, double dt, const Vec3& gyro_floor) {
  const Quat step = rotation_step(w, dt);
  const Vec3 phi = w * dt;
  Mat3 jr = Mat3::Identity();
  jr(0, 1) = 0.5 * phi.z();
  jr(0, 2) = -0.5 * phi.y();
  jr(1, 0) = -0.5 * phi.z();
  jr(1, 2) = 0.5 * phi.x();
  jr(2, 0) = 0.5 * phi.y();
  jr(2, 1) = -0.5 * phi.x();
  a.jacobian = step.toRotationMatrix().transpose() * a.jacobian - jr * dt;
  a.q = (a.q * step).normalized();
  a.noise += gyro_floor.cwiseMax(0.0).mean() * dt * dt;
}

// accumulate: adds one sample to the block (B1); true when the block is complete.
bool accumulate(GyroBiasAccumulator& acc, double block_s, const Vec3& gyro, const Vec3& accel,
                double temperature_c, double dt) {
  if (acc.n == 0) {
    acc.block_n = std::max<int64_t>(4, std::llround(block_s / dt));
    acc.g0 = gyro;
    acc.a0 = accel;
    acc.g_sum.setZero();
    acc.g_sq.setZero();
    acc.a_sum.setZero();
    acc.a_sq.setZero();
    acc.temp_sum = 0.0;
    acc.temp_n = 0;
  }
  const Vec3 dg = gyro - acc.g0, da = accel - acc.a0;
  acc.g_sum += dg;
  acc.g_sq += dg.cwiseAbs2();
  acc.a_sum += da;
  acc.a_sq += da.cwiseAbs2();
  if (std::isfinite(temperature_c)) {
    acc.temp_sum += temperature_c;
    ++acc.temp_n;
  }
  return ++acc.n >= acc.block_n;
}

// The complete block's statistics (B2); the accumulator starts the next block.
GyroBiasBlock close_block(const GyroBiasSettings& s, GyroBiasAccumulator& acc) {
  GyroBiasBlock b;
  const double n = double(acc.n);
  b.n = acc.n;
  b.gyro_mean = acc.g0 + acc.g_sum / n;                                              // (B2)
  b.gyro_var = ((acc.g_sq - acc.g_sum.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0);   // (B2)
  b.accel_mean = acc.a0 + acc.a_sum / n;                                             // (B2)
  b.accel_var = ((acc.a_sq - acc.a_sum.cwiseAbs2() / n) / (n - 1.0)).cwiseMax(0.0);  // (B2)
  b.temperature_c = acc.temp_n == acc.n ? acc.temp_sum / n : NAN;
  b.rate_rad_s = b.gyro_mean - gyro_bias_model(s, b.temperature_c);  // m of (B4)
  acc.n = 0;
  return b;
}

// decide still: the floors take the block when it is quiet, then the block is still against
// them, and agrees when the estimate's gate also takes its mean; a motion ends the rest.
void decide_still(const GyroBiasSettings& s, GyroBiasStillness& sd, const GyroBiasEstimate& e,
                  double time_s, GyroBiasBlock& b) {
  const int pool = std::clamp(s.floor_blocks, 1, NoiseFloor::kMaxBlocks);
  const bool gyro_quiet = b.gyro_var.maxCoeff() <= s.max_gyro_std_rad_s * s.max_gyro_std_rad_s;
  const bool accel_quiet = b.accel_var.maxCoeff() <= s.max_accel_std_m_s2 * s.max_accel_std_m_s2;
  floor_add(sd.gyro_floor, b.gyro_var, gyro_quiet && accel_quiet, pool);    // (B3)
  floor_add(sd.accel_floor, b.accel_var, gyro_quiet && accel_quiet, pool);  // (B3)
  const Vec3& m = b.rate_rad_s;
  b.still = gyro_quiet && accel_quiet && below_floor(sd.gyro_floor, b.gyro_var, s.still_factor) &&
            below_floor(sd.accel_floor, b.accel_var, s.still_factor) &&
            std::fabs(b.accel_mean.norm() - s.g) <= s.gravity_tolerance * s.g &&
            m.cwiseAbs().maxCoeff() <= s.max_bias_rad_s;  // (B4)
  const double k2 = s.bias_random_walk * s.bias_random_walk;
  const Vec3 block_var = sd.gyro_floor.floor.cwiseMax(0.0) / double(b.n);
  const Vec3 gate_var = block_var + e.variance + Vec3::Constant(k2 * (time_s - e.last_update_s));
  b.agrees =
      b.still && (!e.have || within_gate(m - e.offset_rad_s, gate_var, s.gate_sigma));  // (B5)
  sd.not_still_run = b.still ? 0 : sd.not_still_run + 1;
  if (sd.not_still_run == std::max(1, s.motion_blocks)) ++sd.rests;
  b.rest = sd.rests;
  sd.still = b.agrees;
}

// Whether gravity kept its direction across the pending block, from the block before it to `b`
// after it (a rotation about a horizontal axis turns it; a bias turns nothing), (B6). The very
// first block has no block before it to compare with: it waits for the next one.
bool gravity_steady(const GyroBiasSettings& s, const GyroBiasNeighbours& nb,
                    const NoiseFloor& accel_floor, const GyroBiasBlock& b) {
  if (!nb.have_before) return false;
  const double turned =
      std::atan2(nb.before_accel.cross(b.accel_mean).norm(), nb.before_accel.dot(b.accel_mean));
  // Each block mean's direction has a per-axis SD of sqrt(var / n) / g, var the noise floor
  // (the block's own variance until there is one); the difference of two.
  const double var = accel_floor.floor.minCoeff() >= 0 ? accel_floor.floor.maxCoeff()
                                                       : nb.pending.accel_var.maxCoeff();
  const double sd = std::sqrt(2.0 * var / double(b.n)) / s.g;
  return turned <= std::max(s.gate_sigma * sd, 1e-6);
}

// use the block: the pending block p (mean pm, variance pv) is a measurement of the estimate
// (B7), after the gravity of the last rest used when p is at another rest (B8); p becomes the
// anchor the next rest is compared with (the arm has not moved since).
void use_block(const GyroBiasSettings& s, GyroBiasState& st, const GyroBiasBlock& p, const Vec3& pv,
               double dt) {
  GyroBiasEstimate& e = st.estimate;
  GyroBiasAnchor& a = st.anchor;
  const Vec3& pm = p.rate_rad_s;
  if (!e.have) {
    e.offset_rad_s = pm;
    e.variance = pv;
    e.covariance = Mat3(pv.asDiagonal());
    e.have = true;
  } else {
    const double k2 = s.bias_random_walk * s.bias_random_walk;
    const double aged = k2 * (st.time_s - e.last_update_s);
    if (s.rest_to_rest_tilt && a.have && p.rest != a.rest) {
      const double dir_var =
          2.0 * st.stillness.accel_floor.floor.cwiseMax(0.0).maxCoeff() / (double(p.n) * s.g * s.g);
      if (tilt_update(s, a, e, aged, p.accel_mean.normalized(), dir_var)) ++e.tilt_updates;
      block_update(e, 0.0, pm, pv);  // (B7), aged already in (B8)
    } else {
      block_update(e, aged, pm, pv);  // (B7)
    }
  }
  a.have = s.rest_to_rest_tilt;
  a.rest = p.rest;
  a.up = p.accel_mean.normalized();
  a.q = Quat::Identity();
  a.jacobian.setZero();
  a.noise = 0.0;
  e.last_update_s = st.time_s;
  ++e.blocks_used;
  e.still_time_used_s += double(p.n) * dt;
  GyroBiasRecovery& rc = st.recovery;
  if (p.rest != rc.last_rest_used) ++rc.rests_since_rejected;
  rc.last_rest_used = p.rest;
}

// pool rejected: a still, steady block the gate of the estimate rejected is evidence that the
// estimate is wrong, if it recurs at separate rests (a slow turn does not keep the same rate
// from rest to rest), (B9). A block outside the pool's own gate starts the pool again.
void pool_rejected(const GyroBiasSettings& s, GyroBiasRecovery& rc, double time_s,
                   const GyroBiasBlock& p, const Vec3& pv, double dt) {
  const double k2 = s.bias_random_walk * s.bias_random_walk;
  const Vec3& pm = p.rate_rad_s;
  GyroBiasPool& r = rc.rejected;
  const double aged = k2 * (time_s - r.last_update_s);
  if (r.have && within_gate(pm - r.mean, r.variance + pv + Vec3::Constant(aged), s.gate_sigma)) {
    kalman_update(r.mean, r.variance, aged, pm, pv);
  } else {
    r = GyroBiasPool{};
    r.mean = pm;
    r.variance = pv;
    r.have = true;
    rc.rests_since_rejected = 0;
    rc.last_rest_used = -1;  // the estimate's current rest counts again, as the pool's does
  }
  r.last_update_s = time_s;
  r.still_time_s += double(p.n) * dt;
  if (p.rest != r.last_rest) ++r.rests;
  r.last_rest = p.rest;
}

// recover: the pool replaces the estimate once it spans more separate rests than the estimate
// took since the pool began (B10); the rest-to-rest tilt starts again from the next rest.
bool recover(const GyroBiasSettings& s, GyroBiasState& st) {
  GyroBiasRecovery& rc = st.recovery;
  const GyroBiasPool& r = rc.rejected;
  if (!(r.rests >= std::max(1, s.recover_rests) && r.rests > rc.rests_since_rejected)) {
    return false;
  }
  GyroBiasEstimate& e = st.estimate;
  e.offset_rad_s = r.mean;
  e.variance = r.variance;
  e.covariance = Mat3(r.variance.asDiagonal());
  st.anchor.have = false;
  e.last_update_s = r.last_update_s;
  e.still_time_used_s = r.still_time_s;
  rc.last_rest_used = r.last_rest;
  rc.rests_since_rejected = 0;
  ++rc.recoveries;
  rc.rejected = GyroBiasPool{};
  return true;
}

// The pending block becomes the one before, `b` the pending one.
void shift_neighbours(GyroBiasNeighbours& nb, const GyroBiasBlock& b) {
  if (nb.have_pending) {
    nb.before_still = nb.pending.still;
    nb.before_agrees = nb.pending.agrees;
    nb.before_accel = nb.pending.accel_mean;
    nb.before_rate = nb.pending.rate_rad_s;
    nb.have_before = true;
  }
  nb.pending = b;
  nb.have_pending = true;
}

}  // namespace

Vec3 gyro_bias_model(const GyroBiasSettings& s, double temperature_c) {
  if (!s.temperature_bias || !std::isfinite(temperature_c)) return Vec3::Zero();
  return s.temperature_bias(temperature_c);
}

Vec3 gyro_bias(const GyroBiasSettings& s, const GyroBiasState& st, double temperature_c) {
  const Vec3 model = gyro_bias_model(s, temperature_c);
  return s.enabled ? Vec3(model + st.estimate.offset_rad_s) : model;
}

void gyro_bias_break(GyroBiasState& st) {
  st.block.n = 0;
  st.anchor.have = false;
  ++st.stillness.rests;
  st.neighbours.have_pending = false;
  st.neighbours.before_still = false;
  st.neighbours.have_before = false;
  st.stillness.still = false;
}

GyroBiasUpdate gyro_bias_step(const GyroBiasSettings& s, GyroBiasState& st, const Vec3& gyro,
                              const Vec3& accel, double temperature_c, double dt) {
  GyroBiasUpdate out;
  if (!s.enabled) return out;
  st.time_s += dt;
  if (st.anchor.have) {
    carry_anchor(st.anchor, gyro - gyro_bias(s, st, temperature_c), dt,
                 st.stillness.gyro_floor.floor);
  }
  if (!accumulate(st.block, s.block_s, gyro, accel, temperature_c, dt)) return out;
  GyroBiasBlock b = close_block(s, st.block);
  decide_still(s, st.stillness, st.estimate, st.time_s, b);

  // The pending block p is used when it and both its neighbours are still and gravity did not
  // turn across them; when they are still but the gate rejected p, and its neighbours agree
  // with it, it goes to the pool.
  GyroBiasNeighbours& nb = st.neighbours;
  const GyroBiasBlock& p = nb.pending;
  if (nb.have_pending && p.still && nb.before_still && b.still &&
      gravity_steady(s, nb, st.stillness.accel_floor, b)) {
    // The variance of p's mean, σ²_fl,ω/n (kept above zero: an ideal sensor's floor is zero).
    const Vec3 pv = (st.stillness.gyro_floor.floor / double(p.n)).cwiseMax(1e-24);
    if (p.agrees && nb.before_agrees && b.agrees) {
      use_block(s, st, p, pv, dt);
      out.used = true;
      out.mean_rad_s = p.rate_rad_s;
      out.variance = pv;
    } else if (!p.agrees && within_gate(nb.before_rate - p.rate_rad_s, 2.0 * pv, s.gate_sigma) &&
               within_gate(b.rate_rad_s - p.rate_rad_s, 2.0 * pv, s.gate_sigma)) {
      pool_rejected(s, st.recovery, st.time_s, p, pv, dt);
      if (recover(s, st)) {
        // The filters that take used blocks as measurements see the new value.
        out.used = true;
        out.mean_rad_s = st.estimate.offset_rad_s;
        out.variance = st.estimate.variance;
      }
    }
  }
  shift_neighbours(nb, b);
  return out;
}

}  // namespace forearm

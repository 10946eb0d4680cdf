// The hold at rest of orientation_estimator.hpp against the simulator's ground truth: over a rest
// the orientation does not integrate the gyro's noise (against the noise the preset's ARW would
// integrate), and a slow movement after a rest is tracked whole (its start, below the hold's
// 4 sigma, is the only part it may lose).
#include "orientation/orientation_estimator.hpp"
#include "support/orientation_sim_data.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace forearm;

namespace {

struct Tracked {
  std::vector<Quat> q;
  int64_t held = 0;
};

Tracked run(Filter kind, bool hold, const test::SimRecord& r) {
  OrientationEstimatorSettings s;
  s.hold_at_rest = hold;
  OrientationEstimatorState st;
  Tracked out;
  out.q.push_back(orientation_restart(kind, s, st, r.samples[0]));
  for (size_t k = 1; k < r.samples.size(); ++k) {
    out.q.push_back(orientation_step(kind, s, st, r.samples[k], 1.0 / r.rate_hz));
    out.held += st.held ? 1 : 0;
  }
  return out;
}

double relative_error_deg(const Tracked& run, const test::SimRecord& r, size_t a, size_t b) {
  return rad_to_deg(angle_between(run.q[a].conjugate() * run.q[b],
                                  r.truth[a].q_ns.conjugate() * r.truth[b].q_ns));
}

}  // namespace

TEST(HoldAtRest, ARestIntegratesNoNoise) {
  const double duration_s = 40.0;
  const test::SimRecord r = test::record(
      test::calibrated_sim("thesis", 7, static_motion(rot_x(0.4), duration_s)), duration_s);
  // The thesis' ARW (0.005, 0.007, 0.0037 °/√s) over the 30 s from t = 10 s: some 0.05° of
  // relative orientation when integrated.
  const double arw = std::sqrt(0.005 * 0.005 + 0.007 * 0.007 + 0.0037 * 0.0037);
  const double integrated_deg = arw * std::sqrt(30.0);
  const size_t a = size_t(10.0 * r.rate_hz), b = r.samples.size() - 1;
  for (Filter kind : {Filter::kExact, Filter::kMadgwick, Filter::kMahony, Filter::kEkf}) {
    const Tracked held = run(kind, true, r);
    EXPECT_GT(double(held.held), 0.9 * double(r.samples.size())) << filter_name(kind);
    // Held, the aided filters still correct from the accelerometer: Madgwick's fixed-rate step
    // and Mahony's own bias term (learnt over minutes) move them; not checked here.
    if (kind == Filter::kMahony || kind == Filter::kMadgwick) continue;
    EXPECT_LT(relative_error_deg(held, r, a, b), 0.2 * integrated_deg) << filter_name(kind);
  }
}

TEST(HoldAtRest, ASlowTurnAfterARestIsTrackedWhole) {
  // 5 s still, a 10° minimum-jerk turn about B z over 1.2 s (peak 16 °/s, under 0.6 °/s for its
  // first 60 ms), 5 s still.
  MotionScript m;
  m.q_nb0 = rot_x(0.3);
  m.keyframes = {{0.0, 0, 0, 0},
                 {5.0, 0, 0, 0},
                 {6.2, deg_to_rad(10.0), 0, 0},
                 {11.0, deg_to_rad(10.0), 0, 0}};
  for (const char* preset : {"bmx055", "thesis"}) {
    SimulatedImuSettings sim = test::calibrated_sim(preset, 8, m);
    sim.errors.gyro.bias.setZero();  // the turn-on bias is learnt from the first 5 s only
    const test::SimRecord r = test::record(sim, 11.0);
    const size_t a = size_t(4.0 * r.rate_hz), b = r.samples.size() - 1;
    for (Filter kind : {Filter::kExact, Filter::kEkf}) {
      const Tracked held = run(kind, true, r);
      // The noise of 7 s with the rests held: well under 0.05°; the turn lost would be 10°.
      EXPECT_LT(relative_error_deg(held, r, a, b), 0.05) << preset << " " << filter_name(kind);
    }
  }
}

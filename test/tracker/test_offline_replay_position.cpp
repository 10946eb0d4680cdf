// forearm-track --replay --position on synthetic data of known displacement: a sensor mounted
// tilted on a hand that rests, slides 0.30 m along x while turning 90° about the vertical, rests,
// slides −0.20 m along y, rests. Specific force and rate are formed from that truth (with white
// noise and an accelerometer bias along its z axis, which the levelling cannot absorb), written as
// a CSV and replayed. With zero-velocity updates the end position is the true one to a few cm,
// whichever orientation filter the tracker runs (position integrates its own gyro orientation);
// without them the bias integrates to metres (eq. 5.5), which is what the updates are for.
#include "support/run_command.hpp"
#include "tracker/offline_replay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace forearm;

namespace {

constexpr double kRate = 100.0;

// Minimum-jerk profile from 0 to 1 over [t0, t0 + T]: value, first and second derivative.
struct Mj {
  double x, v, a;
};
Mj min_jerk(double t, double t0, double T) {
  const double u = std::clamp((t - t0) / T, 0.0, 1.0);
  if (u <= 0.0 || u >= 1.0) return {u, 0.0, 0.0};
  return {u * u * u * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) * (1 - u) / T,
          60 * u * (1 - u) * (1 - 2 * u) / (T * T)};
}

struct Truth {
  Vec3 p, a;  // position, acceleration in N
  double yaw, yaw_rate;
};
Truth truth_at(double t) {
  const Mj m1 = min_jerk(t, 3.0, 1.5), m2 = min_jerk(t, 6.5, 1.2);
  Truth r;
  r.p = Vec3(0.30 * m1.x, -0.20 * m2.x, 0.0);
  r.a = Vec3(0.30 * m1.a, -0.20 * m2.a, 0.0);
  r.yaw = kPi / 2 * m1.x;
  r.yaw_rate = kPi / 2 * m1.v;
  return r;
}

const Quat kMount = rot_x(0.35) * rot_y(-0.25);  // q_N'S at yaw 0: the sensor sits tilted

// Writes the record; returns the true end position.
Vec3 write_record(const std::string& path, uint64_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 accel_bias(0.0, 0.0, 0.02);  // m/s², along S z
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz\n";
  char line[256];
  const int samples = int(10.5 * kRate);
  for (int k = 0; k <= samples; ++k) {
    const double t = k / kRate;
    const Truth tr = truth_at(t);
    const Quat q_ns = rot_z(tr.yaw) * kMount;
    // The rate over the step k−1 → k: its mean, so that the exact update reproduces the yaw.
    const double yaw_prev = truth_at(t - 1.0 / kRate).yaw;
    const Vec3 w_n(0.0, 0.0, k == 0 ? 0.0 : (tr.yaw - yaw_prev) * kRate);
    const Vec3 gyro = rotate(q_ns.conjugate(), w_n) + 0.002 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 accel = rotate(q_ns.conjugate(), tr.a + Vec3(0, 0, kStandardGravity)) + accel_bias +
                       0.01 * Vec3(n(rng), n(rng), n(rng));
    std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", t, accel.x(),
                  accel.y(), accel.z(), gyro.x(), gyro.y(), gyro.z());
    f << line;
  }
  return truth_at(10.5).p;
}

struct Row {
  double t, px, py, pz;
  int zupt;
};

std::vector<Row> read_position(const std::string& path) {
  std::ifstream f(path);
  std::string header, line;
  std::getline(f, header);
  EXPECT_NE(header.find(",px_m,py_m,pz_m,zupt"), std::string::npos) << header;
  std::vector<Row> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != 16) {
      ADD_FAILURE() << line;
      break;
    }
    rows.push_back({v[0], v[12], v[13], v[14], int(v[15])});
  }
  return rows;
}

std::vector<Row> replay(const std::string& in, const std::string& out, Filter integrator,
                        bool zupt) {
  OfflineReplaySettings s;
  s.input = in;
  s.output = out;
  s.tracker.filter = integrator;
  s.position = true;
  s.position_tracking.zero_velocity_updates = zupt;
  run_offline_replay(s);
  return read_position(out);
}

double horizontal_error(const Row& r, const Vec3& p) {
  return std::hypot(r.px - p.x(), r.py - p.y());
}

TEST(OfflineReplayPosition, ZeroVelocityUpdatesRecoverAKnownDisplacement) {
  test::TempDir dir("position");
  const std::string in = dir.path() + "/slide.csv";
  const Vec3 end = write_record(in, 3);
  for (Filter kind : {Filter::kExact, Filter::kMadgwick}) {
    const std::vector<Row> rows = replay(in, dir.path() + "/out.csv", kind, true);
    ASSERT_EQ(rows.size(), size_t(10.5 * kRate) + 1);
    // Starts at the first still sample, within the first rest; NaN before.
    size_t first = 0;
    while (first < rows.size() && std::isnan(rows[first].px)) ++first;
    ASSERT_LT(rows[first].t, 3.0) << "position never started";
    // The middle rest: where the first slide ended, held there.
    const Row& mid = rows[size_t(6.0 * kRate)];
    const Vec3 mid_truth = truth_at(6.0).p;
    const Row& last = rows.back();
    const double mid_err = horizontal_error(mid, mid_truth), end_err = horizontal_error(last, end);
    std::printf(
        "%s with ZUPT: error %.1f mm after the first slide, %.1f mm at the end (z %.1f mm), %s\n",
        filter_name(kind).c_str(), mid_err * 1e3, end_err * 1e3, last.pz * 1e3,
        "updates in every rest");
    // The bias's horizontal part is absorbed by the levelling only until the 90° turn; after it,
    // about 2·b·sin(tilt) ≈ 0.017 m/s² acts during each slide: some 10-30 mm, against 0.30 m
    // and 0.20 m moved and 1.2 m lost without updates.
    EXPECT_LT(mid_err, 0.03);
    EXPECT_LT(end_err, 0.05);
    // The bias along S z is mostly vertical: b/2·(T1² + T2²) ≈ 37 mm accrue over the two slides
    // (each starts from v = 0); the levelling absorbs only its horizontal part.
    EXPECT_LT(std::abs(last.pz), 0.05);
    int zupts_in_slides = 0, zupts_in_last_rest = 0;
    for (const Row& r : rows) {
      if ((r.t > 3.05 && r.t < 4.45) || (r.t > 6.55 && r.t < 7.65)) zupts_in_slides += r.zupt;
      if (r.t > 8.5) zupts_in_last_rest += r.zupt;
    }
    EXPECT_EQ(zupts_in_slides, 0) << "a zero-velocity update during a movement";
    EXPECT_GT(zupts_in_last_rest, int(1.5 * kRate));
    // At rest the position stays put.
    EXPECT_NEAR(rows[size_t(9.0 * kRate)].px, last.px, 1e-3);
    EXPECT_NEAR(rows[size_t(9.0 * kRate)].pz, last.pz, 1e-3);
  }
}

TEST(OfflineReplayPosition, WithoutZeroVelocityUpdatesTheBiasIntegratesToMetres) {
  test::TempDir dir("position_nozupt");
  const std::string in = dir.path() + "/slide.csv";
  const Vec3 end = write_record(in, 4);
  const std::vector<Row> rows = replay(in, dir.path() + "/out.csv", Filter::kExact, false);
  ASSERT_FALSE(rows.empty());
  EXPECT_FALSE(std::isnan(rows[1].px)) << "without updates the integration starts at once";
  const Row& last = rows.back();
  const double err = (Vec3(last.px, last.py, last.pz) - end).norm();
  std::printf("without ZUPT: error %.2f m at the end\n", err);
  EXPECT_GT(err, 0.3);
}

}  // namespace

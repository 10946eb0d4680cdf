// Accelerometer calibration (eq. 5.1–5.3) against independent truth: exact recovery from
// noise-free poses built with distort(); the simulator's bmx055 errors recovered from its noisy
// calibration sequence; the covariance's 1σ in line with the actual errors; a wrong g shows in
// K; too few and degenerate pose sets refused with directions to add.

#include "calibration/accel_calibration.hpp"
#include "calibration/static_detector.hpp"
#include "support/calibration_data.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace forearm;

namespace {

TriadErrorModel some_accel_errors() {
  TriadErrorModel m;
  m.misalignment = accel_misalignment(deg_to_rad(1.2), deg_to_rad(-0.7), deg_to_rad(1.9));
  m.scale = Vec3(1.021, 0.975, 1.004);
  m.bias = Vec3(0.25, -0.31, 0.12);
  return m;
}

// Pose means a sensor with `m` reads with gravity along each unit direction (true frame).
std::vector<Vec3> readings(const TriadErrorModel& m, const std::vector<Vec3>& ups,
                           double g = kStandardGravity) {
  std::vector<Vec3> r;
  for (const Vec3& u : ups) r.push_back(distort(m, g * u.normalized()));
  return r;
}

std::vector<Vec3> random_directions(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) v.push_back(Vec3(nd(rng), nd(rng), nd(rng)).normalized());
  return v;
}

}  // namespace

TEST(AccelCalibration, RecoversTheModelExactlyFromNoiseFreePoses) {
  const TriadErrorModel truth = some_accel_errors();
  const AccelCalibration c = calibrate_accel(readings(truth, random_directions(20, 3)), {});
  EXPECT_LT((c.model.misalignment - truth.misalignment).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((c.model.scale - truth.scale).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((c.model.bias - truth.bias).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(c.residual_rms_m_s2, 1e-9);
  EXPECT_EQ(c.poses, 20);
  EXPECT_TRUE(c.converged);
  // The thesis' squared residual (eq. 5.2) has the same minimiser.
  AccelCalibrationSettings sq;
  sq.squared_residual = true;
  const AccelCalibration c2 = calibrate_accel(readings(truth, random_directions(20, 3)), sq);
  EXPECT_LT((c2.model.scale - truth.scale).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AccelCalibration, ExactlyNinePosesSolveButHaveNoUncertainty) {
  const TriadErrorModel truth = some_accel_errors();
  // Nine directions spread over the sphere (random ones may be ill-conditioned).
  const std::vector<Vec3> nine = {Vec3(1, 0, 0),  Vec3(0, 1, 0),  Vec3(0, 0, 1),
                                  Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1),
                                  Vec3(1, 1, 0),  Vec3(0, 1, 1),  Vec3(1, 0, 1)};
  const AccelCalibration c = calibrate_accel(readings(truth, nine), {});
  EXPECT_LT((c.model.scale - truth.scale).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_TRUE(std::isnan(c.scale_sigma[0]));
}

TEST(AccelCalibration, SimulatedBmx055SequenceWithinTargetsAndHonestUncertainty) {
  forearm::test::CalibrationRecordSettings s;
  s.poses = 50;
  s.seed = 7;
  const auto rec = forearm::test::simulate_calibration(s);
  const StaticDetection d = detect_static_intervals(rec.samples, {}, 100.0);
  ASSERT_EQ(d.intervals.size(), 50u);
  std::vector<Vec3> means;
  for (const auto& iv : d.intervals) means.push_back(iv.mean_accel_m_s2);
  const AccelCalibration c = calibrate_accel(means, {});
  const TriadErrorModel& t = rec.truth.accel;
  // The targets (RMS over bench_calibration's seeds: misalignment 0.006°, scale 60 ppm, bias
  // 0.04 mg), with room for a single seed.
  const Vec3 mis(c.model.misalignment(0, 1) - t.misalignment(0, 1),
                 c.model.misalignment(0, 2) - t.misalignment(0, 2),
                 c.model.misalignment(1, 2) - t.misalignment(1, 2));
  const Vec3 scale = c.model.scale.cwiseQuotient(t.scale) - Vec3::Ones();
  const Vec3 bias = c.model.bias - rec.mean_accel_bias_m_s2;
  EXPECT_LT(rad_to_deg(mis.cwiseAbs().maxCoeff()), 0.012);
  EXPECT_LT(scale.cwiseAbs().maxCoeff(), 120e-6);
  EXPECT_LT(bias.cwiseAbs().maxCoeff() / kStandardGravity, 0.08e-3);
  // Errors versus 1σ: all within 4σ, and the σ not wildly pessimistic.
  double chi2 = 0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::fabs(scale[i]), 4 * c.scale_sigma[i]);
    EXPECT_LT(std::fabs(bias[i]), 4 * c.bias_sigma_m_s2[i]);
    EXPECT_LT(std::fabs(mis[i]), 4 * c.misalignment_sigma_rad[i]);
    chi2 += std::pow(scale[i] / c.scale_sigma[i], 2) + std::pow(bias[i] / c.bias_sigma_m_s2[i], 2);
  }
  EXPECT_GT(chi2, 0.2);  // 6 terms: < 0.2 would mean σ ~5× too large
  // Before calibration ~0.03 g; after, near the noise of the pose means.
  EXPECT_GT(accel_magnitude_mae({}, means, kStandardGravity) / kStandardGravity, 0.01);
  EXPECT_LT(accel_magnitude_mae(c.model, means, kStandardGravity) / kStandardGravity, 1.1e-4);
}

TEST(AccelCalibration, AWrongLocalGravityEndsUpInTheScaleFactors) {
  const TriadErrorModel truth = some_accel_errors();
  const double local_g = 9.7803;  // equator
  const auto r = readings(truth, random_directions(20, 3), local_g);
  AccelCalibrationSettings right;
  right.g = local_g;
  const AccelCalibration good = calibrate_accel(r, right);
  const AccelCalibration wrong = calibrate_accel(r, {});
  EXPECT_LT((good.model.scale - truth.scale).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(wrong.model.scale[0] / truth.scale[0], kStandardGravity / local_g, 1e-9);
  EXPECT_EQ(wrong.g, kStandardGravity);
}

TEST(AccelCalibration, TooFewPosesNamesWhatToAdd) {
  const auto r = readings(some_accel_errors(), random_directions(6, 1));
  try {
    calibrate_accel(r, {});
    FAIL() << "6 poses accepted";
  } catch (const CalibrationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("too few poses: 6"), std::string::npos) << m;
    EXPECT_NE(m.find("add poses pointing "), std::string::npos) << m;
  }
}

TEST(AccelCalibration, DegenerateSetsAreDetectedWithTheMissingDirections) {
  // 20 poses with gravity in the sensor's x-y plane only: z's scale, bias and misalignment
  // are not observable. The suggestions must point out of the plane.
  std::vector<Vec3> planar;
  for (int i = 0; i < 20; ++i) planar.push_back(Vec3(std::cos(0.3 * i), std::sin(0.3 * i), 0.0));
  const PoseSetCheck c = check_accel_poses(readings(some_accel_errors(), planar), {});
  EXPECT_FALSE(c.ok);
  EXPECT_LT(c.conditioning, 0.01);
  ASSERT_FALSE(c.suggested_up.empty());
  EXPECT_GT(std::fabs(c.suggested_up[0].z()), 0.5) << c.suggested_names[0];
  EXPECT_NE(c.message.find("poses too similar"), std::string::npos) << c.message;
  EXPECT_THROW(calibrate_accel(readings(some_accel_errors(), planar), {}), CalibrationError);

  // All poses within 25° of +z (a sensor only ever tilted a little).
  std::vector<Vec3> cap;
  for (const Vec3& d : random_directions(40, 9))
    cap.push_back((Vec3::UnitZ() + 0.4 * d).normalized());
  const PoseSetCheck k = check_accel_poses(readings(some_accel_errors(), cap), {});
  EXPECT_FALSE(k.ok) << k.conditioning;
  ASSERT_FALSE(k.suggested_up.empty());
  EXPECT_LT(k.suggested_up[0].z(), 0.5) << k.suggested_names[0];  // not more of the same

  // A good set passes; its coverage is high.
  const PoseSetCheck good =
      check_accel_poses(readings(some_accel_errors(), random_directions(50, 2)), {});
  EXPECT_TRUE(good.ok) << good.message;
  EXPECT_GT(good.conditioning, 0.05);
  EXPECT_GT(good.coverage, 0.9);
}

TEST(AccelCalibration, NonFiniteInputIsRefused) {
  auto r = readings(some_accel_errors(), random_directions(12, 1));
  r[4].y() = NAN;
  EXPECT_THROW(calibrate_accel(r, {}), CalibrationError);
}

// The error model of eq. 3.2-3.5: correct() undoes distort(), T_a is upper triangular, T_g has
// its six angles where eq. 3.4 puts them.
#include "calibration/sensor_error_model.hpp"

#include <gtest/gtest.h>

using namespace forearm;

TEST(SensorErrorModel, CorrectUndoesDistort) {
  TriadErrorModel m;
  m.misalignment = gyro_misalignment({0.01, -0.02, 0.015, 0.005, -0.01, 0.02});
  m.scale = Vec3(0.98, 1.02, 1.01);
  m.bias = Vec3(0.1, -0.2, 0.05);
  for (const Vec3& v : {Vec3(1, 2, 3), Vec3(-9.8, 0, 0.1), Vec3(0, 0, 0)}) {
    EXPECT_LT((correct(m, distort(m, v)) - v).norm(), 1e-12);
  }
  // The reading for a zero truth is the bias; a0 = T K (a_m − b) by hand for one value.
  EXPECT_LT((distort(m, Vec3::Zero()) - m.bias).norm(), 1e-15);
  const Vec3 am(1.0, 0.5, -0.25);
  const Vec3 d = am - m.bias;
  const Vec3 k(0.98 * d.x(), 1.02 * d.y(), 1.01 * d.z());
  const Vec3 by_hand(k.x() - 0.01 * k.y() - 0.02 * k.z(), 0.015 * k.x() + k.y() - 0.005 * k.z(),
                     0.01 * k.x() + 0.02 * k.y() + k.z());
  EXPECT_LT((correct(m, am) - by_hand).norm(), 1e-15);
}

TEST(SensorErrorModel, AccelMisalignmentIsUpperTriangular) {
  const Mat3 t = accel_misalignment(0.01, 0.02, 0.03);
  EXPECT_EQ(t(1, 0), 0.0);
  EXPECT_EQ(t(2, 0), 0.0);
  EXPECT_EQ(t(2, 1), 0.0);
  EXPECT_EQ(t(0, 1), -0.01);
  EXPECT_EQ(t(0, 2), 0.02);
  EXPECT_EQ(t(1, 2), -0.03);
  EXPECT_EQ(t.diagonal(), Vec3::Ones());
}

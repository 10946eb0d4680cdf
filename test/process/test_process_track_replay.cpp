// forearm-track --replay as a process: a CSV of simulated forearm motion in, the orientation,
// bias and set-points out, as fast as possible; bad use says what is wrong.
#include "support/orientation_sim_data.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace forearm;
using forearm::test::bin;
using forearm::test::run_command;
using forearm::test::TempDir;

namespace {

TEST(ProcessReplay, CsvInOrientationBiasAndSetpointsOut) {
  const test::SimRecord rec =
      test::record(test::calibrated_sim("thesis", 9, test::human_forearm_motion(60.0, 9)), 60.0);
  TempDir dir("process-replay");
  const std::string in = dir.path() + "/session.csv", out = dir.path() + "/orientation.csv";
  {
    std::FILE* f = std::fopen(in.c_str(), "w");
    std::fprintf(f, "t,ax,ay,az,gx,gy,gz\n");
    for (const ImuSample& s : rec.samples) {
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.device_time_us * 1e-6,
                   s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z(), s.gyro_rad_s.x(),
                   s.gyro_rad_s.y(), s.gyro_rad_s.z());
    }
    std::fclose(f);
  }
  const auto r =
      run_command({bin("forearm-track"), "--filter", "mahony", "--replay", in, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("replayed 6001 samples"), std::string::npos) << r.out;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line.rfind("t,qw,qx,qy,qz,", 0), 0u) << line;
  std::vector<Quat> q;
  std::vector<double> bias_x;
  int active_rows = 0;
  while (std::getline(f, line)) {
    double t, w, x, y, z, bx, by, bz, p1, p2;
    int still, active;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%lf,%d", &t, &w, &x,
                          &y, &z, &bx, &by, &bz, &still, &p1, &p2, &active),
              12)
        << line;
    q.emplace_back(w, x, y, z);
    bias_x.push_back(bx);
    active_rows += active;
  }
  ASSERT_EQ(q.size(), rec.samples.size());
  EXPECT_EQ(active_rows, int(rec.samples.size()) - 200);  // activated 2 s after the first sample
  // The bias found at the start-up rest, and a 5-s relative orientation close to the truth.
  EXPECT_NEAR(bias_x.back(), rec.truth.back().gyro_bias_rad_s.x(), deg_to_rad(0.01));
  const size_t a = q.size() - 501, b = q.size() - 1;
  const Quat rel_true = rec.truth[a].q_ns.conjugate() * rec.truth[b].q_ns;
  EXPECT_LT(rad_to_deg(angle_between(q[a].conjugate() * q[b], rel_true)), 0.1);
}

TEST(ProcessReplay, OutIsRequiredAndUnknownFiltersAreRefused) {
  TempDir dir("process-replay-bad");
  const std::string in = dir.path() + "/x.csv";
  std::ofstream(in) << "t,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,0\n";
  auto r = run_command({bin("forearm-track"), "--replay", in});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = run_command(
      {bin("forearm-track"), "--filter", "kalman", "--replay", in, "--out", dir.path() + "/o.csv"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("kalman"), std::string::npos) << r.err;
}

}  // namespace

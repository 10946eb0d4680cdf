// forearm-track --replay's driver: the offline replay of a CSV and of an lcm-logger log gives the
// orientation, bias and set-points the live tracker (Tracker fed the same samples, as the node
// feeds it) gives, sample for sample, gaps included; and the orientation is the true one.
#include "support/orientation_sim_data.hpp"
#include "support/run_command.hpp"
#include "tracker/offline_replay.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace forearm;
using forearm::test::TempDir;

namespace {

// The record with 30 samples missing in the middle (a gap the tracker does not bridge: 0.31 s).
std::vector<ImuSample> samples_with_gap(const test::SimRecord& r) {
  std::vector<ImuSample> v;
  for (size_t k = 0; k < r.samples.size(); ++k) {
    if (k < 1000 || k >= 1030) v.push_back(r.samples[k]);
  }
  return v;
}

void write_csv(const std::string& path, const std::vector<ImuSample>& v) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "t,ax,ay,az,gx,gy,gz\n");
  for (const ImuSample& s : v) {
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.device_time_us * 1e-6,
                 s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z(), s.gyro_rad_s.x(),
                 s.gyro_rad_s.y(), s.gyro_rad_s.z());
  }
  std::fclose(f);
}

void write_lcm_log(const std::string& path, const std::vector<ImuSample>& v) {
  lcm::LogFile log(path, "w");
  for (size_t i = 0; i < v.size(); ++i) {
    imu_sample_t m{};
    m.seq = int64_t(i);
    m.device_time_us = v[i].device_time_us;
    m.device_counter = v[i].counter;
    for (int a = 0; a < 3; ++a) {
      m.accel_m_s2[a] = v[i].accel_m_s2[a];
      m.gyro_rad_s[a] = v[i].gyro_rad_s[a];
    }
    if (i > 0 && v[i].counter != v[i - 1].counter + 1) m.flags |= imu_sample_t::FLAG_GAP_BEFORE;
    std::vector<uint8_t> buf(m.getEncodedSize());
    m.encode(buf.data(), 0, int(buf.size()));
    lcm::LogEvent e{};
    e.eventnum = int64_t(i);
    e.timestamp = m.device_time_us;
    e.channel = "IMU";
    e.datalen = int32_t(buf.size());
    e.data = buf.data();
    log.writeEvent(&e);
  }
}

struct Row {
  double t;
  Quat q;
  Vec3 bias;
  int still;
  Vec2 phi;
  int active;
};

std::vector<Row> read_output(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(
      line,
      "t,qw,qx,qy,qz,bias_gx_rad_s,bias_gy_rad_s,bias_gz_rad_s,still,phi1_rad,phi2_rad,active");
  std::vector<Row> rows;
  while (std::getline(f, line)) {
    Row r;
    double w, x, y, z;
    std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%lf,%d", &r.t, &w, &x, &y, &z,
                &r.bias.x(), &r.bias.y(), &r.bias.z(), &r.still, &r.phi.x(), &r.phi.y(), &r.active);
    r.q = Quat(w, x, y, z);
    rows.push_back(r);
  }
  return rows;
}

TEST(OfflineReplay, CsvAndLcmLogReproduceTheLiveTrackerSampleForSample) {
  const test::SimRecord rec =
      test::record(test::calibrated_sim("bmx055", 8, test::human_forearm_motion(30.0, 8)), 30.0);
  const std::vector<ImuSample> v = samples_with_gap(rec);
  TempDir dir("replay");
  write_csv(dir.path() + "/in.csv", v);
  write_lcm_log(dir.path() + "/in.lcmlog", v);
  for (Filter kind : {Filter::kEuler, Filter::kEkf}) {
    TrackerSettings ts;
    ts.filter = kind;
    ts.q_sb = rec.truth[0].q_sb;
    // The live tracker: the node hands it each sample with its sequence number and arrival time.
    Tracker live(ts);
    std::vector<TrackerOutput> expected;
    std::vector<Vec3> expected_bias;
    std::vector<bool> expected_active;  // after the sample (and an activation at it)
    for (size_t i = 0; i < v.size(); ++i) {
      expected.push_back(live.on_imu(v[i], int64_t(i), v[i].device_time_us * 1e-6));
      if (i == 200) live.activate("test");  // 2 s after the first sample, like the replay's default
      expected_bias.push_back(live.estimation().bias_rad_s);
      expected_active.push_back(live.control_active());
    }
    for (const char* input : {"/in.csv", "/in.lcmlog"}) {
      OfflineReplaySettings s;
      s.input = dir.path() + input;
      s.output = dir.path() + "/out.csv";
      s.tracker = ts;
      const OfflineReplayReport rep = run_offline_replay(s);
      EXPECT_EQ(rep.samples, int64_t(v.size()));
      EXPECT_EQ(rep.restarts, 2) << "the first sample and the one after the gap";
      const std::vector<Row> rows = read_output(s.output);
      ASSERT_EQ(rows.size(), v.size()) << input;
      double worst_q = 0, worst_phi = 0, worst_bias = 0;
      for (size_t i = 0; i < v.size(); ++i) {
        worst_q = std::max(worst_q, angle_between(rows[i].q, expected[i].q_ns));
        worst_phi = std::max(worst_phi, (rows[i].phi - expected[i].phi_rad).cwiseAbs().maxCoeff());
        worst_bias = std::max(worst_bias, (rows[i].bias - expected_bias[i]).cwiseAbs().maxCoeff());
        EXPECT_EQ(rows[i].active, expected_active[i] ? 1 : 0) << i;
      }
      EXPECT_LT(worst_q, 1e-9) << filter_name(kind) << input;
      EXPECT_LT(worst_phi, 1e-7) << filter_name(kind) << input;
      EXPECT_LT(worst_bias, 1e-9) << filter_name(kind) << input;
      // And the same code tracks the truth: the relative orientation over the last 5 s.
      const size_t a = v.size() - 501, b = v.size() - 1;
      const Quat rel_true = rec.truth[a + 30].q_ns.conjugate() * rec.truth[b + 30].q_ns;
      EXPECT_LT(rad_to_deg(angle_between(rows[a].q.conjugate() * rows[b].q, rel_true)), 0.3)
          << filter_name(kind) << input;
    }
  }
}

TEST(OfflineReplay, RefusesInputWithoutTheNeededColumns) {
  TempDir dir("replay-bad");
  {
    std::ofstream f(dir.path() + "/in.csv");
    f << "t,gx,gy,gz\n0,0,0,0\n0.01,0,0,0\n0.02,0,0,0\n";
  }
  OfflineReplaySettings s;
  s.input = dir.path() + "/in.csv";
  s.output = dir.path() + "/out.csv";
  try {
    run_offline_replay(s);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ax_m_s2"), std::string::npos) << e.what();
  }
}

}  // namespace

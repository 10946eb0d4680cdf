// forearm-allan's report as plain functions: noise.json's unit conversions and skipped sections,
// the CSV files' rows, and the summary, on a hand-made analysis result whose numbers are known.

#include "noise/noise_report.hpp"
#include "common/quaternion.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

using namespace forearm;
using forearm::test::TempDir;

namespace {

// One axis with a two-point curve and the given random-walk value (found when > 0).
AxisNoise axis(int column, double random_walk) {
  AxisNoise a;
  a.column = column;
  for (int k = 0; k < 2; ++k) {
    AllanPoint p;
    p.m = 1 << k;
    p.tau_s = 0.01 * p.m;
    p.n_terms = 1000 - p.m;
    a.curve.push_back(p);
    AllanInterval iv;
    iv.adev = 0.1 / (k + 1);
    iv.lo = iv.adev * 0.9;
    iv.hi = iv.adev * 1.1;
    a.intervals.push_back(iv);
  }
  if (random_walk > 0) {
    a.terms.random_walk.found = true;
    a.terms.random_walk.value = random_walk;
    a.terms.random_walk.range = {0.01, 0.02};
    a.terms.random_walk.points = 2;
  } else {
    a.terms.random_walk.note = "no -1/2 slope";
  }
  a.terms.adev_min = 0.05;
  a.terms.bias_instability = 0.05 / 0.664;
  a.terms.tau_at_min_s = 0.02;
  a.terms.rate_random_walk.note = "no +1/2 slope";
  return a;
}

NoiseReport report() {
  NoiseReport r;
  r.input = "static.csv";
  r.format = RecordFormat::kCsv;
  r.samples = 1000;
  r.rate_hz = 100.0;
  r.present[kColTime] = r.present[kColAz] = r.present[kColGx] = true;
  r.axes = {axis(kColAz, 2e-3), axis(kColGx, 1e-3)};
  r.drift_note = "record too short for one drift stream";
  r.position_note = "needs three gyro and three accelerometer axes";
  return r;
}

int count_lines(const std::string& path) {
  std::ifstream f(path);
  int n = 0;
  for (std::string line; std::getline(f, line);) ++n;
  return n;
}

}  // namespace

TEST(NoiseReport, JsonConvertsTheTermsToThePeoplesUnits) {
  const nlohmann::json j = noise_report_json(report());
  EXPECT_EQ(j["input"]["format"], "csv");
  EXPECT_DOUBLE_EQ(j["input"]["duration_s"].get<double>(), 10.0);
  EXPECT_EQ(j["allan"]["tau_points"], 2);
  EXPECT_EQ(j["allan"]["mode"], "overlapping (NIST SP 1065)");
  ASSERT_EQ(j["axes"].size(), 2u);
  const auto& az = j["axes"][0];
  EXPECT_EQ(az["axis"], "az");
  EXPECT_EQ(az["sensor"], "accelerometer");
  EXPECT_DOUBLE_EQ(az["velocity_random_walk"]["vrw_m_s_per_sqrt_h"].get<double>(), 2e-3 * 60.0);
  const auto& gx = j["axes"][1];
  EXPECT_EQ(gx["sensor"], "gyro");
  // rad/√s to °/√h: × 180/π × √3600.
  EXPECT_NEAR(gx["angular_random_walk"]["arw_deg_per_sqrt_h"].get<double>(),
              1e-3 * 180.0 / kPi * 60.0, 1e-12);
  EXPECT_NEAR(gx["bias_instability"]["b_ieee952_deg_h"].get<double>(),
              0.05 / 0.664 * 180.0 / kPi * 3600.0, 1e-9);
  EXPECT_TRUE(gx["rate_random_walk"]["rrw_rad_s_per_sqrt_s"].is_null());
  EXPECT_EQ(gx["rate_random_walk"]["fit_note"], "no +1/2 slope");
  EXPECT_EQ(j["drift_verification"]["skipped"], "record too short for one drift stream");
  EXPECT_EQ(j["position_error_propagation"]["skipped"],
            "needs three gyro and three accelerometer axes");
  EXPECT_FALSE(j.contains("temperature_bias"));
  EXPECT_FALSE(j.contains("plots"));
}

TEST(NoiseReport, NonOverlappingModeIsNamed) {
  NoiseReport r = report();
  r.settings.allan.mode = AllanMode::kNonOverlapping;
  EXPECT_EQ(noise_report_json(r)["allan"]["mode"], "non-overlapping (thesis eq. 3.18)");
}

TEST(NoiseReport, CsvFilesHoldOneRowPerAxisAndTau) {
  TempDir dir("noise_report");
  write_noise_csv_files(dir.path(), report());
  EXPECT_EQ(count_lines(dir.path() + "/adev.csv"), 1 + 2 * 2);
  std::ifstream f(dir.path() + "/adev.csv");
  std::string header, first;
  std::getline(f, header);
  std::getline(f, first);
  EXPECT_EQ(header, "axis,tau_s,m,adev,ci_lo,ci_hi,n,edf,noise_type,noise_id,error_eq319");
  EXPECT_EQ(first.substr(0, first.find(',')), "az");
  // Nothing for what the report does not have.
  EXPECT_FALSE(std::ifstream(dir.path() + "/drift.csv").good());
  EXPECT_FALSE(std::ifstream(dir.path() + "/position_paths.csv").good());
  EXPECT_FALSE(std::ifstream(dir.path() + "/temperature.csv").good());
}

TEST(NoiseReport, CsvFilesNameAnUnwritableFolder) {
  try {
    write_noise_csv_files("/nonexistent/forearm", report());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/forearm/adev.csv"), std::string::npos)
        << e.what();
  }
}

TEST(NoiseReport, SummaryHasOneLinePerAxisAndTheSkippedSteps) {
  const std::string s = noise_report_summary(report(), 1.25, "off", "/tmp/out");
  EXPECT_NE(s.find("forearm-allan: static.csv: 1000 samples at 100 Hz (10.0 s), 2 axes, "
                   "overlapping ADEV on 2 tau"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("  gx  ARW 0.001 rad/sqrt(s)"), std::string::npos) << s;
  EXPECT_NE(s.find("  az  VRW 0.002 m/s/sqrt(s)"), std::string::npos) << s;
  EXPECT_NE(s.find("drift verification skipped: record too short"), std::string::npos) << s;
  EXPECT_NE(s.find("  plots: off\n  output: /tmp/out\n"), std::string::npos) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1 + 2 + 1 + 1 + 2);
}

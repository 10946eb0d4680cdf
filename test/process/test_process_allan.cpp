// forearm-allan as a user runs it: CSV, raw float64 and lcm-logger input of the same synthetic
// static record give the same ADEV; the output folder has the promised files and fields; the
// identified ARW/VRW match the generator; bad input fails with one line naming file, line and
// field, and a non-zero exit.

#include "noise/noise_processes.hpp"
#include "support/run_command.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace forearm;
using forearm::test::bin;
using forearm::test::run_command;
using forearm::test::TempDir;

namespace {

constexpr double kRate = 100.0;
constexpr double kArw = 1e-3, kVrw = 2e-3;

// rows of t, ax, ay, az, gx, gy, gz
std::vector<std::array<double, 7>> make_rows(int64_t n) {
  NoiseRng rng = make_noise_rng(99);
  std::vector<std::array<double, 7>> rows(n);
  const double sa = kVrw * std::sqrt(kRate), sg = kArw * std::sqrt(kRate);
  for (int64_t i = 0; i < n; ++i) {
    rows[i][0] = i / kRate;
    for (int a = 0; a < 3; ++a) rows[i][1 + a] = (a == 2 ? 9.81 : 0.0) + sa * next_normal(rng);
    for (int a = 0; a < 3; ++a) rows[i][4 + a] = 0.01 + sg * next_normal(rng);
  }
  return rows;
}

void write_csv(const std::string& path, const std::vector<std::array<double, 7>>& rows) {
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz\n";
  f.precision(17);
  for (const auto& r : rows)
    f << r[0] << ',' << r[1] << ',' << r[2] << ',' << r[3] << ',' << r[4] << ',' << r[5] << ','
      << r[6] << '\n';
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST(ProcessAllan, CsvRawAndLcmLogGiveTheSameResult) {
  TempDir dir("allan");
  const auto rows = make_rows(60000);  // 10 min: 119 drift streams of 5 s
  write_csv(dir.path() + "/r.csv", rows);
  {
    std::ofstream f(dir.path() + "/r.f64", std::ios::binary);
    for (const auto& r : rows) f.write(reinterpret_cast<const char*>(r.data()), sizeof(double) * 7);
  }
  {
    lcm::LogFile log(dir.path() + "/r.lcmlog", "w");
    for (size_t i = 0; i < rows.size(); ++i) {
      imu_sample_t m{};
      m.seq = i;
      m.device_time_us = static_cast<int64_t>(i) * 10000;
      for (int a = 0; a < 3; ++a) {
        m.accel_m_s2[a] = rows[i][1 + a];
        m.gyro_rad_s[a] = rows[i][4 + a];
      }
      std::vector<uint8_t> buf(m.getEncodedSize());
      m.encode(buf.data(), 0, buf.size());
      lcm::LogEvent e{};
      e.eventnum = i;
      e.timestamp = m.device_time_us;
      e.channel = i % 7 == 3 ? "OTHER" : "IMU";  // other channels are skipped...
      e.datalen = buf.size();
      e.data = buf.data();
      log.writeEvent(&e);
      if (e.channel == "OTHER") {  // ...so write this sample again on IMU
        e.channel = "IMU";
        log.writeEvent(&e);
      }
    }
  }
  std::string adev[3];
  const char* inputs[] = {"/r.csv", "/r.f64", "/r.lcmlog"};
  for (int k = 0; k < 3; ++k) {
    const std::string out = dir.path() + "/out" + std::to_string(k);
    std::vector<std::string> argv = {bin("forearm-allan"),
                                     dir.path() + inputs[k],
                                     "--out",
                                     out,
                                     "--taus",
                                     "octave",
                                     "--plots",
                                     "off"};
    if (k == 1) argv.insert(argv.end(), {"--columns", "7"});
    const auto r = run_command(argv);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("60000 samples at 100 Hz"), std::string::npos) << r.out;
    adev[k] = read(out + "/adev.csv");
    ASSERT_EQ(first_line(adev[k]),
              "axis,tau_s,m,adev,ci_lo,ci_hi,n,edf,noise_type,noise_id,error_eq319");
    const auto j = nlohmann::json::parse(read(out + "/noise.json"));
    ASSERT_EQ(j["axes"].size(), 6u);
    for (const auto& a : j["axes"]) {
      if (a["sensor"] == "gyro") {
        EXPECT_NEAR(a["angular_random_walk"]["arw_rad_per_sqrt_s"].get<double>() / kArw, 1.0, 0.03)
            << a["axis"];
        EXPECT_TRUE(a["bias_instability"].contains("b_ieee952_rad_s"));
        EXPECT_TRUE(a["bias_instability"].contains("adev_min_rad_s"));
      } else {
        EXPECT_NEAR(a["velocity_random_walk"]["vrw_m_s_per_sqrt_s"].get<double>() / kVrw, 1.0, 0.03)
            << a["axis"];
      }
    }
    EXPECT_EQ(j["drift_verification"]["streams"], 119);
    const double ratio = j["drift_verification"]["angle"]["x"]["ratio_observed_over_predicted"];
    EXPECT_NEAR(ratio, std::sqrt(2.0), 0.3);  // preceding-bin bias: √2 × eq. 5.4 at 5 s
    EXPECT_EQ(j["position_error_propagation"]["two_sigma_at_end_m"].size(), 3u);
    EXPECT_NE(read(out + "/drift.csv").find("angle_rad,x,5,"), std::string::npos);
    EXPECT_NE(read(out + "/position_paths.csv").find("path,t_s,x_m,y_m,z_m"), std::string::npos);
  }
  // The CSV holds 17 significant digits, so the three inputs carry the same numbers.
  EXPECT_EQ(adev[0], adev[1]);
  EXPECT_EQ(adev[0], adev[2]);
}

TEST(ProcessAllan, BadInputNamesFileLineAndField) {
  TempDir dir("allan_bad");
  auto rows = make_rows(3000);
  auto run_err = [&](std::vector<std::string> extra, const std::string& input) {
    std::vector<std::string> argv = {bin("forearm-allan"), input,     "--out",
                                     dir.path() + "/o",    "--plots", "off"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_command(argv);
    EXPECT_NE(r.exit_code, 0) << input;
    return r.err;
  };
  {  // NaN on data line 11 (file line 12), field gy
    auto bad = rows;
    bad[10][5] = NAN;
    write_csv(dir.path() + "/nan.csv", bad);
    const std::string err = run_err({}, dir.path() + "/nan.csv");
    EXPECT_NE(err.find("nan.csv:12: field 'gy' is NaN"), std::string::npos) << err;
  }
  {  // a gap: 5 samples missing after row 100
    auto bad = rows;
    bad.erase(bad.begin() + 100, bad.begin() + 105);
    write_csv(dir.path() + "/gap.csv", bad);
    const std::string err = run_err({}, dir.path() + "/gap.csv");
    EXPECT_NE(err.find("gap.csv:102: gap in timestamps"), std::string::npos) << err;
  }
  {
    std::ofstream(dir.path() + "/cols.csv") << "t,ax,foo\n0,1,2\n";
    const std::string err = run_err({}, dir.path() + "/cols.csv");
    EXPECT_NE(err.find("unknown column 'foo'"), std::string::npos) << err;
  }
  write_csv(dir.path() + "/ok.csv", rows);  // 30 s
  {
    const std::string err = run_err({"--taus", "list:0.1,20"}, dir.path() + "/ok.csv");
    EXPECT_NE(err.find("record too short for tau 20 s"), std::string::npos) << err;
  }
  {
    std::ofstream f(dir.path() + "/raw.f64", std::ios::binary);
    for (const auto& r : rows) f.write(reinterpret_cast<const char*>(&r[1]), sizeof(double) * 6);
    f.close();
    std::string err = run_err({"--columns", "6"}, dir.path() + "/raw.f64");
    EXPECT_NE(err.find("give the sample rate (--rate HZ)"), std::string::npos) << err;
    err = run_err({"--columns", "7", "--names", "t,ax,ay,az,gx,gy,gz"}, dir.path() + "/raw.f64");
    EXPECT_NE(err.find("not a whole number of rows"), std::string::npos) << err;
  }
  {
    const std::string err = run_err({}, dir.path() + "/missing.csv");
    EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  }
}

TEST(ProcessAllan, HelpHasAnExample) {
  const auto r = run_command({bin("forearm-allan"), "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("forearm-allan imu.f64 --columns 6 --rate 100"), std::string::npos) << r.out;
}

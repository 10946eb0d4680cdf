// forearm-calibrate as a user runs it: a CSV (and an lcm-logger log) of a simulated calibration
// sequence in, a calibration file and a summary out, with the promised fields and values close
// to the simulator's truth; progress on stderr; bad input fails with one line and a non-zero exit.

#include "calibration/calibration_file.hpp"
#include "support/calibration_data.hpp"
#include "support/run_command.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace forearm;
using forearm::test::bin;
using forearm::test::run_command;
using forearm::test::TempDir;
using json = nlohmann::json;

namespace {

void write_csv(const std::string& path, const std::vector<ImuSample>& samples) {
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz\n";
  f.precision(17);
  for (const auto& s : samples) {
    f << s.device_time_us * 1e-6 << ',' << s.accel_m_s2.x() << ',' << s.accel_m_s2.y() << ','
      << s.accel_m_s2.z() << ',' << s.gyro_rad_s.x() << ',' << s.gyro_rad_s.y() << ','
      << s.gyro_rad_s.z() << '\n';
  }
}

void write_lcm_log(const std::string& path, const std::vector<ImuSample>& samples,
                   const std::string& serial) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (size_t i = 0; i < samples.size(); ++i) {
    imu_sample_t m{};
    m.utime = samples[i].device_time_us;
    m.seq = static_cast<int64_t>(i);
    m.device_time_us = samples[i].device_time_us;
    m.device_counter = static_cast<int64_t>(i);
    m.device_id = serial;
    for (int k = 0; k < 3; ++k) {
      m.gyro_rad_s[k] = samples[i].gyro_rad_s[k];
      m.accel_m_s2[k] = samples[i].accel_m_s2[k];
    }
    std::vector<uint8_t> buf(m.getEncodedSize());
    m.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent e;
    e.eventnum = static_cast<int64_t>(i);
    e.timestamp = m.utime;
    e.channel = "IMU";
    e.datalen = static_cast<int32_t>(buf.size());
    e.data = buf.data();
    ASSERT_EQ(log.writeEvent(&e), 0);
  }
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

json read_json(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

}  // namespace

TEST(ProcessCalibrate, CsvToCalibrationFileAndSummary) {
  TempDir dir("calibrate_csv");
  forearm::test::CalibrationRecordSettings s;
  s.poses = 30;
  s.seed = 21;
  const auto rec = forearm::test::simulate_calibration(s);
  const std::string csv = dir.path() + "/cal.csv", out = dir.path() + "/calib.json",
                    sum = dir.path() + "/summary.json";
  write_csv(csv, rec.samples);
  const auto r = run_command({bin("forearm-calibrate"), csv, "--g", "9.80665", "--out", out,
                              "--summary", sum, "--serial", "SIM-21"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("forearm-calibrate: reading"), std::string::npos);  // progress
  EXPECT_NE(r.err.find("static poses"), std::string::npos);
  EXPECT_NE(r.out.find("g used: 9.806650"), std::string::npos) << r.out;

  const json j = read_json(sum);
  EXPECT_EQ(j["g_m_s2"], 9.80665);
  EXPECT_EQ(j["static_detection"]["intervals_found"], 30);
  EXPECT_EQ(j["static_detection"]["intervals"].size(), 30u);
  for (const char* triad : {"accel", "gyro"}) {
    ASSERT_TRUE(j.contains(triad));
    ASSERT_EQ(j[triad]["T"].size(), 3u);
    ASSERT_EQ(j[triad]["T"][0].size(), 3u);
    ASSERT_EQ(j[triad]["K"].size(), 3u);
    ASSERT_EQ(j[triad]["b"].size(), 3u);
    EXPECT_TRUE(j[triad].contains("uncertainty_1sigma"));
    EXPECT_TRUE(j[triad].contains("held_out"));
  }
  // Values against the truth (a 30-pose seed: generous bounds, the bench measures the figures).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["accel"]["K"][i].get<double>(), rec.truth.accel.scale[i], 2e-4);
    EXPECT_NEAR(j["accel"]["b"][i].get<double>(), rec.mean_accel_bias_m_s2[i], 2e-3);
    EXPECT_NEAR(j["gyro"]["K"][i].get<double>(), rec.truth.gyro.scale[i], 5e-4);
    EXPECT_NEAR(j["gyro"]["b"][i].get<double>(), rec.mean_gyro_bias_rad_s[i], deg_to_rad(0.01));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(j["accel"]["T"][i][k].get<double>(), rec.truth.accel.misalignment(i, k),
                  deg_to_rad(0.02));
      EXPECT_NEAR(j["gyro"]["T"][i][k].get<double>(), rec.truth.gyro.misalignment(i, k),
                  deg_to_rad(0.03));
    }
  }
  EXPECT_LT(j["accel"]["held_out"]["mae_after_g"].get<double>(), 2e-4);
  EXPECT_GT(j["accel"]["held_out"]["mae_before_g"].get<double>(), 0.01);
  EXPECT_LT(j["gyro"]["held_out"]["direction_rms_after_deg"].get<double>(),
            j["gyro"]["held_out"]["direction_rms_bias_only_deg"].get<double>());

  // The calibration file loads and holds the same model.
  const ImuCalibration cal = load_calibration_file(out);
  EXPECT_EQ(cal.device_serial, "SIM-21");
  EXPECT_EQ(cal.poses, 30);
  EXPECT_EQ(cal.accel.scale[1], j["accel"]["K"][1].get<double>());
  EXPECT_EQ(cal.g_m_s2, 9.80665);
}

TEST(ProcessCalibrate, LcmLogInputTakesTheSerialFromTheLog) {
  TempDir dir("calibrate_lcm");
  forearm::test::CalibrationRecordSettings s;
  s.poses = 12;
  s.seed = 22;
  const auto rec = forearm::test::simulate_calibration(s);
  const std::string log = dir.path() + "/cal.lcmlog", out = dir.path() + "/calib.json";
  write_lcm_log(log, rec.samples, "sim:22");
  const auto r = run_command({bin("forearm-calibrate"), log, "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(load_calibration_file(out).device_serial, "sim:22");
}

TEST(ProcessCalibrate, ClearErrors) {
  TempDir dir("calibrate_err");
  const auto help = run_command({bin("forearm-calibrate"), "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Example:"), std::string::npos);

  // NaN in the input: file, line and field.
  forearm::test::CalibrationRecordSettings s;
  s.poses = 5;
  auto rec = forearm::test::simulate_calibration(s);
  const std::string csv = dir.path() + "/few.csv";
  write_csv(csv, rec.samples);
  auto r = run_command({bin("forearm-calibrate"), csv});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("forearm-calibrate: error: too few poses: 5 static poses"),
            std::string::npos)
      << r.err;

  rec.samples[7].accel_m_s2.x() = NAN;
  const std::string nan_csv = dir.path() + "/nan.csv";
  write_csv(nan_csv, rec.samples);
  r = run_command({bin("forearm-calibrate"), nan_csv});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(nan_csv + ":9: field 'ax' is NaN"), std::string::npos) << r.err;

  // Only rotation about the vertical: every pose sees gravity along the same sensor axis.
  MotionScript m;
  double t = 0;
  for (int i = 0; i < 12; ++i) {
    m.keyframes.push_back({t, deg_to_rad(30.0 * i), 0.0, 0.0});
    t += 2.0;
    m.keyframes.push_back({t, deg_to_rad(30.0 * i), 0.0, 0.0});
    t += 1.5;
  }
  forearm::test::CalibrationRecordSettings flat;
  flat.motion = m;
  const std::string flat_csv = dir.path() + "/flat.csv";
  write_csv(flat_csv, forearm::test::simulate_calibration(flat).samples);
  r = run_command({bin("forearm-calibrate"), flat_csv, "--quiet"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("poses too similar: 12 poses"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("add poses pointing"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;

  // No static intervals: continuous movement.
  ForearmLikeSettings f;
  f.duration_s = 20;
  f.initial_rest_s = 0;
  f.rest_min_s = f.rest_max_s = 0;
  f.submovement_min_s = 0.3;
  f.submovement_max_s = 0.6;
  forearm::test::CalibrationRecordSettings moving;
  moving.motion = forearm_like_motion(f);
  const std::string moving_csv = dir.path() + "/moving.csv";
  write_csv(moving_csv, forearm::test::simulate_calibration(moving).samples);
  r = run_command({bin("forearm-calibrate"), moving_csv, "--quiet"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no static intervals found"), std::string::npos) << r.err;

  // Missing file, bad option value.
  r = run_command({bin("forearm-calibrate"), dir.path() + "/nope.csv", "--quiet"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(first_line(r.err).find("cannot open"), std::string::npos) << r.err;
  r = run_command({bin("forearm-calibrate"), csv, "--g", "3"});
  EXPECT_NE(r.exit_code, 0);
}

// The calibration file: a full round trip keeps every value; unknown figures survive as null;
// bad files fail with the file and the field named; a newer version is refused.

#include "calibration/calibration_file.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace forearm;
using json = nlohmann::json;

namespace {

ImuCalibration example() {
  ImuCalibration c;
  c.device_serial = "BMX055-0042";
  c.created_utc = "2026-01-02T03:04:05Z";
  c.source = "session.lcmlog";
  c.g_m_s2 = 9.8094;
  c.accel.misalignment = accel_misalignment(0.01, -0.02, 0.015);
  c.accel.scale = Vec3(1.01, 0.99, 1.002);
  c.accel.bias = Vec3(0.2, -0.1, 0.3);
  c.gyro.misalignment = gyro_misalignment({0.01, 0.02, -0.03, 0.004, 0.005, -0.006});
  c.gyro.scale = Vec3(0.98, 1.02, 1.01);
  c.gyro.bias = Vec3(0.004, -0.005, 0.006);
  c.poses = 50;
  c.transitions = 49;
  c.accel_scale_sigma = Vec3(1e-5, 2e-5, 3e-5);
  c.accel_mae_after_m_s2 = 8e-4;
  c.gyro_misalignment_sigma_rad = {1e-5, 2e-5, 3e-5, 4e-5, 5e-5, 6e-5};
  c.temperature.present = true;
  c.temperature.reference_c = 24.5;
  c.temperature.order = 3;
  c.temperature.span_c = 70;
  c.temperature.accel_m_s2 = {Vec3(1e-3, 2e-3, 3e-3), Vec3(1e-5, 2e-5, 3e-5),
                              Vec3(1e-7, 2e-7, 3e-7)};
  c.temperature.gyro_rad_s = {Vec3(1e-4, 2e-4, 3e-4), Vec3(1e-6, 2e-6, 3e-6),
                              Vec3(1e-8, 2e-8, 3e-8)};
  return c;
}

std::string load_error(const std::string& path, const std::string& text) {
  {
    std::ofstream f(path);
    f << text;
  }
  try {
    load_calibration_file(path);
  } catch (const CalibrationFileError& e) {
    return e.what();
  }
  return "(loaded)";
}

}  // namespace

TEST(CalibrationFile, RoundTrip) {
  forearm::test::TempDir dir("calib_file");
  const std::string path = dir.path() + "/calib.json";
  const ImuCalibration c = example();
  save_calibration_file(path, c);
  const ImuCalibration r = load_calibration_file(path);
  EXPECT_EQ(r.device_serial, c.device_serial);
  EXPECT_EQ(r.created_utc, c.created_utc);
  EXPECT_EQ(r.g_m_s2, c.g_m_s2);
  EXPECT_EQ(r.accel.misalignment, c.accel.misalignment);
  EXPECT_EQ(r.accel.scale, c.accel.scale);
  EXPECT_EQ(r.accel.bias, c.accel.bias);
  EXPECT_EQ(r.gyro.misalignment, c.gyro.misalignment);
  EXPECT_EQ(r.gyro.scale, c.gyro.scale);
  EXPECT_EQ(r.gyro.bias, c.gyro.bias);
  EXPECT_EQ(r.poses, 50);
  EXPECT_EQ(r.accel_scale_sigma, c.accel_scale_sigma);
  EXPECT_NEAR(r.gyro_misalignment_sigma_rad[5], 6e-5, 1e-18);
  EXPECT_TRUE(std::isnan(r.accel_mae_before_m_s2));  // unknown stays unknown
  EXPECT_EQ(r.accel_mae_after_m_s2, 8e-4);
  EXPECT_TRUE(r.temperature.present);
  EXPECT_EQ(r.temperature.reference_c, 24.5);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.temperature.accel_m_s2[i], c.temperature.accel_m_s2[i]);
    EXPECT_EQ(r.temperature.gyro_rad_s[i], c.temperature.gyro_rad_s[i]);
  }
  // Units are in the field names; T is nested rows.
  std::ifstream f(path);
  const json j = json::parse(f);
  EXPECT_EQ(j["version"], kCalibrationFileVersion);
  EXPECT_TRUE(j["accel"].contains("b_m_s2"));
  EXPECT_TRUE(j["gyro"].contains("b_rad_s"));
  EXPECT_EQ(j["accel"]["T"][1][2], c.accel.misalignment(1, 2));
  EXPECT_NEAR(j["accel"]["misalignment_deg"]["alpha_zx"].get<double>(), rad_to_deg(0.015), 1e-12);
  // Without a temperature model.
  ImuCalibration plain = example();
  plain.temperature = {};
  save_calibration_file(path, plain);
  EXPECT_FALSE(load_calibration_file(path).temperature.present);
}

TEST(CalibrationFile, ErrorsNameTheFileAndTheField) {
  forearm::test::TempDir dir("calib_file_err");
  const std::string path = dir.path() + "/c.json";
  json good = calibration_to_json(example());
  auto with = [&](auto edit) {
    json j = good;
    edit(j);
    return load_error(path, j.dump());
  };
  EXPECT_NE(load_error(path, "{not json").find(path + ": not valid JSON"), std::string::npos);
  std::string e = with([](json& j) { j["accel"]["T"][1] = json::array({0, 1}); });
  EXPECT_EQ(e, path + ": accel.T: expected 3 rows of 3 numbers");
  e = with([](json& j) { j["gyro"].erase("b_rad_s"); });
  EXPECT_EQ(e, path + ": gyro.b_rad_s: missing");
  e = with([](json& j) { j["accel"]["K"][2] = "one"; });
  EXPECT_EQ(e, path + ": accel.K[2]: expected a number");
  e = with([](json& j) { j["accel"]["T"][2][0] = 0.1; });
  EXPECT_NE(e.find("accel.T: must be upper triangular"), std::string::npos) << e;
  e = with([](json& j) { j["gyro"]["K"][0] = -1.0; });
  EXPECT_NE(e.find("gyro.K: scale factors must be positive"), std::string::npos) << e;
  e = with([](json& j) { j["version"] = kCalibrationFileVersion + 1; });
  EXPECT_NE(e.find("version: 2 is newer than this forearm reads"), std::string::npos) << e;
  e = with([](json& j) { j["format"] = "something-else"; });
  EXPECT_NE(e.find("format: expected \"forearm-calibration\""), std::string::npos) << e;
  e = with([](json& j) { j["temperature"]["gyro_bias_rad_s_per_K^i"].erase(2); });
  EXPECT_NE(e.find("temperature.gyro_bias_rad_s_per_K^i: expected 3 rows"), std::string::npos) << e;
  try {
    load_calibration_file(dir.path() + "/nope.json");
    FAIL();
  } catch (const CalibrationFileError& x) {
    EXPECT_NE(
        std::string(x.what()).find("cannot open calibration file '" + dir.path() + "/nope.json'"),
        std::string::npos);
  }
}

// Calibration ids are stored in session folders, logs (TRACKER_STATUS, CALIBRATION) and files
// made before: the hash behind them must not change. These are the ids this code gave before
// the hash moved to common/fnv1a.hpp; any change to the hash, its basis or the JSON form that is
// hashed shows here.
TEST(CalibrationFile, IdsStayTheOnesAlreadyStored) {
  EXPECT_EQ(calibration_id(example()), "BMX055-0042-8fc71410");
  ImuCalibration plain = example();
  plain.temperature = {};
  EXPECT_EQ(calibration_id(plain), "BMX055-0042-7b521aaf");
  EXPECT_EQ(calibration_id(ImuCalibration{}), "unknown-7b1105a1");
}

// A calibration that cannot be saved is a CalibrationFileError naming the file, and leaves
// nothing behind (common/atomic_file.hpp).
TEST(CalibrationFile, ASaveThatCannotBeWrittenNamesTheFile) {
  forearm::test::TempDir dir("calib_file_save");
  const std::string path = dir.path() + "/missing/calib.json";
  try {
    save_calibration_file(path, example());
    FAIL() << "saved into a folder that does not exist";
  } catch (const CalibrationFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot write '" + path + "': ", 0), 0u) << e.what();
  }
  std::ifstream gone(path + ".tmp");
  EXPECT_FALSE(gone.good());
}

// forearm-acquire's LSL options: which stream predicates and which profile they give the source
// (the command line over the profile over the defaults), the shipped profiles, and the errors.
#include "streams/device_profiles.hpp"
#include "acquisition/lsl_cli.hpp"

#include <gtest/gtest.h>

namespace forearm {
namespace {

TEST(LslCli, DefaultsReadTheImuStreamOnly) {
  const LslSourceSettings s = lsl_source_settings(LslCliOptions{});
  EXPECT_EQ(s.imu_predicate, "type='IMU'");
  EXPECT_TRUE(s.emg_predicate.empty());
  EXPECT_FALSE(s.imu_profile);
  EXPECT_FALSE(s.emg_profile);
}

TEST(LslCli, CommandLineWinsOverTheProfileWhichWinsOverTheDefault) {
  LslCliOptions o;
  o.device_profile = "psmove-imu";
  EXPECT_EQ(lsl_source_settings(o).imu_predicate, "name='PSMoveIMU'");
  o.imu_predicate = "name='Mine'";
  const LslSourceSettings s = lsl_source_settings(o);
  EXPECT_EQ(s.imu_predicate, "name='Mine'");
  ASSERT_TRUE(s.imu_profile);
  EXPECT_EQ(s.imu_profile->gyro_unit, "rad/s");
}

TEST(LslCli, AnEmgProfileReadsItsEmgStreamAndNoImu) {
  LslCliOptions o;
  o.device_profile = "generic-emg";
  const LslSourceSettings s = lsl_source_settings(o);
  EXPECT_TRUE(s.imu_predicate.empty());
  EXPECT_EQ(s.emg_predicate, "type='EMG'");
  ASSERT_TRUE(s.emg_profile);
  EXPECT_TRUE(s.emg_profile->raw);
  o.imu_predicate = "type='IMU'";  // both, when asked
  EXPECT_EQ(lsl_source_settings(o).imu_predicate, "type='IMU'");
}

TEST(LslCli, NoStreamAtAllIsAnErrorNamingTheOptions) {
  LslCliOptions o;
  o.imu_predicate = "none";
  try {
    lsl_source_settings(o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--lsl-imu none and no --lsl-emg"), std::string::npos)
        << e.what();
  }
}

TEST(LslCli, ShippedProfilesParseAndUnknownNamesListThem) {
  const std::vector<std::string> names = builtin_device_profile_names();
  for (const char* want : {"generic-imu", "generic-emg", "psmove-imu"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  }
  for (const std::string& n : names) {
    const DeviceProfile p = find_device_profile(n);
    EXPECT_EQ(p.name, n);
    EXPECT_FALSE(p.documentation.empty()) << n;
  }
  try {
    find_device_profile("trigno-9000");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'trigno-9000'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("generic-imu"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forearm

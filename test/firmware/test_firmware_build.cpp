// `make -C firmware` (what `make firmware` runs) with the installed avr-gcc: the hex is written,
// its flash figure matches the bytes in the hex itself, both figures are within the limits, and
// the size check and the configuration checks fail the build when they should; the same for the
// serial variant (FA_LINK=serial: the serial protocol over USB CDC). Skipped (with
// the reason) only where avr-gcc is not installed.
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

namespace forearm {
namespace {

using test::run_command;
using test::TempDir;

bool have_avr_gcc() { return std::system("command -v avr-gcc > /dev/null 2>&1") == 0; }

std::string firmware_dir() { return std::string(FOREARM_SOURCE_DIR) + "/firmware"; }

// Data bytes of an Intel HEX file (records of type 00): what avrdude writes to flash.
long hex_data_bytes(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  long total = 0;
  while (std::getline(in, line)) {
    if (line.size() < 11 || line[0] != ':') return -1;
    const long count = std::stol(line.substr(1, 2), nullptr, 16);
    const long type = std::stol(line.substr(7, 2), nullptr, 16);
    if (type == 0) total += count;
  }
  return total;
}

test::CommandResult make_firmware(const std::string& out,
                                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {"/usr/bin/env", "make",         "--no-print-directory",
                                   "-C",           firmware_dir(), "OUT=" + out};
  argv.insert(argv.end(), extra.begin(), extra.end());
  test::CommandOptions options;
  options.timeout_s = 180;
  // Under `make test` the parent make's flags and variables would leak into this one.
  options.env = {
      {"MAKEFLAGS", std::nullopt}, {"MFLAGS", std::nullopt}, {"MAKELEVEL", std::nullopt}};
  return run_command(argv, options);
}

TEST(FirmwareBuild, BuildsAndFitsTheChipLeavingTheBootloader) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-build");
  const auto r = make_firmware(dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::smatch m;
  const std::regex figures(R"(flash (\d+) of 28672 bytes, RAM (\d+) of 2048 bytes)");
  ASSERT_TRUE(std::regex_search(r.out, m, figures)) << r.out;
  const long flash = std::stol(m[1]), ram = std::stol(m[2]);
  std::cout << "firmware: flash " << flash << " bytes, RAM " << ram << " bytes\n";
  EXPECT_EQ(hex_data_bytes(dir.path() + "/forearm-imu-32u4.hex"), flash);
  EXPECT_LE(flash, 28672);
  EXPECT_LE(ram, 2048);
  EXPECT_GT(flash, 4000);  // USB stack, driver and board logic are really in there
}

TEST(FirmwareBuild, SerialVariantBuildsAndFitsToo) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-serial");
  const auto r = make_firmware(dir.path(), {"FA_LINK=serial"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::smatch m;
  const std::regex figures(
      R"(forearm-imu-32u4-serial: flash (\d+) of 28672 bytes, RAM (\d+) of 2048 bytes)");
  ASSERT_TRUE(std::regex_search(r.out, m, figures)) << r.out;
  const long flash = std::stol(m[1]), ram = std::stol(m[2]);
  std::cout << "serial firmware: flash " << flash << " bytes, RAM " << ram << " bytes\n";
  EXPECT_EQ(hex_data_bytes(dir.path() + "/forearm-imu-32u4-serial.hex"), flash);
  EXPECT_LE(flash, 28672);
  EXPECT_LE(ram, 2048);
  EXPECT_GT(flash, 4000);
  EXPECT_FALSE(
      std::ifstream(dir.path() + "/forearm-imu-32u4.hex").good());  // only the variant asked for
  // Both variants from one OUT, one after the other: each keeps its own objects and hex.
  const auto hid = make_firmware(dir.path());
  ASSERT_EQ(hid.exit_code, 0) << hid.out << hid.err;
  EXPECT_GT(hex_data_bytes(dir.path() + "/forearm-imu-32u4.hex"), 4000);
  EXPECT_EQ(hex_data_bytes(dir.path() + "/forearm-imu-32u4-serial.hex"), flash);

  const auto limit = make_firmware(dir.path(), {"FA_LINK=serial", "FLASH_LIMIT=2000"});
  EXPECT_NE(limit.exit_code, 0);
  EXPECT_NE(limit.err.find("forearm-imu-32u4-serial: flash " + std::to_string(flash) +
                           " bytes exceeds 2000"),
            std::string::npos)
      << limit.err;
  EXPECT_FALSE(std::ifstream(dir.path() + "/forearm-imu-32u4-serial.hex").good());
}

TEST(FirmwareBuild, UnknownLinkIsABuildError) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-link");
  const auto r = make_firmware(dir.path(), {"FA_LINK=usb"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("FA_LINK must be hid or serial, not 'usb'"), std::string::npos) << r.err;
}

TEST(FirmwareBuild, SizeCheckFailsTheBuildWhenALimitIsExceeded) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-limit");
  const auto flash = make_firmware(dir.path(), {"FLASH_LIMIT=2000"});
  EXPECT_NE(flash.exit_code, 0);
  EXPECT_NE(flash.err.find("exceeds 2000"), std::string::npos) << flash.err;
  EXPECT_FALSE(std::ifstream(dir.path() + "/forearm-imu-32u4.hex").good());
  const auto ram = make_firmware(dir.path(), {"RAM_LIMIT=100"});
  EXPECT_NE(ram.exit_code, 0);
  EXPECT_NE(ram.err.find("exceeds 100"), std::string::npos) << ram.err;
}

TEST(FirmwareBuild, UnsupportedRateIsABuildError) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-rate");
  const auto r = make_firmware(dir.path(), {"FA_ODR_HZ=500"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("FA_ODR_HZ must be 100, 200, 400 or 1000"), std::string::npos) << r.err;
}

TEST(FirmwareBuild, EmgAndOtherRangesBuildToo) {
  if (!have_avr_gcc())
    GTEST_SKIP() << "avr-gcc is not installed (scripts/setup.sh installs gcc-avr)";
  TempDir dir("firmware-emg");
  const auto r =
      make_firmware(dir.path(), {"FA_EMG_CHANNELS=2", "FA_ODR_HZ=400", "FA_ACCEL_RANGE_G=8"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("flash "), std::string::npos);
}

}  // namespace
}  // namespace forearm

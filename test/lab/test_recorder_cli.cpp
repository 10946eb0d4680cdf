// forearm-record's options (lab/recorder_cli.hpp): each maps to the recorder's settings, LCM's
// default URL when none is given, the log file is required and the numbers must be positive.
#include "lab/recorder_cli.hpp"

#include "bus/lcm_connection.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace forearm;
using namespace forearm::lab;

namespace {

// The settings, or nothing when CLI11 refuses the arguments.
bool parse(std::vector<std::string> args, RecorderSettings& s) {
  CLI::App app{"test", "forearm-record"};
  add_recorder_options(app, s);
  args.insert(args.begin(), "forearm-record");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(int(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

TEST(RecorderCli, OptionsMapToTheSettings) {
  RecorderSettings s;
  ASSERT_TRUE(parse({"--channel", "RIG2_.*", "--flush-period-s", "0.5", "--max-unwritten-mb", "50",
                     "--lcm-url", "udpm://239.255.76.67:7702?ttl=0", "out.lcmlog"},
                    s));
  EXPECT_EQ(s.channel_regex, "RIG2_.*");
  EXPECT_EQ(s.flush_period_s, 0.5);
  EXPECT_EQ(s.max_unwritten_mb, 50.0);
  EXPECT_EQ(s.lcm_url, "udpm://239.255.76.67:7702?ttl=0");
  EXPECT_EQ(s.path, "out.lcmlog");
}

TEST(RecorderCli, DefaultsAreLcmsUrlAndEveryChannel) {
  RecorderSettings s;
  ASSERT_TRUE(parse({"x.lcmlog"}, s));
  EXPECT_EQ(s.lcm_url, bus::kDefaultLcmUrl);
  EXPECT_EQ(s.channel_regex, ".*");
  EXPECT_EQ(s.flush_period_s, 0.1);
}

TEST(RecorderCli, TheFileIsRequiredAndNumbersPositive) {
  RecorderSettings s;
  EXPECT_FALSE(parse({}, s));
  RecorderSettings t;
  EXPECT_FALSE(parse({"--flush-period-s", "0", "x.lcmlog"}, t));
  RecorderSettings u;
  EXPECT_FALSE(parse({"--max-unwritten-mb", "-1", "x.lcmlog"}, u));
}

}  // namespace

// forearm-acquire's choice of source from its options, parsed as the app parses them.

#include "acquisition/acquire_cli.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <vector>

using namespace forearm;

namespace {

std::string source_of(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-acquire"};
  AcquireCliOptions o;
  add_acquire_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return acquire_source_kind(o);
}

}  // namespace

TEST(AcquireCli, SourceIsTheSimulatorUnlessAsked) {
  EXPECT_EQ(source_of({}), "sim");
  EXPECT_EQ(source_of({"--source", "hid"}), "hid");
  EXPECT_EQ(source_of({"--source", "lsl", "--list"}), "lsl");
}

TEST(AcquireCli, ReplayFileAloneMeansTheReplaySource) {
  test::TempDir dir("acquire_cli");
  const std::string file = dir.path() + "/rec.csv";
  std::ofstream(file) << "t,ax,ay,az,gx,gy,gz\n";
  EXPECT_EQ(source_of({"--replay", file}), "replay");
  // An explicit --source wins (check_replay_options then says why the two do not go together).
  EXPECT_EQ(source_of({"--source", "sim", "--replay", file}), "sim");
}

TEST(AcquireCli, HelpShowsTheDefaultSource) {
  CLI::App app{"test", "forearm-acquire"};
  AcquireCliOptions o;
  add_acquire_options(app, o);
  EXPECT_NE(app.help().find("{sim,hid,serial,lsl,replay}=sim"), std::string::npos) << app.help();
  EXPECT_THROW(source_of({"--source", "carrier-pigeon"}), CLI::ValidationError);
}

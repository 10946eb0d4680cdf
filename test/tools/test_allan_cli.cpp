// forearm-allan's options to the settings of its run, parsed as the app parses them.

#include "tools/allan_cli.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace forearm;

namespace {

// Parses args (after the program name) as forearm-allan does and maps them.
AllanToolSettings settings_from(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-allan"};
  AllanCliOptions o;
  add_allan_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return allan_tool_settings(o);
}

std::string error_of(std::vector<std::string> args) {
  try {
    settings_from(std::move(args));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AllanCli, DefaultsAreTheThesisAnalysis) {
  const AllanToolSettings s = settings_from({"r.csv", "--out", "/tmp/a"});
  EXPECT_EQ(s.input, "r.csv");
  EXPECT_EQ(s.out_dir, "/tmp/a");
  EXPECT_EQ(s.analysis.allan.mode, AllanMode::kOverlapping);
  EXPECT_EQ(s.analysis.grid.kind, TauGridKind::kLog);
  EXPECT_EQ(s.analysis.grid.log_points, 100);
  EXPECT_DOUBLE_EQ(s.analysis.confidence, 0.683);
  EXPECT_EQ(s.analysis.drift.bias, BiasBin::kPreceding);
  EXPECT_FALSE(s.analysis.identification.white_range.has_value());
  EXPECT_EQ(s.plots, PlotMode::kAuto);
  EXPECT_EQ(s.log.channel, "IMU");
  EXPECT_DOUBLE_EQ(s.max_memory_mb, 8192);
}

TEST(AllanCli, OptionsReachTheirSettings) {
  const AllanToolSettings s = settings_from({"r.f64",
                                             "--out",
                                             "o",
                                             "--columns",
                                             "7",
                                             "--rate",
                                             "200",
                                             "--names",
                                             "t,ax,-,az",
                                             "--taus",
                                             "octave",
                                             "--non-overlapping",
                                             "--bias-bin",
                                             "first",
                                             "--rw-range",
                                             "0.1:2",
                                             "--rrw-range",
                                             "10:100",
                                             "--plots",
                                             "off",
                                             "--channel",
                                             "ARM",
                                             "--max-memory-mb",
                                             "16",
                                             "--xdf-stream",
                                             "name=ArmIMU",
                                             "--quiet"});
  EXPECT_EQ(s.record.raw_columns, 7);
  EXPECT_DOUBLE_EQ(s.record.rate_hz, 200);
  EXPECT_DOUBLE_EQ(s.log.rate_hz, 200);
  EXPECT_EQ(s.record.raw_names, (std::vector<std::string>{"t", "ax", "-", "az"}));
  EXPECT_EQ(s.analysis.grid.kind, TauGridKind::kOctave);
  EXPECT_EQ(s.analysis.allan.mode, AllanMode::kNonOverlapping);
  EXPECT_EQ(s.analysis.drift.bias, BiasBin::kFirst);
  ASSERT_TRUE(s.analysis.identification.white_range.has_value());
  EXPECT_DOUBLE_EQ(s.analysis.identification.white_range->lo_s, 0.1);
  EXPECT_DOUBLE_EQ(s.analysis.identification.white_range->hi_s, 2.0);
  ASSERT_TRUE(s.analysis.identification.rrw_range.has_value());
  EXPECT_DOUBLE_EQ(s.analysis.identification.rrw_range->hi_s, 100.0);
  EXPECT_EQ(s.plots, PlotMode::kOff);
  EXPECT_EQ(s.log.channel, "ARM");
  EXPECT_DOUBLE_EQ(s.max_memory_mb, 16);
  EXPECT_EQ(s.xdf.stream, "name=ArmIMU");
  EXPECT_TRUE(s.quiet);
}

TEST(AllanCli, BadRangesNameTheOptionAndWhatIsExpected) {
  EXPECT_EQ(error_of({"r.csv", "--out", "o", "--rw-range", "2:1"}),
            "--rw-range '2:1': expected LO:HI in seconds, 0 < LO <= HI");
  EXPECT_EQ(error_of({"r.csv", "--out", "o", "--rrw-range", "abc"}),
            "--rrw-range 'abc': expected LO:HI in seconds, 0 < LO <= HI");
  EXPECT_EQ(error_of({"r.csv", "--out", "o", "--rw-range", "0:1"}),
            "--rw-range '0:1': expected LO:HI in seconds, 0 < LO <= HI");
  EXPECT_NE(error_of({"r.csv", "--out", "o", "--taus", "sometimes"}), "");
}

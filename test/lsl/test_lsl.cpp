// The C++ face on liblsl against the real library: an outlet and an inlet in this process,
// machine scope, a session of this test's own.

#include "bus/clock.hpp"
#include "lsl/lsl.hpp"
#include "support/lsl_scope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

namespace forearm {
namespace {

class LslTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::use_machine_scope_lsl("test_lsl"); }
};

lsl::OutletSpec imu_spec(const std::string& name, lsl::ChannelFormat format) {
  lsl::OutletSpec s;
  s.name = name;
  s.type = "IMU";
  s.source_id = name + "-src";
  s.nominal_rate_hz = 100.0;
  s.format = format;
  for (const char* l : {"gx", "gy", "gz"}) s.channels.push_back({l, "deg/s", "Gyro"});
  for (const char* l : {"ax", "ay", "az"}) s.channels.push_back({l, "g", "Acc"});
  return s;
}

TEST_F(LslTest, ResolvesByPredicateAndReadsChannelMetadata) {
  lsl::Outlet out(imu_spec("ArmIMU", lsl::ChannelFormat::kDouble64));
  const auto found = lsl::resolve("name='ArmIMU'", 5.0);
  ASSERT_EQ(found.size(), 1u);
  lsl::Inlet in(found[0]);
  const lsl::StreamDescription d = in.full_info(5.0).describe();
  EXPECT_EQ(d.name, "ArmIMU");
  EXPECT_EQ(d.type, "IMU");
  EXPECT_EQ(d.source_id, "ArmIMU-src");
  EXPECT_EQ(d.channel_count, 6);
  EXPECT_DOUBLE_EQ(d.nominal_rate_hz, 100.0);
  EXPECT_EQ(d.format, lsl::ChannelFormat::kDouble64);
  ASSERT_EQ(d.channels.size(), 6u);
  EXPECT_EQ(d.channels[0].label, "gx");
  EXPECT_EQ(d.channels[0].unit, "deg/s");
  EXPECT_EQ(d.channels[5].label, "az");
  EXPECT_EQ(d.channels[5].unit, "g");
  EXPECT_TRUE(lsl::resolve("name='NoSuchStream'", 0.3).empty());
}

TEST_F(LslTest, SamplesAndTimestampsArriveExactly) {
  lsl::Outlet out(imu_spec("ExactIMU", lsl::ChannelFormat::kDouble64));
  const auto found = lsl::resolve("name='ExactIMU'", 5.0);
  ASSERT_EQ(found.size(), 1u);
  lsl::Inlet in(found[0]);
  in.open(5.0);
  ASSERT_TRUE(out.wait_for_consumers(5.0));
  const double t0 = lsl::local_clock();
  std::vector<double> sent, stamps;
  for (int k = 0; k < 50; ++k) {
    for (int c = 0; c < 6; ++c) sent.push_back(std::sin(0.1 * k + c) * 1e3 / 3.0);
    stamps.push_back(t0 + 0.01 * k);
  }
  out.push_chunk(sent.data(), stamps.data(), 50);
  std::vector<double> got, got_t;
  for (int tries = 0; tries < 50 && got_t.size() < 50; ++tries) {
    ASSERT_EQ(in.pull_chunk(got, got_t, 0.1), lsl::PullStatus::kOk);
  }
  ASSERT_EQ(got_t.size(), 50u);
  EXPECT_EQ(got, sent);      // double format: bit for bit
  EXPECT_EQ(got_t, stamps);  // the outlet's own timestamps
  // One host: the correction is tiny (tens of µs), not zero.
  EXPECT_LT(std::fabs(in.time_correction(5.0)), 0.01);
}

TEST_F(LslTest, LosingTheOutletIsReportedNotThrown) {
  auto out = std::make_unique<lsl::Outlet>(imu_spec("GoneIMU", lsl::ChannelFormat::kFloat32));
  const auto found = lsl::resolve("name='GoneIMU'", 5.0);
  ASSERT_EQ(found.size(), 1u);
  lsl::Inlet in(found[0]);
  in.open(5.0);
  out.reset();
  std::vector<double> v, t;
  lsl::PullStatus s = lsl::PullStatus::kOk;
  for (int tries = 0; tries < 100 && s == lsl::PullStatus::kOk; ++tries)
    s = in.pull_chunk(v, t, 0.05);
  EXPECT_EQ(s, lsl::PullStatus::kLost);
}

TEST_F(LslTest, LslClockMapsToTheEpochLikeTheBusClock) {
  const double offset = lsl::epoch_minus_local_clock_s();
  const double mapped_us = (lsl::local_clock() + offset) * 1e6;
  EXPECT_NEAR(mapped_us, double(bus::host_utime()), 1000.0);
}

TEST_F(LslTest, StringMarkersArrive) {
  lsl::OutletSpec spec;
  spec.name = "Markers";
  spec.type = "Markers";
  spec.format = lsl::ChannelFormat::kString;
  spec.channels = {{"event", "", ""}};
  lsl::Outlet out(spec);
  const auto found = lsl::resolve("name='Markers'", 5.0);
  ASSERT_EQ(found.size(), 1u);
  lsl::Inlet in(found[0]);
  in.open(5.0);
  ASSERT_TRUE(out.wait_for_consumers(5.0));
  out.push_strings({"trial_start 3"}, 123.5);
  std::vector<std::string> s;
  double ts = 0;
  lsl::PullStatus st;
  ASSERT_TRUE(in.pull_string(s, ts, 5.0, st));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], "trial_start 3");
  EXPECT_DOUBLE_EQ(ts, 123.5);
}

}  // namespace
}  // namespace forearm

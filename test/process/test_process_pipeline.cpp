// The live pipeline as real processes on a real bus: forearm-lab starts lcm-logger,
// forearm-track, a headless forearm-viz and forearm-acquire (simulated demo motion at 1 kHz) on
// a multicast port of this test's own. The log must show every published sample tracked, and
// set-points equal to the control law's closed form for the known motion.
#include "simulation/forearm_motion.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kRate = 1000.0, kDuration = 4.0, kRest = 1.5;
const char* kMount = "0.5,0.5,-0.5,0.5";  // sensor turned on the forearm: A_SB is not identity

TEST(PipelineProcess, EverySampleIsTrackedAndSetpointsFollowTheControlLaw) {
  TempDir root("pipeline");
  const std::string prefix = "PIPE" + std::to_string(getpid()) + "_";
  const CommandResult r = run_command(
      {bin("forearm-lab"), "--session-root", root.path(), "--rate", "1000", "--duration", "4",
       "--rest", "1.5", "--q-sb", kMount, "--headless", "--frame-every-s", "1", "--lcm-url",
       isolated_lcm_url(), "--channel-prefix", prefix},
      CommandOptions{60.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path dir = only_session_folder(root.path());
  ASSERT_TRUE(fs::exists(dir / "session.lcmlog")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "session.lcmlog.partial"));
  EXPECT_TRUE(fs::exists(dir / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));

  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  ASSERT_FALSE(log.acquire_status.empty());
  const int64_t published = log.acquire_status.back().imu_published;
  EXPECT_EQ(published, int64_t(kRate * kDuration) + 1);

  // Every published sample reached the tracker: a set-point for each sample seq, no gaps.
  std::set<int64_t> tracked;
  for (const auto& s : log.setpoints) tracked.insert(s.sample_seq);
  tracked.erase(-1);
  EXPECT_EQ(int64_t(tracked.size()), published);
  EXPECT_EQ(*tracked.begin(), 0);
  EXPECT_EQ(*tracked.rbegin(), published - 1);
  ASSERT_FALSE(log.tracker_status.empty());
  EXPECT_EQ(log.tracker_status.back().samples_received, published);
  EXPECT_EQ(log.tracker_status.back().gaps, 0);

  // Paced on the monotonic clock by absolute deadlines: the publication times keep step with the
  // device clock over the whole run (no cumulative drift), whatever single wake-ups cost.
  ASSERT_EQ(int64_t(log.imu.size()), published);
  const double host_span_s = double(log.imu.back().utime - log.imu.front().utime) * 1e-6;
  const double device_span_s =
      double(log.imu.back().device_time_us - log.imu.front().device_time_us) * 1e-6;
  EXPECT_NEAR(device_span_s, (published - 1) / kRate, 1e-9);
  EXPECT_NEAR(host_span_s, device_span_s, 0.02);

  // Control was switched on during the rest, where the forearm is at zero angles; from then on
  // the demo motion's closed form holds: φ1 = k sin ψ cos θ, φ2 = −k sin θ (roll moves neither).
  const MotionScript motion = demo_motion_script(kDuration, kRest);
  int64_t first_active = -1;
  double worst_deg = 0;
  int64_t compared = 0;
  for (const auto& s : log.setpoints) {
    if (!s.active || s.frozen) continue;
    if (first_active < 0) first_active = s.sample_seq;
    const double t = double(s.sample_seq) / kRate;
    const ForearmState truth = forearm_motion_at(motion, t);
    const double e1 = s.phi_rad[0] - 5.0 * std::sin(truth.yaw_rad) * std::cos(truth.pitch_rad);
    const double e2 = s.phi_rad[1] + 5.0 * std::sin(truth.pitch_rad);
    worst_deg = std::max(worst_deg, rad_to_deg(std::max(std::abs(e1), std::abs(e2))));
    ++compared;
  }
  ASSERT_GE(first_active, 0) << "control never became active\n" << r.out;
  EXPECT_LT(double(first_active) / kRate, kRest) << "activation came after the rest";
  EXPECT_GT(compared, int64_t(0.9 * kRate * (kDuration - kRest)));
  // The simulated gyro reads the mean rate over each period, so Euler's own error at 1 kHz is
  // about 1e-5°; 0.01° is the stated tolerance (a wrong sign, axis or mount is degrees off).
  // Lost samples are checked above, by sequence number: the device-time step hides them here.
  std::printf("worst set-point error against the closed form: %.6f deg over %lld set-points\n",
              worst_deg, (long long)compared);
  EXPECT_LT(worst_deg, 0.01);

  // The headless viz wrote frames.
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    if (e.path().extension() == ".png") ++frames;
  EXPECT_GE(frames, 2) << r.out;
  EXPECT_NE(r.out.find("received by tracker"), std::string::npos);
}

}  // namespace

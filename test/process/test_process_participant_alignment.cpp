// The simulated participant does the tracker's guided sensor-to-forearm alignment (thesis §5.3.2,
// Fig. 5.6; the study protocol's alignment step, §6.3.1), as real processes on a real bus: a real
// forearm-track and a real `forearm-participant --device imu` (the person's forearm moving the
// simulated IMU, which it carries unturned: q_SB = I). The test sends CONTROL_CMD ALIGN_START as
// the operator would; the person must see TRACKER_STATUS ask for the vertical (hand down), then
// the horizontal pose, hold each still enough, and the tracker must publish an accepted ALIGNMENT
// near the identity within seconds. Afterwards the forearm is back at neutral. Started with a
// wrong mounting (--q-sb 30 deg off), the tracker's forearm orientation is 30 deg off the truth
// before the alignment and on it after.
#include "bus/lcm_connection.hpp"
#include "common/quaternion.hpp"
#include "support/background_bus.hpp"
#include "support/run_command.hpp"

#include "forearm/alignment_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/imu_truth_t.hpp"
#include "forearm/orientation_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

using Clock = std::chrono::steady_clock;

double angle_deg(const Quat& a, const Quat& b) {
  return rad_to_deg(angle_between(a.normalized(), b.normalized()));
}

class Bus {
 public:
  Bus(const std::string& url, const std::string& prefix) : io_(url, prefix, mutex) {
    bus::subscribe(io_.lcm(), prefix + "ALIGNMENT", &Bus::on_alignment, this);
    bus::subscribe(io_.lcm(), prefix + "TRACKER_STATUS", &Bus::on_status, this);
    bus::subscribe(io_.lcm(), prefix + "ORIENTATION", &Bus::on_orientation, this);
    bus::subscribe(io_.lcm(), prefix + "IMU_TRUTH", &Bus::on_truth, this);
    io_.start();
  }
  void command(int8_t what) { io_.command(what, "test:operator"); }
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    return io_.wait_for(pred, timeout_s);
  }
  void on_alignment(const lcm::ReceiveBuffer*, const std::string&, const alignment_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    alignments.push_back(*m);
    alignment_at.push_back(Clock::now());
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    statuses.push_back(*m);
  }
  void on_orientation(const lcm::ReceiveBuffer*, const std::string&, const orientation_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    orientation = *m;
    ++orientations;
  }
  void on_truth(const lcm::ReceiveBuffer*, const std::string&, const imu_truth_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    truth = *m;
    ++truths;
    // The forearm's excursion from neutral (q_NB = q_NS·q_SB; neutral is the identity).
    max_excursion_deg = std::max(max_excursion_deg, angle_deg(truth_q_nb(), Quat::Identity()));
  }
  // Under the mutex.
  Quat truth_q_nb() const { return from_wxyz(truth.q_ns) * from_wxyz(truth.q_sb); }
  Quat tracker_q_nb() const { return from_wxyz(orientation.q_nb); }

  std::mutex mutex;
  std::vector<alignment_t> alignments;
  std::vector<Clock::time_point> alignment_at;
  std::vector<tracker_status_t> statuses;
  orientation_t orientation{};
  imu_truth_t truth{};
  int64_t orientations = 0, truths = 0;
  double max_excursion_deg = 0.0;

 private:
  BackgroundBus io_;  // last: its thread stops before the data above goes
};

// A real forearm-track and a real simulated participant with the IMU, stopped by SIGINT.
class Rig {
 public:
  Rig(const std::string& url, const std::string& prefix, std::vector<std::string> track_extra) {
    std::vector<std::string> track_argv{
        bin("forearm-track"), "--lcm-url", url, "--channel-prefix", prefix, "--stale-ms", "500"};
    track_argv.insert(track_argv.end(), track_extra.begin(), track_extra.end());
    track_thread_ = std::thread([this, track_argv] {
      track_ = run_command(
          track_argv, CommandOptions{60.0, {}, {{0.0, [this](int pid) { track_pid_ = pid; }}}});
    });
    participant_thread_ = std::thread([this, url, prefix] {
      participant_ = run_command(
          {bin("forearm-participant"), "--device", "imu", "--seed", "5", "--lcm-url", url,
           "--channel-prefix", prefix, "--duration-s", "50"},
          CommandOptions{60.0, {}, {{0.0, [this](int pid) { participant_pid_ = pid; }}}});
    });
  }
  ~Rig() { stop(); }
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    // The action that records a pid runs right after the start; wait for it before signalling.
    for (int i = 0; i < 200 && (track_pid_ == 0 || participant_pid_ == 0); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (participant_pid_ > 0) kill(participant_pid_, SIGINT);
    if (track_pid_ > 0) kill(track_pid_, SIGINT);
    participant_thread_.join();
    track_thread_.join();
  }
  const CommandResult& track() const { return track_; }
  const CommandResult& participant() const { return participant_; }

 private:
  std::atomic<int> track_pid_{0}, participant_pid_{0};
  CommandResult track_, participant_;
  std::thread track_thread_, participant_thread_;
  bool stopped_ = false;
};

struct AlignmentRun {
  bool accepted = false;
  double q_sb_deg = 180.0;  // angle of the published q_sb from the identity
  double seconds = 0.0;     // from ALIGN_START to the ALIGNMENT message
  alignment_t message{};
};

// Waits for the tracker to see the participant's IMU, sends ALIGN_START, waits for ALIGNMENT.
AlignmentRun align(Bus& bus) {
  AlignmentRun run;
  EXPECT_TRUE(bus.wait_for(
      [&] { return !bus.statuses.empty() && bus.statuses.back().samples_received > 200; }, 15.0))
      << "the tracker never received the participant's IMU samples";
  const auto start = Clock::now();
  bus.command(control_cmd_t::ALIGN_START);
  if (!bus.wait_for([&] { return !bus.alignments.empty(); }, 15.0)) {
    std::lock_guard<std::mutex> l(bus.mutex);
    std::string seen;
    for (const auto& s : bus.statuses)
      if (s.state == tracker_status_t::STATE_ALIGNING)
        seen = s.guidance + " (" + std::to_string(s.step_done) + "/2)";
    ADD_FAILURE() << "no ALIGNMENT within 15 s; last guidance: " << seen << "; forearm excursion "
                  << bus.max_excursion_deg << " deg";
    return run;
  }
  std::lock_guard<std::mutex> l(bus.mutex);
  run.message = bus.alignments.front();
  run.accepted = run.message.accepted;
  run.q_sb_deg = angle_deg(from_wxyz(run.message.q_sb), Quat::Identity());
  run.seconds = std::chrono::duration<double>(bus.alignment_at.front() - start).count();
  std::printf(
      "alignment: %s (%s), q_sb %.3f deg from identity, axes %.2f deg apart, stillness %.2f / %.2f "
      "deg/s, "
      "%.2f s after ALIGN_START\n",
      run.accepted ? "accepted" : "refused", run.message.reason.c_str(), run.q_sb_deg,
      run.message.axis_angle_deg, rad_to_deg(run.message.stillness_vertical_rad_s),
      rad_to_deg(run.message.stillness_horizontal_rad_s), run.seconds);
  return run;
}

TEST(ParticipantAlignmentProcess,
     TheParticipantHoldsTheAskedPosesAndTheAlignmentIsAcceptedNearIdentity) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "PALIGN" + std::to_string(getpid()) + "A_";
  Bus bus(url, prefix);
  Rig rig(url, prefix, {});
  const AlignmentRun run = align(bus);
  EXPECT_TRUE(run.accepted) << run.message.reason;
  EXPECT_EQ(run.message.reason, "ok");
  EXPECT_LT(run.q_sb_deg, 2.0)
      << "the sensor is carried unturned: the alignment should be near identity";
  EXPECT_NEAR(run.message.axis_angle_deg, 90.0, 2.0);
  // Held still (the procedure wants < 3 deg/s RMS), with the tremor: not a frozen forearm either.
  EXPECT_LT(run.message.stillness_vertical_rad_s, deg_to_rad(3.0));
  EXPECT_LT(run.message.stillness_horizontal_rad_s, deg_to_rad(3.0));
  EXPECT_GT(run.message.stillness_vertical_rad_s, deg_to_rad(0.1));
  EXPECT_LT(run.seconds, 10.0);

  // Back at neutral, and the tracker says it uses the new alignment.
  const bool settled = bus.wait_for(
      [&] {
        return bus.truths > 0 && angle_deg(bus.truth_q_nb(), Quat::Identity()) < 1.0 &&
               !bus.statuses.empty() &&
               bus.statuses.back().state == tracker_status_t::STATE_TRACKING &&
               !bus.statuses.back().alignment_id.empty();
      },
      3.0);
  rig.stop();
  std::lock_guard<std::mutex> l(bus.mutex);
  ASSERT_FALSE(bus.statuses.empty());
  EXPECT_TRUE(settled) << "forearm " << angle_deg(bus.truth_q_nb(), Quat::Identity())
                       << " deg from neutral; tracker state " << int(bus.statuses.back().state)
                       << " alignment id '" << bus.statuses.back().alignment_id << "'";
  // The forearm really went vertical (90 deg from the horizontal neutral) on the way.
  EXPECT_GT(bus.max_excursion_deg, 85.0);
  EXPECT_LT(bus.max_excursion_deg, 95.0);
  // The tracker asked for both poses in order, and the person did them.
  bool asked_vertical = false, asked_horizontal = false;
  for (const auto& s : bus.statuses) {
    if (s.state != tracker_status_t::STATE_ALIGNING) continue;
    EXPECT_EQ(s.step_total, 2);
    if (s.step_done == 0) asked_vertical = true;
    if (s.step_done == 1) {
      EXPECT_TRUE(asked_vertical) << "horizontal asked before vertical";
      asked_horizontal = true;
    }
  }
  EXPECT_TRUE(asked_vertical && asked_horizontal);
  EXPECT_EQ(rig.track().exit_code, 0) << rig.track().err;
  EXPECT_EQ(rig.participant().exit_code, 0) << rig.participant().err;
}

TEST(ParticipantAlignmentProcess,
     AWrongStartingMountingIsReplacedAndTheTrackedForearmMatchesTheTruth) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "PALIGN" + std::to_string(getpid()) + "B_";
  Bus bus(url, prefix);
  const Quat wrong = rot_x(deg_to_rad(30.0));  // a sensor believed turned about the forearm's axis
  char q_sb[128];
  std::snprintf(q_sb, sizeof q_sb, "%.17g,%.17g,%.17g,%.17g", wrong.w(), wrong.x(), wrong.y(),
                wrong.z());
  Rig rig(url, prefix, {"--q-sb", q_sb});

  // Before: the tracker's forearm (q_NS·q_SB with the wrong q_SB) is 30 deg off the truth.
  ASSERT_TRUE(bus.wait_for([&] { return bus.orientations > 100 && bus.truths > 100; }, 15.0));
  {
    std::lock_guard<std::mutex> l(bus.mutex);
    EXPECT_NEAR(angle_deg(bus.tracker_q_nb(), bus.truth_q_nb()), 30.0, 2.0);
  }
  const AlignmentRun run = align(bus);
  EXPECT_TRUE(run.accepted) << run.message.reason;
  EXPECT_LT(run.q_sb_deg, 2.0);
  EXPECT_GT(angle_deg(from_wxyz(run.message.q_sb), wrong), 28.0) << "the wrong mounting was kept";

  // After: back at neutral, and the tracked forearm is the true one.
  const bool settled = bus.wait_for(
      [&] { return bus.truths > 0 && angle_deg(bus.truth_q_nb(), Quat::Identity()) < 1.0; }, 3.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // ORIENTATION from after the return
  rig.stop();
  std::lock_guard<std::mutex> l(bus.mutex);
  EXPECT_TRUE(settled) << "forearm " << angle_deg(bus.truth_q_nb(), Quat::Identity())
                       << " deg from neutral";
  EXPECT_LT(angle_deg(bus.tracker_q_nb(), bus.truth_q_nb()), 2.0);
  EXPECT_LT(angle_deg(bus.tracker_q_nb(), Quat::Identity()), 2.0);
}

}  // namespace

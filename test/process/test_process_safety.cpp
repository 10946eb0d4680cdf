// The tracker's safety hold over a real bus (docs/design.md "Safety"): a real forearm-track, fed by
// a real forearm-acquire that is killed mid-session (SIGKILL: no last message, the samples just
// stop), or by this test publishing samples itself with a NaN rate or a jump of the device clock.
// In every case the set-point holds its last value, control goes off, the status says why, and only
// a new activation turns control on again.
#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"
#include "support/background_process.hpp"
#include "support/run_command.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

using namespace forearm;
using namespace forearm::test;

namespace {

using Clock = std::chrono::steady_clock;

// The test's end of the bus: what the tracker publishes, and commands and samples to it.
class Probe {
 public:
  Probe(const std::string& url, const std::string& prefix)
      : channels_{prefix}, lcm_(bus::open_lcm(url)) {
    bus::subscribe(*lcm_, channels_.setpoint(), &Probe::on_setpoint, this);
    bus::subscribe(*lcm_, channels_.tracker_status(), &Probe::on_status, this);
  }
  // Handles messages until pred() holds or timeout_s passes; returns pred().
  bool wait_for(const std::function<bool()>& pred, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred() && Clock::now() < end) lcm_->handleTimeout(5);
    return pred();
  }
  void pump(double seconds) {
    wait_for([] { return false; }, seconds);
  }
  void command(int8_t what) {
    control_cmd_t m{};
    m.command = what;
    m.source = "test:safety";
    lcm_->publish(channels_.control_cmd(), &m);
  }
  // Sends ACTIVATE until a set-point says active (the tracker may not have subscribed yet).
  bool activate(double timeout_s) {
    const size_t from = setpoints.size();
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      command(control_cmd_t::ACTIVATE);
      if (wait_for([&] { return any_active_since(from); }, 0.2)) return true;
    }
    return false;
  }
  bool any_active_since(size_t from) const {
    for (size_t k = from; k < setpoints.size(); ++k)
      if (setpoints[k].active) return true;
    return false;
  }
  void publish(const imu_sample_t& m) { lcm_->publish(channels_.imu(), &m); }

  std::vector<setpoint_t> setpoints;
  std::vector<tracker_status_t> statuses;

 private:
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    setpoints.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    statuses.push_back(*m);
  }
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
};

std::vector<std::string> tracker_argv(const std::string& url, const std::string& prefix) {
  return {bin("forearm-track"), "--lcm-url", url, "--channel-prefix", prefix, "--stale-ms", "50"};
}

// The first set-point at or after `from` for which pred holds, or -1.
template <class Pred>
long find_from(const std::vector<setpoint_t>& v, size_t from, Pred pred) {
  for (size_t k = from; k < v.size(); ++k)
    if (pred(v[k])) return long(k);
  return -1;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SafetyProcess, KillingAcquireFreezesTheSetpointAndOnlyANewActivationResumesControl) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SAFEK" + std::to_string(getpid()) + "_";
  Probe probe(url, prefix);
  Background tracker(tracker_argv(url, prefix), 60.0);
  // The demo motion turns the forearm, so an active set-point moves and a held one is visible.
  Background acquire(
      {bin("forearm-acquire"), "--lcm-url", url, "--channel-prefix", prefix, "--rate", "200",
       "--motion", "demo", "--motion-duration", "60", "--rest", "0.3"},
      60.0);
  ASSERT_TRUE(probe.wait_for([&] { return !probe.setpoints.empty(); }, 20.0))
      << "no set-point from the tracker";
  ASSERT_TRUE(probe.activate(10.0)) << "control never became active";
  probe.pump(1.0);  // active, following the motion

  ASSERT_EQ(kill(acquire.pid(), SIGKILL), 0);
  const size_t after_kill = probe.setpoints.size();
  ASSERT_TRUE(probe.wait_for(
      [&] { return find_from(probe.setpoints, after_kill, [](auto& s) { return s.frozen; }) >= 0; },
      5.0))
      << "no frozen set-point after the IMU source died";
  const long frozen = find_from(probe.setpoints, 0, [](auto& s) { return s.frozen; });
  ASSERT_GT(frozen, 0);
  const setpoint_t& held = probe.setpoints[size_t(frozen)];
  const setpoint_t& last = probe.setpoints[size_t(frozen) - 1];
  EXPECT_FALSE(held.active);
  EXPECT_TRUE(last.active) << "control was on until the freeze";
  // Held at the last value, exactly: nothing moved it after the last sample.
  EXPECT_EQ(held.phi_rad[0], last.phi_rad[0]);
  EXPECT_EQ(held.phi_rad[1], last.phi_rad[1]);
  EXPECT_EQ(held.sample_seq, last.sample_seq) << "the freeze came without a new sample";
  // Not before the limit: the freeze's time minus the last sample's publication time is at
  // least 50 ms. The upper bound is a sanity bound (a freeze only at shutdown, or by the
  // status period, would break it), generous for a loaded machine, not a latency figure.
  const double waited_s = double(held.utime - held.sample_utime) * 1e-6;
  EXPECT_GE(waited_s, 0.050);
  EXPECT_LT(waited_s, 1.0);
  std::printf("frozen %.1f ms after the last sample's publication (limit 50 ms)\n", waited_s * 1e3);

  // The status says why.
  ASSERT_TRUE(probe.wait_for(
      [&] {
        return !probe.statuses.empty() &&
               probe.statuses.back().state == tracker_status_t::STATE_FROZEN;
      },
      3.0));
  EXPECT_FALSE(probe.statuses.back().control_active);
  EXPECT_EQ(int(probe.statuses.back().reason_code), int(tracker_status_t::REASON_IMU_STALE))
      << probe.statuses.back().reason;
  EXPECT_TRUE(has(probe.statuses.back().reason, "limit 50 ms")) << probe.statuses.back().reason;
  // Frozen stays frozen and inactive while nothing comes.
  probe.pump(0.5);
  for (size_t k = size_t(frozen); k < probe.setpoints.size(); ++k) {
    EXPECT_FALSE(probe.setpoints[k].active);
    EXPECT_EQ(probe.setpoints[k].phi_rad[0], held.phi_rad[0]);
  }

  // Samples come back (a new acquire, its device clock from zero): tracking, not control.
  const size_t before_resume = probe.setpoints.size();
  Background again(
      {bin("forearm-acquire"), "--lcm-url", url, "--channel-prefix", prefix, "--rate", "200",
       "--motion", "demo", "--motion-duration", "60", "--rest", "0.3", "--duration", "4"},
      60.0);
  ASSERT_TRUE(probe.wait_for([&] { return probe.setpoints.size() > before_resume + 200; }, 10.0))
      << "the tracker did not follow the new source";
  const size_t resumed =
      size_t(find_from(probe.setpoints, before_resume, [](auto& s) { return !s.frozen; }));
  // (A stall of the new source beyond 50 ms on a loaded machine freezes again, rightly; so the
  // stream is checked for being mostly live, not for never freezing.)
  size_t refrozen = 0;
  for (size_t k = resumed; k < probe.setpoints.size(); ++k) {
    EXPECT_FALSE(probe.setpoints[k].active) << "control came back without an activation";
    refrozen += probe.setpoints[k].frozen;
    EXPECT_EQ(probe.setpoints[k].phi_rad[0], held.phi_rad[0])
        << "the set-point moved while control was off";
    EXPECT_EQ(probe.setpoints[k].phi_rad[1], held.phi_rad[1]);
  }
  EXPECT_LT(double(refrozen), 0.1 * double(probe.setpoints.size() - resumed))
      << "the tracker did not resume tracking";
  ASSERT_TRUE(probe.wait_for(
      [&] { return probe.statuses.back().state == tracker_status_t::STATE_TRACKING; }, 3.0));
  EXPECT_FALSE(probe.statuses.back().control_active);
  // A new activation does resume it.
  EXPECT_TRUE(probe.activate(5.0));

  EXPECT_EQ(again.join().exit_code, 0);
  ASSERT_EQ(kill(tracker.pid(), SIGINT), 0);
  const CommandResult& t = tracker.join();
  EXPECT_EQ(t.exit_code, 0) << t.out << t.err;
  EXPECT_EQ(acquire.join().signal, SIGKILL);
}

// Samples from the test itself: a steady turn at 200 Hz, at rest on the accelerometer.
class Source {
 public:
  explicit Source(Probe& probe) : probe_(probe) {}
  imu_sample_t next() {
    imu_sample_t m{};
    m.seq = seq_++;
    m.device_time_us = device_us_;
    device_us_ += 5000;
    m.device_counter = m.seq;
    m.device_id = "test:safety";
    m.gyro_rad_s[0] = 0.4;
    m.gyro_rad_s[2] = 0.3;
    m.accel_m_s2[2] = 9.80665;
    m.utime = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::system_clock::now().time_since_epoch())
                  .count();
    return m;
  }
  // Publishes for `seconds` at 200 Hz, handling what comes back in between.
  void run(double seconds) {
    const int n = int(std::lround(seconds * 200));
    for (int k = 0; k < n; ++k) {
      probe_.publish(next());
      probe_.pump(0.005);
    }
  }
  void jump_clock(int64_t us) { device_us_ += us; }
  int64_t next_seq() const { return seq_; }

 private:
  Probe& probe_;
  int64_t seq_ = 0;
  int64_t device_us_ = 0;
};

// Sends ACTIVATE while the source keeps publishing, until a set-point says active.
bool activate_while_publishing(Probe& probe, Source& source, double timeout_s) {
  const size_t from = probe.setpoints.size();
  for (int k = 0; k < int(timeout_s / 0.2); ++k) {
    probe.command(control_cmd_t::ACTIVATE);
    source.run(0.2);
    if (probe.any_active_since(from)) return true;
  }
  return false;
}

long setpoint_of_sample(const std::vector<setpoint_t>& v, int64_t seq) {
  return find_from(v, 0, [&](auto& s) { return s.sample_seq == seq; });
}

TEST(SafetyProcess, ANonFiniteSampleOrAClockJumpHoldsTheSetpointAndTurnsControlOff) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SAFEN" + std::to_string(getpid()) + "_";
  Probe probe(url, prefix);
  Background tracker(tracker_argv(url, prefix), 60.0);
  Source source(probe);
  for (int k = 0; k < 100 && probe.setpoints.empty(); ++k) source.run(0.1);
  ASSERT_FALSE(probe.setpoints.empty()) << "no set-point from the tracker";
  ASSERT_TRUE(activate_while_publishing(probe, source, 10.0));
  source.run(0.5);

  // (a) A NaN rate.
  imu_sample_t bad = source.next();
  bad.gyro_rad_s[1] = std::nan("");
  probe.publish(bad);
  source.run(0.5);
  const long at_nan = setpoint_of_sample(probe.setpoints, bad.seq);
  ASSERT_GT(at_nan, 0) << "no set-point for the NaN sample";
  const setpoint_t& held = probe.setpoints[size_t(at_nan)];
  const setpoint_t& before = probe.setpoints[size_t(at_nan) - 1];
  EXPECT_TRUE(before.active);
  EXPECT_TRUE(held.frozen);
  EXPECT_FALSE(held.active);
  EXPECT_EQ(held.phi_rad[0], before.phi_rad[0]);
  EXPECT_EQ(held.phi_rad[1], before.phi_rad[1]);
  EXPECT_TRUE(std::isfinite(held.phi_rad[0]) && std::isfinite(held.phi_rad[1]));
  // Good samples again: tracking, control off, the set-point where it was.
  for (size_t k = size_t(at_nan) + 1; k < probe.setpoints.size(); ++k) {
    EXPECT_FALSE(probe.setpoints[k].active);
    EXPECT_FALSE(probe.setpoints[k].frozen);
    EXPECT_EQ(probe.setpoints[k].phi_rad[0], held.phi_rad[0]);
    EXPECT_EQ(probe.setpoints[k].phi_rad[1], held.phi_rad[1]);
  }
  // Some status after the NaN names it (it may have been published at once or with the next
  // period; a later one may say that samples resumed, but must keep the cause).
  bool named = false;
  for (const auto& s : probe.statuses) {
    if (s.utime < held.utime) continue;
    named =
        named || (has(s.reason, "non-finite") && has(s.reason, "seq " + std::to_string(bad.seq)));
  }
  EXPECT_TRUE(named) << "last reason: " << probe.statuses.back().reason;
  EXPECT_FALSE(probe.statuses.back().control_active);
  EXPECT_EQ(probe.statuses.back().samples_rejected, 1);

  // (b) An implausible jump of the device clock (1 s between two 200-Hz samples).
  ASSERT_TRUE(activate_while_publishing(probe, source, 5.0));
  source.run(0.3);
  source.jump_clock(1000000);
  const int64_t jumped = source.next_seq();
  source.run(0.5);
  const long at_jump = setpoint_of_sample(probe.setpoints, jumped);
  ASSERT_GT(at_jump, 0);
  const setpoint_t& before_jump = probe.setpoints[size_t(at_jump) - 1];
  EXPECT_TRUE(before_jump.active);
  for (size_t k = size_t(at_jump); k < probe.setpoints.size(); ++k) {
    EXPECT_FALSE(probe.setpoints[k].active);
    EXPECT_EQ(probe.setpoints[k].phi_rad[0], before_jump.phi_rad[0]);
    EXPECT_EQ(probe.setpoints[k].phi_rad[1], before_jump.phi_rad[1]);
  }
  bool jump_named = false;
  for (const auto& s : probe.statuses)
    if (s.utime >= probe.setpoints[size_t(at_jump)].utime)
      jump_named = jump_named || s.reason_code == tracker_status_t::REASON_IMU_TIME_JUMP;
  EXPECT_TRUE(jump_named) << "last reason: " << probe.statuses.back().reason;

  // The tracker kept running through all of it and stops cleanly.
  ASSERT_EQ(kill(tracker.pid(), SIGINT), 0);
  const CommandResult& t = tracker.join();
  EXPECT_EQ(t.exit_code, 0) << t.out << t.err;
}

}  // namespace

namespace {

// The four-channel control under the sEMG watchdog: a real forearm-acquire publishing the demo's
// IMU and sEMG is killed while the control is on; the set-point holds, control goes off with the
// reason, and once a new source streams again an activation works. The IMU stalls at the same
// moment: the status must name the sEMG, whose watchdog is the one that acts under this scheme.
TEST(SafetyProcess, KillingTheEmgSourceHoldsTheFourChannelSetpointAndSaysWhy) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SAFEE" + std::to_string(getpid()) + "_";
  Probe probe(url, prefix);
  std::vector<std::string> argv = tracker_argv(url, prefix);
  argv.insert(argv.end(), {"--scheme", "emg4", "--emg-stale-ms", "100"});
  Background tracker(argv, 60.0);
  const std::vector<std::string> source = {
      bin("forearm-acquire"), "--lcm-url", url, "--channel-prefix", prefix, "--emg", "demo"};
  auto acquire = std::make_unique<Background>(source, 60.0);
  ASSERT_TRUE(probe.wait_for([&] { return !probe.setpoints.empty(); }, 20.0))
      << "no set-point from the tracker";
  ASSERT_TRUE(probe.activate(10.0)) << "control never became active";
  probe.pump(0.5);
  ASSERT_EQ(kill(acquire->pid(), SIGKILL), 0);
  const size_t after_kill = probe.statuses.size();
  ASSERT_TRUE(probe.wait_for(
      [&] {
        for (size_t k = after_kill; k < probe.statuses.size(); ++k)
          if (probe.statuses[k].reason_code == tracker_status_t::REASON_EMG_STALE) return true;
        return false;
      },
      5.0))
      << "no status naming the sEMG; last: "
      << (probe.statuses.empty() ? "" : probe.statuses.back().reason);
  EXPECT_FALSE(probe.statuses.back().control_active);
  EXPECT_TRUE(has(probe.statuses.back().reason, "limit 100 ms")) << probe.statuses.back().reason;
  const long frozen = find_from(probe.setpoints, 0, [](auto& s) { return s.frozen; });
  ASSERT_GT(frozen, 0) << "no held set-point was published";
  EXPECT_EQ(probe.setpoints[size_t(frozen)].phi_rad[0],
            probe.setpoints[size_t(frozen) - 1].phi_rad[0]);
  EXPECT_FALSE(probe.setpoints[size_t(frozen)].active);
  // While nothing streams, activation is refused with the reason.
  probe.command(control_cmd_t::ACTIVATE);
  ASSERT_TRUE(probe.wait_for(
      [&] {
        return probe.statuses.back().reason_code ==
               tracker_status_t::REASON_ACTIVATION_REFUSED_INPUT;
      },
      3.0))
      << probe.statuses.back().reason;
  acquire.reset();
  Background again(source, 60.0);
  EXPECT_TRUE(probe.activate(10.0))
      << "no activation after the sEMG resumed: " << probe.statuses.back().reason;
}

// The clutch rule over the bus: while TASK_STATE says a trial runs, the participant's second
// click (viz:click, DEACTIVATE) leaves control on and the status says it was ignored; the task's
// own DEACTIVATE (another source) still switches it off. A task with --clutch free lets the click
// through.
TEST(SafetyProcess, AClickDuringATrialIsIgnoredUnderTheClutchRule) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "SAFEC" + std::to_string(getpid()) + "_";
  Probe probe(url, prefix);
  Background tracker(tracker_argv(url, prefix), 60.0);
  Background acquire({bin("forearm-acquire"), "--lcm-url", url, "--channel-prefix", prefix}, 60.0);
  auto lcm = bus::open_lcm(url);
  const bus::Channels ch{prefix};
  const auto state = [&](int8_t phase, int8_t clutch) {
    task_state_t m{};
    m.task = "cursor";
    m.device = "imu";
    m.trial = 1;
    m.phase = phase;
    m.clutch = clutch;
    lcm->publish(ch.task_state(), &m);
  };
  const auto click = [&](int8_t command) {
    control_cmd_t m{};
    m.command = command;
    m.source = "viz:click";
    lcm->publish(ch.control_cmd(), &m);
  };
  ASSERT_TRUE(probe.wait_for([&] { return !probe.setpoints.empty(); }, 20.0));
  state(task_state_t::PHASE_RUNNING, task_state_t::CLUTCH_ONE_ACTIVATION_PER_TRIAL);
  ASSERT_TRUE(probe.activate(10.0));
  click(control_cmd_t::DEACTIVATE);
  ASSERT_TRUE(probe.wait_for(
      [&] { return probe.statuses.back().reason_code == tracker_status_t::REASON_SWITCH_IGNORED; },
      3.0))
      << probe.statuses.back().reason;
  const size_t after_click = probe.setpoints.size();
  probe.pump(0.3);
  ASSERT_GT(probe.setpoints.size(), after_click);
  EXPECT_EQ(find_from(probe.setpoints, after_click, [](auto& s) { return !s.active; }), -1)
      << "control went off after the ignored click";
  probe.command(control_cmd_t::DEACTIVATE);  // the task or the conductor: always obeyed
  EXPECT_TRUE(probe.wait_for([&] { return !probe.setpoints.back().active; }, 3.0));
  // Under the free rule the same click switches off.
  state(task_state_t::PHASE_RUNNING, task_state_t::CLUTCH_FREE);
  ASSERT_TRUE(probe.activate(10.0));
  probe.pump(0.1);
  click(control_cmd_t::DEACTIVATE);
  EXPECT_TRUE(probe.wait_for([&] { return !probe.setpoints.back().active; }, 3.0))
      << probe.statuses.back().reason;
}

}  // namespace

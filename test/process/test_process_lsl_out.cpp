// forearm-lsl-out with real processes, a real bus and the real liblsl: forearm-acquire,
// forearm-track and forearm-lsl-out run a short session while the test plays the task runner
// and the operator on the bus (TASK_STATE, TRIAL_RESULT, CONTROL_CMD) and reads the outlets with
// LSL inlets of its own. Every set-point and orientation on the bus arrives on LSL once, in
// order, with the bus's values, stamped with the bus time moved to LSL's clock (within 2 ms);
// the markers are the events the test caused, in order. forearm-lab --lsl-out does the same for
// a demo session, checked against the session's log, and the manifest names the node and its
// streams; and for a real task runner's trials. Bad options are one-line errors.

#include "lsl/lsl.hpp"
#include "lsl_out/lsl_out_streams.hpp"
#include "support/background_bus.hpp"
#include "support/lsl_scope.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/orientation_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kTolerance_s = 2e-3;

class LslOutProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { use_machine_scope_lsl("test_process_lsl_out"); }
};

// One outlet read continuously on a thread of its own: an inlet whose outlet goes away drops
// what it still holds.
class Reader {
 public:
  // recover: liblsl's own recovery, which finds an outlet with the same source_id again (what
  // LabRecorder's inlets do).
  explicit Reader(const lsl::StreamInfo& info, bool recover = false) {
    inlet_ = std::make_unique<lsl::Inlet>(info, 360.0, recover);
    inlet_->open(10.0);
    strings_ = info.describe().format == lsl::ChannelFormat::kString;
    thread_ = std::thread([this] { loop(); });
  }
  ~Reader() {
    stop_ = true;
    thread_.join();
  }
  size_t count() {
    std::lock_guard<std::mutex> l(mutex_);
    return stamps.size();
  }
  std::mutex mutex_;
  std::vector<double> values, stamps, arrivals;
  std::vector<std::string> texts;

 private:
  // Polls without waiting (a pull with a timeout waits for a full buffer), so `arrivals` says
  // when each sample reached this process, to within the 0.5 ms between polls.
  void loop() {
    std::vector<double> v, t;
    while (!stop_) {
      lsl::PullStatus status = lsl::PullStatus::kOk;
      bool got = false;
      if (strings_) {
        std::vector<std::string> s;
        double ts = 0;
        if (inlet_->pull_string(s, ts, 0.0, status)) {
          std::lock_guard<std::mutex> l(mutex_);
          texts.push_back(s.at(0));
          stamps.push_back(ts);
          arrivals.push_back(lsl::local_clock());
          got = true;
        }
      } else {
        v.clear();
        t.clear();
        status = inlet_->pull_chunk(v, t, 0.0);
        const double now = lsl::local_clock();
        std::lock_guard<std::mutex> l(mutex_);
        values.insert(values.end(), v.begin(), v.end());
        stamps.insert(stamps.end(), t.begin(), t.end());
        arrivals.insert(arrivals.end(), t.size(), now);
        got = !t.empty();
      }
      if (status == lsl::PullStatus::kLost) return;
      if (!got) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  std::unique_ptr<lsl::Inlet> inlet_;
  bool strings_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Readers of forearm-lsl-out's outlets (setpoints, orientation, markers), found by one resolve:
// one query wave finds all three, where three resolves one after the other take a wave each.
std::map<std::string, std::unique_ptr<Reader>> open_readers(const std::string& prefix,
                                                            bool recover = false) {
  std::map<std::string, std::unique_ptr<Reader>> readers;
  for (const lsl::StreamInfo& info :
       lsl::resolve("starts-with(name,'" + prefix + "forearm-')", 10.0, 3)) {
    const std::string name =
        info.describe().name.substr(prefix.size() + std::string("forearm-").size());
    readers[name] = std::make_unique<Reader>(info, recover);
  }
  if (readers.size() != 3)
    throw std::runtime_error("found " + std::to_string(readers.size()) + " of the 3 outlets");
  return readers;
}

// What the test hears on the bus: the truth the LSL side is checked against.
class Bus {
 public:
  Bus(const std::string& url, const std::string& prefix)
      : prefix_(prefix), io_(url, prefix, mutex_) {
    bus::subscribe(io_.lcm(), prefix + "SETPOINT", &Bus::on_setpoint, this);
    bus::subscribe(io_.lcm(), prefix + "ORIENTATION", &Bus::on_orientation, this);
    bus::subscribe(io_.lcm(), prefix + "TRACKER_STATUS", &Bus::on_status, this);
    bus::subscribe(io_.lcm(), prefix + "TASK_STATE", &Bus::on_task_state, this);
    bus::subscribe(io_.lcm(), prefix + "TRIAL_RESULT", &Bus::on_trial_result, this);
    io_.start();
  }
  int64_t command(int8_t what) { return io_.command(what, "test"); }
  template <class M>
  void publish(const std::string& channel, const M& m) {
    io_.lcm().publish(prefix_ + channel, &m);
  }
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    return io_.wait_for(pred, timeout_s);
  }
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    setpoints.push_back(*m);
  }
  void on_orientation(const lcm::ReceiveBuffer*, const std::string&, const orientation_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    orientations.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    statuses.push_back(*m);
  }
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    task_states.push_back(*m);
  }
  void on_trial_result(const lcm::ReceiveBuffer*, const std::string&, const trial_result_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    trial_results.push_back(*m);
  }
  std::mutex mutex_;
  std::vector<task_state_t> task_states;
  std::vector<trial_result_t> trial_results;
  std::vector<setpoint_t> setpoints;
  std::vector<orientation_t> orientations;
  std::vector<tracker_status_t> statuses;

 private:
  std::string prefix_;
  BackgroundBus io_;  // last: its thread stops before the data above goes
};

// A bus utime and an LSL timestamp of this host, in seconds apart.
double clock_error_s(double lsl_ts, int64_t utime, double epoch_minus_local_s) {
  return lsl_ts + epoch_minus_local_s - double(utime) * 1e-6;
}

task_state_t task_state(int run, int trial, int8_t phase) {
  task_state_t m{};
  m.utime = bus::host_utime();
  m.task = "cursor";
  m.device = "imu";
  m.run = run;
  m.trial = trial;
  m.trials_in_run = 1;
  m.phase = phase;
  m.target_rad[0] = 0.25;
  m.target_rad[1] = -0.5;
  m.target_radius_rad = 0.0625;
  m.timeout_s = 15;
  m.message = "a message with spaces";
  return m;
}

TEST_F(LslOutProcess, ASessionsSetpointsOrientationsAndEventsArriveOnLslOnTheBusClock) {
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LSLOUT" + std::to_string(getpid()) + "_";
  const std::vector<std::string> node = {"--lcm-url", url, "--channel-prefix", prefix};
  Bus bus(url, prefix);

  std::atomic<int> out_pid{0}, track_pid{0};
  CommandResult out, track;
  std::thread out_thread([&] {
    std::vector<std::string> argv = {bin("forearm-lsl-out"), "--rig-id", "test-rig"};
    argv.insert(argv.end(), node.begin(), node.end());
    out = run_command(argv, CommandOptions{60.0, {}, {{0.0, [&](int pid) { out_pid = pid; }}}});
  });
  std::map<std::string, std::unique_ptr<Reader>> readers;
  try {
    readers = open_readers(prefix);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  Reader* setpoints = readers["setpoints"].get();
  Reader* orientation = readers["orientation"].get();
  Reader* markers = readers["markers"].get();
  std::thread track_thread([&] {
    std::vector<std::string> argv = {bin("forearm-track")};
    argv.insert(argv.end(), node.begin(), node.end());
    track = run_command(argv, CommandOptions{60.0, {}, {{0.0, [&](int pid) { track_pid = pid; }}}});
  });
  // The tracker first, and its last status on the bus, then forearm-lsl-out once it has pushed it.
  const auto stop_tracker = [&] {
    if (track_pid > 0) kill(track_pid, SIGTERM);
    if (track_thread.joinable()) track_thread.join();
  };
  const auto stop = [&] {
    stop_tracker();
    if (out_pid > 0) kill(out_pid, SIGTERM);
    out_thread.join();
  };
  if (!setpoints || !orientation || !markers) return stop();
  if (!bus.wait_for([&] { return !bus.statuses.empty(); }, 10.0)) {
    stop();
    FAIL() << "no TRACKER_STATUS from forearm-track";
  }

  // The source, and while it streams: control on and off, then one trial of a task.
  CommandResult acquire;
  std::thread acquire_thread([&] {
    std::vector<std::string> argv = {
        bin("forearm-acquire"), "--rate", "200",    "--duration", "3", "--motion", "demo",
        "--motion-duration",    "3",      "--rest", "0.5"};
    argv.insert(argv.end(), node.begin(), node.end());
    acquire = run_command(argv, CommandOptions{30.0, {}, {}});
  });
  const auto tracking = [&] {
    return !bus.statuses.empty() && bus.statuses.back().state == tracker_status_t::STATE_TRACKING;
  };
  const auto last_active = [&](bool active) {
    return !bus.setpoints.empty() && bus.setpoints.back().active == active;
  };
  EXPECT_TRUE(bus.wait_for(tracking, 10.0));
  std::vector<std::pair<std::string, int64_t>> expected;  // marker text and bus time
  expected.push_back({"command name=activate source=test", bus.command(control_cmd_t::ACTIVATE)});
  EXPECT_TRUE(bus.wait_for([&] { return last_active(true); }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  expected.push_back(
      {"command name=deactivate source=test", bus.command(control_cmd_t::DEACTIVATE)});
  EXPECT_TRUE(bus.wait_for([&] { return last_active(false); }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));

  const std::string target =
      " task=cursor device=imu target_phi1_rad=0.25 target_phi2_rad=-0.5 "
      "target_radius_rad=0.0625 start_phi1_rad=0 start_phi2_rad=0 origin_target=0 timeout_s=15";
  const auto state = [&](int run, int trial, int8_t phase, std::vector<std::string> texts) {
    for (int repeat = 0; repeat < 3; ++repeat) {  // TASK_STATE repeats; markers only on changes
      const task_state_t m = task_state(run, trial, phase);
      bus.publish("TASK_STATE", m);
      if (repeat == 0)
        for (const std::string& t : texts) expected.push_back({t, m.utime});
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
    }
  };
  state(0, 0, task_state_t::PHASE_IDLE, {"task_phase phase=idle run=0 trial=0"});
  state(1, 1, task_state_t::PHASE_WAITING,
        {"trial_start run=1 trial=1" + target, "task_phase phase=waiting run=1 trial=1"});
  state(1, 1, task_state_t::PHASE_RUNNING, {"task_phase phase=running run=1 trial=1"});
  state(1, 1, task_state_t::PHASE_IN_TARGET, {"task_phase phase=in_target run=1 trial=1"});
  trial_result_t r{};
  r.utime = bus::host_utime();
  r.run = 1;
  r.trial = 1;
  r.success = true;
  r.completion_time_s = 1.25;
  r.path_efficiency = 0.5;
  r.t_first_move_s = 0.375;
  r.t_end_s = NAN;
  bus.publish("TRIAL_RESULT", r);
  expected.push_back(
      {"trial_end run=1 trial=1 success=1 completion_time_s=1.25 path_efficiency=0.5 overshoots=0 "
       "t_first_move_s=0.375 t_end_s=nan",
       r.utime});
  state(1, 1, task_state_t::PHASE_SUCCESS, {"task_phase phase=success run=1 trial=1"});
  state(1, 1, task_state_t::PHASE_BREAK, {"task_phase phase=break run=1 trial=1"});
  state(1, 1, task_state_t::PHASE_DONE, {"task_phase phase=done run=1 trial=1"});
  acquire_thread.join();
  EXPECT_EQ(acquire.exit_code, 0) << acquire.err;

  stop_tracker();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Everything the bus carried has reached the inlets (or 5 s have passed).
  size_t bus_setpoints = 0, bus_orientations = 0;
  bus.wait_for(
      [&] {
        bus_setpoints = bus.setpoints.size();
        bus_orientations = bus.orientations.size();
        return true;
      },
      1.0);
  for (int i = 0;
       i < 500 && (setpoints->count() < bus_setpoints || orientation->count() < bus_orientations);
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double offset = lsl::epoch_minus_local_clock_s();
  stop();
  EXPECT_EQ(out.exit_code, 0) << out.err;
  EXPECT_EQ(track.exit_code, 0) << track.err;

  std::lock_guard<std::mutex> l(bus.mutex_);
  ASSERT_GT(bus.setpoints.size(), 400u);  // 3 s at 200 Hz
  // Set-points: every one once, in order, the bus's values, stamped with its utime.
  {
    std::lock_guard<std::mutex> g(setpoints->mutex_);
    ASSERT_EQ(setpoints->stamps.size(), bus.setpoints.size());
    size_t worst = 0;
    double worst_s = 0;
    for (size_t k = 0; k < bus.setpoints.size(); ++k) {
      const setpoint_t& m = bus.setpoints[k];
      const double* x = &setpoints->values[k * 6];
      ASSERT_EQ(x[0], m.phi_rad[0]) << k;
      ASSERT_EQ(x[1], m.phi_rad[1]) << k;
      ASSERT_EQ(x[2], m.active ? 1.0 : 0.0) << k;
      ASSERT_EQ(x[3], m.frozen ? 1.0 : 0.0) << k;
      ASSERT_EQ(x[4], double(m.mode)) << k;
      ASSERT_NEAR(x[5], double(m.utime - m.sample_utime) * 1e-6, 1e-12) << k;
      const double e = std::fabs(clock_error_s(setpoints->stamps[k], m.utime, offset));
      if (e > worst_s) worst_s = e, worst = k;
    }
    EXPECT_LT(worst_s, kTolerance_s) << "set-point " << worst;
    // For the record (no assertion: timing belongs to benchmarks): set-point published on the
    // bus → sample in this process's inlet.
    std::vector<double> latency_ms;
    for (size_t k = 0; k < bus.setpoints.size(); ++k)
      latency_ms.push_back((setpoints->arrivals[k] - setpoints->stamps[k]) * 1e3);
    std::sort(latency_ms.begin(), latency_ms.end());
    std::printf(
        "set-points: %zu on the bus and on LSL, largest stamp error %.1f us; bus -> LSL inlet "
        "latency "
        "p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
        bus.setpoints.size(), worst_s * 1e6, latency_ms[latency_ms.size() / 2],
        latency_ms[latency_ms.size() * 99 / 100], latency_ms.back());
  }
  // Orientations: the same, stamped with their IMU sample's utime.
  {
    std::lock_guard<std::mutex> g(orientation->mutex_);
    ASSERT_EQ(orientation->stamps.size(), bus.orientations.size());
    double worst_s = 0;
    for (size_t k = 0; k < bus.orientations.size(); ++k) {
      const orientation_t& m = bus.orientations[k];
      const double* x = &orientation->values[k * 8];
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(x[i], m.q_nb[i]) << k;
        ASSERT_EQ(x[4 + i], m.q_ns[i]) << k;
      }
      worst_s = std::max(worst_s,
                         std::fabs(clock_error_s(orientation->stamps[k], m.sample_utime, offset)));
    }
    EXPECT_LT(worst_s, kTolerance_s);
  }
  // Markers: the control's, from the set-points' active flag, at the set-point that changed it.
  for (size_t k = 0; k < bus.setpoints.size(); ++k) {
    const bool was = k > 0 && bus.setpoints[k - 1].active;
    if (bus.setpoints[k].active == was) continue;
    const std::string text =
        bus.setpoints[k].active ? "control_on mode=imu" : "control_off mode=imu";
    // After its command, before the next command or the task's first state.
    const auto at = std::find_if(expected.begin(), expected.end(),
                                 [&](const auto& e) { return e.second > bus.setpoints[k].utime; });
    expected.insert(at, {text, bus.setpoints[k].utime});
  }
  const char* state_names[] = {"waiting_for_imu", "tracking", "active",
                               "frozen",          "aligning", "calibrating"};
  std::vector<std::pair<std::string, int64_t>> tracker_changes;
  for (size_t k = 0; k < bus.statuses.size(); ++k) {
    const tracker_status_t& m = bus.statuses[k];
    if (k > 0 && m.state == bus.statuses[k - 1].state) continue;
    tracker_changes.push_back({std::string("tracker_state state=") + state_names[m.state] +
                                   " reason=" + lsl_out::marker_value(m.reason),
                               m.utime});
  }
  std::lock_guard<std::mutex> g(markers->mutex_);
  std::vector<std::pair<std::string, double>> events, tracker;
  for (size_t k = 0; k < markers->texts.size(); ++k)
    (markers->texts[k].rfind("tracker_state ", 0) == 0 ? tracker : events)
        .push_back({markers->texts[k], markers->stamps[k]});
  ASSERT_EQ(events.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(events[k].first, expected[k].first) << k;
    EXPECT_LT(std::fabs(clock_error_s(events[k].second, expected[k].second, offset)), kTolerance_s)
        << events[k].first;
  }
  // The tracker's changes of state, each once, at its status's time.
  ASSERT_EQ(tracker.size(), tracker_changes.size());
  for (size_t k = 0; k < tracker.size(); ++k) {
    EXPECT_EQ(tracker[k].first, tracker_changes[k].first);
    EXPECT_LT(std::fabs(clock_error_s(tracker[k].second, tracker_changes[k].second, offset)),
              kTolerance_s);
  }
  EXPECT_NE(out.out.find("pushed " + std::to_string(bus.setpoints.size()) + " set-points, " +
                         std::to_string(bus.orientations.size()) + " orientations, " +
                         std::to_string(markers->texts.size()) + " markers"),
            std::string::npos)
      << out.out;
}

TEST_F(LslOutProcess, ForearmLabLslOutRecordsTheDemoSessionsSetpointsOnLsl) {
  TempDir root("lab-lsl-out");
  const std::string prefix = "LABLSL" + std::to_string(getpid()) + "_";
  std::map<std::string, std::unique_ptr<Reader>> readers;
  std::thread open([&] {  // while the lab starts: its outlets come up first
    try {
      readers = open_readers(prefix);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  });
  const CommandResult r = run_command(
      {bin("forearm-lab"), "--demo", "--lsl-out", "--session-root", root.path(), "--duration", "3",
       "--no-viz", "--lcm-url", isolated_lcm_url(), "--channel-prefix", prefix},
      CommandOptions{60.0, {}, {}});
  open.join();
  const double offset = lsl::epoch_minus_local_clock_s();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  Reader* setpoints = readers["setpoints"].get();
  Reader* markers = readers["markers"].get();
  ASSERT_TRUE(setpoints && markers);
  const fs::path dir = only_session_folder(root.path());
  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  ASSERT_GT(log.setpoints.size(), 200u);

  // The manifest names the node and the streams it published.
  std::ifstream in(dir / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  ASSERT_TRUE(manifest["nodes"].contains("lsl-out")) << manifest.dump(2);
  EXPECT_NE(manifest["nodes"]["lsl-out"]["command"].get<std::string>().find("forearm-lsl-out"),
            std::string::npos);
  EXPECT_EQ(manifest["nodes"]["lsl-out"]["exit"], "exited with code 0");
  EXPECT_EQ(manifest["lsl_out"]["streams"][0]["name"], prefix + "forearm-setpoints");
  EXPECT_EQ(manifest["lsl_out"]["streams"][0]["source_id"].get<std::string>().rfind("forearm:", 0),
            0u);
  EXPECT_EQ(manifest["lsl_out"]["lslapicfg"], std::string(std::getenv("LSLAPICFG")));

  // The inlet joined while the tracker started; from its first set-point on, every one of the
  // log's arrived once, in order, with its value and time.
  std::lock_guard<std::mutex> g(setpoints->mutex_);
  ASSERT_FALSE(setpoints->stamps.empty());
  const double first = setpoints->stamps[0] + offset;
  size_t k0 = 0;
  double best = INFINITY;
  for (size_t k = 0; k < log.setpoints.size(); ++k) {
    const double e = std::fabs(first - double(log.setpoints[k].utime) * 1e-6);
    if (e < best) best = e, k0 = k;
  }
  ASSERT_LT(best, kTolerance_s);
  EXPECT_LT(k0, log.setpoints.size() / 2) << "the inlet joined late";
  ASSERT_EQ(setpoints->stamps.size(), log.setpoints.size() - k0);
  for (size_t k = k0; k < log.setpoints.size(); ++k) {
    const size_t j = k - k0;
    ASSERT_EQ(setpoints->values[j * 6], log.setpoints[k].phi_rad[0]) << k;
    ASSERT_EQ(setpoints->values[j * 6 + 1], log.setpoints[k].phi_rad[1]) << k;
    ASSERT_LT(std::fabs(clock_error_s(setpoints->stamps[j], log.setpoints[k].utime, offset)),
              kTolerance_s)
        << k;
  }
  // The end of the session: the source stops (the tracker freezes the set-point and switches
  // control off), then the lab's DEACTIVATE. (Its ACTIVATE comes as soon as the tracker tracks,
  // before an inlet opened while the lab started can be there.)
  std::lock_guard<std::mutex> m(markers->mutex_);
  const auto at = [&](const std::string& t) {
    return std::find_if(markers->texts.begin(), markers->texts.end(),
                        [&](const std::string& x) { return x.rfind(t, 0) == 0; }) -
           markers->texts.begin();
  };
  const long n = long(markers->texts.size());
  EXPECT_LT(at("control_off mode=imu"), n);
  EXPECT_LT(at("tracker_state state=frozen reason="), n);
  EXPECT_LT(at("command name=deactivate source=lab:script"), n);
  EXPECT_LT(at("control_off mode=imu"), at("command name=deactivate source=lab:script"));
}

// The pid of the child of `parent` whose executable is `comm` (as /proc/<pid>/stat names it), or 0.
int child_pid(int parent, const std::string& comm) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const size_t open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    int ppid = 0;
    char state = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) != 2) continue;
    if (ppid == parent && stat.substr(open + 1, close - open - 1) == comm) return std::stoi(pid);
  }
  return 0;
}

// The value of `key` in a marker ("" when it has none).
std::string field(const std::string& marker, const std::string& key) {
  const size_t at = marker.find(" " + key + "=");
  if (at == std::string::npos) return "";
  const size_t from = at + key.size() + 2;
  return marker.substr(from, marker.find(' ', from) - from);
}

// A real task runner's trials: forearm-lab --lsl-out with a simulated participant doing two
// cursor trials with the mouse; the test is the operator who presses Start once its inlets are
// open. Before that, forearm-lsl-out is killed: the lab restarts it, and the test's inlets, with
// liblsl's recovery like LabRecorder's, find the new outlets by their unchanged source ids. Each
// trial's start (with the target the runner showed) and end (with its outcome) then arrive in
// order, stamped with the bus times of the TASK_STATE and TRIAL_RESULT that announced them.
TEST_F(LslOutProcess, ARealTaskRunnersTrialsArriveAsMarkersInOrder) {
  TempDir root("lab-lsl-task");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LSLTASK" + std::to_string(getpid()) + "_";
  Bus bus(url, prefix);
  std::map<std::string, std::unique_ptr<Reader>> readers;
  std::thread open([&] {
    try {
      readers = open_readers(prefix, true);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  });
  CommandResult r;
  std::atomic<int> lab_pid{0};
  std::thread lab([&] {
    r = run_command({bin("forearm-lab"),
                     "--task",
                     "cursor",
                     "--device",
                     "mouse",
                     "--simulated-participant",
                     "--participant-seed",
                     "3",
                     "--runs",
                     "1",
                     "--trials-per-run",
                     "2",
                     "--timeout-s",
                     "6",
                     "--no-viz",
                     "--lsl-out",
                     "--session-root",
                     root.path(),
                     "--lcm-url",
                     url,
                     "--channel-prefix",
                     prefix},
                    CommandOptions{90.0, {}, {{0.0, [&](int pid) { lab_pid = pid; }}}});
  });
  open.join();
  EXPECT_TRUE(bus.wait_for([&] { return !bus.task_states.empty(); }, 15.0)) << "no TASK_STATE";
  // Kill forearm-lsl-out; the set-points (the tracker's and the simulated mouse's, ~200/s) come
  // back through the same inlet once the restarted node's outlet is found.
  const int killed = lab_pid > 0 ? child_pid(lab_pid, "forearm-lsl-out") : 0;
  EXPECT_GT(killed, 0);
  Reader* setpoints = readers["setpoints"].get();
  if (killed > 0 && setpoints) {
    kill(killed, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const size_t before = setpoints->count();
    for (int i = 0; i < 1000 && setpoints->count() < before + 50; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_GE(setpoints->count(), before + 50) << "the inlet did not find the restarted outlet";
    EXPECT_NE(child_pid(lab_pid, "forearm-lsl-out"), killed);
  }
  control_cmd_t start{};
  start.utime = bus::host_utime();
  start.command = 0;  // bus/task_commands.hpp: the operator panel's task buttons
  start.argument = "task:start";
  start.source = "test:panel";
  bus.publish("CONTROL_CMD", start);
  lab.join();
  const double offset = lsl::epoch_minus_local_clock_s();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("node 'lsl-out' killed by signal 9"), std::string::npos) << r.err;
  {
    std::ifstream in(only_session_folder(root.path()) / "manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    ASSERT_TRUE(manifest.contains("restarts")) << manifest.dump(1);
    EXPECT_EQ(manifest["restarts"][0]["node"], "lsl-out");
    EXPECT_EQ(manifest["nodes"]["lsl-out"]["exit"], "exited with code 0");  // the restarted one
  }
  Reader* markers = readers["markers"].get();
  ASSERT_TRUE(markers);

  std::lock_guard<std::mutex> l(bus.mutex_);
  ASSERT_EQ(bus.trial_results.size(), 2u);
  std::lock_guard<std::mutex> g(markers->mutex_);
  std::vector<std::pair<std::string, double>> events;
  for (size_t k = 0; k < markers->texts.size(); ++k) {
    const std::string& t = markers->texts[k];
    if (t.rfind("trial_", 0) == 0 || t.rfind("command name=task:", 0) == 0 ||
        t == "task_phase phase=done run=1 trial=2")
      events.push_back({t, markers->stamps[k]});
  }
  ASSERT_EQ(events.size(), 6u);
  EXPECT_EQ(events[0].first, "command name=task:start source=test:panel");
  EXPECT_LT(std::fabs(clock_error_s(events[0].second, start.utime, offset)), kTolerance_s);
  for (int trial = 1; trial <= 2; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::string& shown = events[2 * trial - 1].first;
    const std::string& ended = events[2 * trial].first;
    EXPECT_EQ(
        shown.rfind(
            "trial_start run=1 trial=" + std::to_string(trial) + " task=cursor device=mouse ", 0),
        0u)
        << shown;
    // The first TASK_STATE that showed the trial: its target and time.
    const auto state =
        std::find_if(bus.task_states.begin(), bus.task_states.end(), [&](const task_state_t& m) {
          return m.trial == trial && m.run == 1 && m.phase >= task_state_t::PHASE_WAITING &&
                 m.phase <= task_state_t::PHASE_IN_TARGET;
        });
    ASSERT_NE(state, bus.task_states.end());
    EXPECT_NEAR(std::stod(field(shown, "target_phi1_rad")), state->target_rad[0], 1e-8);
    EXPECT_NEAR(std::stod(field(shown, "target_phi2_rad")), state->target_rad[1], 1e-8);
    EXPECT_NEAR(std::stod(field(shown, "target_radius_rad")), state->target_radius_rad, 1e-8);
    EXPECT_LT(std::fabs(clock_error_s(events[2 * trial - 1].second, state->utime, offset)),
              kTolerance_s);
    const trial_result_t& result = bus.trial_results[trial - 1];
    EXPECT_EQ(ended.rfind("trial_end run=1 trial=" + std::to_string(trial) +
                              " success=" + (result.success ? "1" : "0"),
                          0),
              0u)
        << ended;
    if (std::isfinite(result.completion_time_s))
      EXPECT_NEAR(std::stod(field(ended, "completion_time_s")), result.completion_time_s, 1e-6);
    EXPECT_LT(std::fabs(clock_error_s(events[2 * trial].second, result.utime, offset)),
              kTolerance_s);
  }
  EXPECT_EQ(events[5].first, "task_phase phase=done run=1 trial=2");
}

TEST_F(LslOutProcess, BadOptionsGetOneClearLine) {
  for (const std::vector<std::string>& argv : std::vector<std::vector<std::string>>{
           {bin("forearm-lsl-out"), "--duration", "-1"}, {bin("forearm-lsl-out"), "--bogus"}}) {
    const CommandResult r = run_command(argv, CommandOptions{10.0, {}, {}});
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.signal, 0);
    EXPECT_NE(r.err.find(argv[1]), std::string::npos) << r.err;
  }
  const CommandResult help =
      run_command({bin("forearm-lsl-out"), "--help"}, CommandOptions{10.0, {}, {}});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  EXPECT_NE(help.out.find("--channel-prefix"), std::string::npos);
}

}  // namespace

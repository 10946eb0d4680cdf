// The live guided calibration as real processes on a real bus: forearm-track waits; the test
// sends CONTROL_CMD CALIBRATE_START; forearm-acquire replays the simulator's calibration sequence
// (bmx055 errors, known seed) four times faster than real time, keeping the device clock. The
// tracker must report progress in TRACKER_STATUS, publish CALIBRATION with parameters close to
// the simulator's truth, save a file that loads back to the same parameters, and report the new
// calibration id. A second forearm-track started with --calibration FILE says it uses it; a bad
// file is a one-line error naming the file and the field.
#include "acquisition/simulated_imu.hpp"
#include "bus/lcm_connection.hpp"
#include "calibration/calibration_file.hpp"
#include "simulation/forearm_motion.hpp"
#include "support/background_bus.hpp"
#include "support/calibration_data.hpp"
#include "support/run_command.hpp"

#include "forearm/calibration_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr int kPoses = 14;  // in the recording; the tracker solves after 11 distinct ones
constexpr double kHold = 2.0;
constexpr uint64_t kSeed = 17;
constexpr double kRate = 100.0;

struct Recording {
  ImuErrorSettings truth;
  Vec3 mean_gyro_bias = Vec3::Zero(), mean_accel_bias = Vec3::Zero();
  double duration_s = 0.0;
};

void write_csv(std::ofstream& f, const ImuSample& x) {
  f << x.device_time_us * 1e-6 << ',' << x.accel_m_s2.x() << ',' << x.accel_m_s2.y() << ','
    << x.accel_m_s2.z() << ',' << x.gyro_rad_s.x() << ',' << x.gyro_rad_s.y() << ','
    << x.gyro_rad_s.z() << ',' << x.temperature_c << '\n';
}

// Hand-held: 20 s on the table, then tremor of up to 2 °/s and 0.1 m/s² peak in every pose
// (calibration_data.hpp), as a CSV.
Recording write_hand_held_recording(const std::string& path) {
  CalibrationRecordSettings c;
  c.poses = kPoses;
  c.hold_s = kHold;
  c.seed = kSeed;
  c.lead_in_s = 20.0;
  c.hand_tremor_rate_rad_s = deg_to_rad(2.0);
  c.hand_tremor_accel_m_s2 = 0.1;
  const CalibrationRecord rec = simulate_calibration(c);
  Recording r;
  r.truth = rec.truth;
  r.mean_gyro_bias = rec.mean_gyro_bias_rad_s;
  r.mean_accel_bias = rec.mean_accel_bias_m_s2;
  r.duration_s = rec.samples.size() / kRate;
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz,temp_c\n";
  f.precision(17);
  for (const ImuSample& x : rec.samples) write_csv(f, x);
  return r;
}

// The calibration sequence forearm-acquire --motion calibration would simulate, as a CSV.
Recording write_recording(const std::string& path) {
  SimulatedImuSettings s;
  s.rate_hz = kRate;
  s.seed = kSeed;
  apply_imu_preset(s, "bmx055");
  CalibrationSequenceSettings c;
  c.poses = kPoses;
  c.hold_s = kHold;
  c.seed = kSeed;
  s.motion = calibration_sequence(c);
  SimulatedImu imu(s);
  Recording r;
  r.truth = s.errors;
  r.duration_s = s.motion.duration_s() + 1.0;
  const int64_t n = int64_t(r.duration_s * kRate);
  std::ofstream f(path);
  f << "t,ax,ay,az,gx,gy,gz,temp_c\n";
  f.precision(17);
  ImuTruth truth;
  for (int64_t k = 0; k < n; ++k) {
    const ImuSample x = imu.sample(k, &truth);
    r.mean_gyro_bias += truth.gyro_bias_rad_s / double(n);
    r.mean_accel_bias += truth.accel_bias_m_s2 / double(n);
    write_csv(f, x);
  }
  return r;
}

class Bus {
 public:
  Bus(const std::string& url, const std::string& prefix) : io_(url, prefix, mutex_) {
    bus::subscribe(io_.lcm(), prefix + "CALIBRATION", &Bus::on_calibration, this);
    bus::subscribe(io_.lcm(), prefix + "TRACKER_STATUS", &Bus::on_status, this);
    io_.start();
  }
  void command(int8_t what) { io_.command(what, "test"); }
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    return io_.wait_for(pred, timeout_s);
  }
  void on_calibration(const lcm::ReceiveBuffer*, const std::string&, const calibration_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    calibrations.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    std::lock_guard<std::mutex> l(mutex_);
    statuses.push_back(*m);
  }
  std::mutex mutex_;
  std::vector<calibration_t> calibrations;
  std::vector<tracker_status_t> statuses;

 private:
  BackgroundBus io_;  // last: its thread stops before the data above goes
};

// forearm-track waits, CALIBRATE_START, forearm-acquire replays the CSV 4× faster than real time.
struct LiveRun {
  CommandResult track, acquire;
  std::vector<calibration_t> calibrations;
  std::vector<tracker_status_t> statuses;
  std::string url, prefix;
};

LiveRun run_live(const std::string& csv, const std::string& out, double duration_s) {
  LiveRun run;
  run.url = isolated_lcm_url();
  run.prefix = "CALIB" + std::to_string(getpid()) + "_";
  Bus bus(run.url, run.prefix);
  std::atomic<int> track_pid{0};
  const double speed = 4.0, budget_s = duration_s / speed + 20.0;
  std::thread tracker([&] {
    CommandOptions o{budget_s, {}, {{0.0, [&](int pid) { track_pid = pid; }}}};
    run.track =
        run_command({bin("forearm-track"), "--lcm-url", run.url, "--channel-prefix", run.prefix,
                     "--calibration-out", out, "--calibration-poses", "11", "--stale-ms", "2000"},
                    o);
  });
  const auto stop = [&] {
    if (track_pid > 0) kill(track_pid, SIGINT);
    tracker.join();
    std::lock_guard<std::mutex> l(bus.mutex_);
    run.calibrations = bus.calibrations;
    run.statuses = bus.statuses;
  };
  if (!bus.wait_for([&] { return !bus.statuses.empty(); }, 10.0)) {
    stop();
    ADD_FAILURE() << "no TRACKER_STATUS";
    return run;
  }
  bus.command(control_cmd_t::CALIBRATE_START);
  if (!bus.wait_for(
          [&] {
            return bus.statuses.back().reason_code == tracker_status_t::REASON_CALIBRATION_STARTED;
          },
          5.0))
    ADD_FAILURE() << "the calibration did not start";
  run.acquire =
      run_command({bin("forearm-acquire"), "--source", "replay", "--replay", csv, "--speed",
                   std::to_string(speed), "--lcm-url", run.url, "--channel-prefix", run.prefix},
                  CommandOptions{budget_s, {}, {}});
  bus.wait_for([&] { return !bus.calibrations.empty(); }, 5.0);
  // Status shows the capture's progress while it ran, then the calibration in effect.
  bus.wait_for([&] { return bus.statuses.back().state == tracker_status_t::STATE_TRACKING; }, 2.0);
  stop();
  return run;
}

TEST(CalibrationLiveProcess, CalibrateStartSolvesPublishesSavesAndAppliesTheCalibration) {
  TempDir dir("calib-live");
  const std::string csv = dir.path() + "/sequence.csv", out = dir.path() + "/live.json";
  const Recording rec = write_recording(csv);
  LiveRun run = run_live(csv, out, rec.duration_s);
  const CommandResult& track = run.track;
  const std::string& url = run.url;
  const std::string& prefix = run.prefix;
  EXPECT_EQ(run.acquire.exit_code, 0) << run.acquire.out << run.acquire.err;
  ASSERT_FALSE(run.calibrations.empty()) << "no CALIBRATION\n" << track.err;
  EXPECT_EQ(track.exit_code, 0) << track.err;
  int most_poses = 0;
  bool guided = false, coverage_seen = false;
  for (const auto& s : run.statuses) {
    if (s.state != tracker_status_t::STATE_CALIBRATING) continue;
    most_poses = std::max(most_poses, s.step_done);
    guided = guided || (s.guidance.find("points up") != std::string::npos &&
                        std::abs(Vec3(s.guidance_direction_s[0], s.guidance_direction_s[1],
                                      s.guidance_direction_s[2])
                                     .norm() -
                                 1.0) < 1e-9);
    coverage_seen = coverage_seen || s.direction_coverage > 0.2;
    EXPECT_EQ(s.step_total, 11);
  }
  EXPECT_GE(most_poses, 8);
  EXPECT_TRUE(guided) << "no guidance with a direction to hold";
  EXPECT_TRUE(coverage_seen) << "coverage never reported";

  const calibration_t& m = run.calibrations.front();
  EXPECT_EQ(m.file_path, out);
  EXPECT_EQ(m.device_id, "csv:sequence.csv");
  EXPECT_GE(m.num_poses, 11);
  const auto& ta = rec.truth.accel;
  const auto& tg = rec.truth.gyro;
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    // Uncalibrated: scale 0.97-1.03, bias ~0.3 m/s² and ~0.5 deg/s, misalignment 0.5-2 deg.
    EXPECT_NEAR(m.accel_scale[i], ta.scale[i], 500e-6 * ta.scale[i]);
    EXPECT_NEAR(m.accel_bias_m_s2[i], rec.mean_accel_bias[i], 5e-3);
    EXPECT_NEAR(m.gyro_scale[i], tg.scale[i], 5e-3);
    EXPECT_NEAR(m.gyro_bias_rad_s[i], rec.mean_gyro_bias[i], deg_to_rad(0.02));
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(m.accel_misalignment[3 * i + j], ta.misalignment(i, j), deg_to_rad(0.05));
      EXPECT_NEAR(m.gyro_misalignment[3 * i + j], tg.misalignment(i, j), deg_to_rad(0.3));
    }
  }
  EXPECT_LT(m.accel_mae_after_m_s2, 0.05 * m.accel_mae_before_m_s2);

  // The file says the same, names the device, and its id is the one in effect.
  const ImuCalibration file = load_calibration_file(out);
  EXPECT_EQ(file.device_serial, "csv:sequence.csv");
  EXPECT_EQ(calibration_id(file), m.calibration_id);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(file.accel.scale[i], m.accel_scale[i]);
    EXPECT_DOUBLE_EQ(file.gyro.bias[i], m.gyro_bias_rad_s[i]);
  }
  EXPECT_EQ(run.statuses.back().calibration_id, m.calibration_id);
  EXPECT_NE(track.err.find("saved to " + out), std::string::npos) << track.err;

  // Loaded at start: the tracker says which calibration it uses.
  const CommandResult again =
      run_command({bin("forearm-track"), "--calibration", out, "--duration", "0.5", "--lcm-url",
                   url, "--channel-prefix", prefix + "B_"},
                  CommandOptions{10.0, {}, {}});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("calibration " + m.calibration_id + " from " + out), std::string::npos)
      << again.err;
}

// The same with the poses hand-held after a rest on the table: the tracker's capture finds the
// poses through the tremor and the calibration is as close to the truth.
TEST(CalibrationLiveProcess, HandHeldWithTremorAfterARestOnTheTable) {
  TempDir dir("calib-hand");
  const std::string csv = dir.path() + "/hand.csv", out = dir.path() + "/hand.json";
  const Recording rec = write_hand_held_recording(csv);
  const LiveRun run = run_live(csv, out, rec.duration_s);
  EXPECT_EQ(run.acquire.exit_code, 0) << run.acquire.out << run.acquire.err;
  ASSERT_FALSE(run.calibrations.empty()) << "no CALIBRATION\n" << run.track.err;
  const calibration_t& m = run.calibrations.front();
  EXPECT_GE(m.num_poses, 11);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    EXPECT_NEAR(m.accel_scale[i], rec.truth.accel.scale[i], 500e-6 * rec.truth.accel.scale[i]);
    EXPECT_NEAR(m.gyro_bias_rad_s[i], rec.mean_gyro_bias[i], deg_to_rad(0.02));
  }
  // Eleven poses leave the fit of each held-out pose nine or ten: about 3e-4 g without tremor
  // too (bench_calibration's 10-pose row); 2e-4 g is the 50-pose target (test_calibration_*).
  EXPECT_LT(m.accel_mae_after_m_s2 / kStandardGravity, 4e-4);
  EXPECT_LT(m.accel_mae_after_m_s2, 0.05 * m.accel_mae_before_m_s2);
}

TEST(CalibrationLiveProcess, AnUnreadableCalibrationFileIsAOneLineErrorNamingFileAndField) {
  TempDir dir("calib-bad");
  const std::string path = dir.path() + "/bad.json";
  std::ofstream(path) << R"({"format": "forearm-calibration", "version": 1, "g_m_s2": 9.81,
    "accel": {"T": [[1,0,0],[0,1,0],[0,0,1]], "K": [1, -1, 1], "b_m_s2": [0,0,0]},
    "gyro": {"T": [[1,0,0],[0,1,0],[0,0,1]], "K": [1, 1, 1], "b_rad_s": [0,0,0]}})";
  const CommandResult r =
      run_command({bin("forearm-track"), "--calibration", path, "--duration", "0.2"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("error: " + path + ": accel.K: scale factors must be positive"),
            std::string::npos)
      << r.err;
  const CommandResult missing =
      run_command({bin("forearm-track"), "--calibration", dir.path() + "/none.json"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

}  // namespace

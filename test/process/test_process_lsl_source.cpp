// forearm-acquire --source lsl against a real LSL device in another process: forearm-lsl-device
// streams IMU or sEMG samples through the real liblsl, writing every sample it pushes (LSL
// timestamp, values in the units it announced) to a truth file. What arrives on LCM must be each
// of those samples exactly once, in SI by this test's own constants, on the LSL timestamps; also
// chunked, float32, irregular, a stream without metadata through a device profile, raw sEMG, the
// outlet going away and coming back with another source_id, a bad profile, and --list.
#include "bus/clock.hpp"
#include "support/acquire_listener.hpp"
#include "support/lsl_scope.hpp"
#include "support/run_command.hpp"

#include "bus/lcm_connection.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kG = 9.80665;

struct TruthRow {
  int run = 0;
  int64_t k = 0;
  double t = 0;
  std::vector<double> v;
};

std::vector<TruthRow> read_truth(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<TruthRow> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    TruthRow r;
    std::getline(ss, cell, ',');
    r.run = std::stoi(cell);
    std::getline(ss, cell, ',');
    r.k = std::stoll(cell);
    std::getline(ss, cell, ',');
    r.t = std::stod(cell);
    while (std::getline(ss, cell, ',')) r.v.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

// What forearm-acquire publishes, with the host time each IMU message arrived.
using Collector = AcquireListener;

class LslSourceProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { use_machine_scope_lsl("test_process_lsl_source"); }

  void SetUp() override {
    url_ = isolated_lcm_url();
    prefix_ = "LSLSRC" + std::to_string(getpid()) + "_" + std::to_string(++counter_) + "_";
    collector_ = std::make_unique<Collector>(url_, prefix_);
  }

  // The device in the background (it waits for the acquire's inlet), forearm-acquire in front.
  CommandResult run_pair(const std::vector<std::string>& device_args,
                         const std::vector<std::string>& acquire_args, double acquire_duration_s,
                         CommandResult* device_result = nullptr) {
    CommandResult device;
    std::thread dev([&] {
      std::vector<std::string> argv = {bin("forearm-lsl-device"), "--truth", truth_path(),
                                       "--wait-consumer", "8"};
      argv.insert(argv.end(), device_args.begin(), device_args.end());
      device = run_command(argv, CommandOptions{40.0, {}, {}});
    });
    std::vector<std::string> argv = {bin("forearm-acquire"),
                                     "--source",
                                     "lsl",
                                     "--duration",
                                     std::to_string(acquire_duration_s),
                                     "--lcm-url",
                                     url_,
                                     "--channel-prefix",
                                     prefix_};
    argv.insert(argv.end(), acquire_args.begin(), acquire_args.end());
    const CommandResult acquire = run_command(argv, CommandOptions{40.0, {}, {}});
    dev.join();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last messages in flight
    EXPECT_EQ(device.exit_code, 0) << device.out << device.err;
    if (device_result) *device_result = device;
    return acquire;
  }

  std::string truth_path() const { return dir_.path() + "/truth.csv"; }

  // Every truth row arrived once, in order, as an IMU sample in SI (gyro_si, accel_si: the
  // device unit's factor), on its LSL timestamp.
  void expect_imu_matches_truth(double gyro_si, double accel_si, double rel_tol) {
    const std::vector<TruthRow> truth = read_truth(truth_path());
    std::lock_guard<std::mutex> l(collector_->mutex);
    const auto& imu = collector_->imu;
    ASSERT_FALSE(truth.empty());
    ASSERT_EQ(imu.size(), truth.size());
    for (size_t i = 0; i < truth.size(); ++i) {
      SCOPED_TRACE("sample " + std::to_string(i));
      const imu_sample_t& m = imu[i];
      const TruthRow& t = truth[i];
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(m.gyro_rad_s[a], t.v[size_t(a)] * gyro_si,
                    rel_tol * std::fabs(t.v[size_t(a)] * gyro_si) + 1e-15);
        EXPECT_NEAR(m.accel_m_s2[a], t.v[size_t(3 + a)] * accel_si,
                    rel_tol * std::fabs(t.v[size_t(3 + a)] * accel_si) + 1e-15);
      }
      EXPECT_NEAR(double(m.device_time_us), t.t * 1e6, 1.0);
      EXPECT_EQ(m.device_counter, int64_t(i));
      EXPECT_EQ(m.seq, int64_t(i));
      EXPECT_EQ(m.flags & imu_sample_t::FLAG_SIMULATED, 0);
      // The host time is the LSL time on the bus's epoch clock: never after the arrival, and
      // once streaming (the first samples wait in the inlet while the source starts) before it
      // by the transport only; a wrong clock mapping would be off by the machine's uptime or more.
      EXPECT_LE(m.utime, collector_->imu_received_us[i] + 2000);
      if (i >= truth.size() / 2) {
        EXPECT_LT(collector_->imu_received_us[i] - m.utime, 200000);
      }
    }
  }

  static inline int counter_ = 0;
  TempDir dir_{"lslsrc"};
  std::string url_, prefix_;
  std::unique_ptr<Collector> collector_;
};

TEST_F(LslSourceProcess, Imu100HzDoubleInDegPerSecondAndGArrivesExactlyOnceInSi) {
  const CommandResult r =
      run_pair({"--name", "Imu100", "--rate", "100", "--count", "200", "--format", "double",
                "--gyro-unit", "deg/s", "--accel-unit", "g"},
               {"--lsl-imu", "name='Imu100'"}, 4.0);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  expect_imu_matches_truth(kDeg, kG, 1e-9);
  std::lock_guard<std::mutex> l(collector_->mutex);
  for (const auto& m : collector_->imu) EXPECT_EQ(m.flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
  ASSERT_FALSE(collector_->status.empty());
  EXPECT_EQ(collector_->status.back().source, "lsl");
  EXPECT_EQ(collector_->status.back().device_id, "lsl:Imu100");
  EXPECT_EQ(collector_->status.back().device_gaps, 0);
  EXPECT_EQ(collector_->status.back().imu_published, 200);
}

TEST_F(LslSourceProcess, Imu1kHzFloat32InChunksArrivesExactlyOnce) {
  const CommandResult r = run_pair({"--name", "Imu1k", "--rate", "1000", "--count", "2000",
                                    "--format", "float32", "--chunk", "32"},
                                   {"--lsl-imu", "name='Imu1k'"}, 4.5);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // The truth holds the float32 values that went on the wire; converted in double they are exact.
  expect_imu_matches_truth(kDeg, kG, 1e-9);
  std::lock_guard<std::mutex> l(collector_->mutex);
  for (const auto& m : collector_->imu) EXPECT_EQ(m.flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
}

TEST_F(LslSourceProcess, IrregularRateStreamHasNoGapDetection) {
  const CommandResult r =
      run_pair({"--name", "Irr", "--rate", "200", "--irregular", "--count", "300"},
               {"--lsl-imu", "name='Irr'"}, 3.5);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  expect_imu_matches_truth(kDeg, kG, 1e-9);
  std::lock_guard<std::mutex> l(collector_->mutex);
  for (const auto& m : collector_->imu) EXPECT_EQ(m.flags & imu_sample_t::FLAG_GAP_BEFORE, 0);
}

TEST_F(LslSourceProcess, Emg1kHzFromItsOwnStreamArrivesOnItsTimestamps) {
  const CommandResult r = run_pair({"--type", "EMG", "--name", "Emg1k", "--rate", "1000", "--count",
                                    "2000", "--emg-unit", "mV", "--chunk", "10"},
                                   {"--lsl-imu", "none", "--lsl-emg", "name='Emg1k'"}, 4.5);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<TruthRow> truth = read_truth(truth_path());
  std::lock_guard<std::mutex> l(collector_->mutex);
  EXPECT_TRUE(collector_->imu.empty());
  ASSERT_EQ(collector_->emg.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    const emg_sample_t& m = collector_->emg[i];
    ASSERT_EQ(m.num_channels, 2);
    EXPECT_NEAR(m.envelope_v[0], truth[i].v[0] * 1e-3, 1e-9 * std::fabs(truth[i].v[0] * 1e-3));
    EXPECT_NEAR(m.envelope_v[1], truth[i].v[1] * 1e-3, 1e-9 * std::fabs(truth[i].v[1] * 1e-3));
    EXPECT_NEAR(double(m.device_time_us), truth[i].t * 1e6, 1.0);
    EXPECT_EQ(m.seq, int64_t(i));
  }
  EXPECT_EQ(collector_->status.back().emg_published, int64_t(truth.size()));
}

TEST_F(LslSourceProcess, OutletGoneForTwoSecondsAndBackWithAnotherSourceIdLosesNothing) {
  CommandResult device;
  const CommandResult r =
      run_pair({"--name", "Flaky", "--source-id", "flaky-a", "--restart-source-id", "flaky-b",
                "--rate", "200", "--count", "500", "--stop-after", "1", "--pause", "2"},
               {"--lsl-imu", "name='Flaky'"}, 10.0, &device);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(device.out.find("in 2 runs"), std::string::npos) << device.out;
  const std::vector<TruthRow> truth = read_truth(truth_path());
  ASSERT_GT(truth.back().run, 1);
  expect_imu_matches_truth(kDeg, kG, 1e-9);
  std::lock_guard<std::mutex> l(collector_->mutex);
  size_t first_of_run2 = 0;
  while (truth[first_of_run2].run == 1) ++first_of_run2;
  for (size_t i = 0; i < collector_->imu.size(); ++i) {
    // The outage is a gap on the device clock, flagged on the first sample after it.
    EXPECT_EQ((collector_->imu[i].flags & imu_sample_t::FLAG_GAP_BEFORE) != 0, i == first_of_run2)
        << i;
  }
  bool lost = false, streaming_after = false;
  for (const acquire_status_t& s : collector_->status) {
    // Until the inlet notices, the node may already have said "no samples for 0.5 s".
    if (s.state == acquire_status_t::STATE_DEVICE_LOST &&
        s.message.rfind("no samples for ", 0) != 0) {
      lost = true;
      EXPECT_NE(
          s.message.find("LSL stream 'Flaky' lost; waiting for a stream matching name='Flaky'"),
          std::string::npos)
          << s.message;
    }
    if (lost && s.state == acquire_status_t::STATE_STREAMING) {
      streaming_after = true;
      EXPECT_NE(s.message.find("flaky-b"), std::string::npos) << s.message;
    }
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(streaming_after);
  EXPECT_EQ(collector_->status.back().device_gaps, 1);
}

TEST_F(LslSourceProcess, StreamWithoutMetadataIsReadThroughAShippedProfile) {
  const CommandResult r =
      run_pair({"--name", "Bare", "--type", "IMU", "--no-metadata", "--count", "150"},
               {"--device-profile", "generic-imu", "--lsl-imu", "name='Bare'"}, 3.5);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  expect_imu_matches_truth(kDeg, kG, 1e-9);  // generic-imu: deg/s and g, channels in order
}

TEST_F(LslSourceProcess, ProfileFileMapsUnitsAndAxesOfABareStream) {
  const std::string profile = dir_.path() + "/rig.json";
  std::ofstream(profile) << R"({"format": "forearm-device-profile", "version": 1, "name": "rig",
    "imu": {"predicate": "name='Rig'", "channels": {"gx": 0, "gy": 1, "gz": 2, "ax": 3, "ay": 4, "az": 5},
            "gyro_unit": "rad/s", "accel_unit": "m/s^2", "axes": ["y", "-x", "z"]}})";
  const CommandResult r =
      run_pair({"--name", "Rig", "--no-metadata", "--gyro-unit", "rad/s", "--accel-unit", "m/s^2",
                "--count", "150"},
               {"--device-profile", profile}, 3.5);  // the predicate comes from the profile
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<TruthRow> truth = read_truth(truth_path());
  std::lock_guard<std::mutex> l(collector_->mutex);
  ASSERT_EQ(collector_->imu.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const imu_sample_t& m = collector_->imu[i];
    const std::vector<double>& v = truth[i].v;
    // S's x is the device's y, S's y the device's −x.
    EXPECT_DOUBLE_EQ(m.gyro_rad_s[0], v[1]);
    EXPECT_DOUBLE_EQ(m.gyro_rad_s[1], -v[0]);
    EXPECT_DOUBLE_EQ(m.gyro_rad_s[2], v[2]);
    EXPECT_DOUBLE_EQ(m.accel_m_s2[0], v[4]);
    EXPECT_DOUBLE_EQ(m.accel_m_s2[1], -v[3]);
    EXPECT_DOUBLE_EQ(m.accel_m_s2[2], v[5]);
  }
}

TEST_F(LslSourceProcess, RawSemgThroughTheGenericEmgProfileBecomesItsEnvelope) {
  const CommandResult r = run_pair({"--type", "EMG", "--name", "RawEmg", "--emg-signal", "raw",
                                    "--rate", "1000", "--count", "2600", "--chunk", "20"},
                                   {"--lsl-imu", "none", "--device-profile", "generic-emg"}, 5.0);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::lock_guard<std::mutex> l(collector_->mutex);
  ASSERT_EQ(collector_->emg.size(), 2600u);
  // The device's raw signal is a 150 Hz carrier of amplitude (π/2)·envelope, so the rectified
  // and smoothed signal is the envelope: electrode 1 contracts to 0.52 V between 0.5 and 2 s,
  // electrode 2 rests at 0.02 V in this first cycle.
  double peak1 = 0, peak2 = 0, low = 1e9;
  for (size_t i = 300; i < collector_->emg.size(); ++i) {
    peak1 = std::max(peak1, collector_->emg[i].envelope_v[0]);
    peak2 = std::max(peak2, collector_->emg[i].envelope_v[1]);
    low =
        std::min(low, std::min(collector_->emg[i].envelope_v[0], collector_->emg[i].envelope_v[1]));
  }
  EXPECT_GT(peak1, 0.40);
  EXPECT_LT(peak1, 0.56);
  EXPECT_NEAR(peak2, 0.02, 0.01);
  EXPECT_GT(low, 0.0);  // an envelope, not the carrier
}

TEST_F(LslSourceProcess, ProfileWithAWrongFieldIsOneLineNamingFileAndField) {
  const std::string profile = dir_.path() + "/bad.json";
  std::ofstream(profile) << R"({"format": "forearm-device-profile", "version": 1, "name": "bad",
    "imu": {"gyro_units": "deg/s"}})";
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--source", "lsl", "--device-profile", profile,
                   "--lcm-url", url_, "--channel-prefix", prefix_},
                  CommandOptions{20.0, {}, {}});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(profile), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gyro_units"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  const CommandResult none =
      run_command({bin("forearm-acquire"), "--source", "lsl", "--device-profile", "no-such-device",
                   "--lcm-url", url_, "--channel-prefix", prefix_},
                  CommandOptions{20.0, {}, {}});
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("generic-imu"), std::string::npos) << none.err;  // lists the shipped ones
}

TEST_F(LslSourceProcess, MissingStreamIsAnErrorNamingThePredicate) {
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--source", "lsl", "--lsl-imu", "name='Nobody'",
                   "--lsl-wait", "0.5", "--lcm-url", url_, "--channel-prefix", prefix_},
                  CommandOptions{20.0, {}, {}});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no LSL stream matching name='Nobody'"), std::string::npos) << r.err;
}

TEST_F(LslSourceProcess, ListShowsTheStreamWithItsChannels) {
  CommandResult device;
  std::thread dev([&] {
    device = run_command(
        {bin("forearm-lsl-device"), "--name", "Listed", "--source-id", "listed-1", "--rate", "250",
         "--format", "float32", "--wait-consumer", "0", "--duration", "4"},
        CommandOptions{20.0, {}, {}});
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const CommandResult r =
      run_command({bin("forearm-acquire"), "--list", "--source", "lsl", "--lsl-list-wait", "1.5"},
                  CommandOptions{20.0, {}, {}});
  dev.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* want : {"stream 'Listed'", "type 'IMU'", "6 channels", "250 Hz", "float32",
                           "source_id 'listed-1'", "gx", "deg/s", "az", " g "}) {
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  }
}

}  // namespace

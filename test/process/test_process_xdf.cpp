// XDF files (LabRecorder's format) through the offline tools as a user runs them: a file written
// by test/support/xdf_writer with known samples — two IMU streams (float32 in deg/s and g, double
// in SI), an EMG stream, a string marker stream, clock offsets — gives forearm-allan,
// forearm-track --replay, forearm-acquire --replay (onto the bus, and --export-csv) and, for a
// calibration record, forearm-calibrate the same results as the CSV of
// the same samples (the clock-corrected timestamps computed here from the true offset line);
// a file that is not XDF, a truncated one, one without an IMU stream and one with two are
// one-line errors naming the file and what to do, with a non-zero exit.

#include "common/quaternion.hpp"
#include "support/calibration_data.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"
#include "support/xdf_writer.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

using namespace forearm;
using forearm::test::bin;
using forearm::test::run_command;
using forearm::test::TempDir;
using forearm::test::XdfStreamSpec;
using forearm::test::XdfWriter;

namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string without_comments(const std::string& text) {
  std::stringstream in(text), out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') out << line << '\n';
  }
  return out.str();
}

// The true clock offset lines of the two IMU streams (offset = a + b·t, exact, so that the
// robust fit finds them and the CSV can be written from them).
constexpr double kArmA = -0.0375, kArmB = 2.5e-6, kRefA = 0.0112, kRefB = -1e-6;

struct Files {
  std::string xdf, arm_csv, ref_csv, no_imu, garbage, truncated;
};

void write_csv_row(std::FILE* f, double t, const double* si) {
  std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, si[3], si[4], si[5], si[0],
               si[1], si[2]);
}

Files make_files(const std::string& dir) {
  Files out{dir + "/lab.xdf",     dir + "/arm.csv",     dir + "/ref.csv",
            dir + "/markers.xdf", dir + "/garbage.xdf", dir + "/cut.xdf"};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  XdfStreamSpec arm;
  arm.id = 1;
  arm.name = "ArmIMU";
  arm.type = "IMU";
  arm.source_id = "arm-0042";
  arm.format = "float32";
  arm.labels_units = {{"gx", "deg/s"}, {"gy", "deg/s"}, {"gz", "deg/s"},
                      {"ax", "g"},     {"ay", "g"},     {"az", "g"}};
  XdfStreamSpec ref = arm;
  ref.id = 2;
  ref.name = "RefIMU";
  ref.source_id = "ref-7";
  ref.format = "double64";
  ref.labels_units = {{"gx", "rad/s"}, {"gy", "rad/s"}, {"gz", "rad/s"},
                      {"ax", "m/s^2"}, {"ay", "m/s^2"}, {"az", "m/s^2"}};
  XdfStreamSpec emg;
  emg.id = 3;
  emg.name = "EMG";
  emg.type = "EMG";
  emg.format = "int16";
  emg.channels = 2;
  emg.srate = 200;
  XdfStreamSpec marks;
  marks.id = 4;
  marks.name = "Markers";
  marks.type = "Markers";
  marks.format = "string";
  marks.channels = 1;
  marks.srate = 0;

  std::FILE* arm_csv = std::fopen(out.arm_csv.c_str(), "w");
  std::FILE* ref_csv = std::fopen(out.ref_csv.c_str(), "w");
  std::fprintf(arm_csv, "t,ax,ay,az,gx,gy,gz\n");
  std::fprintf(ref_csv, "t,ax,ay,az,gx,gy,gz\n");
  const double d2r = kPi / 180.0;
  XdfWriter w(out.xdf);
  for (const auto* s : {&arm, &ref, &emg, &marks}) w.stream_header(*s);
  // Arm: 5 min static at 100 Hz, 50 samples a chunk, only the first stamped (the rest are the
  // previous + 1/srate, as the spec says). Ref: 30 s of turning, every sample stamped, jittered.
  double arm_last = 0;
  const int chunks = 600;
  for (int c = 0; c < chunks; ++c) {
    std::vector<double> t, v;
    std::vector<bool> stamped;
    for (int k = 0; k < 50; ++k) {
      const int i = c * 50 + k;
      t.push_back(5000.0 + i * 0.01);
      stamped.push_back(k == 0);
      const double raw_t = k == 0 ? t.back() : arm_last + 1.0 / 100.0;
      arm_last = raw_t;
      double row[6];
      for (int a = 0; a < 3; ++a) row[a] = 0.2 + 0.3 * n01(rng);                         // deg/s
      for (int a = 0; a < 3; ++a) row[3 + a] = (a == 2 ? 1.0 : 0.0) + 0.002 * n01(rng);  // g
      double si[6];
      for (int a = 0; a < 6; ++a) {
        v.push_back(row[a]);
        si[a] = double(float(row[a])) * (a < 3 ? d2r : kStandardGravity);
      }
      write_csv_row(arm_csv, raw_t + (kArmA + kArmB * raw_t), si);
    }
    w.samples(arm, t, stamped, v);
    if (c < 60) {
      std::vector<double> tr, vr;
      for (int k = 0; k < 50; ++k) {
        const int i = c * 50 + k;
        const double raw_t = 5000.002 + i * 0.01 + 1e-4 * n01(rng);
        tr.push_back(raw_t);
        const double phase = i * 0.01;
        const double si[6] = {
            0.8 * std::sin(phase), 0.5 * std::cos(0.7 * phase), 0.3, 0.1 * n01(rng),
            0.1 * n01(rng),        9.81 + 0.1 * n01(rng)};
        vr.insert(vr.end(), si, si + 6);
        write_csv_row(ref_csv, raw_t + (kRefA + kRefB * raw_t), si);
      }
      w.samples(ref, tr, std::vector<bool>(tr.size(), true), vr);
    }
    if (c % 10 == 0) {
      std::vector<double> te, ve;
      for (int k = 0; k < 100; ++k) {
        te.push_back(5000.0 + c * 0.5 + k / 200.0);
        ve.push_back(std::round(1000 * n01(rng)));
        ve.push_back(std::round(1000 * n01(rng)));
      }
      w.samples(emg, te, std::vector<bool>(te.size(), true), ve);
      w.string_samples(marks, {5000.0 + c * 0.5}, {"trial " + std::to_string(c / 10)});
    }
    if (c % 10 == 5) {  // every 5 s, as LabRecorder measures them
      const double tc = 5000.0 + c * 0.5;
      w.clock_offset(1, tc, kArmA + kArmB * tc);
      w.clock_offset(2, tc, kRefA + kRefB * tc);
      w.boundary();
    }
  }
  w.footer(1, 5000, 5300, 30000);
  w.footer(2, 5000, 5030, 3000);
  w.close();
  std::fclose(arm_csv);
  std::fclose(ref_csv);
  {
    XdfWriter m(out.no_imu);
    m.stream_header(emg);
    m.stream_header(marks);
    m.string_samples(marks, {1.0}, {"hello"});
  }
  std::ofstream(out.garbage) << "t,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n";
  const std::string bytes = read(out.xdf);
  std::ofstream(out.truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  return out;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(ProcessXdf, AllanOfTheXdfStreamEqualsAllanOfItsCsv) {
  TempDir dir("xdf-allan");
  const Files f = make_files(dir.path());
  const std::string out_x = dir.path() + "/allan-xdf", out_c = dir.path() + "/allan-csv";
  const auto rx = run_command({bin("forearm-allan"), f.xdf, "--xdf-stream", "name=ArmIMU", "--out",
                               out_x, "--taus", "octave", "--plots", "off"});
  ASSERT_EQ(rx.exit_code, 0) << rx.err;
  const auto rc = run_command(
      {bin("forearm-allan"), f.arm_csv, "--out", out_c, "--taus", "octave", "--plots", "off"});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_NE(rx.out.find("30000 samples at"), std::string::npos) << rx.out;
  const auto jx = nlohmann::json::parse(read(out_x + "/noise.json"));
  EXPECT_EQ(jx["input"]["format"], "xdf");
  EXPECT_EQ(jx["input"]["samples"], 30000);
  // On the recorder's clock the stream's 100 Hz runs slow by the clock drift the offsets say.
  EXPECT_NEAR(jx["input"]["rate_hz"].get<double>(), 100.0 / (1.0 + kArmB), 1e-6);
  // Same rows → the same curve, to the last printed digit but for the rate's rounding.
  std::stringstream ax(read(out_x + "/adev.csv")), ac(read(out_c + "/adev.csv"));
  std::string lx, lc;
  int compared = 0;
  std::getline(ax, lx);
  std::getline(ac, lc);
  ASSERT_EQ(lx, lc);
  while (std::getline(ax, lx) && std::getline(ac, lc)) {
    std::stringstream sx(lx), sc(lc);
    std::string fx, fc;
    int field = 0;
    while (std::getline(sx, fx, ',') && std::getline(sc, fc, ',')) {
      ++field;
      if (field == 1 || field == 9 || field == 10) {  // axis, noise type and id method
        EXPECT_EQ(fx, fc) << lx;
      } else {
        EXPECT_NEAR(std::stod(fx), std::stod(fc), 1e-9 * std::fabs(std::stod(fc)))
            << "field " << field << ": " << lx;
      }
    }
    ++compared;
  }
  EXPECT_FALSE(std::getline(ax, lx));
  EXPECT_GT(compared, 6 * 10);
  EXPECT_EQ(read(out_x + "/drift.csv").size(), read(out_c + "/drift.csv").size());
}

TEST(ProcessXdf, TrackReplayOfTheXdfStreamEqualsTheCsvReplay) {
  TempDir dir("xdf-track");
  const Files f = make_files(dir.path());
  const std::string ox = dir.path() + "/x.csv", oc = dir.path() + "/c.csv";
  const auto rx = run_command({bin("forearm-track"), "--replay", f.xdf, "--xdf-stream",
                               "name=RefIMU", "--filter", "ekf", "--out", ox});
  ASSERT_EQ(rx.exit_code, 0) << rx.err;
  const auto rc =
      run_command({bin("forearm-track"), "--replay", f.ref_csv, "--filter", "ekf", "--out", oc});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_NE(rx.out.find("replayed 3000 samples"), std::string::npos) << rx.out;
  const std::string x = read(ox), c = read(oc);
  EXPECT_EQ(lines(x), 3001);
  EXPECT_EQ(x, c);  // every orientation, bias and set-point, digit for digit
}

TEST(ProcessXdf, AcquireExportsTheXdfStreamAsTheCsv) {
  TempDir dir("xdf-acquire");
  const Files f = make_files(dir.path());
  const std::string ox = dir.path() + "/x.csv", oc = dir.path() + "/c.csv";
  const auto rx1 = run_command({bin("forearm-acquire"), "--replay", f.xdf, "--xdf-stream",
                                "source_id=arm-0042", "--export-csv", ox});
  ASSERT_EQ(rx1.exit_code, 0) << rx1.err;
  EXPECT_NE(rx1.out.find("exported 30000 IMU samples"), std::string::npos) << rx1.out;
  const auto rc = run_command({bin("forearm-acquire"), "--replay", f.arm_csv, "--export-csv", oc});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_EQ(without_comments(read(ox)), without_comments(read(oc)));
  EXPECT_NE(read(ox).find("stream 'ArmIMU', device arm-0042"), std::string::npos);
}

TEST(ProcessXdf, AcquireReplaysTheXdfStreamOntoTheBus) {
  TempDir dir("xdf-bus");
  const Files f = make_files(dir.path());
  const std::string url = forearm::test::isolated_lcm_url(),
                    prefix = "X" + std::to_string(getpid()) + "_";
  const std::string log = dir.path() + "/replayed.lcmlog";
  forearm::test::CommandResult acquire;
  forearm::test::CommandOptions options;
  options.timeout_s = 60;
  options.actions.push_back({0.5, [&](int pid) {
                               acquire =
                                   run_command({bin("forearm-acquire"), "--lcm-url", url,
                                                "--channel-prefix", prefix, "--replay", f.xdf,
                                                "--xdf-stream", "name=RefIMU", "--speed", "0"},
                                               forearm::test::CommandOptions{40.0, {}, {}});
                               std::this_thread::sleep_for(std::chrono::milliseconds(400));
                               kill(pid, SIGINT);
                             }});
  const auto rec = run_command(
      {bin("forearm-record"), "--lcm-url", url, "--channel", prefix + ".*", log}, options);
  ASSERT_EQ(acquire.exit_code, 0) << acquire.err;
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  const auto imu = forearm::test::read_session_log(log, bus::Channels{prefix}).imu;
  // The CSV of the same samples: t (s, clock-corrected) and the SI values.
  std::stringstream csv(read(f.ref_csv));
  std::string line;
  std::getline(csv, line);
  size_t i = 0;
  while (std::getline(csv, line)) {
    std::stringstream l(line);
    std::string v;
    double row[7];
    for (double& x : row) {
      std::getline(l, v, ',');
      x = std::stod(v);
    }
    ASSERT_LT(i, imu.size());
    const imu_sample_t& m = imu[i];
    EXPECT_EQ(m.device_time_us, std::llround(row[0] * 1e6)) << i;
    EXPECT_EQ(m.device_counter, int64_t(i));
    EXPECT_EQ(m.device_id, "ref-7");
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.accel_m_s2[k], row[1 + k]) << i;
      EXPECT_EQ(m.gyro_rad_s[k], row[4 + k]) << i;
    }
    ++i;
  }
  EXPECT_EQ(i, 3000u);
  EXPECT_EQ(imu.size(), 3000u);
}

TEST(ProcessXdf, CalibrateFromTheXdfStreamEqualsTheCsv) {
  TempDir dir("xdf-calibrate");
  forearm::test::CalibrationRecordSettings cs;
  cs.poses = 12;
  cs.seed = 22;
  const auto rec = forearm::test::simulate_calibration(cs);
  const std::string xdf = dir.path() + "/cal.xdf", csv = dir.path() + "/cal.csv";
  XdfStreamSpec s;
  s.id = 9;
  s.name = "Board";
  s.type = "IMU";
  s.source_id = "FA055-0042";
  s.format = "double64";
  s.labels_units = {{"ax", "m/s^2"}, {"ay", "m/s^2"}, {"az", "m/s^2"},
                    {"gx", "rad/s"}, {"gy", "rad/s"}, {"gz", "rad/s"}};
  const double offset = 0.25;  // one clock offset: a constant shift
  {
    XdfWriter w(xdf);
    w.stream_header(s);
    w.clock_offset(9, 1.0, offset);
    std::FILE* c = std::fopen(csv.c_str(), "w");
    std::fprintf(c, "t,ax,ay,az,gx,gy,gz\n");
    for (size_t i = 0; i < rec.samples.size(); i += 100) {
      std::vector<double> t, v;
      for (size_t k = i; k < std::min(rec.samples.size(), i + 100); ++k) {
        const ImuSample& x = rec.samples[k];
        t.push_back(x.device_time_us * 1e-6);
        const double si[6] = {x.accel_m_s2.x(), x.accel_m_s2.y(), x.accel_m_s2.z(),
                              x.gyro_rad_s.x(), x.gyro_rad_s.y(), x.gyro_rad_s.z()};
        v.insert(v.end(), si, si + 6);
        std::fprintf(c, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                     t.back() + (offset + 0.0 * t.back()), si[0], si[1], si[2], si[3], si[4],
                     si[5]);
      }
      w.samples(s, t, std::vector<bool>(t.size(), true), v);
    }
    std::fclose(c);
  }
  const auto rx = run_command({bin("forearm-calibrate"), xdf, "--quiet", "--summary",
                               dir.path() + "/x.json", "--out", dir.path() + "/x-cal.json"});
  ASSERT_EQ(rx.exit_code, 0) << rx.err;
  const auto rc =
      run_command({bin("forearm-calibrate"), csv, "--quiet", "--summary", dir.path() + "/c.json"});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  const auto jx = nlohmann::json::parse(read(dir.path() + "/x.json")),
             jc = nlohmann::json::parse(read(dir.path() + "/c.json"));
  EXPECT_EQ(jx["samples"], rec.samples.size());
  EXPECT_EQ(jx["accel"], jc["accel"]);
  EXPECT_EQ(jx["gyro"], jc["gyro"]);
  EXPECT_EQ(jx["static_detection"]["intervals_found"], 12);
  EXPECT_NE(read(dir.path() + "/x-cal.json").find("\"FA055-0042\""),
            std::string::npos);  // the serial: the stream's source_id
}

TEST(ProcessXdf, BadXdfInputIsOneLineNamingTheFile) {
  TempDir dir("xdf-errors");
  const Files f = make_files(dir.path());
  struct Case {
    std::string file, expect;
  } cases[] = {
      {f.garbage, "'" + f.garbage + "': not an XDF file"},
      {f.truncated, "(truncated?)"},
      {f.no_imu, "no stream matches type=IMU (the default); the file has id 3 'EMG'"},
      {f.xdf,
       "2 streams match type=IMU (the default): id 1 'ArmIMU' (type IMU, 6 x float32, 100 Hz, "
       "30000 samples); "
       "id 2 'RefIMU'"},
  };
  for (const auto& c : cases) {
    const std::string out = dir.path() + "/out";
    const std::vector<std::vector<std::string>> commands = {
        {bin("forearm-allan"), c.file, "--out", out, "--plots", "off"},
        {bin("forearm-track"), "--replay", c.file, "--out", out + ".csv"},
        {bin("forearm-calibrate"), c.file},
        {bin("forearm-acquire"), "--replay", c.file, "--export-csv", out + ".csv"},
    };
    for (const auto& argv : commands) {
      const auto r = run_command(argv);
      EXPECT_EQ(r.exit_code, 1) << argv[0] << " " << c.file << "\n" << r.err;
      // One error line (progress notes aside) naming the file and what is wrong.
      const size_t at = r.err.find("error: ");
      ASSERT_NE(at, std::string::npos) << argv[0] << ": " << r.err;
      const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
      EXPECT_NE(line.find(c.expect), std::string::npos) << argv[0] << ": " << r.err;
      EXPECT_NE(line.find(c.file), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find("error: ", at + 1), std::string::npos) << r.err;
      EXPECT_EQ(r.err.back(), '\n');
    }
  }
  const auto r = run_command({bin("forearm-allan"), f.truncated, "--xdf-stream", "name=ArmIMU",
                              "--out", dir.path() + "/o"});
  EXPECT_NE(r.err.find("at byte"), std::string::npos) << r.err;
  const auto h = run_command({bin("forearm-allan"), "--help"});
  EXPECT_NE(h.out.find("--xdf-stream"), std::string::npos);
  EXPECT_NE(h.out.find("forearm-allan lab.xdf --xdf-stream name=ArmIMU"), std::string::npos);
}

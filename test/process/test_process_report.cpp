// forearm-report as a real process on results folders written by the real TacResultsWriter:
// two participants in two groups, two devices, a cursor task, plus two days of the long-term
// protocol and a training list of it that the report must leave out (§6.3.3).
// Each trial is a straight, scripted movement whose CT and PE the state machine gives;
// the report's participant means, device means and learning curve must equal the means computed
// here from those records, and its HTML must name plots that exist.
#include "study/tac_results.hpp"
#include "study/tac_trial.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

constexpr int64_t kStepUs = 10'000;

// A trial that starts at once and moves from home to `via`, then to the target centre, at
// `speed_deg_s`: CT and PE follow from the geometry (PE < 1 when via is off the line).
TacTrialRecord scripted_trial(int run, int trial, const ScheduledTarget& target,
                              const Vec2& via_deg, double speed_deg_s, const TrialConfig& config) {
  const TrialTarget tt = trial_target(target);
  TrialState st = trial_begin(1'000'000);
  Vec2 phi = tt.start_rad;
  const Vec2 via(deg_to_rad(via_deg.x()), deg_to_rad(via_deg.y()));
  const double step = deg_to_rad(speed_deg_s) * kStepUs * 1e-6;
  int64_t t = 1'000'000;
  bool reached_via = via_deg.squaredNorm() == 0;
  for (int k = 0; k < 100000 && !trial_finished(st); ++k) {
    t += kStepUs;
    trial_step(st, tt, config, {t, phi, k == 0});
    const Vec2 goal = reached_via ? tt.circle.centre : via;
    const Vec2 d = goal - phi;
    if (d.norm() <= step) {
      phi = goal;
      reached_via = true;
    } else {
      phi += d / d.norm() * step;
    }
  }
  return make_trial_record(run, trial, target, st, config);
}

struct Expected {
  std::vector<double> ct, pe;
  double mean_ct() const { return mean(ct); }
  double mean_pe() const { return mean(pe); }
  static double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
  }
};

// Rows of a CSV by header name.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(ReportProcess, MeansCurvesAndPlotsFromResultsFolders) {
  TempDir root("report");
  TacSchedule cursor;
  cursor.task = TacTask::kCursor;
  cursor.name = "report-test";
  cursor.runs = {TacRun{{ScheduledTarget{TargetKind::kPeripheral, Vec2(40, 0), 5, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 5, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kPeripheral, Vec2(0, 30), 4, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 4, Vec2::Zero()}}}};
  const TrialConfig config = trial_config(cursor, MetricsSettings{});
  // participant -> (group, device -> speed). Straight movements; P2 detours on its first trial.
  struct Who {
    std::string id, group;
  };
  const Who people[] = {{"P1", "able-bodied"}, {"P2", "prosthesis-user"}};
  const std::map<std::string, double> speed = {{"mouse", 80.0}, {"imu", 40.0}};
  std::map<std::string, Expected> expected;  // key participant|device
  for (const Who& p : people) {
    for (const auto& [device, v] : speed) {
      const std::string dir =
          (fs::path(root.path()) / p.id / (std::string("cursor-") + device)).string();
      TacResultsWriter w(dir, TacSessionInfo{p.id + "-" + device, p.id, p.group, device}, cursor,
                         {});
      Vec2 home = Vec2::Zero();
      for (size_t i = 0; i < cursor.runs[0].targets.size(); ++i) {
        ScheduledTarget target = cursor.runs[0].targets[i];
        target.start_deg = home;  // the cursor starts where the last trial left it
        const Vec2 via = (p.id == "P2" && i == 0) ? Vec2(20, 15) : Vec2::Zero();
        // The start configuration carries the cursor's home into the trial (trial_target).
        ScheduledTarget scripted = target;
        scripted.kind = TargetKind::kStartConfiguration;
        TacTrialRecord r =
            scripted_trial(1, int(i) + 1, scripted, via, v * (p.id == "P2" ? 0.8 : 1.0), config);
        r.target = cursor.runs[0].targets[i];  // stored as the schedule has it
        ASSERT_EQ(r.outcome, TrialPhase::kSuccess);
        w.append(r);
        expected[p.id + "|" + device].ct.push_back(r.metrics.completion_time_s);
        expected[p.id + "|" + device].pe.push_back(r.metrics.path_efficiency);
        home = target.centre_deg;
      }
    }
  }
  // Long-term: P1 with the IMU on days 1 and 2, straighter on day 2.
  std::map<int, Expected> days;
  for (int day = 1; day <= 2; ++day) {
    LongTermDay d = long_term_day(3, day);
    TacSchedule s = d.test;
    s.runs.resize(1);
    s.runs[0].targets.resize(3);
    const std::string dir =
        (fs::path(root.path()) / "P1" / ("long-term-" + std::to_string(day))).string();
    TacResultsWriter w(
        dir, TacSessionInfo{"P1-lt" + std::to_string(day), "P1", "able-bodied", "imu"}, s, {});
    for (size_t i = 0; i < 3; ++i) {
      const ScheduledTarget& t = s.runs[0].targets[i];
      const Vec2 via =
          day == 1 ? Vec2(t.start_deg.x() * 0.5 + 15, t.start_deg.y() * 0.5 - 15) : Vec2::Zero();
      const TacTrialRecord r = scripted_trial(1, int(i) + 1, t, via, 50.0, trial_config(s, {}));
      ASSERT_EQ(r.outcome, TrialPhase::kSuccess);
      w.append(r);
      days[day].ct.push_back(r.metrics.completion_time_s);
      days[day].pe.push_back(r.metrics.path_efficiency);
    }
  }
  // Day 1's training list: practice with long detours, which the thesis did not record (§6.3.3)
  // and the report must leave out.
  {
    TacSchedule s = long_term_day(3, 1).training;
    s.runs.resize(1);
    s.runs[0].targets.resize(2);
    const std::string dir = (fs::path(root.path()) / "P1" / "long-term-1-training").string();
    TacResultsWriter w(dir, TacSessionInfo{"P1-lt1-training", "P1", "able-bodied", "imu"}, s, {});
    for (size_t i = 0; i < 2; ++i) {
      const ScheduledTarget& t = s.runs[0].targets[i];
      const TacTrialRecord r =
          scripted_trial(1, int(i) + 1, t, Vec2(60, -60), 30.0, trial_config(s, {}));
      w.append(r);
    }
  }
  std::ofstream(fs::path(root.path()) / "P1" / "latency.json")
      << R"({"format": "forearm-viz-latency", "version": 1, "fps": 60, "frame_period_ms": 16.667,
            "setpoint_to_frame": {"count": 10, "p50_ms": 4.5, "p99_ms": 9.0, "max_ms": 12.0},
            "sample_to_frame": {"count": 10, "p50_ms": 5.0, "p99_ms": 10.0, "max_ms": 13.0}})";

  const std::string out = root.path() + "/report";
  const CommandResult r = run_command({bin("forearm-report"), root.path(), "--out", out},
                                      CommandOptions{120.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("reading 7 results folder(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 training folder(s)"), std::string::npos) << r.err;

  // Participant means: each equal to the mean of that participant's records.
  int matched = 0;
  for (const auto& row : read_csv(fs::path(out) / "participant_means.csv")) {
    if (row.at("task") != "cursor") continue;
    const Expected& e = expected.at(row.at("participant_id") + "|" + row.at("device"));
    EXPECT_NEAR(std::stod(row.at("mean_ct_s")), e.mean_ct(), 1e-9);
    EXPECT_NEAR(std::stod(row.at("mean_pe")), e.mean_pe(), 1e-9);
    EXPECT_EQ(row.at("successes"), "4");
    EXPECT_EQ(std::stod(row.at("completion_rate")), 1.0);
    ++matched;
  }
  EXPECT_EQ(matched, 4);
  // Device rows are per group here (one participant each): the mouse faster than the IMU.
  std::map<std::string, double> device_ct;
  for (const auto& row : read_csv(fs::path(out) / "devices.csv"))
    if (row.at("task") == "cursor")
      device_ct[row.at("device") + "|" + row.at("group")] = std::stod(row.at("mean_ct_s"));
  ASSERT_EQ(device_ct.size(), 4u);
  EXPECT_NEAR(device_ct["mouse|able-bodied"], expected["P1|mouse"].mean_ct(), 1e-9);
  EXPECT_LT(device_ct["mouse|able-bodied"], device_ct["imu|able-bodied"]);
  // The learning curve: day 2's straight paths are more efficient.
  const auto learning = read_csv(fs::path(out) / "learning.csv");
  ASSERT_EQ(learning.size(), 2u);
  for (const auto& row : learning) {
    const int day = std::stoi(row.at("day"));
    EXPECT_NEAR(std::stod(row.at("mean_pe")), days[day].mean_pe(), 1e-9);
    EXPECT_NEAR(std::stod(row.at("mean_ct_s")), days[day].mean_ct(), 1e-9);
  }
  EXPECT_GT(days[2].mean_pe(), days[1].mean_pe());
  // Latency from the session's latency.json.
  const auto latency = read_csv(fs::path(out) / "latency.csv");
  ASSERT_FALSE(latency.empty());
  EXPECT_EQ(latency[0].at("p99_ms"), "9.0");

  // The HTML names plots that exist and are PNGs.
  std::ifstream in(fs::path(out) / "index.html");
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  int images = 0;
  for (size_t pos = page.find("<img src='"); pos != std::string::npos;
       pos = page.find("<img src='", pos + 1)) {
    const size_t start = pos + 10, end = page.find('\'', start);
    const fs::path png = fs::path(out) / page.substr(start, end - start);
    std::ifstream f(png, std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    ++images;
  }
  EXPECT_GE(images, 5);  // cursor + prosthesis CT/PE boxplots and the learning curve
  EXPECT_NE(r.out.find("cursor"), std::string::npos) << r.out;  // the stdout table
}

TEST(ReportProcess, NoResultsIsAClearError) {
  TempDir root("report-empty");
  const CommandResult r =
      run_command({bin("forearm-report"), root.path(), "--out", root.path() + "/out"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no TAC results"), std::string::npos) << r.err;
  std::ofstream(fs::path(root.path()) / "trials.jsonl")
      << "{\"type\": \"trial\"}\n{\"type\": \"trial\"}\n";
  const CommandResult bad =
      run_command({bin("forearm-report"), root.path(), "--out", root.path() + "/out"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("trials.jsonl"), std::string::npos) << bad.err;
}

}  // namespace

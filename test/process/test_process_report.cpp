// forearm-report as a real process on results folders written by the real TacResultsWriter:
// two participants in two groups, two devices, a cursor task, plus two days of the long-term
// protocol and a training list of it that the report must leave out (§6.3.3).
// Each trial is a straight, scripted movement whose CT and PE the state machine gives;
// the report's participant means, device means and learning curve must equal the means computed
// here from those records, and its HTML must name plots that exist.
#include "participant_model/participant_study.hpp"
#include "tac/tac_results.hpp"
#include "tac/tac_trial.hpp"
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

// The Markdown tables of a file, each as its rows: the key cells joined by '|' -> the other
// cells. The first table's key is its first `first_key_cells` cells, the others' their first.
using MdTable = std::map<std::string, std::vector<std::string>>;
std::vector<MdTable> read_markdown_tables(const fs::path& path, int first_key_cells) {
  std::ifstream in(path);
  std::string line;
  std::vector<MdTable> tables;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      in_table = false;
      continue;
    }
    if (!in_table) tables.emplace_back();
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    if (in_table && !cells.empty() && cells[0].rfind("---", 0) == 0) continue;
    std::string key;
    const int k = std::min<int>(tables.size() == 1 ? first_key_cells : 1, int(cells.size()));
    for (int i = 0; i < k; ++i) key += (i ? "|" : "") + cells[i];
    tables.back()[key] = std::vector<std::string>(cells.begin() + k, cells.end());
    in_table = true;
  }
  return tables;
}

// make demo's table (docs/study.md, "Simulated figures next to the thesis'"): forearm-report --in-process
// on results of three participants in two groups. The pipeline cells must be the means of
// participant means over successful trials, computed here from the records; the in-process cells
// the CSV's numbers; cells without data a dash.
TEST(ReportProcess, ThesisTableFromTheResultsAndTheInProcessStudy) {
  TempDir root("report-thesis");
  TacSchedule cursor;
  cursor.task = TacTask::kCursor;
  cursor.name = "thesis-table-test";
  cursor.runs = {TacRun{{ScheduledTarget{TargetKind::kPeripheral, Vec2(40, 0), 5, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 5, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kPeripheral, Vec2(0, -30), 4, Vec2::Zero()},
                         ScheduledTarget{TargetKind::kOrigin, Vec2(0, 0), 4, Vec2::Zero()}}}};
  TacSchedule prosthesis = cursor;
  prosthesis.task = TacTask::kProsthesis;
  struct Who {
    std::string id, group;
    double speed;  // deg/s
  };
  const Who people[] = {
      {"PU1", "prosthesis-user", 30.0}, {"AB1", "able-bodied", 50.0}, {"AB2", "able-bodied", 70.0}};
  const std::map<std::string, double> device_speed = {{"mouse", 2.0}, {"imu", 1.0}, {"emg4", 0.4}};
  // task|device|group -> each participant's (CT mean, PE mean) over successful trials.
  std::map<std::string, std::vector<std::pair<double, double>>> per_participant;
  for (const Who& p : people) {
    for (const auto& [device, factor] : device_speed) {
      for (const TacSchedule* s : {&cursor, &prosthesis}) {
        if (s == &prosthesis && (device == "mouse" || p.group == "able-bodied")) continue;
        const std::string task = to_string(s->task);
        const std::string dir = (fs::path(root.path()) / p.id / (task + "-" + device)).string();
        TacResultsWriter w(dir, TacSessionInfo{p.id + "-" + task + device, p.id, p.group, device},
                           *s, {});
        const TrialConfig config = trial_config(*s, MetricsSettings{});
        Expected e;
        Vec2 home = Vec2::Zero();
        for (size_t i = 0; i < s->runs[0].targets.size(); ++i) {
          ScheduledTarget scripted = s->runs[0].targets[i];
          scripted.start_deg = home;
          scripted.kind = TargetKind::kStartConfiguration;
          const Vec2 via = i == 1 ? Vec2(10, 12) : Vec2::Zero();
          TacTrialRecord r = scripted_trial(1, int(i) + 1, scripted, via, p.speed * factor, config);
          ASSERT_EQ(r.outcome, TrialPhase::kSuccess);
          r.target = s->runs[0].targets[i];
          home = r.target.centre_deg;
          if (i == 2) r.outcome = TrialPhase::kTimeout;  // counted, but has no CT or PE
          w.append(r);
          if (r.outcome != TrialPhase::kSuccess) continue;
          e.ct.push_back(r.metrics.completion_time_s);
          e.pe.push_back(r.metrics.path_efficiency);
        }
        per_participant[task + "|" + device + "|" + p.group].push_back({e.mean_ct(), e.mean_pe()});
      }
    }
  }
  auto pipeline = [&](const std::string& task, const std::string& device, const std::string& group,
                      bool pe) {
    const auto it = per_participant.find(task + "|" + device + "|" + group);
    if (it == per_participant.end()) return double(NAN);
    double sum = 0;
    for (const auto& [ct, p] : it->second) sum += pe ? p : ct;
    return sum / double(it->second.size());
  };
  // An in-process CSV as forearm-participant --group-study writes it, with made-up numbers.
  const std::string csv = root.path() + "/in-process.csv";
  std::ofstream(csv) << "task,device,group,day,participants,ct_mean_s,ct_sd_s,pe_mean,completion\n"
                        "cursor,mouse,prosthesis-user,1,5,0.7012,0.1,0.9612,1\n"
                        "cursor,imu,able-bodied,1,12,1.5549,0.1,0.8951,1\n"
                        "single_dof,emg4,able-bodied,2,4,1.1667,0.1,0.93,1\n";

  const std::string out = root.path() + "/report";
  const CommandResult r =
      run_command({bin("forearm-report"), root.path(), "--out", out, "--in-process", csv},
                  CommandOptions{120.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path md = fs::path(out) / "thesis_table.md";
  ASSERT_TRUE(fs::exists(md)) << r.out;
  const std::vector<MdTable> tables = read_markdown_tables(md, 2);
  ASSERT_EQ(tables.size(), 2u);
  const MdTable& ct = tables[0];
  const MdTable& pe = tables[1];
  ASSERT_EQ(ct.size(), 8u);  // header + docs/study.md's seven rows
  EXPECT_EQ(
      ct.at("task|device"),
      (std::vector<std::string>{"thesis", "in-process: prosthesis users", "in-process: able-bodied",
                                "pipeline: prosthesis user", "pipeline: able-bodied"}));
  const struct {
    std::string label, task, device, thesis;
  } rows[] = {{"cursor|mouse", "cursor", "mouse", "faster than IMU"},
              {"cursor|IMU", "cursor", "imu", "1.6"},
              {"cursor|sEMG", "cursor", "emg4", "4.5"},
              {"repositioning|IMU", "prosthesis", "imu", "2.3"},
              {"repositioning|sEMG", "prosthesis", "emg4", "3.8"},
              {"single-DoF|IMU", "single_dof", "imu", "0.7 (able-bodied)"},
              {"single-DoF|sEMG", "single_dof", "emg4", "1.16 (able-bodied)"}};
  auto expect_cell = [](const std::string& cell, double value, const std::string& where) {
    if (std::isnan(value)) {
      EXPECT_EQ(cell, "—") << where;
    } else {
      EXPECT_NEAR(std::stod(cell), value, 0.005 + 1e-9) << where << ": " << cell;
    }
  };
  int pipeline_cells = 0;
  for (const auto& row : rows) {
    SCOPED_TRACE(row.label);
    ASSERT_EQ(ct.count(row.label), 1u);
    const std::vector<std::string>& c = ct.at(row.label);
    ASSERT_EQ(c.size(), 5u);
    EXPECT_EQ(c[0], row.thesis);
    for (int g = 0; g < 2; ++g) {
      const std::string group = g == 0 ? "prosthesis-user" : "able-bodied";
      const double v = pipeline(row.task, row.device, group, false);
      expect_cell(c[3 + g], v, "pipeline " + group);
      pipeline_cells += !std::isnan(v);
    }
  }
  EXPECT_EQ(pipeline_cells, 8);  // cursor × 3 devices × 2 groups, repositioning × 2 for PU
  EXPECT_EQ(ct.at("cursor|mouse")[1], "0.70");
  EXPECT_EQ(ct.at("cursor|mouse")[2], "—");
  EXPECT_EQ(ct.at("cursor|IMU")[2], "1.55");
  EXPECT_EQ(ct.at("single-DoF|sEMG")[2], "1.17");
  // Path efficiency, cursor task.
  ASSERT_EQ(pe.size(), 4u);
  for (const auto& [label, device] :
       std::map<std::string, std::string>{{"mouse", "mouse"}, {"IMU", "imu"}, {"sEMG", "emg4"}}) {
    ASSERT_EQ(pe.count(label), 1u) << label;
    expect_cell(pe.at(label)[2], pipeline("cursor", device, "prosthesis-user", true), label);
    expect_cell(pe.at(label)[3], pipeline("cursor", device, "able-bodied", true), label);
  }
  EXPECT_EQ(pe.at("mouse")[0], "0.96");
  EXPECT_EQ(pe.at("IMU")[1], "0.90");

  // A CSV that is not the study's is refused with its name and the missing field.
  std::ofstream(root.path() + "/bad.csv") << "task,device,group\ncursor,imu,able-bodied\n";
  const CommandResult bad = run_command(
      {bin("forearm-report"), root.path(), "--out", out, "--in-process", root.path() + "/bad.csv"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.csv:2: no 'participants'"), std::string::npos) << bad.err;
}

// forearm-participant --group-study writes what simulate_group_study computes (the function the
// in-process test checks against the thesis), cell for cell.
TEST(ReportProcess, GroupStudyCsvIsTheInProcessStudy) {
  TempDir root("group-study");
  const std::string csv = root.path() + "/in-process.csv";
  const CommandResult r = run_command({bin("forearm-participant"), "--group-study", csv},
                                      CommandOptions{120.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<GroupStudyCell> cells =
      simulate_group_study(ParticipantSettings{}, StudyPlantSettings{}, GroupStudyDesign{});
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), cells.size());
  ASSERT_EQ(rows.size(), 14u);  // 5 two-DoF and 2 single-DoF cells per group
  for (size_t i = 0; i < rows.size(); ++i) {
    const GroupStudyCell& c = cells[i];
    EXPECT_EQ(rows[i].at("task"), to_string(c.task));
    EXPECT_EQ(rows[i].at("device"), to_string(c.device));
    EXPECT_EQ(rows[i].at("group"), to_string(c.group));
    EXPECT_EQ(std::stoi(rows[i].at("participants")), c.participants);
    EXPECT_DOUBLE_EQ(std::stod(rows[i].at("ct_mean_s")), c.ct_mean_s);
    EXPECT_DOUBLE_EQ(std::stod(rows[i].at("pe_mean")), c.pe_mean);
  }
  const CommandResult bad =
      run_command({bin("forearm-participant"), "--group-study", "/nonexistent-dir/x.csv"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("cannot write '/nonexistent-dir/x.csv'"), std::string::npos) << bad.err;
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

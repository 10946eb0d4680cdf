// The TAC results folder: written as trials end, read back exactly, metrics recomputed from the
// raw trajectories identical; a killed writer keeps every finished trial.
#include "tac/tac_results.hpp"

#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace forearm {
namespace {

// A small cursor schedule with a short timeout, so that a timed-out trial stays small.
TacSchedule small_schedule() {
  ScheduleSettings s = cursor_preset(77);
  s.runs = 2;
  s.trials_per_run = 4;
  s.timeout_s = 3.0;
  return generate_schedule(s);
}

enum class Behaviour { direct, overshoot, never_arrives };

// A simulated participant: after a click at the 5th sample, moves towards the target (beyond it
// first when overshooting) at up to 2 rad/s with a small wobble; samples at ~100 Hz with jitter.
// Values are irrational on purpose: the round trip must be exact, not merely close.
TacTrialRecord simulate(int run, int trial, const ScheduledTarget& st, const TrialConfig& config,
                        const Vec2& home, int64_t shown, Behaviour behaviour) {
  const TrialTarget target = trial_target(st);
  const Vec2 c = target.circle.centre;
  Vec2 p = target.has_start ? target.start_rad : home;
  const Vec2 dir = (c - p).norm() > 0 ? Vec2((c - p).normalized()) : Vec2(1, 0);
  Vec2 aim = behaviour == Behaviour::overshoot       ? Vec2(c + dir * 3.0 * target.circle.radius)
             : behaviour == Behaviour::never_arrives ? Vec2(p - dir)
                                                     : c;
  TrialState state = trial_begin(shown);
  int64_t utime = shown + 3000;
  for (int k = 0; !trial_finished(state); ++k) {
    if (k >= 5) {
      const Vec2 to_aim = aim - p;
      const double step = std::min(to_aim.norm(), 2.0 * 0.01);
      if (to_aim.norm() > 0) p += to_aim.normalized() * step;
      p += Vec2(std::sin(0.37 * k + trial), std::cos(0.23 * k + run)) * 3e-4;
      if (behaviour == Behaviour::overshoot && (p - aim).norm() < 0.01) aim = c;
    }
    trial_step(state, target, config, {utime, p, k == 5});
    utime += 10'000 + (k * 7919) % 301 - 150;
  }
  return make_trial_record(run, trial, st, state, config);
}

struct Session {
  TacSessionInfo info{"20261214-170312-P03", "P03", "able-bodied", "imu"};
  TacSchedule schedule = small_schedule();
  MetricsSettings metrics{1.0};
  std::vector<TacTrialRecord> records;
};

// Every trial of the schedule, with an overshoot in trial 2 and a timeout in trial 3 of each run.
Session simulate_session(int max_trials = 1000) {
  Session s;
  const TrialConfig config = trial_config(s.schedule, s.metrics);
  int64_t shown = 1'700'000'000'000'000;
  Vec2 home = Vec2::Zero();
  for (size_t r = 0; r < s.schedule.runs.size(); ++r)
    for (size_t t = 0; t < s.schedule.runs[r].targets.size(); ++t) {
      if (static_cast<int>(s.records.size()) == max_trials) return s;
      const Behaviour b = t == 1   ? Behaviour::overshoot
                          : t == 2 ? Behaviour::never_arrives
                                   : Behaviour::direct;
      s.records.push_back(
          simulate(int(r) + 1, int(t) + 1, s.schedule.runs[r].targets[t], config, home, shown, b));
      home = s.records.back().trajectory.back().phi_rad;
      shown = s.records.back().events.back().utime + 500'000;
    }
  return s;
}

void expect_identical(const std::vector<TacTrialRecord>& a, const std::vector<TacTrialRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (const std::string& d : compare_trial_records(a[i], b[i])) ADD_FAILURE() << d;
    ASSERT_EQ(a[i].trajectory.size(), b[i].trajectory.size());
    for (size_t k = 0; k < a[i].trajectory.size(); ++k) {
      ASSERT_EQ(a[i].trajectory[k].utime, b[i].trajectory[k].utime);
      ASSERT_EQ(a[i].trajectory[k].phi_rad, b[i].trajectory[k].phi_rad);  // bitwise
    }
  }
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(TacResults, TheSimulatedSessionCoversEveryOutcome) {
  const Session s = simulate_session();
  ASSERT_EQ(s.records.size(), 8u);
  int success = 0, timeout = 0, overshoots = 0;
  for (const TacTrialRecord& r : s.records) {
    success += r.outcome == TrialPhase::kSuccess;
    timeout += r.outcome == TrialPhase::kTimeout;
    overshoots += r.metrics.overshoots;
    if (r.outcome == TrialPhase::kSuccess) {
      // The trial ends with the first sample ≥ 1 s after the final entry (samples ~10 ms apart).
      const double dwell = end_time_s(r) - final_entry_time_s(r);
      EXPECT_GE(dwell, 1.0);
      EXPECT_LT(dwell, 1.011);
    } else {
      EXPECT_TRUE(std::isnan(final_entry_time_s(r)));
    }
  }
  EXPECT_EQ(success, 6);
  EXPECT_EQ(timeout, 2);
  EXPECT_GE(overshoots, 2);
}

TEST(TacResults, WriteThenRecomputeGivesIdenticalNumbers) {
  test::TempDir dir("tac-results");
  const Session s = simulate_session();
  {
    TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer.append(r);
  }
  const TacSessionData back = read_tac_session(dir.path());
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(back.info.participant_id, "P03");
  EXPECT_EQ(back.info.device, "imu");
  EXPECT_EQ(back.metrics_version, kTacMetricsVersion);
  EXPECT_EQ(back.metrics.first_movement_deg, 1.0);
  EXPECT_EQ(schedule_id(back.schedule), schedule_id(s.schedule));
  expect_identical(back.trials, s.records);  // the files hold exactly what was written
  expect_identical(recompute_tac_session(back),
                   back.trials);  // and the metrics follow from the raw data
}

TEST(TacResults, RecomputeNoticesAChangedTrajectory) {
  // The comparison can fail: move one raw sample of a successful trial and CT/PE change.
  test::TempDir dir("tac-results-changed");
  const Session s = simulate_session();
  {
    TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer.append(r);
  }
  TacSessionData back = read_tac_session(dir.path());
  back.trials[0].trajectory[20].phi_rad += Vec2(0.05, 0.0);
  const std::vector<TacTrialRecord> again = recompute_tac_session(back);
  EXPECT_FALSE(compare_trial_records(again[0], back.trials[0]).empty());
  EXPECT_TRUE(compare_trial_records(again[1], back.trials[1]).empty());
}

TEST(TacResults, FolderLayoutAndCsv) {
  test::TempDir dir("tac-results-layout");
  const Session s = simulate_session();
  {
    TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer.append(r);
  }
  EXPECT_EQ(schedule_id(load_schedule(dir.path() + "/schedule.json")), schedule_id(s.schedule));
  const auto csv = lines(dir.path() + "/trials.csv");
  ASSERT_EQ(csv.size(), 2 + s.records.size());
  EXPECT_EQ(csv[0].rfind("# forearm-tac-results 1; metrics: {", 0), 0u);
  const auto commas = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
  for (size_t i = 2; i < csv.size(); ++i) EXPECT_EQ(commas(csv[i]), commas(csv[1])) << csv[i];
  EXPECT_NE(csv[2].find(",1,1,peripheral,"), std::string::npos) << csv[2];
  EXPECT_NE(csv[4].find(",timeout,"), std::string::npos) << csv[4];
  EXPECT_EQ(lines(dir.path() + "/trials.jsonl").size(), 1 + s.records.size());
  const auto traj = lines(dir.path() + "/trajectories/run2_trial03.csv");
  EXPECT_EQ(traj[0], "utime,phi1_rad,phi2_rad");
  EXPECT_EQ(traj.size(), 1 + s.records[6].trajectory.size());

  std::ifstream summary_file(dir.path() + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  ASSERT_EQ(summary["runs"].size(), 3u);  // run 1, run 2, all
  EXPECT_EQ(summary["runs"][0]["trials"], 4);
  EXPECT_EQ(summary["runs"][0]["successes"], 3);
  EXPECT_EQ(summary["runs"][0]["completion_rate"], 0.75);
  EXPECT_EQ(summary["runs"][2]["run"], 0);
  EXPECT_EQ(summary["runs"][2]["trials"], 8);
  // This run's targets never repeat a condition: no ISO TPe (null), the pooled one is there.
  const nlohmann::json& tp = summary["runs"][0]["throughput"];
  EXPECT_EQ(tp["conditions_effective"], 0);
  EXPECT_TRUE(tp["throughput_effective_bit_s"].is_null());
  EXPECT_TRUE(tp["throughput_effective_pooled_bit_s"].is_number());
  std::ifstream metrics_file(dir.path() + "/metrics.json");
  EXPECT_EQ(nlohmann::json::parse(metrics_file)["version"], kTacMetricsVersion);
}

TEST(TacResults, AKilledWriterKeepsEveryFinishedTrial) {
  test::TempDir dir("tac-results-killed");
  const Session s = simulate_session(3);
  ASSERT_EQ(s.records.size(), 3u);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: write 3 trials, then die without closing anything (no destructors, no exit).
    auto* writer = new TacResultsWriter(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer->append(r);
    kill(getpid(), SIGKILL);
    _exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);

  const TacSessionData back = read_tac_session(dir.path());
  EXPECT_TRUE(back.warnings.empty());
  expect_identical(back.trials, s.records);
  expect_identical(recompute_tac_session(back), s.records);
}

TEST(TacResults, ATornLastLineIsSkippedWithAWarning) {
  test::TempDir dir("tac-results-torn");
  const Session s = simulate_session(3);
  {
    TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer.append(r);
  }
  std::ofstream(dir.path() + "/trials.jsonl", std::ios::app)
      << "{\"type\":\"trial\",\"run\":1,\"tri";
  const TacSessionData back = read_tac_session(dir.path());
  EXPECT_EQ(back.trials.size(), 3u);
  ASSERT_EQ(back.warnings.size(), 1u);
  EXPECT_NE(back.warnings[0].find("trials.jsonl:5: incomplete last line"), std::string::npos)
      << back.warnings[0];
}

TEST(TacResults, ResultsAreNeverOverwritten) {
  test::TempDir dir("tac-results-twice");
  const Session s = simulate_session(1);
  { TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics); }
  EXPECT_THROW(TacResultsWriter(dir.path(), s.info, s.schedule, s.metrics), std::runtime_error);
}

TEST(TacResults, ReadErrorsNameFileAndLine) {
  test::TempDir dir("tac-results-bad");
  const Session s = simulate_session(2);
  {
    TacResultsWriter writer(dir.path(), s.info, s.schedule, s.metrics);
    for (const TacTrialRecord& r : s.records) writer.append(r);
  }
  const std::string traj = dir.path() + "/trajectories/run1_trial02.csv";
  auto rows = lines(traj);
  rows[3] = "12,abc,0";
  {
    std::ofstream out(traj);
    for (const std::string& r : rows) out << r << '\n';
  }
  try {
    read_tac_session(dir.path());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              traj + ":4: expected utime,phi1_rad,phi2_rad, got \"12,abc,0\"");
  }
  auto jl = lines(dir.path() + "/trials.jsonl");
  nlohmann::json j = nlohmann::json::parse(jl[1]);
  j["outcome"] = "won";
  jl[1] = j.dump();
  {
    std::ofstream out(dir.path() + "/trials.jsonl");
    for (const std::string& l : jl) out << l << '\n';
  }
  try {
    read_tac_session(dir.path());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.path() + "/trials.jsonl:2: outcome: \"won\" is not success, timeout or aborted");
  }
}

TEST(TacResults, SummaryCountsAbortedTrialsApart) {
  Session s = simulate_session(4);
  TrialState aborted = trial_begin(1);
  trial_step(aborted, trial_target(s.schedule.runs[0].targets[0]),
             trial_config(s.schedule, s.metrics), {2, Vec2::Zero(), true});
  trial_abort(aborted, 3);
  s.records[3] = make_trial_record(1, 4, s.schedule.runs[0].targets[3], aborted,
                                   trial_config(s.schedule, s.metrics));
  const std::vector<RunSummary> sum = summarize_runs(s.records);
  ASSERT_EQ(sum.size(), 2u);  // run 1 and all
  EXPECT_EQ(sum[0].trials, 3);
  EXPECT_EQ(sum[0].aborted, 1);
  EXPECT_EQ(sum[0].successes, 2);
  EXPECT_EQ(sum[0].timeouts, 1);
  EXPECT_DOUBLE_EQ(sum[0].completion_rate, 2.0 / 3.0);
  const double mean_ct =
      (s.records[0].metrics.completion_time_s + s.records[1].metrics.completion_time_s) / 2;
  EXPECT_DOUBLE_EQ(sum[0].mean_completion_time_s, mean_ct);
  EXPECT_EQ(sum[0].throughput.trials, 2);
  EXPECT_THROW(
      make_trial_record(1, 1, s.schedule.runs[0].targets[0], trial_begin(0), TrialConfig{}),
      std::invalid_argument);
}

}  // namespace
}  // namespace forearm

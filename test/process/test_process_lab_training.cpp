// Guided training (§6.3.1) through forearm-lab with real processes: a protocol whose two task
// blocks (mouse cursor, IMU prosthesis) train first, done by the simulated participant with the
// lab's simulated conductor placing 2 targets per block (--training-targets) and then starting
// the test. The training must be in the log (TASK_STATE with training set, one target per
// placement) and in each block's training/ folder, and nowhere in the results: the trial counts
// are the schedule's. The same protocol with --no-training has no training at all. The
// long-term preset trains on the day's own training list, which the task runner places.
#include "bus/channels.hpp"
#include "tac/tac_results.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <utility>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* kProtocol = R"({
  "format": "forearm-protocol", "version": 1, "name": "trainpilot",
  "seed": 5, "dwell_s": 0.3, "timeout_s": 8, "break_s": 0,
  "blocks": [
    {"name": "cursor-mouse", "kind": "task", "task": "cursor", "device": "mouse", "runs": 1,
     "trials_per_run": 2, "guided_training": {"targets": 10}},
    {"name": "prosthesis-imu", "kind": "task", "task": "prosthesis", "device": "imu", "runs": 1,
     "trials_per_run": 2, "guided_training": {"targets": 10}}
  ]})";

const char* kBlocks[] = {"01-cursor-mouse", "02-prosthesis-imu"};
constexpr int kTrialsPerBlock = 2;  // the schedule's: 1 run of 2

json read_json(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in) << p;
  return json::parse(in);
}

int lines_of_type(const fs::path& jsonl, const std::string& type) {
  std::ifstream in(jsonl);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && json::parse(line).value("type", "") == type) ++n;
  return n;
}

struct Session {
  fs::path dir;
  json manifest;
  SessionLog log;
  int64_t trial_results = 0;
};

Session run_protocol(const TempDir& root, const std::string& name, std::vector<std::string> extra) {
  const std::string prefix = "TRAIN" + std::to_string(getpid()) + name + "_";
  const fs::path protocol = fs::path(root.path()) / "trainpilot.json";
  std::ofstream(protocol) << kProtocol;
  const fs::path sessions = fs::path(root.path()) / name;
  std::vector<std::string> argv = {bin("forearm-lab"),
                                   "--session-root",
                                   sessions.string(),
                                   "--protocol",
                                   protocol.string(),
                                   "--simulated-participant",
                                   "--participant-seed",
                                   "4",
                                   "--autostart",
                                   "--no-viz",
                                   "--rate",
                                   "200",
                                   "--lcm-url",
                                   isolated_lcm_url(),
                                   "--channel-prefix",
                                   prefix};
  argv.insert(argv.end(), extra.begin(), extra.end());
  CommandOptions options;
  options.timeout_s = 120;
  const CommandResult r = run_command(argv, options);
  EXPECT_FALSE(r.timed_out) << r.out << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  Session s;
  s.dir = only_session_folder(sessions.string());
  s.manifest = read_json(s.dir / "manifest.json");
  const bus::Channels ch{prefix};
  s.log = read_session_log((s.dir / "session.lcmlog").string(), ch);
  s.trial_results =
      read_json(s.dir / "summary.json")["events_per_channel"].value(ch.trial_result(), 0);
  return s;
}

// The results of every block are the schedule's trials, whatever the training did.
void expect_results_are_the_schedules(const Session& s) {
  for (const char* block : kBlocks) {
    const fs::path results = s.dir / "tac" / block;
    EXPECT_EQ(read_tac_session(results.string()).trials.size(), size_t(kTrialsPerBlock)) << block;
    for (const auto& run : read_json(results / "summary.json")["runs"]) {
      if (run["run"] != 0) continue;
      EXPECT_EQ(run["trials"].get<int>() + run["aborted"].get<int>(), kTrialsPerBlock) << block;
    }
  }
  EXPECT_EQ(s.trial_results, 2 * kTrialsPerBlock) << "TRIAL_RESULT is the test's only";
}

// (task, training target number) of every training target the log shows, and the test's
// (task, run, trial).
std::set<std::pair<std::string, int>> training_targets_in_log(const SessionLog& log) {
  std::set<std::pair<std::string, int>> seen;
  for (const task_state_t& m : log.task_state)
    if (m.training && m.phase != task_state_t::PHASE_IDLE) seen.insert({m.task, m.trial});
  return seen;
}

TEST(LabTrainingProcess, TrainingIsInTheLogAndItsFolderAndNotInTheResults) {
  TempDir root("labtraining");
  const Session s = run_protocol(root, "with", {"--training-targets", "2"});
  expect_results_are_the_schedules(s);
  EXPECT_EQ(training_targets_in_log(s.log),
            (std::set<std::pair<std::string, int>>{
                {"cursor", 1}, {"cursor", 2}, {"prosthesis", 1}, {"prosthesis", 2}}));
  // Between the targets: training, phase idle, free control.
  int between = 0;
  for (const task_state_t& m : s.log.task_state)
    if (m.training && m.phase == task_state_t::PHASE_IDLE) {
      ++between;
      EXPECT_EQ(m.clutch,
                int8_t(task_state_t::CLUTCH_FREE));  // a copy: lcm-gen never defines constants
    }
  EXPECT_GT(between, 0);
  for (size_t b = 0; b < 2; ++b) {
    const fs::path training = s.dir / "tac" / kBlocks[b] / "training";
    EXPECT_EQ(lines_of_type(training / "targets.jsonl", "training_target"), 2) << kBlocks[b];
    const json t = read_json(training / "training.json");
    EXPECT_EQ(t["training"], true);
    EXPECT_EQ(t["targets_placed"], 2);
    // The simulated participant reaches for them as for test targets.
    EXPECT_EQ(t["reached"].get<int>() + t["timeouts"].get<int>(), 2) << t.dump();
    EXPECT_GE(t["reached"].get<int>(), 1) << t.dump();
    EXPECT_GT(t["duration_s"].get<double>(), 0.0);
    const json& g = s.manifest["blocks"][b]["guided_training"];
    EXPECT_EQ(g["took_place"], true) << g.dump();
    EXPECT_EQ(g["planned_targets"], 10);
    EXPECT_EQ(g["targets_placed"], 2);
    EXPECT_EQ(s.manifest["blocks"][b]["results_summary"]["trials"].get<int>() +
                  s.manifest["blocks"][b]["results_summary"]["aborted"].get<int>(),
              kTrialsPerBlock);
  }
  EXPECT_EQ(s.manifest["protocol"]["training"], true);
}

// The long-term preset (§5.5.3): the day's own training list, placed by the task runner, then the
// test; shortened to one target each.
TEST(LabTrainingProcess, TheLongTermProtocolTrainsOnTheDaysTrainingList) {
  TempDir root("labtraining-lt");
  const std::string prefix = "TRAINLT" + std::to_string(getpid()) + "_";
  CommandOptions options;
  options.timeout_s = 120;
  const CommandResult r = run_command(
      {bin("forearm-lab"), "--session-root", root.path(), "--protocol", "long-term", "--day", "2",
       "--simulated-participant", "--runs", "1", "--trials-per-run", "1", "--autostart", "--no-viz",
       "--lcm-url", isolated_lcm_url(), "--channel-prefix", prefix},
      options);
  ASSERT_FALSE(r.timed_out) << r.out << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path dir = only_session_folder(root.path());
  const fs::path results = dir / "tac" / "02-test";
  const TacSessionData test = read_tac_session(results.string());
  ASSERT_EQ(test.trials.size(), 1u);
  const LongTermDay day = long_term_day(1, 2);  // the preset's seed
  EXPECT_EQ(test.trials[0].target.start_deg, day.test.runs[0].targets[0].start_deg);
  const json t = read_json(results / "training" / "training.json");
  EXPECT_EQ(t["targets_placed"], 1);
  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  int shown = 0;
  for (const task_state_t& m : log.task_state) {
    if (!m.training || m.phase == task_state_t::PHASE_IDLE) continue;
    EXPECT_EQ(m.trials_in_run, 1) << "the list's length";
    EXPECT_NEAR(rad_to_deg(m.start_rad[0]), day.training.runs[0].targets[0].start_deg.x(), 1e-9);
    ++shown;
  }
  EXPECT_GT(shown, 0);
}

TEST(LabTrainingProcess, NoTrainingMeansNoTraining) {
  TempDir root("labtraining-none");
  const Session s = run_protocol(root, "without", {"--no-training"});
  expect_results_are_the_schedules(s);
  for (const task_state_t& m : s.log.task_state) EXPECT_FALSE(m.training);
  EXPECT_FALSE(s.log.task_state.empty());
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_FALSE(fs::exists(s.dir / "tac" / kBlocks[b] / "training"));
    EXPECT_FALSE(s.manifest["blocks"][b].contains("guided_training"));
  }
  EXPECT_EQ(s.manifest["protocol"]["training"], false);
}

}  // namespace

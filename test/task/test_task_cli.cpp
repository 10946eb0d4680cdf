// forearm-task's options to the schedule and the node's settings, parsed as the app parses them.

#include "task/task_cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace forearm;
using namespace forearm::task;

namespace {

TaskCliOptions parse(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-task"};
  TaskCliOptions o;
  add_task_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return o;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

TEST(TaskCli, PresetIsShortenedAsAsked) {
  const TacSchedule full = task_schedule(parse({"--task", "prosthesis", "--seed", "3"}));
  EXPECT_EQ(full.task, TacTask::kProsthesis);
  const ScheduleSettings preset = prosthesis_preset(3);
  EXPECT_EQ(int(full.runs.size()), preset.runs);
  const TacSchedule short_one = task_schedule(
      parse({"--task", "prosthesis", "--seed", "3", "--runs", "1", "--trials-per-run", "4"}));
  ASSERT_EQ(short_one.runs.size(), 1u);
  EXPECT_EQ(short_one.runs[0].targets.size(), 4u);
}

TEST(TaskCli, LongTermDayIsTheDaysListCut) {
  const LongTermDay day = long_term_day(1, 2);
  const TacSchedule test_list = task_schedule(parse({"--long-term-day", "2"}));
  EXPECT_EQ(schedule_id(test_list), schedule_id(day.test));
  const TacSchedule cut =
      task_schedule(parse({"--long-term-day", "2", "--long-term-list", "training", "--runs", "1",
                           "--trials-per-run", "3"}));
  ASSERT_EQ(cut.runs.size(), 1u);
  ASSERT_EQ(cut.runs[0].targets.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(cut.runs[0].targets[k].start_deg, day.training.runs[0].targets[k].start_deg);
  }
}

TEST(TaskCli, DefaultSessionIdAndResultsFolder) {
  const TaskCliOptions o = parse({"--participant", "P07", "--device", "mouse", "--results-root",
                                  "/data", "--autostart", "--break-s", "5"});
  const TaskNodeSettings s = task_node_settings(o, task_schedule(o));
  EXPECT_EQ(s.runner.device, TacDevice::kMouse);
  EXPECT_EQ(s.info.session_id.rfind("P07-", 0), 0u) << s.info.session_id;
  EXPECT_EQ(s.results_dir.rfind("/data/P07/", 0), 0u) << s.results_dir;
  EXPECT_TRUE(ends_with(s.results_dir, "-cursor-mouse")) << s.results_dir;
  EXPECT_TRUE(s.autostart);
  EXPECT_DOUBLE_EQ(s.runner.break_s, 5.0);
  const TaskNodeSettings given =
      task_node_settings(parse({"--results", "r", "--session-id", "S1"}), task_schedule(o));
  EXPECT_EQ(given.results_dir, "r");
  EXPECT_EQ(given.info.session_id, "S1");
  EXPECT_EQ(given.info.participant_id, "P00");
}

TEST(TaskCli, TrainingFirstWithTheRadiusGiven) {
  const TaskNodeSettings s = task_node_settings(
      parse({"--training", "--training-radius-deg", "3.5"}), task_schedule(parse({})));
  EXPECT_TRUE(s.training);
  EXPECT_DOUBLE_EQ(s.runner.training_radius_deg, 3.5);
  EXPECT_FALSE(task_node_settings(parse({}), task_schedule(parse({}))).training);
  EXPECT_THROW(parse({"--training-radius-deg", "0"}), CLI::ValidationError);
  // The long-term day's training list, cut like the test list; it implies the training.
  const TaskCliOptions lt = parse({"--long-term-day", "2", "--training-schedule", "long-term",
                                   "--runs", "1", "--trials-per-run", "3"});
  const TaskNodeSettings l = task_node_settings(lt, task_schedule(lt));
  EXPECT_TRUE(l.training);
  const LongTermDay day = long_term_day(1, 2);
  ASSERT_EQ(l.training_list.size(), 3u);
  for (size_t k = 0; k < 3; ++k)
    EXPECT_EQ(l.training_list[k].start_deg, day.training.runs[0].targets[k].start_deg);
  EXPECT_EQ(schedule_id(l.schedule), schedule_id(task_schedule(lt))) << "the test is the test's";
  const TaskCliOptions no_day = parse({"--training-schedule", "long-term"});
  EXPECT_THROW(task_node_settings(no_day, task_schedule(no_day)), std::invalid_argument);
}

TEST(TaskCli, MissingScheduleFileIsNamed) {
  try {
    task_schedule(parse({"--schedule", "/nonexistent/schedule.json"}));
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/schedule.json"), std::string::npos)
        << e.what();
  }
}

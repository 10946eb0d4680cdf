// TAC target schedules (thesis §5.5, Table 5.1, Fig. 5.13): distributions, origin interleaving,
// presets, determinism, the versioned file and its error messages.
#include "tac/tac_schedule.hpp"

#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

namespace forearm {
namespace {

using nlohmann::json;

std::vector<ScheduledTarget> all_targets(const TacSchedule& s) {
  std::vector<ScheduledTarget> out;
  for (const TacRun& r : s.runs) out.insert(out.end(), r.targets.begin(), r.targets.end());
  return out;
}

bool same_targets(const TacSchedule& a, const TacSchedule& b) {
  const auto x = all_targets(a), y = all_targets(b);
  if (x.size() != y.size()) return false;
  for (size_t i = 0; i < x.size(); ++i)
    if (x[i].kind != y[i].kind || x[i].centre_deg != y[i].centre_deg ||
        x[i].radius_deg != y[i].radius_deg || x[i].start_deg != y[i].start_deg)
      return false;
  return true;
}

TEST(TacSchedule, PresetsReproduceTable51) {
  const TacSchedule cursor = generate_schedule(cursor_preset(7));
  const TacSchedule prosthesis = generate_schedule(prosthesis_preset(7));
  const TacSchedule single = generate_schedule(single_dof_preset(7));
  for (const TacSchedule* s : {&cursor, &prosthesis, &single}) {
    ASSERT_EQ(s->runs.size(), 3u);
    EXPECT_EQ(s->dwell_s, 1.0);
    EXPECT_EQ(s->timeout_s, 15.0);
  }
  for (const TacRun& r : cursor.runs) EXPECT_EQ(r.targets.size(), 30u);
  for (const TacRun& r : prosthesis.runs) EXPECT_EQ(r.targets.size(), 20u);
  for (const TacRun& r : single.runs) EXPECT_EQ(r.targets.size(), 30u);
  EXPECT_EQ(cursor.task, TacTask::kCursor);
  EXPECT_EQ(prosthesis.task, TacTask::kProsthesis);
  EXPECT_EQ(single.task, TacTask::kSingleDof);
}

TEST(TacSchedule, CursorTargetsWithinTheDistributionsAndOriginAfterEach) {
  const TacSchedule s = generate_schedule(cursor_preset(11));
  for (const TacRun& run : s.runs) {
    int peripheral = 0;
    for (size_t i = 0; i < run.targets.size(); ++i) {
      const ScheduledTarget& t = run.targets[i];
      EXPECT_GE(t.radius_deg, 1.8);
      EXPECT_LE(t.radius_deg, 9.0);
      if (i % 2 == 0) {
        ASSERT_EQ(t.kind, TargetKind::kPeripheral) << i;
        ++peripheral;
        EXPECT_GE(t.centre_deg.norm(), 22.5 - 1e-9);
        EXPECT_LE(t.centre_deg.norm(), 72.0 + 1e-9);
      } else {
        ASSERT_EQ(t.kind, TargetKind::kOrigin) << i;
        EXPECT_EQ(t.centre_deg, Vec2::Zero());
      }
    }
    EXPECT_EQ(peripheral, 15);  // 30 trials per run = 15 targets + their 15 origin targets
  }
}

TEST(TacSchedule, DistributionsAreUniformOverTheirRanges) {
  // 2000 peripheral targets: means within 4 standard errors of the uniform means, and the
  // angle covering every quadrant about equally.
  ScheduleSettings settings = cursor_preset(3);
  settings.runs = 1;
  settings.trials_per_run = 4000;
  const TacSchedule s = generate_schedule(settings);
  double r_sum = 0, d_sum = 0, a_sum = 0;
  int n = 0, quadrant[4] = {0, 0, 0, 0};
  for (const ScheduledTarget& t : s.runs[0].targets) {
    if (t.kind != TargetKind::kPeripheral) continue;
    ++n;
    r_sum += t.radius_deg;
    d_sum += t.centre_deg.norm();
    double a = std::atan2(t.centre_deg.y(), t.centre_deg.x());
    if (a < 0) a += 2 * kPi;
    a_sum += a;
    ++quadrant[static_cast<int>(a / (kPi / 2)) % 4];
  }
  ASSERT_EQ(n, 2000);
  const double se = 1.0 / std::sqrt(12.0 * n);  // SD of U(0,1)/√n, scaled by each range below
  EXPECT_NEAR(r_sum / n, (1.8 + 9.0) / 2, 4 * se * 7.2);
  EXPECT_NEAR(d_sum / n, (22.5 + 72.0) / 2, 4 * se * 49.5);
  EXPECT_NEAR(a_sum / n, kPi, 4 * se * 2 * kPi);
  for (int q : quadrant) EXPECT_NEAR(q, 500, 90);
}

TEST(TacSchedule, ProsthesisStartConfigurationsAndTolerance) {
  const TacSchedule s = generate_schedule(prosthesis_preset(5));
  for (const ScheduledTarget& t : all_targets(s)) {
    EXPECT_EQ(t.kind, TargetKind::kStartConfiguration);
    EXPECT_EQ(t.centre_deg, Vec2::Zero());  // neutral
    EXPECT_EQ(t.radius_deg, 9.0);           // ±9° as a radius
    EXPECT_GE(t.start_deg.norm(), 22.5 - 1e-9);
    EXPECT_LE(t.start_deg.norm(), 72.0 + 1e-9);
  }
}

TEST(TacSchedule, SingleDofTargetsOnTheHorizontalAxisBothSides) {
  const TacSchedule s = generate_schedule(single_dof_preset(9));
  int left = 0, right = 0;
  for (const ScheduledTarget& t : all_targets(s)) {
    EXPECT_EQ(t.centre_deg.y(), 0.0);
    if (t.kind == TargetKind::kOrigin) continue;
    EXPECT_GE(std::abs(t.centre_deg.x()), 22.5);
    EXPECT_LE(std::abs(t.centre_deg.x()), 72.0);
    (t.centre_deg.x() < 0 ? left : right)++;
  }
  EXPECT_EQ(left + right, 45);
  EXPECT_GT(left, 10);
  EXPECT_GT(right, 10);
}

TEST(TacSchedule, LongTermDaysHaveIndependentTrainingAndTestLists) {
  const std::vector<LongTermDay> days = long_term_protocol(2017, 3);
  ASSERT_EQ(days.size(), 3u);
  for (const LongTermDay& d : days) {
    for (const TacSchedule* s : {&d.training, &d.test}) {
      ASSERT_EQ(s->runs.size(), 3u);
      for (const TacRun& r : s->runs) EXPECT_EQ(r.targets.size(), 15u);
      EXPECT_EQ(s->task, TacTask::kProsthesis);
    }
    EXPECT_NE(schedule_id(d.training), schedule_id(d.test));
  }
  EXPECT_NE(schedule_id(days[0].test), schedule_id(days[1].test));
  // Any day can be regenerated alone.
  EXPECT_EQ(schedule_id(long_term_day(2017, 2).test), schedule_id(days[1].test));
  EXPECT_EQ(days[2].test.name, "long-term-day3-test");
  EXPECT_THROW(long_term_day(2017, 0), std::invalid_argument);
}

TEST(TacSchedule, SameSeedSameListDifferentSeedDifferentList) {
  const TacSchedule a = generate_schedule(cursor_preset(42));
  const TacSchedule b = generate_schedule(cursor_preset(42));
  const TacSchedule c = generate_schedule(cursor_preset(43));
  EXPECT_TRUE(same_targets(a, b));
  EXPECT_EQ(schedule_id(a), schedule_id(b));
  EXPECT_FALSE(same_targets(a, c));
  EXPECT_NE(schedule_id(a), schedule_id(c));
  // The id covers what the participant sees, not the name.
  TacSchedule renamed = a;
  renamed.name = "other";
  EXPECT_EQ(schedule_id(renamed), schedule_id(a));
  TacSchedule longer_dwell = a;
  longer_dwell.dwell_s = 1.5;
  EXPECT_NE(schedule_id(longer_dwell), schedule_id(a));
}

TEST(TacSchedule, GeneratorIsPinned) {
  // Regression pin, not a hand value: a changed generator would silently give later
  // participants different lists from the same seed. Change only with a new format version.
  // (cos/sin come from the C library: glibc on Debian, as everywhere this project runs.)
  const TacSchedule s = generate_schedule(cursor_preset(42));
  EXPECT_EQ(schedule_id(s), "fnv1a64:0754ca0b1d90ee92");
  EXPECT_EQ(schedule_id(generate_schedule(prosthesis_preset(42))), "fnv1a64:1eb7f213125a200f");
}

TEST(TacSchedule, SaveLoadRoundTripIsExact) {
  test::TempDir dir("tac-schedule");
  for (const ScheduleSettings& settings :
       {cursor_preset(1), prosthesis_preset(2), single_dof_preset(3)}) {
    const TacSchedule s = generate_schedule(settings);
    const std::string path = dir.path() + "/s.json";
    save_schedule(s, path);
    const TacSchedule back = load_schedule(path);
    EXPECT_TRUE(same_targets(s, back));  // bitwise: == on doubles
    EXPECT_EQ(schedule_id(back), schedule_id(s));
    EXPECT_EQ(back.task, s.task);
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.dwell_s, s.dwell_s);
    EXPECT_EQ(back.timeout_s, s.timeout_s);
    ASSERT_TRUE(back.has_generator);
    EXPECT_EQ(back.generator.seed, s.generator.seed);
    EXPECT_EQ(back.generator.trials_per_run, s.generator.trials_per_run);
    EXPECT_EQ(schedule_to_json_text(back), schedule_to_json_text(s));
  }
}

// The text of a valid small file, edited by `edit`, loaded: the error message.
std::string load_error(const std::function<void(json&)>& edit) {
  ScheduleSettings settings = cursor_preset(1);
  settings.runs = 1;
  settings.trials_per_run = 2;
  json j = json::parse(schedule_to_json_text(generate_schedule(settings)));
  j.erase("id");
  edit(j);
  try {
    schedule_from_json_text(j.dump(), "lists/day1.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TacSchedule, BadFilesNameTheFileAndTheField) {
  EXPECT_EQ(load_error([](json&) {}), "(no error)");
  EXPECT_EQ(load_error([](json& j) { j["runs"][0]["targets"][1].erase("radius_deg"); }),
            "lists/day1.json: runs[0].targets[1].radius_deg: missing");
  EXPECT_EQ(load_error([](json& j) { j["runs"][0]["targets"][0]["radius_deg"] = -2; }),
            "lists/day1.json: runs[0].targets[0].radius_deg: must be > 0, got -2.0");
  EXPECT_EQ(load_error([](json& j) { j["runs"][0]["targets"][0]["centre_deg"] = "north"; }),
            "lists/day1.json: runs[0].targets[0].centre_deg: expected [x, y] (two numbers)");
  EXPECT_EQ(load_error([](json& j) { j["runs"][0]["targets"][0]["kind"] = "start_configuration"; }),
            "lists/day1.json: runs[0].targets[0].kind: \"start_configuration\" does not belong to "
            "a cursor "
            "schedule");
  EXPECT_EQ(
      load_error([](json& j) { j["task"] = "juggling"; }),
      "lists/day1.json: task: unknown task \"juggling\" (known: cursor, prosthesis, single_dof)");
  EXPECT_EQ(load_error([](json& j) { j["version"] = 2; }),
            "lists/day1.json: version: 2 is not supported (this build reads 1..1)");
  EXPECT_EQ(load_error([](json& j) { j["format"] = "something-else"; }),
            "lists/day1.json: format: \"something-else\" is not forearm-tac-schedule");
  EXPECT_EQ(load_error([](json& j) { j["timeout_s"] = 0.5; }),
            "lists/day1.json: timeout_s: must be longer than dwell_s");
  EXPECT_EQ(load_error([](json& j) { j["runs"] = json::array(); }),
            "lists/day1.json: runs: no runs");
  EXPECT_EQ(load_error([](json& j) {
              j["runs"][0]["targets"][1]["centre_deg"] = {1, 0};
            }),
            "lists/day1.json: runs[0].targets[1].centre_deg: an origin target must be at [0, 0]");
}

TEST(TacSchedule, AnEditedListIsRefusedUntilItsIdIsRemoved) {
  json j = json::parse(schedule_to_json_text(generate_schedule(cursor_preset(1))));
  j["runs"][0]["targets"][0]["radius_deg"] = 5.0;
  try {
    schedule_from_json_text(j.dump(), "edited.json");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("edited.json: id: stored fnv1a64:"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("remove \"id\""), std::string::npos) << e.what();
  }
  j.erase("id");
  EXPECT_EQ(schedule_from_json_text(j.dump(), "edited.json").runs[0].targets[0].radius_deg, 5.0);
}

TEST(TacSchedule, MissingOrBrokenFiles) {
  test::TempDir dir("tac-schedule-bad");
  const std::string missing = dir.path() + "/none.json";
  EXPECT_THROW(
      {
        try {
          load_schedule(missing);
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), missing + ": cannot open");
          throw;
        }
      },
      std::runtime_error);
  const std::string broken = dir.path() + "/broken.json";
  std::ofstream(broken) << "{\"format\": ";
  try {
    load_schedule(broken);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(broken + ": (top level): not valid JSON", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(
      save_schedule(generate_schedule(cursor_preset(1)), dir.path() + "/no/such/dir/s.json"),
      std::runtime_error);
}

TEST(TacSchedule, SettingsAreValidated) {
  ScheduleSettings odd = cursor_preset(1);
  odd.trials_per_run = 29;
  EXPECT_THROW(generate_schedule(odd), std::invalid_argument);
  odd.origin_after_each = false;
  EXPECT_EQ(generate_schedule(odd).runs[0].targets.size(), 29u);
  ScheduleSettings slow = prosthesis_preset(1);
  slow.timeout_s = 1.0;
  EXPECT_THROW(generate_schedule(slow), std::invalid_argument);
  ScheduleSettings inverted = cursor_preset(1);
  inverted.radius_min_deg = 10;
  try {
    generate_schedule(inverted);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius_deg"), std::string::npos);
  }
}

}  // namespace
}  // namespace forearm

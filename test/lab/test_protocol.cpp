// Study protocols (lab/protocol.hpp): the shipped presets are the thesis' designs (Table 5.1,
// §5.5.2, §5.5.3, the order of §6.3.1), a file's mistakes are named by field, and the task
// blocks' options give every device of a task the same targets.
#include "lab/protocol.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>

using namespace forearm::lab;
using nlohmann::json;

namespace {

std::string error_of(const json& doc) {
  try {
    parse_protocol(doc, "p.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

json minimal() {
  return json::parse(R"({"format": "forearm-protocol", "version": 1, "name": "pilot",
    "blocks": [{"name": "cursor-imu", "kind": "task", "task": "cursor", "device": "imu"}]})");
}

std::string value_after(const std::vector<std::string>& args, const std::string& flag) {
  const auto it = std::find(args.begin(), args.end(), flag);
  return it == args.end() || it + 1 == args.end() ? "" : *(it + 1);
}

TEST(Protocol, TwoDofPresetIsTable51InTheOrderOfSection631) {
  const Protocol p = load_protocol("two-dof");
  std::vector<std::string> sequence;
  for (const auto& b : p.blocks)
    sequence.push_back(b.kind == BlockKind::kAlignment ? "alignment" : b.task + "/" + b.device);
  EXPECT_EQ(sequence, (std::vector<std::string>{"cursor/emg4", "prosthesis/emg4", "alignment",
                                                "cursor/imu", "prosthesis/imu", "cursor/mouse"}));
  // Table 5.1: 3 runs per device, 30 cursor targets or 20 start configurations per run.
  for (const auto& b : p.blocks) {
    if (b.kind != BlockKind::kTask) continue;
    EXPECT_EQ(b.runs.value_or(0), 3) << b.name;
    EXPECT_EQ(b.trials_per_run.value_or(0), b.task == "cursor" ? 30 : 20) << b.name;
  }
  EXPECT_EQ(p.dwell_s.value_or(0), 1.0);
  EXPECT_EQ(p.timeout_s.value_or(0), 15.0);
}

TEST(Protocol, SameTaskSameTargetsWhateverTheDevice) {
  const Protocol p = load_protocol("two-dof");
  std::map<std::string, std::string> seed_of_task;
  for (const auto& b : p.blocks) {
    if (b.kind != BlockKind::kTask) continue;
    const auto args = task_block_arguments(p, b, 0, 0, 0);
    EXPECT_EQ(value_after(args, "--task"), b.task);
    const std::string seed = value_after(args, "--seed");
    ASSERT_FALSE(seed.empty());
    const auto [it, inserted] = seed_of_task.emplace(b.task, seed);
    EXPECT_EQ(it->second, seed) << b.name;
  }
  EXPECT_EQ(seed_of_task.size(), 2u);
}

TEST(Protocol, OverridesShortenEveryTaskBlock) {
  const Protocol p = load_protocol("two-dof");
  const auto full = task_block_arguments(p, p.blocks[0], 0, 0, 0);
  EXPECT_EQ(value_after(full, "--runs"), "3");
  EXPECT_EQ(value_after(full, "--trials-per-run"), "30");
  const auto shortened = task_block_arguments(p, p.blocks[0], 0, 1, 6);
  EXPECT_EQ(value_after(shortened, "--runs"), "1");
  EXPECT_EQ(value_after(shortened, "--trials-per-run"), "6");
  EXPECT_EQ(value_after(shortened, "--break-s"), "-1");  // wait for the operator between runs
}

TEST(Protocol, LongTermBlocksUseTheDaysTwoListsAndNeedTheDay) {
  // §5.5.3: the day's training list, then its test list, in one block (the training phase first).
  const Protocol p = load_protocol("long-term");
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_EQ(p.blocks[0].kind, BlockKind::kAlignment);
  ASSERT_TRUE(p.blocks[1].guided_training);
  EXPECT_EQ(p.blocks[1].guided_training->schedule, "long-term");
  EXPECT_EQ(p.blocks[1].guided_training->targets, 0) << "the list is the training";
  const auto test = task_block_arguments(p, p.blocks[1], 4, 0, 0);
  EXPECT_EQ(value_after(test, "--long-term-day"), "4");
  EXPECT_EQ(value_after(test, "--long-term-list"), "test");
  EXPECT_THROW(task_block_arguments(p, p.blocks[1], 0, 0, 0), std::invalid_argument);
}

TEST(Protocol, SingleDofPresetHasBothDevicesOnTheSameTargets) {
  const Protocol p = load_protocol("single-dof");
  std::vector<std::string> devices;
  for (const auto& b : p.blocks)
    if (b.kind == BlockKind::kTask) {
      EXPECT_EQ(b.task, "single_dof");
      devices.push_back(b.device);
    }
  EXPECT_EQ(devices, (std::vector<std::string>{"emg4", "imu"}));
}

// §6.3.1: a guided training before every sEMG and IMU block of the two-DoF test (none named for
// the mouse), about ten cursor targets; §6.3.2 likewise for both single-DoF blocks.
TEST(Protocol, PresetsTrainBeforeTheSemgAndImuBlocks) {
  for (const Protocol& p : {load_protocol("two-dof"), load_protocol("single-dof")}) {
    for (const auto& b : p.blocks) {
      if (b.kind != BlockKind::kTask) continue;
      EXPECT_EQ(b.guided_training.has_value(), b.device != "mouse") << p.name << " " << b.name;
      if (b.guided_training && b.task != "prosthesis")
        EXPECT_EQ(b.guided_training->targets, 10) << b.name;
    }
  }
  const Protocol one = parse_protocol(json::parse(R"({"format": "forearm-protocol", "version": 1,
    "name": "x", "blocks": [{"name": "c", "kind": "task", "task": "cursor", "device": "imu",
    "guided_training": {}}]})"),
                                      "x.json");
  ASSERT_TRUE(one.blocks[0].guided_training);
  EXPECT_EQ(one.blocks[0].guided_training->targets, 10);
  EXPECT_EQ(one.blocks[0].guided_training->radius_deg, 5.4);
}

TEST(Protocol, EveryPresetParsesAndNamesItself) {
  const auto names = protocol_preset_names();
  EXPECT_EQ(names, (std::vector<std::string>{"long-term", "single-dof", "two-dof"}));
  for (const auto& n : names) EXPECT_EQ(load_protocol(n).name, n);
  EXPECT_THROW(protocol_preset_text("three-dof"), std::invalid_argument);
}

TEST(Protocol, MistakesAreNamedByField) {
  EXPECT_EQ(error_of(minimal()), "");
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["format"] = "forearm-schedule"; },
       "p.json: format: expected \"forearm-protocol\""},
      {[](json& j) { j["version"] = 2; },
       "p.json: version: this forearm-lab reads version 1, got 2"},
      {[](json& j) { j["blocks"][0]["device"] = "joystick"; },
       "blocks[0].device: 'joystick' is not one of imu | emg4 | mouse"},
      {[](json& j) { j["blocks"][0]["runs"] = 0; }, "blocks[0].runs: must be 1 to 1000, got 0"},
      {[](json& j) { j["blocks"][0]["trails_per_run"] = 4; },
       "blocks[0].trails_per_run: unknown field"},
      {[](json& j) { j["blocks"].push_back(j["blocks"][0]); },
       "blocks[1].name: 'cursor-imu' is used by an earlier block"},
      {[](json& j) { j["blocks"][0]["name"] = "Cursor IMU"; },
       "blocks[0].name: 'Cursor IMU': use lower-case"},
      {[](json& j) { j["blocks"] = json::array(); }, "blocks: expected a non-empty list"},
      {[](json& j) {
         j["blocks"][0] = {{"name", "align"}, {"kind", "alignment"}};
       },
       "blocks: no task block"},
      {[](json& j) { j["blocks"][0]["long_term_list"] = "test"; },
       "blocks[0].long_term_list: the long-term lists are prosthesis tasks"},
      {[](json& j) { j["dwell_s"] = -1; }, "dwell_s: must be > 0, got -1"},
      {[](json& j) { j["blocks"][0]["guided_training"] = 10; },
       "blocks[0].guided_training: expected an object"},
      {[](json& j) {
         j["blocks"][0]["guided_training"] = {{"target", 3}};
       },
       "blocks[0].guided_training.target: unknown field"},
      {[](json& j) {
         j["blocks"][0]["guided_training"] = {{"targets", -2}};
       },
       "blocks[0].guided_training.targets: must be 0 to 100, got -2"},
      {[](json& j) {
         j["blocks"][0]["guided_training"] = {{"radius_deg", 0}};
       },
       "blocks[0].guided_training.radius_deg: must be in (0, 90], got 0"},
      {[](json& j) {
         j["blocks"][0]["training"] = true;
         j["blocks"][0]["guided_training"] = json::object();
       },
       "blocks[0].guided_training: a training block"},
      {[](json& j) {
         j["blocks"][0]["guided_training"] = {{"schedule", "long-term"}};
       },
       "blocks[0].guided_training.schedule: the long-term training list goes before a long-term "
       "test"},
      {[](json& j) {
         j["blocks"][0]["guided_training"] = {{"schedule", "daily"}};
       },
       "blocks[0].guided_training.schedule: 'daily' is not one of long-term"},
  };
  for (const Case& c : cases) {
    json j = minimal();
    c.edit(j);
    const std::string e = error_of(j);
    EXPECT_NE(e.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << e << "'";
  }
}

}  // namespace

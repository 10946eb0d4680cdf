// forearm-lab's plan (lab/block_plan.hpp): which blocks a session runs, where their files go and
// every node's command line, checked against the command lines written out by hand from the
// session's rules (docs/sessions.md, "forearm-lab"), without starting anything.
#include "lab/block_plan.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

using namespace forearm;
using namespace forearm::lab;
namespace fs = std::filesystem;
using Args = std::vector<std::string>;

namespace {

Protocol pilot() {
  return parse_protocol(nlohmann::json::parse(R"({"format": "forearm-protocol", "version": 1,
    "name": "pilot", "seed": 7, "dwell_s": 1.5,
    "blocks": [{"name": "cursor-emg", "kind": "task", "task": "cursor", "device": "emg4",
                "runs": 3, "trials_per_run": 30, "training": true},
               {"name": "align", "kind": "alignment"},
               {"name": "reposition", "kind": "task", "task": "prosthesis", "device": "mouse",
                "seed": 9}]})"),
                        "pilot.json");
}

LabSettings base() {
  LabSettings s;
  s.bin_dir = "/opt/forearm/bin";
  s.bus.lcm_url = "udpm://239.255.76.67:7700?ttl=0";
  s.bus.channel_prefix = "RIG2_";
  return s;
}

TEST(BlockPlan, TheScriptedRunHasNoBlocks) { EXPECT_TRUE(plan_blocks(base()).empty()); }

TEST(BlockPlan, OneTaskIsOneBlockWithoutAFolder) {
  LabSettings s = base();
  s.task = "cursor";
  s.device = "mouse";
  s.task_args = {"--runs", "1", "--autostart"};
  const auto plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].block.name, "cursor-mouse");
  EXPECT_EQ(plans[0].block.kind, BlockKind::kTask);
  EXPECT_EQ(plans[0].folder, "");
  EXPECT_EQ(plans[0].task_args, (Args{"--task", "cursor", "--runs", "1", "--autostart"}));
  // Its files stay at the top of tac/ and frames/, the latency next to the manifest.
  EXPECT_EQ(results_dir("/s", plans[0]), fs::path("/s/tac/"));
  EXPECT_EQ(frames_dir("/s", plans[0]), fs::path("/s/frames/"));
  EXPECT_EQ(latency_file("/s", plans[0]), fs::path("/s/latency.json"));
}

TEST(BlockPlan, AProtocolsBlocksAreNumberedFoldersWithTheirScheduleAndTheShortening) {
  LabSettings s = base();
  s.protocol = pilot();
  s.trials_override = 4;
  s.task_args = {"--autostart"};
  const auto plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 3u);
  EXPECT_EQ(plans[0].folder, "01-cursor-emg");
  EXPECT_EQ(plans[1].folder, "02-align");
  EXPECT_EQ(plans[2].folder, "03-reposition");
  // The protocol's seed and dwell, the block's runs, the shortened trials, then the session's.
  EXPECT_EQ(plans[0].task_args, (Args{"--task", "cursor", "--seed", "7", "--runs", "3",
                                      "--trials-per-run", "4", "--dwell-s", "1.5", "--autostart"}));
  // An alignment block runs no task: only the session's options (unused by it).
  EXPECT_EQ(plans[1].task_args, (Args{"--autostart"}));
  EXPECT_EQ(plans[2].task_args, (Args{"--task", "prosthesis", "--seed", "9", "--trials-per-run",
                                      "4", "--dwell-s", "1.5", "--autostart"}));
  EXPECT_EQ(block_device(plans[0]), "emg4");
  EXPECT_EQ(block_device(plans[1]), "imu");
  // A task block's latency is with its results; an alignment block's with its frames.
  EXPECT_EQ(latency_file("/s", plans[0]), fs::path("/s/tac/01-cursor-emg/latency.json"));
  EXPECT_EQ(latency_file("/s", plans[1]), fs::path("/s/frames/02-align/latency.json"));
  EXPECT_EQ(frames_dir("/s", plans[2]), fs::path("/s/frames/03-reposition"));
}

// Guided training (§6.3.1) is forearm-task's --training with the block's radius, before the
// session's options; --no-training drops it and leaves the training blocks out, the others keeping
// their folder numbers.
TEST(BlockPlan, GuidedTrainingIsTheTasksTrainingAndNoTrainingSkipsAllOfIt) {
  LabSettings s = base();
  s.protocol = parse_protocol(nlohmann::json::parse(R"({"format": "forearm-protocol",
    "version": 1, "name": "t", "seed": 2,
    "blocks": [{"name": "practice", "kind": "task", "task": "cursor", "device": "imu",
                "training": true},
               {"name": "cursor-imu", "kind": "task", "task": "cursor", "device": "imu",
                "guided_training": {"targets": 3, "radius_deg": 4.5}}]})"),
                              "t.json");
  s.task_args = {"--autostart"};
  auto plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[0].task_args, (Args{"--task", "cursor", "--seed", "2", "--autostart"}));
  EXPECT_EQ(plans[1].task_args, (Args{"--task", "cursor", "--seed", "2", "--training",
                                      "--training-radius-deg", "4.5", "--autostart"}));
  s.training = false;
  plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].folder, "02-cursor-imu");
  EXPECT_FALSE(plans[0].block.guided_training);
  EXPECT_EQ(plans[0].task_args, (Args{"--task", "cursor", "--seed", "2", "--autostart"}));
  // The long-term protocol trains on the day's list before the test; without it, only the test.
  s.protocol = load_protocol("long-term");
  s.day = 1;
  s.task_args.clear();
  s.training = true;
  plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[1].folder, "02-test");
  EXPECT_EQ(plans[1].task_args,
            (Args{"--long-term-day", "1", "--long-term-list", "test", "--seed", "1", "--dwell-s",
                  "1", "--timeout-s", "15", "--break-s", "-1", "--training",
                  "--training-radius-deg", "5.4", "--training-schedule", "long-term"}));
  s.training = false;
  plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(std::count(plans[1].task_args.begin(), plans[1].task_args.end(), "--training"), 0);
}

TEST(BlockPlan, ALongTermListWithoutADayFailsBeforeAnythingStarts) {
  LabSettings s = base();
  s.protocol = load_protocol("long-term");
  EXPECT_THROW(plan_blocks(s), std::invalid_argument);
  s.day = 2;
  EXPECT_FALSE(plan_blocks(s).empty());
}

TEST(BlockPlan, EveryNodeGetsTheBusOptionsFirst) {
  LabSettings s = base();
  EXPECT_EQ(node_command(s, "forearm-viz", {"--headless"}),
            (Args{"/opt/forearm/bin/forearm-viz", "--lcm-url=udpm://239.255.76.67:7700?ttl=0",
                  "--channel-prefix=RIG2_", "--headless"}));
  // Without a prefix no empty "--channel-prefix=" (CLI11 would take the next argument).
  s.bus.channel_prefix.clear();
  EXPECT_EQ(node_command(s, "forearm-task", {}),
            (Args{"/opt/forearm/bin/forearm-task", "--lcm-url=udpm://239.255.76.67:7700?ttl=0"}));
}

TEST(BlockPlan, TheRecorderRecordsThePrefixsChannelsWithALargeReceiveBuffer) {
  LabSettings s = base();
  const Args r = recorder_command(s, "/s/session.lcmlog.partial");
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0], "/opt/forearm/bin/forearm-record");
  EXPECT_NE(r[1].find("recv_buf_size="), std::string::npos) << r[1];
  EXPECT_EQ(r[2], "--channel=RIG2_.*");
  EXPECT_EQ(r[3], "/s/session.lcmlog.partial");
  s.bus.channel_prefix.clear();
  EXPECT_EQ(recorder_command(s, "x")[2], "--channel=.*");
}

TEST(BlockPlan, TheTrackerUsesTheLiveCalibrationOnceThereIsOne) {
  LabSettings s = base();
  EXPECT_EQ(tracker_arguments(s, "0,1,0,0", "/s", false, "imu"),
            (Args{"--q-sb", "0,1,0,0", "--filter", "euler", "--calibration-out",
                  "/s/calibration-live.json", "--emg-config-out", "/s/emg_config.json"}));
  s.calibration_file = "/cal/board.json";
  s.filter = "exact";
  EXPECT_EQ(tracker_arguments(s, "1,0,0,0", "/s", false, "mouse"),
            (Args{"--q-sb", "1,0,0,0", "--filter", "exact", "--calibration", "/cal/board.json",
                  "--calibration-out", "/s/calibration-live.json", "--emg-config-out",
                  "/s/emg_config.json"}));
  EXPECT_EQ(
      tracker_arguments(s, "1,0,0,0", "/s", true, "emg4", "/p/P07/emg_config.json"),
      (Args{"--q-sb", "1,0,0,0", "--filter", "exact", "--calibration", "/s/calibration-live.json",
            "--calibration-out", "/s/calibration-live.json", "--scheme", "emg4", "--emg-config",
            "/p/P07/emg_config.json", "--emg-config-out", "/s/emg_config.json"}));
}

TEST(BlockPlan, SourcesOfTheScriptedRunAndOfABlock) {
  LabSettings s = base();
  s.rate_hz = 500;
  s.motion_s = 8;
  s.rest_s = 1.5;
  EXPECT_EQ(scripted_acquire_arguments(s),
            (Args{"--rate", "500", "--duration", "8", "--motion-duration", "8", "--rest", "1.5",
                  "--q-sb", "1,0,0,0"}));
  s.acquire_args = {"--source=hid"};
  EXPECT_EQ(block_acquire_arguments(s),
            (Args{"--rate", "500", "--q-sb", "1,0,0,0", "--motion", "static", "--source=hid"}));
  s.acquire_args = {"--motion", "forearm"};  // a motion of its own: no static forearm
  EXPECT_EQ(block_acquire_arguments(s),
            (Args{"--rate", "500", "--q-sb", "1,0,0,0", "--motion", "forearm"}));
  s.simulated_participant = true;
  EXPECT_TRUE(participant_is_the_imu(s, "imu"));
  EXPECT_FALSE(participant_is_the_imu(s, "mouse"));
  s.simulated_participant = false;
  EXPECT_FALSE(participant_is_the_imu(s, "imu"));
}

TEST(BlockPlan, TheSimulatedParticipantTrainsOnTheProtocolsDayUnlessTold) {
  LabSettings s = base();
  s.group = "able-bodied";
  s.day = 3;
  EXPECT_EQ(participant_arguments(s, "imu"),
            (Args{"--device", "imu", "--rate-hz", "100", "--group", "able-bodied", "--day", "3"}));
  s.participant_args = {"--day", "5", "--seed", "2"};
  EXPECT_EQ(participant_arguments(s, "emg4"),
            (Args{"--device", "emg4", "--group", "able-bodied", "--day", "5", "--seed", "2"}));
}

TEST(BlockPlan, TheTaskWritesToItsBlocksResults) {
  LabSettings s = base();
  s.protocol = pilot();
  s.participant_id = "P07";
  s.group = "prosthesis-user";
  const auto plans = plan_blocks(s);
  EXPECT_EQ(task_arguments(s, "/s", plans[2]),
            (Args{"--device", "mouse", "--results", "/s/tac/03-reposition", "--participant", "P07",
                  "--group", "prosthesis-user", "--task", "prosthesis", "--seed", "9", "--dwell-s",
                  "1.5"}));
}

TEST(BlockPlan, TheVizShowsWhatTheBlocksDeviceGives) {
  LabSettings s = base();
  s.frame_every_s = 0.5;
  const Args head = {"--frames-dir", "/s/f", "--frame-every-s", "0.5", "--latency-out", "/s/l"};
  const auto with = [&](Args tail) {
    Args a = head;
    a.insert(a.end(), tail.begin(), tail.end());
    return a;
  };
  // The scripted run: frames and latency only.
  EXPECT_EQ(viz_arguments(s, nullptr, "/s/f", "/s/l", true), with({"--headless"}));
  BlockPlan mouse{{}, "01-m", {}};
  mouse.block.kind = BlockKind::kTask;
  mouse.block.device = "mouse";
  EXPECT_EQ(viz_arguments(s, &mouse, "/s/f", "/s/l", false),
            with({"--input", "mouse", "--operator-panel"}));
  s.simulated_participant = true;  // its mouse is on the bus
  EXPECT_EQ(viz_arguments(s, &mouse, "/s/f", "/s/l", true),
            with({"--headless", "--setpoints-from", "mouse"}));
  BlockPlan align{{}, "02-a", {}};
  align.block.kind = BlockKind::kAlignment;
  s.participant_id = "P01";
  s.group = "g";
  EXPECT_EQ(viz_arguments(s, &align, "/s/f", "/s/l", false),
            with({"--setpoints-from", "tracker", "--operator-panel", "--participant", "P01",
                  "--group", "g"}));
  // The displays of a windowed run go with it; a headless one has none.
  s.display_args = {"--fullscreen", "--panel-monitor", "1"};
  EXPECT_EQ(viz_arguments(s, nullptr, "/s/f", "/s/l", false),
            with({"--fullscreen", "--panel-monitor", "1"}));
  EXPECT_EQ(viz_arguments(s, nullptr, "/s/f", "/s/l", true), with({"--headless"}));
}

TEST(BlockPlan, SessionFoldersAreNewAndAParticipantsGoUnderTheirIdAndDate) {
  test::TempDir root("block-plan");
  LabSettings s = base();
  s.session_root = root.path();
  s.label = "pilot";
  const fs::path a = make_session_folder(s), b = make_session_folder(s);
  EXPECT_TRUE(fs::is_directory(a));
  EXPECT_NE(a, b);  // the same second: "-2"
  EXPECT_EQ(a.parent_path(), fs::path(root.path()));
  EXPECT_EQ(a.filename().string().substr(a.filename().string().size() - 6), "-pilot");
  s.participant_id = "P01";
  const fs::path p = make_session_folder(s);
  EXPECT_EQ(p.parent_path().parent_path(), fs::path(root.path()) / "P01");
  EXPECT_EQ(p.parent_path().filename().string().size(), 10u);  // YYYY-MM-DD
}

}  // namespace

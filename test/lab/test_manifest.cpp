// The session's manifest (lab/manifest.hpp) as a session builds it up: the blocks from "to do" to
// "done" with their nodes, results and latency; the session's nodes; restarts and the failed
// node; what the run was asked to do, for each kind of session. Each expectation is written out
// from the manifest's description (docs/sessions.md, "forearm-lab"; lab_session.hpp).
#include "lab/manifest.hpp"
#include "lab/session_summary.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

using namespace forearm;
using namespace forearm::lab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

Protocol pilot() {
  return parse_protocol(json::parse(R"({"format": "forearm-protocol", "version": 1,
    "name": "pilot", "title": "Pilot", "source": "thesis 6.3.1", "seed": 7,
    "participant_fields": ["age", "dominant_hand"],
    "blocks": [{"name": "cursor-imu", "kind": "task", "task": "cursor", "device": "imu",
                "training": true},
               {"name": "align", "kind": "alignment"}]})"),
                        "pilot.json");
}

LabSettings protocol_settings() {
  LabSettings s;
  s.label = "pilot";
  s.bus.lcm_url = "udpm://239.255.76.67:7701?ttl=0";
  s.bus.channel_prefix = "T_";
  s.protocol = pilot();
  s.day = 0;
  s.trials_override = 5;
  s.participant_id = "P07";
  s.group = "able-bodied";
  s.participant_info = {{"age", 31}};
  s.source = "hid";
  return s;
}

void write(const fs::path& path, const json& j) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << j.dump();
}

bool is_local_time(const json& v) {
  return v.is_string() &&
         std::regex_match(v.get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)"));
}

TEST(Manifest, AProtocolSessionsBlocksGoFromToDoToDone) {
  test::TempDir dir("manifest");
  const LabSettings s = protocol_settings();
  const auto plans = plan_blocks(s);
  Manifest m(s, "v1.2-3-gabc", true, dir.path());
  m.plan(plans);
  ManifestMoment now;
  now.source = {{"requested", "hid"}};
  now.nodes = {{"recorder", "forearm-record x", true, -10}};
  json d = m.document("running", "recording", now);
  EXPECT_EQ(d["source_version"], "v1.2-3-gabc");
  EXPECT_EQ(d["outcome"], "running");
  EXPECT_EQ(d["log"], json({{"file", "session.lcmlog"}, {"state", "recording"}}));
  EXPECT_EQ(d["channel_prefix"], "T_");
  EXPECT_EQ(d["protocol"]["name"], "pilot");
  EXPECT_EQ(d["protocol"]["seed"], 7);
  EXPECT_EQ(d["protocol"]["trials_per_run_override"], 5);
  EXPECT_EQ(d["protocol"]["shortened"], true);
  EXPECT_EQ(d["run"]["headless"], true);
  EXPECT_EQ(d["participant"]["id"], "P07");
  EXPECT_EQ(d["participant"]["info"], json({{"age", 31}}));
  EXPECT_EQ(d["participant"]["fields_missing"], json({"dominant_hand"}));
  EXPECT_EQ(d["source"], now.source);
  EXPECT_EQ(d["nodes"], json({{"recorder", {{"command", "forearm-record x"}, {"nice", -10}}}}));
  ASSERT_EQ(d["blocks"].size(), 2u);
  EXPECT_EQ(d["blocks"][0], json({{"name", "cursor-imu"},
                                  {"folder", "01-cursor-imu"},
                                  {"state", "to do"},
                                  {"kind", "task"},
                                  {"task", "cursor"},
                                  {"device", "imu"},
                                  {"training", true},
                                  {"results", "tac/01-cursor-imu"},
                                  {"task_args", plans[0].task_args}}));
  EXPECT_EQ(
      d["blocks"][1],
      json({{"name", "align"}, {"folder", "02-align"}, {"state", "to do"}, {"kind", "alignment"}}));
  EXPECT_FALSE(d.contains("restarts"));
  EXPECT_FALSE(d.contains("failed_node"));

  // Block 1 runs: its nodes and its source go into its record, the recorder stays the session's.
  m.block_started(0);
  now.block_source = {{"requested", "hid"}, {"kind", "hid"}};
  now.nodes.push_back({"track", "forearm-track --q-sb 1,0,0,0", true, -5});
  d = m.document("running", "recording", now);
  EXPECT_EQ(d["blocks"][0]["state"], "running");
  EXPECT_TRUE(is_local_time(d["blocks"][0]["started"]));
  EXPECT_EQ(d["blocks"][0]["source"], now.block_source);
  EXPECT_EQ(d["blocks"][0]["nodes"],
            json({{"track", {{"command", "forearm-track --q-sb 1,0,0,0"}}}}));
  EXPECT_FALSE(d["nodes"].contains("track"));

  // The viz restarted; the block ends with results and latency written by the nodes.
  m.restarted("viz", "killed by signal 9 (Killed)", "cursor-imu", 1);
  m.node_stopped("track", "forearm-track --q-sb 1,0,0,0", "exited with code 0");
  write(dir.path() + "/tac/01-cursor-imu/latency.json",
        {{"setpoint_to_frame", {{"p50_ms", 20.0}}}});
  write(dir.path() + "/tac/01-cursor-imu/summary.json",
        {{"runs", {{{"run", 1}, {"trials", 5}}, {{"run", 0}, {"trials", 10}, {"successes", 9}}}}});
  m.block_ended(0, plans[0], "completed", now.block_source, json{{"q_sb_wxyz", {1, 0, 0, 0}}});
  now.nodes = {{"recorder", "forearm-record x", true, -10}};
  d = m.document("running", "recording", now);
  const json& b = d["blocks"][0];
  EXPECT_EQ(b["state"], "done");
  EXPECT_EQ(b["outcome"], "completed");
  EXPECT_TRUE(is_local_time(b["ended"]));
  EXPECT_EQ(b["latency"]["setpoint_to_frame"]["p50_ms"], 20.0);
  EXPECT_EQ(b["results_summary"], json({{"run", 0}, {"trials", 10}, {"successes", 9}}));
  EXPECT_FALSE(b.contains("alignment"));  // a task block
  EXPECT_EQ(b["nodes"]["track"]["exit"], "exited with code 0");
  ASSERT_EQ(d["restarts"].size(), 1u);
  EXPECT_EQ(d["restarts"][0]["node"], "viz");
  EXPECT_EQ(d["restarts"][0]["block"], "cursor-imu");
  EXPECT_EQ(d["restarts"][0]["restart"], 1);
  EXPECT_EQ(d["restarts"][0]["status"], "killed by signal 9 (Killed)");
  EXPECT_EQ(m.restart_count(), 1u);

  // The alignment block: accepted, so its record carries the alignment; then the tracker fails.
  m.block_started(1);
  const json alignment = {{"q_sb_wxyz", {0.5, 0.5, 0.5, 0.5}}, {"accepted", true}};
  m.block_ended(1, plans[1], "accepted", now.block_source, alignment);
  m.failed("track");
  now.alignment = alignment;
  m.node_stopped("recorder", "forearm-record x", "exited with code 0");
  now.nodes.clear();
  m.write("node 'track' exited with code 1", "complete", now);
  std::ifstream in(dir.path() + "/manifest.json");
  const json written = json::parse(in);
  EXPECT_EQ(written["blocks"][1]["alignment"], alignment);
  EXPECT_EQ(written["alignment"], alignment);
  EXPECT_EQ(written["failed_node"], "track");
  EXPECT_EQ(written["outcome"], "node 'track' exited with code 1");
  EXPECT_EQ(written["log"]["state"], "complete");
  // The session's recorder: its command and exit (a stopped node's nice value: below).
  EXPECT_EQ(written["nodes"]["recorder"],
            json({{"command", "forearm-record x"}, {"exit", "exited with code 0"}}));
  EXPECT_FALSE(fs::exists(dir.path() + "/manifest.json.tmp"));
  EXPECT_EQ(m.blocks().size(), 2u);
}

// A guided training: planned in the block's record, and what took place read from the task's
// training/training.json when the block ends; the test's summary stays the test's.
TEST(Manifest, AGuidedTrainingIsRecordedWithWhatTookPlace) {
  test::TempDir dir("manifest-training");
  LabSettings s = protocol_settings();
  s.protocol = parse_protocol(json::parse(R"({"format": "forearm-protocol", "version": 1,
    "name": "t", "blocks": [{"name": "cursor-imu", "kind": "task", "task": "cursor",
    "device": "imu", "guided_training": {"targets": 4}}]})"),
                              "t.json");
  const auto plans = plan_blocks(s);
  Manifest m(s, "v", true, dir.path());
  m.plan(plans);
  EXPECT_EQ(m.document("running", "recording", {})["blocks"][0]["guided_training"],
            json({{"planned_targets", 4},
                  {"schedule", ""},
                  {"radius_deg", 5.4},
                  {"results", "tac/01-cursor-imu/training"}}));
  EXPECT_EQ(m.document("running", "recording", {})["protocol"]["training"], true);
  m.block_started(0);
  write(fs::path(dir.path()) / "tac/01-cursor-imu/training/training.json", {{"targets_placed", 3},
                                                                            {"reached", 2},
                                                                            {"timeouts", 1},
                                                                            {"aborted", 0},
                                                                            {"duration_s", 41.5}});
  write(fs::path(dir.path()) / "tac/01-cursor-imu/summary.json",
        {{"runs", json::array({{{"run", 0}, {"trials", 6}}})}});
  m.block_ended(0, plans[0], "completed", json(), json());
  const json b = m.document("completed", "complete", {})["blocks"][0];
  EXPECT_EQ(b["guided_training"]["took_place"], true);
  EXPECT_EQ(b["guided_training"]["targets_placed"], 3);
  EXPECT_EQ(b["guided_training"]["reached"], 2);
  EXPECT_EQ(b["guided_training"]["duration_s"], 41.5);
  EXPECT_EQ(b["results_summary"]["trials"], 6);
  // The end-of-session lines say it too, apart from the block's results.
  const std::string lines = format_block_lines(b);
  EXPECT_NE(lines.find("block cursor-imu"), std::string::npos) << lines;
  EXPECT_NE(lines.find("training             3 targets placed, 2 reached, 41.5 s (not in the "
                       "results)"),
            std::string::npos)
      << lines;
}

TEST(Manifest, ANotAcceptedAlignmentIsNotRecordedAsTheBlocksAlignment) {
  test::TempDir dir("manifest");
  const LabSettings s = protocol_settings();
  const auto plans = plan_blocks(s);
  Manifest m(s, "v", false, dir.path());
  m.plan(plans);
  m.block_started(1);
  m.block_ended(1, plans[1], "not accepted (refused: moved)", {},
                json{{"q_sb_wxyz", {1, 0, 0, 0}}});
  EXPECT_FALSE(m.blocks()[1].contains("alignment"));
  EXPECT_FALSE(m.blocks()[1].contains("latency"));  // none written
}

TEST(Manifest, ATaskSessionAndTheScriptedRunSayWhatRan) {
  test::TempDir dir("manifest");
  LabSettings s;
  s.task = "cursor";
  s.device = "mouse";
  s.task_args = {"--runs", "1"};
  s.calibration_file = "/cal/b.json";
  Manifest task(s, "v", false, dir.path());
  task.plan(plan_blocks(s));  // no block records without a protocol
  task.block_started(0);
  ManifestMoment now;
  now.nodes = {{"task", "forearm-task --runs 1", true, 0}, {"viz", "forearm-viz", false, 0}};
  json d = task.document("completed", "complete", now);
  EXPECT_EQ(d["run"]["task"], "cursor");
  EXPECT_EQ(d["run"]["device"], "mouse");
  EXPECT_EQ(d["run"]["task_args"], json({"--runs", "1"}));
  EXPECT_EQ(d["calibration_file"], "/cal/b.json");
  EXPECT_FALSE(d.contains("blocks"));
  EXPECT_FALSE(d.contains("participant"));  // no participant, no protocol
  // Without a protocol every node is the session's; a stopped one has no nice value.
  EXPECT_EQ(d["nodes"], json({{"task", {{"command", "forearm-task --runs 1"}, {"nice", 0}}},
                              {"viz", {{"command", "forearm-viz"}}}}));
  task.node_stopped("task", "forearm-task --runs 1", "exited with code 0");
  EXPECT_EQ(task.document("completed", "complete", {})["nodes"]["task"]["exit"],
            "exited with code 0");

  LabSettings demo;
  demo.rate_hz = 1000;
  demo.activate = false;
  Manifest scripted(demo, "v", true, dir.path());
  write(dir.path() + "/latency.json", {{"frame_period_ms", 16.7}});
  d = scripted.document("completed", "complete", {});
  EXPECT_EQ(d["run"]["motion"], "demo");
  EXPECT_EQ(d["run"]["source"], "sim");
  EXPECT_EQ(d["run"]["rate_hz"], 1000.0);
  EXPECT_EQ(d["run"]["activate"], false);
  EXPECT_EQ(d["latency"]["frame_period_ms"], 16.7);
  EXPECT_FALSE(d.contains("calibration_file"));
  EXPECT_FALSE(d.contains("lsl_out"));
  demo.lsl_out = true;
  d = Manifest(demo, "v", true, dir.path()).document("running", "recording", {});
  EXPECT_EQ(d["lsl_out"]["streams"].size(), 3u);
}

}  // namespace

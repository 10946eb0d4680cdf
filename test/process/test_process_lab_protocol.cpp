// A study protocol through forearm-lab with real processes: a four-block protocol (mouse cursor
// task, the guided alignment, IMU cursor and prosthesis tasks) done by the simulated participant,
// in one session folder with one log. The viz is killed during the first block: the lab must
// restart it, record that, and the protocol must still finish. The IMU block's tracker must use the
// alignment the alignment block produced, and both cursor blocks must have had the same targets
// (§5.5.1).
#include "bus/channels.hpp"
#include "calibration/calibration_file.hpp"
#include "tac/tac_results.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in) << p;
  return json::parse(in);
}

// The four numbers after "--q-sb " in a command line.
std::vector<double> q_sb_argument(const std::string& command) {
  const auto at = command.find("--q-sb ");
  if (at == std::string::npos) return {};
  std::stringstream in(command.substr(at + 7));
  std::vector<double> q(4);
  char comma;
  in >> q[0] >> comma >> q[1] >> comma >> q[2] >> comma >> q[3];
  return in ? q : std::vector<double>{};
}

const char* kProtocol = R"({
  "format": "forearm-protocol", "version": 1, "name": "pilot",
  "title": "test pilot", "participant_fields": ["age", "dominant_hand"],
  "seed": 11, "dwell_s": 0.5, "timeout_s": 8,
  "blocks": [
    {"name": "cursor-mouse", "kind": "task", "task": "cursor", "device": "mouse", "runs": 1, "trials_per_run": 2},
    {"name": "alignment", "kind": "alignment", "instructions": "forearm vertical, then horizontal"},
    {"name": "cursor-imu", "kind": "task", "task": "cursor", "device": "imu", "runs": 1, "trials_per_run": 2},
    {"name": "prosthesis-imu", "kind": "task", "task": "prosthesis", "device": "imu", "runs": 1, "trials_per_run": 2}
  ]})";

TEST(LabProtocolProcess, BlocksRunInOneSessionAndACrashedVizIsRestarted) {
  TempDir root("labprotocol");
  const std::string prefix = "PROTO" + std::to_string(getpid()) + "_";
  const fs::path protocol = fs::path(root.path()) / "pilot.json";
  const fs::path info = fs::path(root.path()) / "info.json";
  std::ofstream(protocol) << kProtocol;
  std::ofstream(info) << R"({"age": 30})";
  // The sensor's calibration, as forearm-calibrate would write it (here: a 0.1 % accelerometer
  // scale, nothing else), for every tracker of the session.
  const fs::path calibration = fs::path(root.path()) / "calibration-SIM.json";
  ImuCalibration cal;
  cal.device_serial = "SIM-TEST";
  cal.accel.scale = Vec3(1.001, 1.0, 1.0);
  save_calibration_file(calibration.string(), cal);
  CommandOptions options;
  options.timeout_s = 150;
  // The first block's trials take a few seconds; its viz dies in the middle of them.
  options.actions.push_back(
      {4.0, [&](int) {
         run_command({"/usr/bin/pkill", "-KILL", "-f", "--", "forearm-viz.*" + prefix});
       }});
  const CommandResult r = run_command({bin("forearm-lab"),
                                       "--session-root",
                                       root.path(),
                                       "--protocol",
                                       protocol.string(),
                                       "--participant",
                                       "SIM07",
                                       "--group",
                                       "able-bodied",
                                       "--participant-info",
                                       info.string(),
                                       "--calibration",
                                       calibration.string(),
                                       "--simulated-participant",
                                       "--participant-seed",
                                       "3",
                                       "--autostart",
                                       "--headless",
                                       "--frame-every-s",
                                       "2",
                                       "--rate",
                                       "200",
                                       "--lcm-url",
                                       isolated_lcm_url(),
                                       "--channel-prefix",
                                       prefix},
                                      options);
  ASSERT_FALSE(r.timed_out) << r.out << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root.path()))
    if (e.path().filename() == "manifest.json") found.push_back(e.path().parent_path());
  ASSERT_EQ(found.size(), 1u) << "one session folder for the whole protocol";
  const fs::path dir = found[0];
  EXPECT_EQ(dir.parent_path().parent_path().filename(), "SIM07");
  EXPECT_TRUE(fs::exists(dir / "session.lcmlog"));
  EXPECT_TRUE(fs::exists(dir / "protocol.json"));
  EXPECT_EQ(read_json(dir / "protocol.json")["name"], "pilot");

  const json m = read_json(dir / "manifest.json");
  EXPECT_EQ(m["outcome"], "completed") << m.dump(1);
  EXPECT_EQ(m["protocol"]["name"], "pilot");
  // The manifest names the source the build came from: a commit of this repository (the build
  // may be older than the checkout's HEAD, so only that it exists is checked).
  if (fs::exists(fs::path(FOREARM_SOURCE_DIR) / ".git")) {
    std::string version = m["source_version"].get<std::string>();
    if (version.size() > 6 && version.compare(version.size() - 6, 6, "-dirty") == 0)
      version.resize(version.size() - 6);
    const std::string commit =
        version.substr(version.rfind("-g") == std::string::npos ? 0 : version.rfind("-g") + 2);
    EXPECT_GE(commit.size(), 12u) << version;
    EXPECT_EQ(run_command({"/usr/bin/git", "-C", FOREARM_SOURCE_DIR, "cat-file", "-e",
                           commit + "^{commit}"})
                  .exit_code,
              0)
        << "source_version '" << m["source_version"] << "' is not a commit here";
  }
  EXPECT_EQ(m["participant"]["info"]["age"], 30);
  EXPECT_EQ(m["participant"]["fields_missing"], json::array({"dominant_hand"}));
  ASSERT_EQ(m["blocks"].size(), 4u);
  EXPECT_EQ(m["blocks"][0]["outcome"], "completed");
  EXPECT_EQ(m["blocks"][1]["outcome"], "accepted") << m["blocks"][1].dump(1);
  EXPECT_EQ(m["blocks"][2]["outcome"], "completed");
  EXPECT_EQ(m["blocks"][3]["outcome"], "completed");

  // The crash and the restart are on record, and the block went on.
  ASSERT_TRUE(m.contains("restarts")) << r.err;
  ASSERT_GE(m["restarts"].size(), 1u);
  EXPECT_EQ(m["restarts"][0]["node"], "viz");
  EXPECT_EQ(m["restarts"][0]["block"], "cursor-mouse");
  EXPECT_NE(m["restarts"][0]["status"].get<std::string>().find("signal 9"), std::string::npos);

  // The IMU block's tracker started with the alignment that the alignment block accepted.
  const json alignment = read_json(dir / "alignment.json");
  const std::vector<double> used =
      q_sb_argument(m["blocks"][2]["nodes"]["track"]["command"].get<std::string>());
  ASSERT_EQ(used.size(), 4u) << m["blocks"][2].dump(1);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(used[i], alignment["q_sb_wxyz"][i].get<double>(), 1e-8);
  // Before it, the tracker assumed the default mounting.
  EXPECT_EQ(q_sb_argument(m["blocks"][0]["nodes"]["track"]["command"].get<std::string>()),
            (std::vector<double>{1, 0, 0, 0}));

  // Every block's tracker used the calibration, and said so on the bus (calibration.json is
  // what the trackers published).
  for (const auto& b : m["blocks"])
    EXPECT_NE(b["nodes"]["track"]["command"].get<std::string>().find("--calibration " +
                                                                     calibration.string()),
              std::string::npos)
        << b.dump(1);
  EXPECT_EQ(read_json(dir / "calibration.json")["calibration_id"],
            calibration_id(load_calibration_file(calibration.string())));

  // Each task block has its own results, with its device, all trials, and the same targets.
  const TacSessionData mouse = read_tac_session((dir / "tac" / "01-cursor-mouse").string());
  const TacSessionData imu = read_tac_session((dir / "tac" / "03-cursor-imu").string());
  EXPECT_EQ(mouse.info.device, "mouse");
  EXPECT_EQ(imu.info.device, "imu");
  EXPECT_EQ(mouse.info.group, "able-bodied");
  ASSERT_EQ(mouse.trials.size(), 2u);
  ASSERT_EQ(imu.trials.size(), 2u);
  ASSERT_EQ(mouse.schedule.runs.size(), 1u);
  ASSERT_EQ(imu.schedule.runs.size(), 1u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(mouse.schedule.runs[0].targets[k].centre_deg,
              imu.schedule.runs[0].targets[k].centre_deg);
    EXPECT_EQ(mouse.schedule.runs[0].targets[k].radius_deg,
              imu.schedule.runs[0].targets[k].radius_deg);
  }
  EXPECT_EQ(m["blocks"][0]["results_summary"]["trials"], 2);
  // The prosthesis trials start from their configurations; the simulated person brings the hand
  // to neutral through the real tracker (a timeout here means the person never saw the trial).
  const TacSessionData prosthesis = read_tac_session((dir / "tac" / "04-prosthesis-imu").string());
  ASSERT_EQ(prosthesis.trials.size(), 2u);
  for (const TacTrialRecord& t : prosthesis.trials)
    EXPECT_EQ(t.outcome, TrialPhase::kSuccess) << "trial " << t.trial;
  EXPECT_TRUE(fs::exists(dir / "tac" / "03-cursor-imu" / "latency.json"));
  EXPECT_TRUE(m["blocks"][2].contains("latency"));

  // One log for the session, with the accepted alignment in it.
  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  EXPECT_GT(log.imu.size(), 500u);
  // Simulated all through: the lab's simulator (mouse block) and the simulated participant's
  // forearm (alignment, IMU blocks) flag every sample, and each block's record says so.
  for (const imu_sample_t& s : log.imu)
    ASSERT_TRUE(s.flags & imu_sample_t::FLAG_SIMULATED) << s.device_id;
  for (const auto& b : m["blocks"]) {
    EXPECT_EQ(b["source"]["kind"], "sim") << b.dump(1);
    EXPECT_EQ(b["source"]["simulated"], true) << b.dump(1);
  }
  EXPECT_EQ(m["source"]["requested"], "sim");
  // The session's summary adds up its four sources and four trackers (each counts from zero):
  // every IMU sample published in any block was logged and tracked.
  const json summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["imu_published"].get<int64_t>(), int64_t(log.imu.size()));
  EXPECT_EQ(summary["tracker_received"].get<int64_t>(), int64_t(log.imu.size()));
  EXPECT_EQ(run_command({"/usr/bin/pgrep", "-f", "-c", "--", prefix}).out, "0\n")
      << "nothing left running";
}

TEST(LabProtocolProcess, BadProtocolOptionsGetOneClearLine) {
  TempDir root("labprotocol-bad");
  const fs::path bad_info = fs::path(root.path()) / "info.json";
  std::ofstream(bad_info) << "[1, 2]";
  struct Case {
    std::vector<std::string> argv;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{bin("forearm-lab"), "--protocol", "three-dof"},
       "not a preset (long-term, single-dof, two-dof)"},
      {{bin("forearm-lab"), "--protocol", "two-dof", "--task", "cursor"}, "--protocol and --task"},
      {{bin("forearm-lab"), "--day", "3"}, "--day is a protocol option"},
      {{bin("forearm-lab"), "--protocol", "two-dof", "--participant-info", bad_info.string()},
       "expected a JSON object"},
      {{bin("forearm-lab"), "--write-protocol", "nope"}, "no protocol preset 'nope'"},
      {{bin("forearm-lab"), "--protocol", "two-dof", "--calibration",
        "/nonexistent/calibration.json"},
       "/nonexistent/calibration.json"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run_command(c.argv, CommandOptions{10.0, {}, {}});
    EXPECT_EQ(r.exit_code, 1) << c.argv[1];
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
  // A preset printed by --write-protocol is a protocol file forearm-lab reads back.
  const CommandResult w = run_command({bin("forearm-lab"), "--write-protocol", "long-term"});
  ASSERT_EQ(w.exit_code, 0);
  EXPECT_EQ(json::parse(w.out)["name"], "long-term");
}

}  // namespace

// A TAC session through forearm-lab with the real tracker: forearm-lab starts the recorder,
// forearm-track, a headless forearm-viz, forearm-acquire (--source sim: a static forearm) and
// forearm-task (a two-trial prosthesis schedule). This test is the participant who clicks but
// never moves: each trial must start from its configuration (the tracker obeyed SET_SETPOINT),
// time out, and switch control off; the session ends when the task does, in
// <root>/<participant>/<date>/, with the results in tac/, and the manifest naming the
// participant, the task and the latency.
#include "bus/channels.hpp"
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "tac/tac_results.hpp"
#include "support/clicking_participant.hpp"
#include "support/run_command.hpp"

#include "forearm/alignment_t.hpp"
#include "forearm/calibration_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

TEST(LabTaskProcess, ProsthesisTrialsStartFromTheirConfigurationAndTimeOut) {
  TempDir root("labtask");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LABTASK" + std::to_string(getpid()) + "_";
  ClickingParticipant participant(url, bus::Channels{prefix});
  std::atomic<bool> stop{false};
  std::thread listener([&] { participant.run_until(stop); });
  const CommandResult r = run_command({bin("forearm-lab"),
                                       "--session-root",
                                       root.path(),
                                       "--task",
                                       "prosthesis",
                                       "--device",
                                       "imu",
                                       "--participant",
                                       "P42",
                                       "--group",
                                       "able-bodied",
                                       "--source",
                                       "sim",
                                       "--runs",
                                       "1",
                                       "--trials-per-run",
                                       "2",
                                       "--dwell-s",
                                       "0.5",
                                       "--timeout-s",
                                       "1.5",
                                       "--autostart",
                                       "--headless",
                                       "--frame-every-s",
                                       "1",
                                       "--rate",
                                       "200",
                                       "--lcm-url",
                                       url,
                                       "--channel-prefix",
                                       prefix},
                                      CommandOptions{90.0, {}, {}});
  stop = true;
  listener.join();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("the task is done"), std::string::npos) << r.out;

  // <root>/P42/<date>/<time>-prosthesis-imu
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root.path()))
    if (e.path().filename() == "manifest.json") found.push_back(e.path().parent_path());
  ASSERT_EQ(found.size(), 1u);
  const fs::path dir = found[0];
  EXPECT_EQ(dir.parent_path().parent_path().filename(), "P42");
  EXPECT_NE(dir.filename().string().find("prosthesis-imu"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "session.lcmlog"));

  const TacSessionData session = read_tac_session((dir / "tac").string());
  ASSERT_EQ(session.trials.size(), 2u);
  EXPECT_EQ(session.info.participant_id, "P42");
  EXPECT_EQ(session.info.group, "able-bodied");
  for (const TacTrialRecord& t : session.trials) {
    SCOPED_TRACE("trial " + std::to_string(t.trial));
    EXPECT_EQ(t.outcome, TrialPhase::kTimeout);
    ASSERT_FALSE(t.trajectory.empty());
    // The real tracker moved the set-point to the start before the trial was shown.
    EXPECT_NEAR(t.trajectory.front().phi_rad.x(), deg_to_rad(t.target.start_deg.x()), 1e-9);
    EXPECT_NEAR(t.trajectory.front().phi_rad.y(), deg_to_rad(t.target.start_deg.y()), 1e-9);
    // Clicked, never moved: the timeout counts from the click.
    EXPECT_NEAR(end_time_s(t) - event_time_s(t, TrialEventType::kStart), 1.5, 0.05);
  }
  EXPECT_GE(participant.clicks, 2);
  EXPECT_GE(participant.switched_off, 2) << "control must switch off at the end of every trial";
  EXPECT_GT(participant.done_states, 0);

  std::ifstream in(dir / "manifest.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_EQ(m["participant"]["id"], "P42");
  EXPECT_EQ(m["run"]["task"], "prosthesis");
  EXPECT_EQ(m["outcome"], "completed");
  ASSERT_TRUE(m.contains("latency")) << m.dump(1);
  EXPECT_GT(m["latency"]["setpoint_to_frame"]["count"].get<int>(), 0);
  EXPECT_TRUE(m["nodes"].contains("task"));
}

}  // namespace

namespace {

// What the tracker settles during a session is kept in the session folder as it arrives: an
// accepted ALIGNMENT (a refused one only in the manifest) and the CALIBRATION in effect.
TEST(LabTaskProcess, AlignmentAndCalibrationAreKeptInTheSessionFolder) {
  TempDir root("labsettled");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LABSET" + std::to_string(getpid()) + "_";
  const bus::Channels ch{prefix};
  std::thread announcer([&] {
    std::unique_ptr<lcm::LCM> lcm = bus::open_lcm(url);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    alignment_t refused{};
    refused.accepted = false;
    refused.reason = "forearm not still";
    refused.q_sb[0] = 1;
    lcm->publish(ch.alignment(), &refused);
    alignment_t a{};
    a.utime = bus::host_utime();
    a.accepted = true;
    a.alignment_id = "aligned@test";
    a.reason = "ok";
    const double q[4] = {0.5, 0.5, -0.5, 0.5};
    std::copy(q, q + 4, a.q_sb);
    a.axis_angle_deg = 89.5;
    lcm->publish(ch.alignment(), &a);
    calibration_t c{};
    c.device_id = "SIM-0001";
    c.calibration_id = "calibration-test";
    for (int i = 0; i < 3; ++i) {
      c.accel_misalignment[4 * i] = c.gyro_misalignment[4 * i] = 1.0;
      c.accel_scale[i] = 1.0 + 0.01 * i;
      c.gyro_scale[i] = 1.0;
    }
    c.num_poses = 12;
    lcm->publish(ch.calibration(), &c);
  });
  const CommandResult r =
      run_command({bin("forearm-lab"), "--session-root", root.path(), "--duration", "3", "--rest",
                   "1", "--no-viz", "--lcm-url", url, "--channel-prefix", prefix},
                  CommandOptions{60.0, {}, {}});
  announcer.join();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root.path()))
    if (e.path().filename() == "manifest.json") found.push_back(e.path().parent_path());
  ASSERT_EQ(found.size(), 1u);
  const fs::path dir = found[0];
  ASSERT_TRUE(fs::exists(dir / "alignment.json"));
  ASSERT_TRUE(fs::exists(dir / "calibration.json"));
  const nlohmann::json a = nlohmann::json::parse(std::ifstream(dir / "alignment.json"));
  EXPECT_EQ(a["alignment_id"], "aligned@test");
  EXPECT_EQ(a["q_sb_wxyz"][1].get<double>(), 0.5);
  EXPECT_EQ(a["q_sb_wxyz"][2].get<double>(), -0.5);
  const nlohmann::json c = nlohmann::json::parse(std::ifstream(dir / "calibration.json"));
  EXPECT_EQ(c["calibration_id"], "calibration-test");
  EXPECT_NEAR(c["accel"]["K"][2].get<double>(), 1.02, 1e-12);
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "manifest.json"));
  EXPECT_EQ(m["alignment"]["alignment_id"], "aligned@test");
  ASSERT_EQ(m["refused_alignments"].size(), 1u);
  EXPECT_EQ(m["refused_alignments"][0]["reason"], "forearm not still");
  EXPECT_EQ(m["calibration"]["device_id"], "SIM-0001");
}

}  // namespace

// A TAC session through forearm-lab with the real tracker: forearm-lab starts the recorder,
// forearm-track, a headless forearm-viz, forearm-acquire (a static forearm) and forearm-task
// (a two-trial prosthesis schedule). This test is the participant who clicks but never moves:
// each trial must start from its configuration (the tracker obeyed SET_SETPOINT), time out, and
// switch control off; the session ends when the task does, in <root>/<participant>/<date>/, with
// the results in tac/, and the manifest naming the participant, the task and the latency.
#include "bus/channels.hpp"
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "core/tac_results.hpp"
#include "support/run_command.hpp"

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

// Clicks (ACTIVATE) once per trial, when the runner reports the set-point at the trial's start.
class ClickingParticipant {
 public:
  ClickingParticipant(const std::string& url, const bus::Channels& ch) : lcm_(bus::open_lcm(url)), ch_(ch) {
    bus::subscribe(*lcm_, ch_.task_state(), &ClickingParticipant::on_state, this);
    bus::subscribe(*lcm_, ch_.setpoint(), &ClickingParticipant::on_setpoint, this);
  }
  void run_until(const std::atomic<bool>& stop) {
    while (!stop) lcm_->handleTimeout(10);
  }
  int clicks = 0, switched_off = 0, done_states = 0;

 private:
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    if (m->phase == task_state_t::PHASE_DONE) ++done_states;
    const int key = m->run * 1000 + m->trial;
    const double off = std::hypot(m->cursor_rad[0] - m->start_rad[0], m->cursor_rad[1] - m->start_rad[1]);
    if (m->phase != task_state_t::PHASE_WAITING || key == clicked_key_ || off > 1e-6) return;
    clicked_key_ = key;
    control_cmd_t c{};
    c.utime = bus::host_utime();
    c.command = control_cmd_t::ACTIVATE;
    c.source = "test:participant";
    lcm_->publish(ch_.control_cmd(), &c);
    ++clicks;
  }
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    if (was_active_ && !m->active) ++switched_off;
    was_active_ = m->active;
  }
  std::unique_ptr<lcm::LCM> lcm_;
  bus::Channels ch_;
  int clicked_key_ = -1;
  bool was_active_ = false;
};

TEST(LabTaskProcess, ProsthesisTrialsStartFromTheirConfigurationAndTimeOut) {
  TempDir root("labtask");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LABTASK" + std::to_string(getpid()) + "_";
  ClickingParticipant participant(url, bus::Channels{prefix});
  std::atomic<bool> stop{false};
  std::thread listener([&] { participant.run_until(stop); });
  const CommandResult r = run_command(
      {bin("forearm-lab"), "--session-root", root.path(), "--task", "prosthesis", "--device", "imu",
       "--participant", "P42", "--group", "able-bodied", "--runs", "1", "--trials-per-run", "2",
       "--dwell-s", "0.5", "--timeout-s", "1.5", "--autostart", "--headless", "--frame-every-s", "1",
       "--rate", "200", "--lcm-url", url, "--channel-prefix", prefix},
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
    EXPECT_EQ(t.outcome, TrialPhase::timeout);
    ASSERT_FALSE(t.trajectory.empty());
    // The real tracker moved the set-point to the start before the trial was shown.
    EXPECT_NEAR(t.trajectory.front().phi_rad.x(), deg_to_rad(t.target.start_deg.x()), 1e-9);
    EXPECT_NEAR(t.trajectory.front().phi_rad.y(), deg_to_rad(t.target.start_deg.y()), 1e-9);
    // Clicked, never moved: the timeout counts from the click.
    EXPECT_NEAR(end_time_s(t) - event_time_s(t, TrialEventType::start), 1.5, 0.05);
  }
  EXPECT_EQ(participant.clicks, 2);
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

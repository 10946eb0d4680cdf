// The whole loop without anyone present: forearm-lab runs a TAC task with the simulated participant
// (forearm-participant) as the person, through the real task runner, the real tracker (IMU
// orientation control from the simulated IMU the person's forearm moves, or four-channel sEMG
// control) or the mouse path, and the headless viz. Every trial must end in success, the results
// must be in the session folder, and the thesis' ordering must hold (§6.3.4: the mouse faster than
// IMU control, 1.6 s, faster than four-channel control, 4.5 s).
#include "tac/tac_results.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

TacSessionData run_simulated(const std::string& device, int trials, const std::string& tag) {
  TempDir root("simpart-" + tag);
  const std::string prefix = "SIMP" + std::to_string(getpid()) + tag + "_";
  const CommandResult r = run_command({bin("forearm-lab"),
                                       "--session-root",
                                       root.path(),
                                       "--task",
                                       "cursor",
                                       "--device",
                                       device,
                                       "--simulated-participant",
                                       "--participant-seed",
                                       "3",
                                       "--runs",
                                       "1",
                                       "--trials-per-run",
                                       std::to_string(trials),
                                       "--autostart",
                                       "--headless",
                                       "--frame-every-s",
                                       "2",
                                       "--lcm-url",
                                       isolated_lcm_url(),
                                       "--channel-prefix",
                                       prefix},
                                      CommandOptions{120.0, {}, {}});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("the task is done"), std::string::npos) << r.out;
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root.path()))
    if (e.path().filename() == "trials.jsonl") found.push_back(e.path().parent_path());
  if (found.size() != 1) {
    ADD_FAILURE() << "expected one results folder, found " << found.size() << "\n" << r.out;
    return {};
  }
  // The person's sEMG and the IMU (the lab's simulator, or the person's forearm) are simulated,
  // and every sample says so.
  const SessionLog log =
      read_session_log((found[0].parent_path() / "session.lcmlog").string(), bus::Channels{prefix});
  EXPECT_FALSE(log.imu.empty());
  if (device == "emg4") EXPECT_FALSE(log.emg.empty());
  EXPECT_EQ(std::count_if(
                log.imu.begin(), log.imu.end(),
                [](const imu_sample_t& m) { return !(m.flags & imu_sample_t::FLAG_SIMULATED); }),
            0)
      << device;
  EXPECT_EQ(std::count_if(
                log.emg.begin(), log.emg.end(),
                [](const emg_sample_t& m) { return !(m.flags & emg_sample_t::FLAG_SIMULATED); }),
            0)
      << device;
  return read_tac_session(found[0].string());
}

double mean_ct(const TacSessionData& s) {
  double sum = 0;
  for (const TacTrialRecord& t : s.trials) sum += t.metrics.completion_time_s;
  return sum / double(s.trials.size());
}

TEST(SimulatedParticipantProcess, MouseImuAndFourChannelCursorSessionsRunToTheEnd) {
  const TacSessionData mouse = run_simulated("mouse", 4, "m");
  const TacSessionData imu = run_simulated("imu", 4, "i");
  const TacSessionData emg = run_simulated("emg4", 2, "e");
  ASSERT_EQ(mouse.trials.size(), 4u);
  ASSERT_EQ(imu.trials.size(), 4u);
  ASSERT_EQ(emg.trials.size(), 2u);
  for (const auto* s : {&mouse, &imu, &emg})
    for (const TacTrialRecord& t : s->trials) {
      EXPECT_EQ(t.outcome, TrialPhase::kSuccess) << s->info.device << " trial " << t.trial;
      EXPECT_GT(t.metrics.path_efficiency, 0.3);
      EXPECT_LE(t.metrics.path_efficiency, 1.0 + 1e-9);
    }
  EXPECT_EQ(mouse.info.device, "mouse");
  EXPECT_EQ(emg.info.device, "emg4");
  EXPECT_EQ(imu.info.device, "imu");
  // Pointing, then the forearm, then sequential joints at velocity control's pace (§6.3.4).
  EXPECT_LT(mean_ct(mouse), mean_ct(imu));
  EXPECT_LT(mean_ct(imu), mean_ct(emg));
  EXPECT_LT(mean_ct(mouse), 2.0);
}

}  // namespace

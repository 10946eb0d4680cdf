// The participant's sEMG config through forearm-lab: in a session of participant P07 the
// conductor (this test, on the session's bus) runs the four-channel adjustment on simulated
// envelopes with known rest and maximal levels (support/emg_conductor), first accepts values the
// control cannot use (refused, with the reason in TRACKER_STATUS, the proposal still waiting),
// then the proposal with changed values. The accepted file must be in the session folder and in
// P07's folder with exactly those values, recorded in the manifest while the session runs; P07's
// next session must start its tracker with it (TRACKER_STATUS shows the values in effect).
#include "support/background_process.hpp"
#include "support/emg_conductor.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> lab_command(const std::string& root, const std::string& url,
                                     const std::string& prefix) {
  return {bin("forearm-lab"), "--session-root", root, "--participant",    "P07", "--duration", "60",
          "--no-viz",         "--lcm-url",      url,  "--channel-prefix", prefix};
}

// The session folders under root, oldest first (their names start with the time).
std::vector<fs::path> sessions(const fs::path& root) {
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() == "manifest.json") found.push_back(e.path().parent_path());
  std::sort(found.begin(), found.end());
  return found;
}

nlohmann::json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

TEST(LabEmgConfigProcess, TheAcceptedConfigIsKeptForTheParticipantsNextSession) {
  TempDir root("labemg");
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LABEMG" + std::to_string(getpid()) + "_";
  double u_on = 0, u_high = 0;
  const double t_s = 0.35;
  {
    EmgConductor conductor(url, prefix);
    Background lab(lab_command(root.path(), url, prefix), 60.0);
    ASSERT_TRUE(conductor.wait_for([&] { return !conductor.statuses.empty(); }, 15.0))
        << "no TRACKER_STATUS";
    conductor.command(control_cmd_t::EMG_ADJUST_START);
    ASSERT_TRUE(conductor.wait_for(
        [&] { return conductor.statuses.back().state == tracker_status_t::STATE_ADJUSTING_EMG; },
        5.0));
    // Known levels: rest 0.02 V, maximal plateaus 0.82 / 0.62 V (support/emg_adjustment_script).
    const FourChannelAdjustmentState own = conductor.play_adjustment(31);
    ASSERT_EQ(own.step, AdjustmentStep::kProposed) << own.result.reason;
    ASSERT_TRUE(conductor.wait_for(
        [&] { return conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_PROPOSED); }, 5.0))
        << conductor.statuses.back().reason;
    const FourChannelSettings& p = own.result.proposal;

    // U_high below U_on: refused, said in the status, nothing in effect or saved.
    conductor.command(control_cmd_t::EMG_ADJUST_ACCEPT,
                      nlohmann::json{{"u_on_v", p.u_high_v}, {"u_high_v", p.u_on_v}}.dump());
    ASSERT_TRUE(conductor.wait_for(
        [&] { return conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_NOT_ACCEPTED); },
        5.0))
        << conductor.statuses.back().reason;
    EXPECT_NE(conductor.statuses.back().reason.find("u_high_v must exceed u_on_v"),
              std::string::npos);
    EXPECT_EQ(int(conductor.statuses.back().state), int(tracker_status_t::STATE_ADJUSTING_EMG));
    EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_u_on_v, p.u_on_v);  // the proposal waits

    // The conductor's values (as the panel sends them): all three changed.
    u_on = p.u_on_v + 0.0123;
    u_high = p.u_high_v - 0.0456;
    conductor.command(control_cmd_t::EMG_ADJUST_ACCEPT,
                      nlohmann::json{{"u_on_v", u_on}, {"u_high_v", u_high}, {"t_s", t_s}}.dump());
    ASSERT_TRUE(conductor.wait_for(
        [&] { return conductor.status_is(tracker_status_t::REASON_EMG_ADJUSTMENT_ACCEPTED); }, 5.0))
        << conductor.statuses.back().reason;
    EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_u_on_v, u_on);  // in effect
    EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_u_high_v, u_high);
    EXPECT_DOUBLE_EQ(conductor.statuses.back().emg_t_s, t_s);

    // In the manifest while the session runs.
    fs::path dir;
    ASSERT_TRUE(conductor.wait_for(
        [&] {
          const auto found = sessions(root.path());
          if (found.size() != 1) return false;
          dir = found[0];
          const nlohmann::json m = read_json_file(dir / "manifest.json");
          return m.is_object() && m.contains("emg_config") && m["emg_config"].contains("accepted");
        },
        5.0))
        << "the manifest does not record the accepted sEMG config";
    EXPECT_TRUE(
        conductor.wait_for([&] { return conductor.statuses.back().samples_received > 0; }, 15.0));
    kill(lab.pid(), SIGINT);
    const CommandResult& r = lab.join();
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;

    ASSERT_EQ(dir.parent_path().parent_path(), fs::path(root.path()) / "P07");
    for (const fs::path& file :
         {dir / "emg_config.json", fs::path(root.path()) / "P07" / "emg_config.json"}) {
      const nlohmann::json c = read_json_file(file);
      ASSERT_TRUE(c.is_object()) << file;
      EXPECT_EQ(c["u_on_v"].get<double>(), u_on) << file;
      EXPECT_EQ(c["u_high_v"].get<double>(), u_high) << file;
      EXPECT_EQ(c["t_s"].get<double>(), t_s) << file;
      // The rule and the raw levels: the script's maximal plateau above its baseline, ±5 %.
      EXPECT_EQ(c["adjustment"]["rule"], own.result.reason) << file;
      EXPECT_NEAR(c["adjustment"]["channels"][0]["maximal_v"].get<double>(),
                  kAdjustBaseline + kAdjustLevel[0][0], 0.05 * kAdjustLevel[0][0]);
      EXPECT_DOUBLE_EQ(c["adjustment"]["proposal"]["u_on_v"].get<double>(), p.u_on_v);
    }
    const nlohmann::json m = read_json_file(dir / "manifest.json");
    EXPECT_TRUE(m["emg_config"]["started_with"].is_null());
    EXPECT_EQ(m["emg_config"]["accepted"]["u_high_v"].get<double>(), u_high);
    EXPECT_EQ(m["emg_config"]["participant_copy"],
              (fs::path(root.path()) / "P07" / "emg_config.json").string());
  }

  // P07's next session: its tracker starts with the accepted values.
  EmgConductor conductor(url, prefix);
  Background lab(lab_command(root.path(), url, prefix), 60.0);
  ASSERT_TRUE(conductor.wait_for([&] { return !conductor.statuses.empty(); }, 15.0))
      << "no TRACKER_STATUS";
  const tracker_status_t st = conductor.statuses.back();
  EXPECT_DOUBLE_EQ(st.emg_u_on_v, u_on);
  EXPECT_DOUBLE_EQ(st.emg_u_high_v, u_high);
  EXPECT_DOUBLE_EQ(st.emg_t_s, t_s);
  // Stopped once the source streams (as the first: a stop while the nodes start is a failure).
  EXPECT_TRUE(
      conductor.wait_for([&] { return conductor.statuses.back().samples_received > 0; }, 15.0));
  kill(lab.pid(), SIGINT);
  const CommandResult& r = lab.join();
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto found = sessions(root.path());
  ASSERT_EQ(found.size(), 2u);
  const nlohmann::json m = read_json_file(found[1] / "manifest.json");
  const std::string participant_file = (fs::path(root.path()) / "P07" / "emg_config.json").string();
  EXPECT_EQ(m["emg_config"]["started_with"], participant_file);
  EXPECT_FALSE(m["emg_config"].contains("accepted"));
  EXPECT_NE(
      m["nodes"]["track"]["command"].get<std::string>().find("--emg-config " + participant_file),
      std::string::npos)
      << m["nodes"]["track"];
}

}  // namespace

// forearm-lab's options (lab/lab_cli.hpp) parsed as the executable parses them: what each kind
// of session becomes (the task's and the simulated participant's options passed on, a
// protocol's shortening, the source passed to forearm-acquire, the label), and the one-line
// errors for combinations that make no session, before anything starts.
#include "calibration/calibration_file.hpp"
#include "lab/lab_cli.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace forearm;
using namespace forearm::lab;
using Args = std::vector<std::string>;

namespace {

LabSettings settings_of(Args args) {
  CLI::App app{"test", "forearm-lab"};
  LabCliOptions o;
  o.settings.bin_dir = "/bin-dir";
  add_lab_options(app, o);
  args.insert(args.begin(), "forearm-lab");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(int(argv.size()), argv.data());
  return lab_settings(o);
}

std::string error_of(const Args& args) {
  try {
    settings_of(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LabCli, TheDemoIsTheScriptedRunOnTheSimulator) {
  const LabSettings s = settings_of({"--demo", "--rate", "500", "--duration", "4"});
  EXPECT_EQ(s.label, "demo");
  EXPECT_EQ(s.rate_hz, 500.0);
  EXPECT_EQ(s.motion_s, 4.0);
  EXPECT_FALSE(s.protocol.has_value());
  EXPECT_TRUE(s.task.empty());
  EXPECT_EQ(s.source, "sim");
  EXPECT_TRUE(s.acquire_args.empty());
  EXPECT_EQ(s.bin_dir, "/bin-dir");
}

TEST(LabCli, ATaskPassesItsOptionsOnAndIsLabelledByTaskAndDevice) {
  const LabSettings s =
      settings_of({"--task", "cursor", "--device", "mouse", "--source", "hid", "--runs", "2",
                   "--dwell-s", "0.5", "--autostart", "--participant", "P01"});
  EXPECT_EQ(s.label, "cursor-mouse");
  EXPECT_EQ(s.task_args, (Args{"--runs", "2", "--dwell-s", "0.5", "--autostart"}));
  EXPECT_EQ(s.source, "hid");
  EXPECT_EQ(s.acquire_args, (Args{"--source=hid"}));
  EXPECT_EQ(s.participant_id, "P01");
}

TEST(LabCli, AProtocolShortensEveryBlockInsteadOfPassingRunsOn) {
  const LabSettings s =
      settings_of({"--protocol", "two-dof", "--simulated-participant", "--runs", "1",
                   "--trials-per-run", "6", "--timeout-s", "9", "--participant-day", "2"});
  ASSERT_TRUE(s.protocol.has_value());
  EXPECT_EQ(s.label, "two-dof");
  EXPECT_EQ(s.runs_override, 1);
  EXPECT_EQ(s.trials_override, 6);
  EXPECT_EQ(s.task_args, (Args{"--timeout-s", "9"}));
  EXPECT_EQ(s.participant_args, (Args{"--day", "2"}));
  EXPECT_EQ(s.device, "imu");
  EXPECT_EQ(s.source, "sim");  // a simulated participant's forearm is the simulated IMU
}

TEST(LabCli, TrainingIsOnUnlessToldAndTheSimulatedConductorsCountIsPassed) {
  EXPECT_TRUE(settings_of({"--protocol", "two-dof", "--simulated-participant"}).training);
  EXPECT_EQ(settings_of({"--protocol", "two-dof", "--simulated-participant"}).training_targets, -1);
  const LabSettings s = settings_of({"--protocol", "two-dof", "--simulated-participant",
                                     "--no-training", "--training-targets", "2"});
  EXPECT_FALSE(s.training);
  EXPECT_EQ(s.training_targets, 2);
}

TEST(LabCli, TheParticipantsMetadataIsAJsonObject) {
  test::TempDir dir("lab-cli");
  const std::string good = dir.path() + "/p.json", bad = dir.path() + "/bad.json",
                    list = dir.path() + "/list.json";
  std::ofstream(good) << R"({"age": 27, "dominant_hand": "right"})";
  std::ofstream(bad) << "{age: 27";
  std::ofstream(list) << "[27]";
  const Args base = {"--protocol", "single-dof", "--source", "sim", "--participant-info"};
  const auto with = [&](const std::string& file) {
    Args a = base;
    a.push_back(file);
    return a;
  };
  EXPECT_EQ(settings_of(with(good)).participant_info["age"], 27);
  EXPECT_NE(error_of(with(bad)).find("--participant-info " + bad + ": not valid JSON"),
            std::string::npos);
  EXPECT_NE(error_of(with(list)).find("expected a JSON object"), std::string::npos);
  EXPECT_EQ(error_of(with(dir.path() + "/none.json")),
            "--participant-info " + dir.path() + "/none.json: cannot open");
}

TEST(LabCli, CombinationsThatMakeNoSessionAreOneLineErrors) {
  const std::pair<Args, std::string> cases[] = {
      {{"--protocol", "two-dof", "--task", "cursor"},
       "--protocol and --task: a protocol names its own tasks; give one"},
      {{"--protocol", "two-dof", "--seed", "3", "--source", "sim"},
       "--seed with --protocol: set it in the protocol file"},
      {{"--day", "3"}, "--day is a protocol option: add --protocol long-term"},
      {{"--runs", "2"}, "--runs is a task option: add --task or --protocol"},
      {{"--task", "cursor", "--source", "sim", "--participant-seed", "4"},
       "--participant-* options need --simulated-participant"},
      {{"--simulated-participant"}, "--simulated-participant needs --task or --protocol"},
      {{"--task", "cursor", "--simulated-participant", "--q-sb", "0,1,0,0"},
       "--simulated-participant with --device imu: the simulated forearm carries the sensor "
       "unturned; leave --q-sb at 1,0,0,0"},
      {{"--demo", "--source", "hid"},
       "--source hid: the scripted run (--demo) is the simulator; a source is for --task and "
       "--protocol sessions"},
      {{"--protocol", "two-dof", "--source", "sim", "--training-targets", "2"},
       "--training-targets is the simulated conductor's: add --protocol and "
       "--simulated-participant (a conductor places the targets on the operator panel)"},
      {{"--task", "cursor", "--simulated-participant", "--source", "hid"},
       "--source hid with --simulated-participant: the simulated participant's forearm is the "
       "(simulated) IMU"},
  };
  for (const auto& [args, expected] : cases) EXPECT_EQ(error_of(args), expected);
  // A participant's session without a source: session_source.hpp's error, one line.
  const std::string e = error_of({"--task", "cursor"});
  EXPECT_NE(e.find("--source"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(error_of({"--q-sb", "1,2"}).find("--q-sb"), std::string::npos);
}

TEST(LabCli, TheCalibrationFileIsCheckedAndMadeAbsolute) {
  test::TempDir dir("lab-cli");
  const std::string missing = dir.path() + "/none.json";
  EXPECT_NE(error_of({"--calibration", missing}).find("none.json"), std::string::npos);
  // A valid file given relative to the working folder: every tracker gets its absolute path.
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  save_calibration_file("cal.json", ImuCalibration{});
  const std::string absolute = settings_of({"--calibration", "cal.json"}).calibration_file;
  std::filesystem::current_path(cwd);
  EXPECT_EQ(absolute, dir.path() + "/cal.json");
}

TEST(LabCli, TheEmgConfigMustExistAndIsMadeAbsolute) {
  test::TempDir dir("lab-cli");
  EXPECT_NE(error_of({"--emg-config", dir.path() + "/none.json"}).find("none.json"),
            std::string::npos);
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  std::ofstream("p07.json") << "{}";
  const std::string absolute = settings_of({"--emg-config", "p07.json"}).emg_config_file;
  std::filesystem::current_path(cwd);
  EXPECT_EQ(absolute, dir.path() + "/p07.json");
}

TEST(LabCli, WriteProtocolPrintsThePresetAndRunsNothing) {
  LabCliOptions o;
  o.write_protocol = "single-dof";
  o.settings.session_root = "/nonexistent/never-created";
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(run_lab_cli(o, out), 0);
  std::rewind(out);
  std::string text;
  for (int c; (c = std::fgetc(out)) != EOF;) text += char(c);
  std::fclose(out);
  EXPECT_EQ(text, protocol_preset_text("single-dof"));
  EXPECT_EQ(parse_protocol(nlohmann::json::parse(text), "printed").name, "single-dof");
}

}  // namespace

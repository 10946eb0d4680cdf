// The participant's sEMG config across sessions (lab/emg_config_keeper): which file a tracker
// starts with, and the accepted file copied byte for byte into the participant's folder once per
// write, with the manifest's record of both.
#include "lab/emg_config_keeper.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using namespace forearm;
using namespace forearm::lab;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(EmgConfigKeeper, TheSessionsFileThenTheLabsThenTheParticipantsThenNone) {
  test::TempDir root("emgkeep");
  LabSettings s;
  s.session_root = root.path();
  const fs::path session = fs::path(root.path()) / "P07" / "2026-12-18" / "s1";
  fs::create_directories(session);
  EXPECT_EQ(participant_folder(s), fs::path());
  EXPECT_EQ(emg_config_to_start_with(s, session), "");
  s.participant_id = "P07";
  EXPECT_EQ(participant_folder(s), fs::path(root.path()) / "P07");
  EXPECT_EQ(emg_config_to_start_with(s, session), "");  // no file in the participant's folder
  write_text(fs::path(root.path()) / "P07" / "emg_config.json", "{}");
  EXPECT_EQ(emg_config_to_start_with(s, session),
            (fs::path(root.path()) / "P07" / "emg_config.json").string());
  s.emg_config_file = "/elsewhere/p07.json";
  EXPECT_EQ(emg_config_to_start_with(s, session), "/elsewhere/p07.json");
  write_text(session / "emg_config.json", "{}");
  EXPECT_EQ(emg_config_to_start_with(s, session), (session / "emg_config.json").string());
}

TEST(EmgConfigKeeper, EachWriteOfTheAcceptedFileIsCopiedToTheParticipantOnce) {
  test::TempDir root("emgkeep");
  const fs::path session = fs::path(root.path()) / "s1",
                 participant = fs::path(root.path()) / "P07";
  fs::create_directories(session);
  EmgConfigKeeper keeper(session, participant);
  EXPECT_FALSE(keeper.check());  // nothing accepted yet
  EXPECT_EQ(keeper.manifest_record("/p/old.json"),
            (nlohmann::json{{"started_with", "/p/old.json"}}));

  const std::string first = R"({"u_on_v": 0.07, "u_high_v": 0.41, "t_s": 0.5, "adjustment": {}})";
  write_text(session / "emg_config.json", first);
  const auto got = keeper.check();
  ASSERT_TRUE(got);
  EXPECT_EQ((*got)["u_high_v"].get<double>(), 0.41);
  EXPECT_EQ(read_text(participant / "emg_config.json"), first);
  EXPECT_FALSE(keeper.check());  // the same write: not again
  const nlohmann::json record = keeper.manifest_record("");
  EXPECT_TRUE(record["started_with"].is_null());
  EXPECT_EQ(record["accepted"]["t_s"].get<double>(), 0.5);
  EXPECT_EQ(record["file"], "emg_config.json");
  EXPECT_EQ(record["participant_copy"], (participant / "emg_config.json").string());

  // A second adjustment in the session replaces the first in both places.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::string second = R"({"u_on_v": 0.08, "u_high_v": 0.5, "t_s": 0.6})";
  write_text(session / "emg_config.json", second);
  ASSERT_TRUE(keeper.check());
  EXPECT_EQ(read_text(participant / "emg_config.json"), second);
  EXPECT_EQ(keeper.accepted()["u_on_v"].get<double>(), 0.08);

  // Not JSON: not kept, the participant's file stays.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  write_text(session / "emg_config.json", "{broken");
  EXPECT_FALSE(keeper.check());
  EXPECT_EQ(read_text(participant / "emg_config.json"), second);

  // JSON, but not a config the tracker would start with: not kept either.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  write_text(session / "emg_config.json", R"({"u_on_v": "low", "t_s": 0.6})");
  EXPECT_FALSE(keeper.check());
  EXPECT_EQ(read_text(participant / "emg_config.json"), second);
  EXPECT_EQ(keeper.accepted()["u_on_v"].get<double>(), 0.08);
}

TEST(EmgConfigKeeper, WithoutAParticipantOnlyTheSessionKeepsIt) {
  test::TempDir root("emgkeep");
  const fs::path session = fs::path(root.path()) / "s1";
  fs::create_directories(session);
  EmgConfigKeeper keeper(session, {});
  write_text(session / "emg_config.json", R"({"u_on_v": 0.07})");
  ASSERT_TRUE(keeper.check());
  EXPECT_FALSE(keeper.manifest_record("").contains("participant_copy"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root.path()), fs::directory_iterator()), 1);
}

}  // namespace

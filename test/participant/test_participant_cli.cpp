// forearm-participant's options to the node's settings, parsed as the app parses them: the
// device, the group kept through the individual's draw, and the population's mean person.

#include "participant/participant_cli.hpp"
#include "participant_model/participant_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace forearm;
using namespace forearm::participant;

namespace {

ParticipantNodeSettings settings_from(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-participant"};
  ParticipantCliOptions o;
  add_participant_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return participant_node_settings(o);
}

}  // namespace

TEST(ParticipantCli, DeviceGroupAndSeedReachTheNode) {
  const ParticipantNodeSettings s = settings_from(
      {"--device", "emg4", "--group", "prosthesis-user", "--seed", "7", "--day", "3"});
  EXPECT_EQ(s.device, TacDevice::kEmg4);
  EXPECT_EQ(s.person.group, ParticipantGroup::kProsthesisUser);  // kept through the draw
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.day, 3.0);
}

TEST(ParticipantCli, TheSeedDrawsAnIndividualUnlessThePopulationMeanIsAsked) {
  ParticipantSettings mean;
  const ParticipantSettings drawn = individual_participant(mean, PopulationSpread{}, 7);
  const ParticipantNodeSettings individual = settings_from({"--seed", "7"});
  const ParticipantNodeSettings average = settings_from({"--seed", "7", "--population-mean"});
  EXPECT_EQ(participant_settings_values(individual.person).dump(),
            participant_settings_values(drawn).dump());
  EXPECT_EQ(participant_settings_values(average.person).dump(),
            participant_settings_values(mean).dump());
  EXPECT_NE(participant_settings_values(individual.person).dump(),
            participant_settings_values(average.person).dump());
}

TEST(ParticipantCli, MissingFilesAreNamed) {
  EXPECT_THROW(settings_from({"--participant-file", "/nonexistent/p.json"}), std::exception);
  EXPECT_THROW(settings_from({"--emg-config", "/nonexistent/emg.json"}), std::exception);
  for (const auto& [option, path] :
       {std::pair<std::string, std::string>{"--participant-file", "/nonexistent/p.json"},
        {"--emg-config", "/nonexistent/emg.json"}}) {
    try {
      settings_from({option, path});
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << option << ": " << e.what();
    }
  }
  EXPECT_THROW(settings_from({"--group", "astronaut"}), CLI::ValidationError);
}

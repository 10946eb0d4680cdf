#pragma once
// forearm-participant's options and what they build: the simulated person (a parameter file, the
// group, an individual of the population drawn from the seed or its mean), the device it acts
// through, and the run of the node. Kept next to the node so the mapping is tested directly.

#include "participant/participant_node.hpp"
#include "participant_model/participant_population.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm::participant {

struct ParticipantCliOptions {
  ParticipantNodeSettings node;  // the options that map one to one bind here
  std::string device = "mouse", person_file, emg_config;
  std::string group = to_string(ParticipantGroup::kAbleBodied);
  bool population_mean = false;
  std::string group_study;  // --group-study FILE.csv: the in-process study, no bus
};

void add_participant_options(CLI::App& app, ParticipantCliOptions& options);

// The node's settings; reads --participant-file and --emg-config (errors name the file and
// field).
ParticipantNodeSettings participant_node_settings(const ParticipantCliOptions& options);

// forearm-participant: runs the node until the task runner says done; prints what it did. With
// --group-study, writes the in-process study instead (write_group_study) and exits.
int run_participant(const ParticipantCliOptions& options);

// The in-process study of the thesis' design (participant_model/participant_study.hpp) over the population
// of --participant-file (default: the compiled-in one), as CSV at `path`; throws naming the file
// when it cannot be written.
void write_group_study(const ParticipantCliOptions& options, const std::string& path);

}  // namespace forearm::participant

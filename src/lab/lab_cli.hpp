#pragma once
// forearm-lab's options and what they mean for the session: which kind of session (--demo,
// --task, --protocol), the task's and the simulated participant's options passed on, the
// participant's metadata, the source rule (session_source.hpp), and every check that must fail
// before anything starts. Kept out of the app so the mapping and its error texts are tested
// directly.

#include "lab/lab_settings.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace forearm::lab {

// The options as given; `settings` receives those that map one to one.
struct LabCliOptions {
  LabSettings settings;
  bool demo = false;
  // forearm-task's options (passed on for a task or protocol session).
  std::string schedule, seed, runs, trials, dwell, timeout, break_s;
  std::string clutch;  // task: --clutch
  bool autostart = false;
  // forearm-participant's options (with --simulated-participant).
  std::string person_day, person_seed, person_file;
  std::string protocol, write_protocol, participant_info;
  std::string source;
  std::string rig, host;  // --rig FILE, --host NAME (rig.hpp)
};

// `options.settings.bin_dir` should be set first (executable_directory): --help shows it.
void add_lab_options(CLI::App& app, LabCliOptions& options);

// The folder of the running executable (/proc/self/exe), else argv0's folder.
std::string executable_directory(const char* argv0);

// The session the options ask for, checked: throws std::invalid_argument with one line naming
// the option and what is expected (or what load_protocol / load_calibration_file throw).
LabSettings lab_settings(const LabCliOptions& options);

// forearm-lab: prints the --write-protocol preset to `out`, or runs the session
// (run_lab_session) with SIGINT/SIGTERM stopping it in order. Returns the exit code.
int run_lab_cli(const LabCliOptions& options, std::FILE* out = stdout);

}  // namespace forearm::lab

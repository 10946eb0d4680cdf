#pragma once
// forearm-acquire's options, all sources' together, and the run: which source the options ask
// for (--source, or replay when only --replay is given), --list, the CSV export of a recording,
// and the acquire node publishing the chosen source. Each source's own options stay next to it
// (sim_cli, hid_cli, serial_cli, lsl_cli, replay_cli).

#include "acquisition/acquire_node.hpp"
#include "acquisition/hid_cli.hpp"
#include "acquisition/lsl_cli.hpp"
#include "acquisition/replay_cli.hpp"
#include "acquisition/serial_cli.hpp"
#include "acquisition/sim_cli.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm {

struct AcquireCliOptions {
  AcquireNodeSettings node;
  SimCliOptions sim;
  HidCliOptions hid;
  LslCliOptions lsl;
  ReplayCliOptions replay;
  SerialCliOptions serial;
  std::string source;  // --source; "": not given (sim, or replay when --replay names a file)
  bool list = false;
};

void add_acquire_options(CLI::App& app, AcquireCliOptions& options);

// "sim", "hid", "serial", "lsl" or "replay": the source the options ask for.
std::string acquire_source_kind(const AcquireCliOptions& options);

// forearm-acquire: lists, exports, or publishes the source until it ends or is stopped; prints
// what it did. Returns the exit code; throws naming the option, file or device.
int run_acquire(const AcquireCliOptions& options);

}  // namespace forearm

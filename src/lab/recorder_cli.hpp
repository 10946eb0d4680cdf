#pragma once
// forearm-record's options and its run: the recorder's settings from the command line, and the
// one-line report at the end (events, bytes, drops) whose exit code says whether anything was
// lost. Kept out of the app so the options are tested directly.

#include "lab/recorder.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace forearm::lab {

// --lcm-url (an empty settings.lcm_url becomes LCM's default), --channel, --flush-period-s,
// --max-unwritten-mb and the FILE to write.
void add_recorder_options(CLI::App& app, RecorderSettings& settings);

// Records until SIGINT/SIGTERM, then prints "forearm-record: N events (X MB) written to FILE,
// D dropped" to `out`. Returns 0, or 3 when events were dropped.
int run_recorder_cli(const RecorderSettings& settings, std::FILE* out = stdout);

}  // namespace forearm::lab

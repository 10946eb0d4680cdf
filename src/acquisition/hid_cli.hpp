#pragma once
// forearm-acquire's HID options and what they build: which board (--device VID:PID[:SERIAL]),
// whether to record its raw reports (--hid-capture) or to play a recording instead of a board
// (--hid-replay), the reconnect back-off, and --list. Kept out of the app so the parsing of the
// options and the error texts are tested directly.

#include "acquisition/hid_source.hpp"
#include "acquisition/hid_transport.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace forearm {

struct HidCliOptions {
  std::string device = "1209:A055";
  std::string capture_path;   // --hid-capture
  std::string replay_path;    // --hid-replay
  double replay_speed = 1.0;  // 0: as fast as possible
  double backoff_initial_s = 0.1;
  double backoff_max_s = 2.0;
};

void add_hid_options(CLI::App& app, HidCliOptions& options);

// "1209:A055" or "1209:a055:FA055-0001"; throws std::invalid_argument naming the text.
hid::DeviceSelector parse_device_selector(const std::string& text);

// The transport the options ask for: a capture being replayed, or the real hidapi one; wrapped
// to write a capture when --hid-capture is given. Throws on unreadable or unwritable files.
std::unique_ptr<hid::Transport> make_hid_transport(const HidCliOptions& options);

// The HID source, opened and configured; throws with a message a person can act on.
std::unique_ptr<SampleSource> make_hid_source(const HidCliOptions& options);

// Prints the boards present (a table), or that there are none; returns the exit code.
int list_hid_devices(const HidCliOptions& options, std::FILE* out);

// "no forearm IMU found (looked for 1209:A055); is it plugged in? see docs/hid_protocol.md"
std::string no_device_message(const hid::DeviceSelector& selector);

}  // namespace forearm

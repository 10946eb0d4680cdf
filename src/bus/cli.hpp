#pragma once
// How every executable turns bad input into one clear line and a non-zero exit: CLI11 parse
// errors print CLI11's message; any std::exception from the body prints "<program>: error: …".
// Also the options shared by the tools that read recordings.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace forearm::bus {

// The options of an XDF input (streams/xdf_record.hpp), worded once for every tool that reads one.
// device_profile may be null where the executable has a --device-profile of its own for every
// input (forearm-acquire: the LSL source's), which then serves the XDF stream too.
inline void add_xdf_options(CLI::App& app, std::string& stream, std::string* device_profile,
                            const std::string& group = "XDF input") {
  app.add_option(
         "--xdf-stream", stream,
         "XDF input: the IMU stream, name=NAME, type=TYPE, source_id=ID or id=N (default: the one "
         "stream of type IMU)")
      ->group(group);
  if (!device_profile) return;
  app.add_option("--device-profile", *device_profile,
                 "XDF input: device profile naming the IMU channels and units of a stream whose "
                 "desc/channels metadata does not: a JSON file, or a shipped one (data/devices/, "
                 "e.g. generic-imu)")
      ->group(group);
}

template <typename Body>
int run_main(CLI::App& app, int argc, char** argv, Body&& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 1;
  }
}

}  // namespace forearm::bus

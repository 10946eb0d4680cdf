#pragma once
// How every executable turns bad input into one clear line and a non-zero exit: CLI11 parse
// errors print CLI11's message; any std::exception from the body prints "<program>: error: …".

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace forearm::bus {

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

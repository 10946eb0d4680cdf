#pragma once
// The options every node shares: which bus, and which channel prefix.

#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace forearm::bus {

struct NodeOptions {
  std::string lcm_url = kDefaultLcmUrl;
  std::string channel_prefix;
  Channels channels() const { return Channels{channel_prefix}; }
};

inline void add_node_options(CLI::App& app, NodeOptions& options) {
  app.add_option("--lcm-url", options.lcm_url, "LCM provider URL")->capture_default_str();
  app.add_option("--channel-prefix", options.channel_prefix,
                 "prefix for every channel name, to keep rigs or tests apart (e.g. RIG2_)");
}

}  // namespace forearm::bus

#pragma once
// Opening the bus with an error a person can act on. lcm::LCM only reports "not good"; the
// usual causes here are a missing multicast route or a malformed URL.

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace forearm::bus {

// LCM's own default, spelled out so that --help can show it.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// Returns a connected lcm::LCM or throws std::runtime_error naming the URL and what to try.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

}  // namespace forearm::bus

#pragma once
// Opening the bus with an error a person can act on. lcm::LCM only reports "not good"; the
// usual causes here are a missing multicast route or a malformed URL.

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace forearm::bus {

// LCM's own default, spelled out so that --help can show it.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// The receive buffer every forearm node asks for on udpm:// (2 MiB). The kernel's default
// (about 200 KiB) holds some 25 ms of a 1 kHz session's traffic, since every subscriber socket
// receives every channel; a node that is descheduled for longer on a busy 2-core machine would
// drop samples. The kernel caps it at net.core.rmem_max.
inline constexpr int kReceiveBufferBytes = 2 * 1024 * 1024;

// `url` with recv_buf_size=kReceiveBufferBytes added when it is a udpm:// URL that sets none.
std::string with_receive_buffer(const std::string& url);

// Returns a connected lcm::LCM (with_receive_buffer applied) or throws std::runtime_error
// naming the URL and what to try.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

}  // namespace forearm::bus

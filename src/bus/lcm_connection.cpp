#include "bus/lcm_connection.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>
#include <unistd.h>

namespace forearm::bus {

std::unique_ptr<lcm::LCM> open_lcm(const std::string& url) {
  // liblcm prints its own diagnostics to stderr; keep them (they name the socket call that
  // failed) but follow them with what to do.
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (!lcm->good()) {
    throw std::runtime_error(fmt::format(
        "cannot open LCM at '{}': no multicast route? Try 'ip route add 224.0.0.0/4 dev lo' "
        "(and 'ip link set lo up multicast on'), or pass another --lcm-url",
        url.empty() ? kDefaultLcmUrl : url));
  }
  return lcm;
}

}  // namespace forearm::bus

#include "bus/lcm_connection.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>
#include <fcntl.h>
#include <unistd.h>

namespace forearm::bus {

std::string with_receive_buffer(const std::string& url) {
  const std::string base = url.empty() ? kDefaultLcmUrl : url;
  if (base.rfind("udpm://", 0) != 0 || base.find("recv_buf_size=") != std::string::npos)
    return base;
  return base + (base.find('?') == std::string::npos ? "?" : "&") +
         "recv_buf_size=" + std::to_string(kReceiveBufferBytes);
}

std::unique_ptr<lcm::LCM> open_lcm(const std::string& requested_url) {
  const std::string url = with_receive_buffer(requested_url);
  // liblcm prints a page of diagnostics (with ifconfig/route advice) when it fails; silence
  // it while connecting and say it in one line instead.
  std::fflush(stderr);
  const int saved_stderr = dup(STDERR_FILENO);
  const int devnull = open("/dev/null", O_WRONLY);
  if (saved_stderr >= 0 && devnull >= 0) dup2(devnull, STDERR_FILENO);
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (saved_stderr >= 0) {
    dup2(saved_stderr, STDERR_FILENO);
    close(saved_stderr);
  }
  if (devnull >= 0) close(devnull);
  if (!lcm->good()) {
    throw std::runtime_error(fmt::format(
        "cannot open LCM at '{}': no multicast route? Try 'ip route add 224.0.0.0/4 dev lo' "
        "(and 'ip link set lo up multicast on'), or pass another --lcm-url",
        requested_url.empty() ? kDefaultLcmUrl : requested_url));
  }
  return lcm;
}

}  // namespace forearm::bus

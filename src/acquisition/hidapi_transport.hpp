#pragma once
// The real USB transport: hidapi over Linux hidraw (pkg-config hidapi-hidraw). Kept behind
// hid::Transport so nothing else in the driver depends on a device being present.

#include "acquisition/hid_transport.hpp"

#include <memory>

namespace forearm::hid {

std::unique_ptr<Transport> make_hidapi_transport();

}  // namespace forearm::hid

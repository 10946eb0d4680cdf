#pragma once
// The device profiles forearm ships (data/devices/*.json, compiled in by
// cmake/embed_json.cmake so they are found wherever the executable runs) and the
// lookup of --device-profile FILE|NAME.

#include "streams/device_profile.hpp"

#include <string>
#include <utility>
#include <vector>

namespace forearm {

// A path to a file, or the name of a shipped profile ("generic-imu"); a file wins when both
// exist. Throws std::runtime_error naming the file and field (the parser's words), or, for a name
// that is neither, listing the shipped profiles.
DeviceProfile find_device_profile(const std::string& file_or_name);

std::vector<std::string> builtin_device_profile_names();

namespace detail {
const std::vector<std::pair<std::string, std::string>>&
builtin_device_profiles();  // name, JSON text
}

}  // namespace forearm

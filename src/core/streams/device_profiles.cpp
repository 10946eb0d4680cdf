#include "streams/device_profiles.hpp"

#include <filesystem>
#include <stdexcept>

namespace forearm {

std::vector<std::string> builtin_device_profile_names() {
  std::vector<std::string> names;
  for (const auto& p : detail::builtin_device_profiles()) names.push_back(p.first);
  return names;
}

DeviceProfile find_device_profile(const std::string& file_or_name) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(file_or_name, ec)) return load_device_profile(file_or_name);
  for (const auto& p : detail::builtin_device_profiles()) {
    if (p.first == file_or_name)
      return parse_device_profile(p.second, "data/devices/" + p.first + ".json");
  }
  std::string names;
  for (const std::string& n : builtin_device_profile_names())
    names += (names.empty() ? "" : ", ") + n;
  throw std::runtime_error("--device-profile '" + file_or_name +
                           "': no such file, and not a shipped profile (" + names +
                           "; see data/devices/)");
}

}  // namespace forearm

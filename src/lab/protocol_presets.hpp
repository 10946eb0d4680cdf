#pragma once
// The protocol presets compiled into forearm-lab: the text of each data/protocols/<name>.json,
// embedded by the build (cmake/embed_json.cmake). Use protocol.hpp, not this.

#include <string>
#include <vector>

namespace forearm::lab::detail {

struct ProtocolPresetText {
  std::string name;  // the file name without .json
  std::string text;
};

const std::vector<ProtocolPresetText>& protocol_presets();

}  // namespace forearm::lab::detail

#pragma once
// The instruments compiled in: the text of each data/questionnaires/<name>.json (not the
// *_counts.json reference files), embedded by the build (cmake/embed_json.cmake). Use
// questionnaire.hpp, not this.

#include <string>
#include <utility>
#include <vector>

namespace forearm::detail {

const std::vector<std::pair<std::string, std::string>>& builtin_questionnaires();

}  // namespace forearm::detail

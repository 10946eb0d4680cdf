#pragma once
// Parsing of the small comma-separated values that options take ("1,0,0,0", "30,20,6"), with
// errors that name the option and say what was expected.

#include "common/quaternion.hpp"
#include "common/text.hpp"

#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace forearm::bus {

inline std::vector<double> parse_numbers(const std::string& text, size_t count,
                                         const std::string& what) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<double> v = to_double(item);
    if (!v) {
      throw std::invalid_argument(what + ": '" + text + "' is not " + std::to_string(count) +
                                  " comma-separated numbers");
    }
    values.push_back(*v);
  }
  if (values.size() != count) {
    throw std::invalid_argument(what + ": '" + text + "' has " + std::to_string(values.size()) +
                                " values, expected " + std::to_string(count));
  }
  return values;
}

// A unit quaternion "w,x,y,z"; normalised, but a near-zero norm is an error.
inline Quat parse_quaternion(const std::string& text, const std::string& what) {
  const auto v = parse_numbers(text, 4, what);
  Quat q(v[0], v[1], v[2], v[3]);
  if (q.norm() < 1e-6) throw std::invalid_argument(what + ": '" + text + "' has zero norm");
  return q.normalized();
}

}  // namespace forearm::bus

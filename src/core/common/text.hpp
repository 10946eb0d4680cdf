#pragma once
// Small text helpers for matching names people write (channel labels, units, stream selections)
// without regard to case.

#include <algorithm>
#include <cctype>
#include <string>

namespace forearm {

// ASCII lower case (labels and units are ASCII; other bytes pass unchanged).
inline std::string to_lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

}  // namespace forearm

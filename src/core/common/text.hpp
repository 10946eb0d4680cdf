#pragma once
// Small text helpers for the names and fields people write (channel labels, units, stream
// selections, CSV headers, file names).

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

namespace forearm {

// ASCII lower case (labels and units are ASCII; other bytes pass unchanged).
inline std::string to_lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Without leading and trailing spaces, tabs and line ends.
inline std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The whole text as one finite number (spaces around it allowed); nullopt for anything else,
// out-of-range values included.
inline std::optional<double> to_double(const std::string& text) {
  const char* begin = text.c_str();
  char* stop = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &stop);
  if (stop == begin || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  while (*stop == ' ' || *stop == '\t') ++stop;
  if (*stop != '\0') return std::nullopt;
  return value;
}

// The same, or std::invalid_argument "<what>: '<text>' is not a number".
inline double parse_double(const std::string& text, const std::string& what) {
  if (const std::optional<double> v = to_double(text)) return *v;
  throw std::invalid_argument(what + ": '" + text + "' is not a number");
}

}  // namespace forearm

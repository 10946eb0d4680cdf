#pragma once
// One table of names per enum, read both ways, so that the name a value is written with and the
// parsing of it cannot drift apart. Each enum keeps its own to_string/parse functions (and their
// error messages), written over its table:
//   constexpr EnumNames<TacDevice, 3> kTacDeviceNames{{{TacDevice::kImu, "imu"}, …}};
//   const char* to_string(TacDevice d) { return enum_name(kTacDeviceNames, d); }

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace forearm {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

// The value's name; "?" for a value the table lacks (a cast from a bad integer).
template <typename E, std::size_t N>
constexpr const char* enum_name(const EnumNames<E, N>& names, E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

template <typename E, std::size_t N>
std::optional<E> enum_from_name(const EnumNames<E, N>& names, const std::string& name) {
  for (const EnumName<E>& n : names)
    if (name == n.name) return n.value;
  return std::nullopt;
}

// "a, b, c" (or with another separator), for the message that lists the known names.
template <typename E, std::size_t N>
std::string enum_name_list(const EnumNames<E, N>& names, const char* separator = ", ") {
  std::string list;
  for (const EnumName<E>& n : names) {
    if (!list.empty()) list += separator;
    list += n.name;
  }
  return list;
}

}  // namespace forearm

#include "orientation/orientation_integration.hpp"

#include "common/enum_names.hpp"

#include <stdexcept>

namespace forearm {

constexpr EnumNames<Filter, 5> kFilterNames{{{Filter::kEuler, "euler"},
                                             {Filter::kExact, "exact"},
                                             {Filter::kMadgwick, "madgwick"},
                                             {Filter::kMahony, "mahony"},
                                             {Filter::kEkf, "ekf"}}};

std::string filter_name(Filter filter) { return enum_name(kFilterNames, filter); }

Filter parse_filter(const std::string& name) {
  if (const std::optional<Filter> f = enum_from_name(kFilterNames, name)) return *f;
  throw std::invalid_argument(
      "unknown filter '" + name +
      "': expected 'euler' or 'exact' (gyro only) or 'madgwick', 'mahony', 'ekf' "
      "(accelerometer-aided)");
}

}  // namespace forearm

#include "orientation/orientation_integration.hpp"

#include "common/enum_names.hpp"

#include <stdexcept>

namespace forearm {

constexpr EnumNames<Integrator, 5> kIntegratorNames{{{Integrator::kEuler, "euler"},
                                                     {Integrator::kExact, "exact"},
                                                     {Integrator::kMadgwick, "madgwick"},
                                                     {Integrator::kMahony, "mahony"},
                                                     {Integrator::kEkf, "ekf"}}};

std::string integrator_name(Integrator integrator) {
  return enum_name(kIntegratorNames, integrator);
}

Integrator parse_integrator(const std::string& name) {
  if (const std::optional<Integrator> i = enum_from_name(kIntegratorNames, name)) return *i;
  throw std::invalid_argument(
      "unknown integrator '" + name +
      "': expected 'euler' or 'exact' (gyro only) or 'madgwick', 'mahony', 'ekf' "
      "(accelerometer-aided)");
}

}  // namespace forearm

#include "orientation/orientation_integration.hpp"

#include <stdexcept>

namespace forearm {

std::string integrator_name(Integrator integrator) {
  switch (integrator) {
    case Integrator::kEuler:
      return "euler";
    case Integrator::kExact:
      return "exact";
    case Integrator::kMadgwick:
      return "madgwick";
    case Integrator::kMahony:
      return "mahony";
    case Integrator::kEkf:
      return "ekf";
  }
  return "?";
}

Integrator parse_integrator(const std::string& name) {
  for (Integrator i : {Integrator::kEuler, Integrator::kExact, Integrator::kMadgwick,
                       Integrator::kMahony, Integrator::kEkf}) {
    if (name == integrator_name(i)) return i;
  }
  throw std::invalid_argument(
      "unknown integrator '" + name +
      "': expected 'euler' or 'exact' (gyro only) or 'madgwick', 'mahony', 'ekf' "
      "(accelerometer-aided)");
}

}  // namespace forearm

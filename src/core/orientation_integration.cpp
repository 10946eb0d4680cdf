#include "core/orientation_integration.hpp"

#include <stdexcept>

namespace forearm {

std::string integrator_name(Integrator integrator) {
  return integrator == Integrator::kEuler ? "euler" : "exact";
}

Integrator parse_integrator(const std::string& name) {
  if (name == "euler") return Integrator::kEuler;
  if (name == "exact") return Integrator::kExact;
  throw std::invalid_argument("unknown integrator '" + name + "': expected 'euler' or 'exact'");
}

}  // namespace forearm

#include "tracker/control_config.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>

namespace forearm {

FourChannelSettings load_four_channel_config(const std::string& path, FourChannelSettings s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the EMG control config '" + path + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::runtime_error(path + ": expected a JSON object");
  auto number = [&](const char* field, double& out) {
    if (!j.contains(field)) return;
    if (!j[field].is_number())
      throw std::runtime_error(path + ": " + field + ": expected a number");
    out = j[field].get<double>();
  };
  double v_max_deg_s = rad_to_deg(s.v_max_rad_s);
  number("u_on_v", s.u_on_v);
  number("u_high_v", s.u_high_v);
  number("t_s", s.t_s);
  number("v_max_deg_s", v_max_deg_s);
  s.v_max_rad_s = deg_to_rad(v_max_deg_s);
  if (j.contains("second_mode")) {
    if (!j["second_mode"].is_boolean())
      throw std::runtime_error(path + ": second_mode: expected true or false");
    s.second_mode_enabled = j["second_mode"].get<bool>();
  }
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return s;
}

}  // namespace forearm

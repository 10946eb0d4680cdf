#include "tracker/control_config.hpp"

#include "common/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace forearm {
namespace {

FourChannelSettings from_json(const nlohmann::json& j, const std::string& where,
                              FourChannelSettings s) {
  if (!j.is_object()) throw std::runtime_error(where + ": expected a JSON object");
  auto number = [&](const char* field, double& out) {
    if (!j.contains(field)) return;
    if (!j[field].is_number())
      throw std::runtime_error(where + ": " + field + ": expected a number");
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
      throw std::runtime_error(where + ": second_mode: expected true or false");
    s.second_mode_enabled = j["second_mode"].get<bool>();
  }
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  return s;
}

nlohmann::json parse(std::istream& in, const std::string& where) {
  try {
    nlohmann::json j;
    in >> j;
    return j;
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace

FourChannelSettings load_four_channel_config(const std::string& path, FourChannelSettings s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the EMG control config '" + path + "'");
  return from_json(parse(in, path), path, s);
}

FourChannelSettings parse_four_channel_config(const std::string& text, const std::string& where,
                                              FourChannelSettings s) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return s;
  std::istringstream in(text);
  return from_json(parse(in, where), where, s);
}

void save_four_channel_config(const std::string& path, const FourChannelSettings& s,
                              const std::string& note) {
  nlohmann::json j;
  j["u_on_v"] = s.u_on_v;
  j["u_high_v"] = s.u_high_v;
  j["t_s"] = s.t_s;
  j["v_max_deg_s"] = rad_to_deg(s.v_max_rad_s);
  j["second_mode"] = s.second_mode_enabled;
  if (!note.empty()) j["source"] = note;
  try {
    write_file_atomically(path, j.dump(2) + "\n");
  } catch (const AtomicFileError& e) {
    throw std::runtime_error(std::string("EMG control config not saved: ") + e.what());
  }
}

}  // namespace forearm

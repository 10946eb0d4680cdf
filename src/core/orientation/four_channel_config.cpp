#include "orientation/four_channel_config.hpp"

#include "common/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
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

void validate_adjustment(const FourChannelSettings& s) {
  const std::pair<const char*, double> values[] = {
      {"u_on_v", s.u_on_v}, {"u_high_v", s.u_high_v}, {"t_s", s.t_s}};
  for (const auto& [field, v] : values)
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string(field) + ": expected a finite number");
  if (!(s.u_on_v > 0)) throw std::invalid_argument("u_on_v: expected > 0 V");
  if (!(s.u_high_v > s.u_on_v))
    throw std::invalid_argument("u_high_v: expected more than u_on_v (" + std::to_string(s.u_on_v) +
                                " V)");
  if (!(s.t_s > 0)) throw std::invalid_argument("t_s: expected > 0 s");
  validate(s);
}

FourChannelSettings apply_adjustment_changes(const std::string& changes, const std::string& where,
                                             const FourChannelSettings& proposal) {
  if (changes.find_first_not_of(" \t\r\n") != std::string::npos) {
    std::istringstream in(changes);
    const nlohmann::json j = parse(in, where);
    if (!j.is_object()) throw std::runtime_error(where + ": expected a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "u_on_v" && it.key() != "u_high_v" && it.key() != "t_s")
        throw std::runtime_error(where + ": " + it.key() +
                                 ": not a field of the adjustment (expected u_on_v, u_high_v or "
                                 "t_s)");
  }
  // Types and the control's own ranges first; then the adjustment's stricter ones (a threshold at
  // 0 V drives at rest, an infinite one never).
  const FourChannelSettings s = parse_four_channel_config(changes, where, proposal);
  try {
    validate_adjustment(s);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  return s;
}

namespace {

nlohmann::json adjustment_record(const FourChannelAdjustmentResult& r) {
  nlohmann::json channels = nlohmann::json::array();
  for (const ChannelAdjustment& c : r.channel)
    channels.push_back({{"rest_mean_v", c.rest_mean_v},
                        {"rest_sd_v", c.rest_sd_v},
                        {"maximal_v", c.maximal_v},
                        {"moderate_v", c.moderate_v},
                        {"maximal_levels_v", c.maximal_levels_v},
                        {"moderate_levels_v", c.moderate_levels_v},
                        {"rise_times_s", c.rise_times_s},
                        {"u_on_v", c.u_on_v},
                        {"u_high_v", c.u_high_v}});
  return {
      {"rule", r.reason},
      {"proposal",
       {{"u_on_v", r.proposal.u_on_v}, {"u_high_v", r.proposal.u_high_v}, {"t_s", r.proposal.t_s}}},
      {"rise_time_median_s", r.rise_time_median_s},
      {"channels", channels}};
}

}  // namespace

void save_four_channel_config(const std::string& path, const FourChannelSettings& s,
                              const std::string& note,
                              const FourChannelAdjustmentResult* adjustment) {
  nlohmann::json j;
  j["u_on_v"] = s.u_on_v;
  j["u_high_v"] = s.u_high_v;
  j["t_s"] = s.t_s;
  j["v_max_deg_s"] = rad_to_deg(s.v_max_rad_s);
  j["second_mode"] = s.second_mode_enabled;
  if (!note.empty()) j["source"] = note;
  if (adjustment != nullptr) j["adjustment"] = adjustment_record(*adjustment);
  try {
    write_file_atomically(path, j.dump(2) + "\n");
  } catch (const AtomicFileError& e) {
    throw std::runtime_error(std::string("EMG control config not saved: ") + e.what());
  }
}

}  // namespace forearm

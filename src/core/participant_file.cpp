#include "core/participant_file.hpp"

#include "core/json_fields.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace forearm {

using nlohmann::json;

namespace {

// One parameter: its place in the file, and the struct field in SI (value_si = file · scale).
struct Field {
  const char* group;  // "" for top level
  const char* key;
  double* value;
  double scale;
};

std::vector<Field> fields(ParticipantSettings& s) {
  std::vector<Field> f = {
      {"", "reaction_time_mean_s", &s.reaction_time_mean_s, 1},
      {"", "reaction_time_sd_s", &s.reaction_time_sd_s, 1},
      {"", "reaction_time_min_s", &s.reaction_time_min_s, 1},
      {"", "click_to_move_s", &s.click_to_move_s, 1},
      {"", "verification_s", &s.verification_s, 1},
  };
  auto motor = [&f](const char* g, DeviceMotorSettings& m) {
    f.push_back({g, "fitts_a_s", &m.fitts.a_s, 1});
    f.push_back({g, "fitts_b_s_per_bit", &m.fitts.b_s_per_bit, 1});
    f.push_back({g, "endpoint_sd_along", &m.endpoint_sd_along, 1});
    f.push_back({g, "endpoint_sd_across", &m.endpoint_sd_across, 1});
    f.push_back({g, "duration_sd", &m.duration_sd, 1});
    f.push_back({g, "min_duration_s", &m.min_duration_s, 1});
  };
  motor("mouse", s.mouse);
  motor("imu", s.imu);
  motor("emg4", s.emg4);
  auto task = [&f](const char* g, TaskStrategySettings& t) {
    f.push_back({g, "sequential_probability", &t.sequential_probability, 1});
    f.push_back({g, "time_factor", &t.time_factor, 1});
    f.push_back({g, "noise_factor", &t.noise_factor, 1});
    f.push_back({g, "segment_pause_s", &t.segment_pause_s, 1});
  };
  task("cursor", s.cursor);
  task("prosthesis", s.prosthesis);
  task("single_dof", s.single_dof);
  f.push_back({"learning", "time_exponent", &s.learning.time_exponent, 1});
  f.push_back({"learning", "noise_exponent", &s.learning.noise_exponent, 1});
  f.push_back({"learning", "sequential_exponent", &s.learning.sequential_exponent, 1});
  f.push_back({"four_channel", "peak_speed_fraction", &s.four_channel.peak_speed_fraction, 1});
  f.push_back({"four_channel", "relax_s", &s.four_channel.relax_s, 1});
  f.push_back({"four_channel", "skip_fraction", &s.four_channel.skip_fraction, 1});
  f.push_back({"emg", "baseline_v", &s.emg.baseline_v, 1});
  f.push_back({"emg", "hold_margin_v", &s.emg.hold_margin_v, 1});
  f.push_back({"emg", "burst_rise_s", &s.emg.burst_rise_s, 1});
  f.push_back({"emg", "burst_peak_factor", &s.emg.burst_peak_factor, 1});
  f.push_back({"emg", "noise_fraction", &s.emg.noise_fraction, 1});
  f.push_back({"tremor", "rms_deg", &s.tremor.rms_rad, kRadPerDeg});
  f.push_back({"tremor", "freq_min_hz", &s.tremor.freq_min_hz, 1});
  f.push_back({"tremor", "freq_max_hz", &s.tremor.freq_max_hz, 1});
  return f;
}

// validate() names struct fields; the file's names differ only here.
std::string file_path_of(const std::string& field) {
  if (field == "tremor.rms_rad") return "tremor.rms_deg";
  return field;
}

}  // namespace

ParticipantSettings participant_settings_from_json_text(const std::string& text, const std::string& source) {
  const JsonFields in(source);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    in.fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) in.fail("", "expected an object");
  if (in.string(doc, "", "format") != kParticipantFileFormat)
    in.fail("format", std::string("expected \"") + kParticipantFileFormat + "\"");
  const int64_t version = in.integer(doc, "", "version");
  if (version < 1 || version > kParticipantFileVersion)
    in.fail("version", "unsupported version " + std::to_string(version) + " (this build reads 1)");

  ParticipantSettings s;
  std::set<std::string> known = {"format", "version", "name", "description"};
  std::map<std::string, std::set<std::string>> known_in_group;
  for (const Field& f : fields(s)) {
    const std::string group = f.group;
    const json* obj = &doc;
    if (!group.empty()) {
      known.insert(group);
      known_in_group[group].insert(f.key);
      obj = &in.member(doc, "", f.group);
    } else {
      known.insert(f.key);
    }
    const json& leaf = in.member(*obj, group, f.key);
    const std::string path = JsonFields::join(group, f.key);
    if (!leaf.is_object()) in.fail(path, "expected {\"value\", \"unit\", \"source\"}");
    const double value = in.number(leaf, path, "value");
    for (const char* k : {"unit", "source"})
      if (in.string(leaf, path, k).empty()) in.fail(JsonFields::join(path, k), "must not be empty");
    for (auto it = leaf.begin(); it != leaf.end(); ++it)
      if (it.key() != "value" && it.key() != "unit" && it.key() != "source")
        in.fail(JsonFields::join(path, it.key().c_str()), "unknown field");
    *f.value = value * f.scale;
  }
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!known.count(it.key())) in.fail(it.key(), "unknown field");
    auto g = known_in_group.find(it.key());
    if (g == known_in_group.end()) continue;
    if (!it->is_object()) in.fail(it.key(), "expected an object");
    for (auto jt = it->begin(); jt != it->end(); ++jt)
      if (!g->second.count(jt.key())) in.fail(it.key() + "." + jt.key(), "unknown field");
  }
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    // "participant: <field> <what>" → "<file>: <field>: <what>"
    std::string what = e.what();
    const std::string prefix = "participant: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const auto space = what.find(' ');
    in.fail(file_path_of(what.substr(0, space)), space == std::string::npos ? "invalid" : what.substr(space + 1));
  }
  return s;
}

ParticipantSettings load_participant_settings(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot be read");
  std::stringstream text;
  text << file.rdbuf();
  return participant_settings_from_json_text(text.str(), path);
}

json participant_settings_values(const ParticipantSettings& settings) {
  ParticipantSettings copy = settings;
  json out = json::object();
  for (const Field& f : fields(copy)) {
    const double v = *f.value / f.scale;
    if (std::string(f.group).empty())
      out[f.key] = v;
    else
      out[f.group][f.key] = v;
  }
  return out;
}

}  // namespace forearm

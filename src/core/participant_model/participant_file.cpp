#include "participant_model/participant_file.hpp"

#include "common/json_fields.hpp"
#include "common/text_file.hpp"

#include <set>
#include <stdexcept>
#include <vector>

namespace forearm {

using nlohmann::json;

namespace {

// One parameter: its place in the file, and the struct field in SI (value_si = file · scale).
struct Field {
  std::string group;  // "" for top level; nested objects joined by '.' ("groups.able-bodied")
  const char* key;
  double* value;
  double scale;
};

// "a.b" → {"a", "b"}; "" → {}.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < path.size()) {
    const size_t dot = path.find('.', start);
    const size_t end = dot == std::string::npos ? path.size() : dot;
    out.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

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
  auto group = [&f](ParticipantGroup g, GroupSettings& gs) {
    const std::string name = std::string("groups.") + to_string(g);
    f.push_back({name, "emg4_prior_sessions", &gs.emg4_prior_sessions, 1});
    f.push_back({name, "imu_prior_sessions", &gs.imu_prior_sessions, 1});
    f.push_back({name, "mouse_time_factor", &gs.mouse_time_factor, 1});
  };
  group(ParticipantGroup::kAbleBodied, s.able_bodied);
  group(ParticipantGroup::kProsthesisUser, s.prosthesis_user);
  return f;
}

// Every object member of the document must be a known parameter, a known section, or one of the
// top level's descriptive fields; a section must be an object.
void check_known(const JsonFields& in, const json& obj, const std::string& path,
                 const std::set<std::string>& leaves, const std::set<std::string>& sections) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string full = JsonFields::join(path, it.key().c_str());
    if (leaves.count(full)) continue;  // read and checked field by field
    if (!sections.count(full)) in.fail(full, "unknown field");
    if (!it->is_object()) in.fail(full, "expected an object");
    check_known(in, *it, full, leaves, sections);
  }
}

// validate() names struct fields; the file's names differ only here.
std::string file_path_of(const std::string& field) {
  if (field == "tremor.rms_rad") return "tremor.rms_deg";
  return field;
}

}  // namespace

ParticipantSettings participant_settings_from_json_text(const std::string& text,
                                                        const std::string& source) {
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
  if (version == 1)
    in.fail("version",
            "version 1 has no \"groups\" and calibrated emg4 to one population; this build reads " +
                std::to_string(kParticipantFileVersion) + " (see data/participant/default.json)");
  if (version < 1 || version > kParticipantFileVersion)
    in.fail("version", "unsupported version " + std::to_string(version) + " (this build reads " +
                           std::to_string(kParticipantFileVersion) + ")");

  ParticipantSettings s;
  std::set<std::string> leaves = {"format", "version", "name", "description"};
  std::set<std::string> sections;
  for (const Field& f : fields(s)) {
    const json* obj = &doc;
    std::string at;
    for (const std::string& part : split_path(f.group)) {
      obj = &in.member(*obj, at, part.c_str());
      if (!obj->is_object()) in.fail(JsonFields::join(at, part.c_str()), "expected an object");
      at = JsonFields::join(at, part.c_str());
      sections.insert(at);
    }
    const std::string path = JsonFields::join(f.group, f.key);
    leaves.insert(path);
    const json& leaf = in.member(*obj, f.group, f.key);
    if (!leaf.is_object()) in.fail(path, "expected {\"value\", \"unit\", \"source\"}");
    const double value = in.number(leaf, path, "value");
    for (const char* k : {"unit", "source"})
      if (in.string(leaf, path, k).empty()) in.fail(JsonFields::join(path, k), "must not be empty");
    for (auto it = leaf.begin(); it != leaf.end(); ++it)
      if (it.key() != "value" && it.key() != "unit" && it.key() != "source")
        in.fail(JsonFields::join(path, it.key().c_str()), "unknown field");
    *f.value = value * f.scale;
  }
  check_known(in, doc, "", leaves, sections);
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    // "participant: <field> <what>" → "<file>: <field>: <what>"
    std::string what = e.what();
    const std::string prefix = "participant: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const auto space = what.find(' ');
    in.fail(file_path_of(what.substr(0, space)),
            space == std::string::npos ? "invalid" : what.substr(space + 1));
  }
  return s;
}

ParticipantSettings load_participant_settings(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::runtime_error(path + ": cannot be read");
  return participant_settings_from_json_text(*text, path);
}

json participant_settings_values(const ParticipantSettings& settings) {
  ParticipantSettings copy = settings;
  json out = json::object();
  for (const Field& f : fields(copy)) {
    json* obj = &out;
    for (const std::string& part : split_path(f.group)) obj = &(*obj)[part];
    (*obj)[f.key] = *f.value / f.scale;
  }
  out["group"] = to_string(settings.group);  // whom of the two the settings simulate
  return out;
}

}  // namespace forearm

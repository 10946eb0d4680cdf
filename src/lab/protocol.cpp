#include "lab/protocol.hpp"

#include "common/json_fields.hpp"
#include "lab/protocol_presets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <stdexcept>

namespace forearm::lab {
namespace {

using json = nlohmann::json;

constexpr const char* kFormat = "forearm-protocol";
constexpr int kVersion = 1;

const std::set<std::string> kTopKeys = {
    "format", "version", "name",      "title",   "source", "description", "participant_fields",
    "seed",   "dwell_s", "timeout_s", "break_s", "blocks"};
const std::set<std::string> kBlockKeys = {
    "name", "kind",           "instructions", "task",           "device",
    "runs", "trials_per_run", "dwell_s",      "timeout_s",      "break_s",
    "seed", "long_term_list", "training",     "guided_training"};
const std::set<std::string> kTrainingKeys = {"targets", "radius_deg", "instructions", "schedule"};

std::string optional_string(const JsonFields& f, const json& obj, const std::string& path,
                            const char* key) {
  return obj.contains(key) ? f.string(obj, path, key) : std::string();
}

std::optional<double> optional_number(const JsonFields& f, const json& obj, const std::string& path,
                                      const char* key) {
  if (!obj.contains(key)) return std::nullopt;
  return f.number(obj, path, key);
}

std::optional<int> optional_count(const JsonFields& f, const json& obj, const std::string& path,
                                  const char* key) {
  if (!obj.contains(key)) return std::nullopt;
  const int64_t n = f.integer(obj, path, key);
  if (n < 1 || n > 1000) f.fail(path + "." + key, "must be 1 to 1000, got " + std::to_string(n));
  return int(n);
}

void check_positive(const JsonFields& f, const std::optional<double>& v, const std::string& field) {
  if (v && !(*v > 0)) f.fail(field, "must be > 0, got " + json(*v).dump());
}

std::string one_of(const JsonFields& f, const json& obj, const std::string& path, const char* key,
                   const std::vector<std::string>& accepted) {
  const std::string v = f.string(obj, path, key);
  if (std::find(accepted.begin(), accepted.end(), v) == accepted.end()) {
    std::string names;
    for (const auto& a : accepted) names += (names.empty() ? "" : " | ") + a;
    f.fail(path + "." + key, "'" + v + "' is not one of " + names);
  }
  return v;
}

ProtocolBlock parse_block(const JsonFields& f, const json& j, const std::string& path) {
  if (!j.is_object()) f.fail(path, "expected an object");
  f.reject_unknown(j, path, kBlockKeys);
  ProtocolBlock b;
  b.name = f.string(j, path, "name");
  if (b.name.empty() ||
      b.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos)
    f.fail(path + ".name",
           "'" + b.name + "': use lower-case letters, digits, '-' and '_' (it names a folder)");
  b.kind = one_of(f, j, path, "kind", {"task", "alignment"}) == "task" ? BlockKind::kTask
                                                                       : BlockKind::kAlignment;
  b.instructions = optional_string(f, j, path, "instructions");
  if (b.kind == BlockKind::kAlignment) {
    for (const char* key : {"task", "device", "runs", "trials_per_run", "long_term_list",
                            "training", "guided_training"})
      if (j.contains(key)) f.fail(path + "." + key, "an alignment block has no task options");
    return b;
  }
  b.task = one_of(f, j, path, "task", {"cursor", "prosthesis", "single_dof"});
  b.device = one_of(f, j, path, "device", {"imu", "emg4", "mouse"});
  b.runs = optional_count(f, j, path, "runs");
  b.trials_per_run = optional_count(f, j, path, "trials_per_run");
  b.dwell_s = optional_number(f, j, path, "dwell_s");
  b.timeout_s = optional_number(f, j, path, "timeout_s");
  b.break_s = optional_number(f, j, path, "break_s");
  check_positive(f, b.dwell_s, path + ".dwell_s");
  check_positive(f, b.timeout_s, path + ".timeout_s");
  if (j.contains("seed")) b.seed = f.unsigned_integer(j, path, "seed");
  if (j.contains("long_term_list")) {
    b.long_term_list = one_of(f, j, path, "long_term_list", {"training", "test"});
    if (b.task != "prosthesis")
      f.fail(path + ".long_term_list", "the long-term lists are prosthesis tasks (§5.5.3)");
    if (b.runs || b.trials_per_run)
      f.fail(path + ".runs",
             "a long-term list has its own runs (3 x 15, §5.5.3); shorten with forearm-lab --runs");
  }
  if (j.contains("training")) b.training = f.boolean(j, path, "training");
  if (j.contains("guided_training")) {
    const std::string at = path + ".guided_training";
    const json& g = j["guided_training"];
    if (!g.is_object()) f.fail(at, "expected an object such as {\"targets\": 10}");
    f.reject_unknown(g, at, kTrainingKeys);
    GuidedTraining t;
    if (g.contains("schedule")) {
      t.schedule = one_of(f, g, at, "schedule", {"long-term"});
      if (b.long_term_list != "test")
        f.fail(at + ".schedule",
               "the long-term training list goes before a long-term test "
               "(\"long_term_list\": \"test\")");
      t.targets = 0;
    }
    if (g.contains("targets")) {
      const int64_t n = f.integer(g, at, "targets");
      if (n < 0 || n > 100) f.fail(at + ".targets", "must be 0 to 100, got " + std::to_string(n));
      t.targets = int(n);
    }
    if (g.contains("radius_deg")) {
      t.radius_deg = f.number(g, at, "radius_deg");
      if (!(t.radius_deg > 0 && t.radius_deg <= 90))
        f.fail(at + ".radius_deg", "must be in (0, 90], got " + json(t.radius_deg).dump());
    }
    t.instructions = optional_string(f, g, at, "instructions");
    if (b.training)
      f.fail(at, "a training block (\"training\": true) has no training phase of its own");
    b.guided_training = t;
  }
  return b;
}

}  // namespace

Protocol parse_protocol(const json& doc, const std::string& where) {
  const JsonFields f(where);
  if (!doc.is_object()) f.fail("", "expected a JSON object (a forearm protocol)");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"] != kFormat)
    f.fail("format",
           std::string("expected \"") + kFormat + "\" (is this a forearm protocol file?)");
  if (f.integer(doc, "", "version") != kVersion)
    f.fail("version", fmt::format("this forearm-lab reads version {}, got {}", kVersion,
                                  doc["version"].dump()));
  f.reject_unknown(doc, "", kTopKeys);
  Protocol p;
  p.document = doc;
  p.name = f.string(doc, "", "name");
  p.title = optional_string(f, doc, "", "title");
  p.source = optional_string(f, doc, "", "source");
  p.description = optional_string(f, doc, "", "description");
  if (doc.contains("participant_fields")) {
    const json& fields = doc["participant_fields"];
    if (!fields.is_array()) f.fail("participant_fields", "expected a list of names");
    for (size_t i = 0; i < fields.size(); ++i) {
      if (!fields[i].is_string())
        f.fail(fmt::format("participant_fields[{}]", i), "expected a string");
      p.participant_fields.push_back(fields[i].get<std::string>());
    }
  }
  if (doc.contains("seed")) p.seed = f.unsigned_integer(doc, "", "seed");
  p.dwell_s = optional_number(f, doc, "", "dwell_s");
  p.timeout_s = optional_number(f, doc, "", "timeout_s");
  p.break_s = optional_number(f, doc, "", "break_s");
  check_positive(f, p.dwell_s, "dwell_s");
  check_positive(f, p.timeout_s, "timeout_s");
  const json& blocks = f.member(doc, "", "blocks");
  if (!blocks.is_array() || blocks.empty()) f.fail("blocks", "expected a non-empty list of blocks");
  std::set<std::string> names;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const std::string path = fmt::format("blocks[{}]", i);
    ProtocolBlock b = parse_block(f, blocks[i], path);
    if (!names.insert(b.name).second)
      f.fail(path + ".name", "'" + b.name + "' is used by an earlier block");
    p.blocks.push_back(std::move(b));
  }
  const bool any_task = std::any_of(p.blocks.begin(), p.blocks.end(), [](const ProtocolBlock& b) {
    return b.kind == BlockKind::kTask;
  });
  if (!any_task) f.fail("blocks", "no task block: a protocol runs at least one TAC task");
  return p;
}

std::vector<std::string> protocol_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : detail::protocol_presets()) names.push_back(p.name);
  return names;
}

std::string protocol_preset_text(const std::string& name) {
  for (const auto& p : detail::protocol_presets())
    if (p.name == name) return p.text;
  std::string names;
  for (const auto& n : protocol_preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no protocol preset '" + name + "' (presets: " + names +
                              "; or give the path of a protocol file)");
}

Protocol load_protocol(const std::string& name_or_path) {
  const auto names = protocol_preset_names();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end()) {
    return parse_protocol(json::parse(protocol_preset_text(name_or_path)),
                          "protocol preset " + name_or_path);
  }
  std::ifstream in(name_or_path);
  if (!in) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::runtime_error("protocol '" + name_or_path + "': no such file, and not a preset (" +
                             list + ")");
  }
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(name_or_path + ": not valid JSON (" + e.what() + ")");
  }
  return parse_protocol(doc, name_or_path);
}

std::vector<std::string> task_block_arguments(const Protocol& protocol, const ProtocolBlock& block,
                                              int day, int runs_override, int trials_override) {
  std::vector<std::string> args;
  const uint64_t seed = block.seed.value_or(protocol.seed);
  if (!block.long_term_list.empty()) {
    if (day < 1)
      throw std::invalid_argument("block '" + block.name +
                                  "' runs a long-term list: give the day (--day N)");
    args = {"--long-term-day", std::to_string(day), "--long-term-list", block.long_term_list};
  } else {
    args = {"--task", block.task};
  }
  args.insert(args.end(), {"--seed", std::to_string(seed)});
  const int runs = runs_override > 0 ? runs_override : block.runs.value_or(0);
  const int trials = trials_override > 0 ? trials_override : block.trials_per_run.value_or(0);
  if (runs > 0) args.insert(args.end(), {"--runs", std::to_string(runs)});
  if (trials > 0) args.insert(args.end(), {"--trials-per-run", std::to_string(trials)});
  const auto number = [](double v) { return fmt::format("{}", v); };
  if (const auto d = block.dwell_s ? block.dwell_s : protocol.dwell_s)
    args.insert(args.end(), {"--dwell-s", number(*d)});
  if (const auto t = block.timeout_s ? block.timeout_s : protocol.timeout_s)
    args.insert(args.end(), {"--timeout-s", number(*t)});
  if (const auto b = block.break_s ? block.break_s : protocol.break_s)
    args.insert(args.end(), {"--break-s", number(*b)});
  return args;
}

}  // namespace forearm::lab

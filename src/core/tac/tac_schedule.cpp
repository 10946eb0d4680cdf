#include "tac/tac_schedule.hpp"

#include "common/enum_names.hpp"

#include "common/fnv1a.hpp"
#include "common/json_fields.hpp"
#include "common/text_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>

namespace forearm {

using nlohmann::json;

namespace {

constexpr const char* kFormatName = "forearm-tac-schedule";

// U(a, b) from the top 53 bits: the same numbers on every standard library (see header).
class Uniform {
 public:
  explicit Uniform(uint64_t seed) : rng_(seed) {}
  double operator()(double a, double b) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return a + (b - a) * u;
  }

 private:
  std::mt19937_64 rng_;
};

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

ScheduledTarget peripheral_target(const ScheduleSettings& s, Uniform& uniform) {
  ScheduledTarget t;
  t.kind = TargetKind::kPeripheral;
  t.radius_deg = uniform(s.radius_min_deg, s.radius_max_deg);
  const double distance = uniform(s.distance_min_deg, s.distance_max_deg);
  if (s.task == TacTask::kSingleDof) {
    const double side = uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    t.centre_deg = Vec2(side * distance, 0.0);
  } else {
    const double angle = uniform(0.0, 2.0 * kPi);
    t.centre_deg = Vec2(distance * std::cos(angle), distance * std::sin(angle));
  }
  return t;
}

ScheduledTarget origin_target(const ScheduleSettings& s, Uniform& uniform) {
  ScheduledTarget t;
  t.kind = TargetKind::kOrigin;
  t.radius_deg = uniform(s.radius_min_deg, s.radius_max_deg);
  return t;
}

ScheduledTarget start_configuration(const ScheduleSettings& s, Uniform& uniform) {
  ScheduledTarget t;
  t.kind = TargetKind::kStartConfiguration;
  t.radius_deg = s.tolerance_deg;
  const double distance = uniform(s.distance_min_deg, s.distance_max_deg);
  const double angle = uniform(0.0, 2.0 * kPi);
  t.start_deg = Vec2(distance * std::cos(angle), distance * std::sin(angle));
  return t;
}

json vec_json(const Vec2& v) { return json::array({v.x(), v.y()}); }

json target_json(const ScheduledTarget& t) {
  json j = {{"kind", to_string(t.kind)},
            {"centre_deg", vec_json(t.centre_deg)},
            {"radius_deg", t.radius_deg}};
  if (t.kind == TargetKind::kStartConfiguration) j["start_deg"] = vec_json(t.start_deg);
  return j;
}

// What the id hashes: everything a participant is given, in order, nothing else.
json content_json(const TacSchedule& s) {
  json runs = json::array();
  for (const TacRun& run : s.runs) {
    json targets = json::array();
    for (const ScheduledTarget& t : run.targets) targets.push_back(target_json(t));
    runs.push_back({{"targets", targets}});
  }
  return {{"task", to_string(s.task)},
          {"dwell_s", s.dwell_s},
          {"timeout_s", s.timeout_s},
          {"runs", runs}};
}

json generator_json(const ScheduleSettings& g) {
  return {{"seed", g.seed},
          {"runs", g.runs},
          {"trials_per_run", g.trials_per_run},
          {"origin_after_each", g.origin_after_each},
          {"radius_deg", json::array({g.radius_min_deg, g.radius_max_deg})},
          {"distance_deg", json::array({g.distance_min_deg, g.distance_max_deg})},
          {"tolerance_deg", g.tolerance_deg}};
}

ScheduledTarget read_target(const JsonFields& r, const json& j, const std::string& path,
                            TacTask task) {
  ScheduledTarget t;
  const std::string kind_path = JsonFields::join(path, "kind");
  t.kind = r.parsed(kind_path, [&] { return parse_target_kind(r.string(j, path, "kind")); });
  t.centre_deg = r.vec2(j, path, "centre_deg");
  t.radius_deg = r.positive(j, path, "radius_deg");
  const bool prosthesis = task == TacTask::kProsthesis;
  if (prosthesis != (t.kind == TargetKind::kStartConfiguration))
    r.fail(kind_path, std::string("\"") + to_string(t.kind) + "\" does not belong to a " +
                          to_string(task) + " schedule");
  if (prosthesis) t.start_deg = r.vec2(j, path, "start_deg");
  if (t.kind == TargetKind::kOrigin && t.centre_deg != Vec2::Zero())
    r.fail(JsonFields::join(path, "centre_deg"), "an origin target must be at [0, 0]");
  return t;
}

ScheduleSettings read_generator(const JsonFields& r, const json& j, const std::string& path,
                                const TacSchedule& s) {
  ScheduleSettings g;
  g.task = s.task;
  g.name = s.name;
  g.dwell_s = s.dwell_s;
  g.timeout_s = s.timeout_s;
  g.seed = r.unsigned_integer(j, path, "seed");
  g.runs = static_cast<int>(r.integer(j, path, "runs"));
  g.trials_per_run = static_cast<int>(r.integer(j, path, "trials_per_run"));
  g.origin_after_each = r.boolean(j, path, "origin_after_each");
  const Vec2 radius = r.vec2(j, path, "radius_deg");
  const Vec2 distance = r.vec2(j, path, "distance_deg");
  g.radius_min_deg = radius.x();
  g.radius_max_deg = radius.y();
  g.distance_min_deg = distance.x();
  g.distance_max_deg = distance.y();
  g.tolerance_deg = r.positive(j, path, "tolerance_deg");
  return g;
}

}  // namespace

constexpr EnumNames<TacTask, 3> kTacTaskNames{{{TacTask::kCursor, "cursor"},
                                               {TacTask::kProsthesis, "prosthesis"},
                                               {TacTask::kSingleDof, "single_dof"}}};

const char* to_string(TacTask task) { return enum_name(kTacTaskNames, task); }

constexpr EnumNames<TargetKind, 3> kTargetKindNames{
    {{TargetKind::kPeripheral, "peripheral"},
     {TargetKind::kOrigin, "origin"},
     {TargetKind::kStartConfiguration, "start_configuration"}}};

const char* to_string(TargetKind kind) { return enum_name(kTargetKindNames, kind); }

TacTask parse_tac_task(const std::string& name) {
  if (const std::optional<TacTask> t = enum_from_name(kTacTaskNames, name)) return *t;
  throw std::invalid_argument("unknown task \"" + name +
                              "\" (known: " + enum_name_list(kTacTaskNames) + ")");
}

TargetKind parse_target_kind(const std::string& name) {
  if (const std::optional<TargetKind> k = enum_from_name(kTargetKindNames, name)) return *k;
  throw std::invalid_argument("unknown target kind \"" + name +
                              "\" (known: " + enum_name_list(kTargetKindNames) + ")");
}

ScheduleSettings cursor_preset(uint64_t seed) {
  ScheduleSettings s;
  s.task = TacTask::kCursor;
  s.name = "cursor-table5.1";
  s.seed = seed;
  return s;
}

ScheduleSettings prosthesis_preset(uint64_t seed) {
  ScheduleSettings s;
  s.task = TacTask::kProsthesis;
  s.name = "prosthesis-table5.1";
  s.seed = seed;
  s.trials_per_run = 20;
  s.origin_after_each = false;
  return s;
}

ScheduleSettings single_dof_preset(uint64_t seed) {
  ScheduleSettings s = cursor_preset(seed);
  s.task = TacTask::kSingleDof;
  s.name = "single-dof-5.5.2";
  return s;
}

void validate(const ScheduleSettings& s) {
  auto bad = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("schedule settings: " + field + ": " + what);
  };
  if (s.runs < 1) bad("runs", "must be ≥ 1");
  if (s.trials_per_run < 1) bad("trials_per_run", "must be ≥ 1");
  const bool interleaved = s.origin_after_each && s.task != TacTask::kProsthesis;
  if (interleaved && s.trials_per_run % 2 != 0)
    bad("trials_per_run", "must be even when every target is followed by an origin target");
  if (!(s.radius_min_deg > 0 && s.radius_min_deg <= s.radius_max_deg))
    bad("radius_deg", "need 0 < min ≤ max");
  if (!(s.distance_min_deg > 0 && s.distance_min_deg <= s.distance_max_deg))
    bad("distance_deg", "need 0 < min ≤ max");
  if (!(s.tolerance_deg > 0)) bad("tolerance_deg", "must be > 0");
  if (!(s.dwell_s > 0)) bad("dwell_s", "must be > 0");
  if (!(s.timeout_s > s.dwell_s)) bad("timeout_s", "must be longer than the dwell");
}

TacSchedule generate_schedule(const ScheduleSettings& s) {
  validate(s);
  TacSchedule out;
  out.task = s.task;
  out.name = s.name;
  out.dwell_s = s.dwell_s;
  out.timeout_s = s.timeout_s;
  out.has_generator = true;
  out.generator = s;
  Uniform uniform(s.seed);
  for (int r = 0; r < s.runs; ++r) {
    TacRun run;
    for (int i = 0; i < s.trials_per_run; ++i) {
      if (s.task == TacTask::kProsthesis)
        run.targets.push_back(start_configuration(s, uniform));
      else if (s.origin_after_each && i % 2 == 1)
        run.targets.push_back(origin_target(s, uniform));
      else
        run.targets.push_back(peripheral_target(s, uniform));
    }
    out.runs.push_back(std::move(run));
  }
  return out;
}

LongTermDay long_term_day(uint64_t seed, int day) {
  if (day < 1)
    throw std::invalid_argument("long-term day: must be ≥ 1, got " + std::to_string(day));
  LongTermDay out;
  out.day = day;
  auto list = [&](int which, const char* label) {
    ScheduleSettings s =
        prosthesis_preset(splitmix64(seed ^ splitmix64(uint64_t(day) * 2 + which)));
    s.trials_per_run = 15;
    s.name = "long-term-day" + std::to_string(day) + "-" + label;
    return generate_schedule(s);
  };
  out.training = list(0, "training");
  out.test = list(1, "test");
  return out;
}

std::vector<LongTermDay> long_term_protocol(uint64_t seed, int days) {
  std::vector<LongTermDay> out;
  for (int d = 1; d <= days; ++d) out.push_back(long_term_day(seed, d));
  return out;
}

std::string schedule_id(const TacSchedule& schedule) {
  // FNV-1a: tiny, stable and enough to tell lists apart (it is an id, not a signature).
  const uint64_t h = fnv1a64(content_json(schedule).dump());
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string schedule_to_json_text(const TacSchedule& s) {
  json j = content_json(s);
  j["format"] = kFormatName;
  j["version"] = TacSchedule::kFormatVersion;
  j["id"] = schedule_id(s);
  j["name"] = s.name;
  if (s.has_generator) j["generator"] = generator_json(s.generator);
  return j.dump(1);
}

TacSchedule schedule_from_json_text(const std::string& text, const std::string& source) {
  const JsonFields r(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    r.fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) r.fail("", "expected a JSON object");
  const std::string format = r.string(j, "", "format");
  if (format != kFormatName) r.fail("format", "\"" + format + "\" is not " + kFormatName);
  const int64_t version = r.integer(j, "", "version");
  if (version < 1 || version > TacSchedule::kFormatVersion)
    r.fail("version", std::to_string(version) + " is not supported (this build reads 1.." +
                          std::to_string(TacSchedule::kFormatVersion) + ")");

  TacSchedule s;
  s.task = r.parsed("task", [&] { return parse_tac_task(r.string(j, "", "task")); });
  if (j.contains("name")) s.name = r.string(j, "", "name");
  s.dwell_s = r.positive(j, "", "dwell_s");
  s.timeout_s = r.positive(j, "", "timeout_s");
  if (!(s.timeout_s > s.dwell_s)) r.fail("timeout_s", "must be longer than dwell_s");
  const json& runs = r.array(j, "", "runs");
  if (runs.empty()) r.fail("runs", "no runs");
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string run_path = JsonFields::index("runs", i);
    const json& targets = r.array(runs[i], run_path, "targets");
    const std::string targets_path = JsonFields::join(run_path, "targets");
    if (targets.empty()) r.fail(targets_path, "no targets");
    TacRun run;
    for (size_t k = 0; k < targets.size(); ++k)
      run.targets.push_back(read_target(r, targets[k], JsonFields::index(targets_path, k), s.task));
    s.runs.push_back(std::move(run));
  }
  if (j.contains("generator")) {
    s.has_generator = true;
    s.generator = read_generator(r, j["generator"], "generator", s);
  }
  if (j.contains("id")) {
    const std::string stored = r.string(j, "", "id");
    const std::string actual = schedule_id(s);
    if (stored != actual)
      r.fail("id", "stored " + stored + " but the content hashes to " + actual +
                       " (the list was edited; remove \"id\" to accept the edit)");
  }
  return s;
}

void save_schedule(const TacSchedule& schedule, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << schedule_to_json_text(schedule) << '\n';
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

TacSchedule load_schedule(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::runtime_error(path + ": cannot open");
  return schedule_from_json_text(*text, path);
}

}  // namespace forearm

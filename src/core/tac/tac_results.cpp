#include "tac/tac_results.hpp"

#include "common/atomic_file.hpp"
#include "common/json_fields.hpp"
#include "common/text_file.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace forearm {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormatName = "forearm-tac-results";

std::string fmt_double(double x) {
  if (std::isnan(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// RFC 4180 quoting, only where needed (ids are typed by people).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void flush_or_throw(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::ofstream open_or_throw(const std::string& path, std::ios::openmode mode = std::ios::out) {
  std::ofstream out(path, mode);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out = open_or_throw(path);
  out << text;
  flush_or_throw(out, path);
}

json vec_json(const Vec2& v) { return json::array({v.x(), v.y()}); }

json event_json(const TrialEvent& e, int64_t shown_utime) {
  return {{"type", to_string(e.type)},
          {"utime", e.utime},
          {"t_s", static_cast<double>(e.utime - shown_utime) * 1e-6},  // for people; not read back
          {"sample", e.sample},
          {"phi_rad", vec_json(e.phi_rad)}};
}

json session_json(const TacSessionInfo& info) {
  return {{"session_id", info.session_id},
          {"participant_id", info.participant_id},
          {"group", info.group},
          {"device", info.device}};
}

json trial_json(const TacTrialRecord& r, const TacSessionInfo& info, TacTask task,
                const std::string& schedule_id) {
  json events = json::array();
  for (const TrialEvent& e : r.events) events.push_back(event_json(e, r.shown_utime));
  json j = session_json(info);
  j["type"] = "trial";
  j["task"] = to_string(task);
  j["schedule_id"] = schedule_id;
  j["run"] = r.run;
  j["trial"] = r.trial;
  j["kind"] = to_string(r.target.kind);
  j["centre_deg"] = vec_json(r.target.centre_deg);
  j["radius_deg"] = r.target.radius_deg;
  j["start_deg"] = vec_json(r.target.start_deg);
  j["outcome"] = to_string(r.outcome);
  // NaN is written as null by nlohmann-json: "undefined" in the metrics definition.
  j["completion_time_s"] = r.metrics.completion_time_s;
  j["path_efficiency"] = r.metrics.path_efficiency;
  j["overshoots"] = r.metrics.overshoots;
  j["shortest_rad"] = r.metrics.shortest;
  j["travelled_rad"] = r.metrics.travelled;
  j["s0_sample"] = r.metrics.s0;
  j["s1_sample"] = r.metrics.s1;
  j["shown_utime"] = r.shown_utime;
  j["events"] = events;
  j["samples"] = r.trajectory.size();
  j["trajectory"] = trajectory_file_name(r.run, r.trial);
  j["metrics_version"] = kTacMetricsVersion;
  return j;
}

const char* kCsvHeader =
    "session_id,participant_id,group,device,task,schedule_id,run,trial,kind,target_phi1_deg,"
    "target_phi2_deg,radius_deg,start_phi1_deg,start_phi2_deg,outcome,completion_time_s,"
    "path_efficiency,overshoots,shortest_rad,travelled_rad,t_start_s,t_first_movement_s,"
    "t_final_entry_s,t_end_s,shown_utime,samples,trajectory,metrics_version";

std::string trial_csv(const TacTrialRecord& r, const TacSessionInfo& info, TacTask task,
                      const std::string& schedule_id) {
  std::ostringstream o;
  o << csv_field(info.session_id) << ',' << csv_field(info.participant_id) << ','
    << csv_field(info.group) << ',' << csv_field(info.device) << ',' << to_string(task) << ','
    << schedule_id << ',' << r.run << ',' << r.trial << ',' << to_string(r.target.kind) << ','
    << fmt_double(r.target.centre_deg.x()) << ',' << fmt_double(r.target.centre_deg.y()) << ','
    << fmt_double(r.target.radius_deg) << ',' << fmt_double(r.target.start_deg.x()) << ','
    << fmt_double(r.target.start_deg.y()) << ',' << to_string(r.outcome) << ','
    << fmt_double(r.metrics.completion_time_s) << ',' << fmt_double(r.metrics.path_efficiency)
    << ',' << r.metrics.overshoots << ',' << fmt_double(r.metrics.shortest) << ','
    << fmt_double(r.metrics.travelled) << ',' << fmt_double(event_time_s(r, TrialEventType::kStart))
    << ',' << fmt_double(event_time_s(r, TrialEventType::kFirstMovement)) << ','
    << fmt_double(final_entry_time_s(r)) << ',' << fmt_double(end_time_s(r)) << ',' << r.shown_utime
    << ',' << r.trajectory.size() << ',' << trajectory_file_name(r.run, r.trial) << ','
    << kTacMetricsVersion << '\n';
  return o.str();
}

json throughput_json(const Throughput& t) {
  return {{"trials", t.trials},
          {"id_nominal_bits", t.id_nominal_bits},
          {"throughput_nominal_bit_s", t.throughput_nominal},
          {"we", t.we},
          {"de", t.de},
          {"id_effective_bits", t.id_effective_bits},
          {"throughput_effective_bit_s", t.throughput_effective},
          {"conditions", t.conditions},
          {"conditions_effective", t.conditions_effective},
          {"throughput_effective_pooled_bit_s", t.throughput_effective_pooled},
          {"mean_movement_time_s", t.mean_movement_time_s}};
}

json summary_json(const RunSummary& s) {
  return {{"run", s.run},
          {"trials", s.trials},
          {"successes", s.successes},
          {"timeouts", s.timeouts},
          {"aborted", s.aborted},
          {"overshoots", s.overshoots},
          {"completion_rate", s.completion_rate},
          {"overshoot_rate", s.overshoot_rate},
          {"mean_completion_time_s", s.mean_completion_time_s},
          {"mean_path_efficiency", s.mean_path_efficiency},
          {"throughput", throughput_json(s.throughput)}};
}

void write_trajectory(const std::string& path, const Trajectory& t) {
  std::ofstream out = open_or_throw(path);
  out << "utime,phi1_rad,phi2_rad\n";
  char buf[96];
  for (const TrajectorySample& s : t) {
    std::snprintf(buf, sizeof buf, "%" PRId64 ",%.17g,%.17g\n", s.utime, s.phi_rad.x(),
                  s.phi_rad.y());
    out << buf;
  }
  flush_or_throw(out, path);
}

Trajectory read_trajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != "utime,phi1_rad,phi2_rad")
    throw std::runtime_error(path + ":1: expected the header utime,phi1_rad,phi2_rad");
  Trajectory t;
  for (int64_t n = 2; std::getline(in, line); ++n) {
    TrajectorySample s;
    double x = 0, y = 0;
    int consumed = 0;
    if (std::sscanf(line.c_str(), "%" SCNd64 ",%lf,%lf%n", &s.utime, &x, &y, &consumed) != 3 ||
        consumed != static_cast<int>(line.size()))
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": expected utime,phi1_rad,phi2_rad, got \"" + line + "\"");
    s.phi_rad = Vec2(x, y);
    t.push_back(s);
  }
  return t;
}

TacTrialRecord read_trial(const JsonFields& r, const json& j) {
  TacTrialRecord t;
  t.run = static_cast<int>(r.integer(j, "", "run"));
  t.trial = static_cast<int>(r.integer(j, "", "trial"));
  t.target.kind = r.parsed("kind", [&] { return parse_target_kind(r.string(j, "", "kind")); });
  t.target.centre_deg = r.vec2(j, "", "centre_deg");
  t.target.radius_deg = r.positive(j, "", "radius_deg");
  t.target.start_deg = r.vec2(j, "", "start_deg");
  const std::string outcome = r.string(j, "", "outcome");
  if (outcome == "success")
    t.outcome = TrialPhase::kSuccess;
  else if (outcome == "timeout")
    t.outcome = TrialPhase::kTimeout;
  else if (outcome == "aborted")
    t.outcome = TrialPhase::kAborted;
  else
    r.fail("outcome", "\"" + outcome + "\" is not success, timeout or aborted");
  t.metrics.completion_time_s = r.number_or_nan(j, "", "completion_time_s");
  t.metrics.path_efficiency = r.number_or_nan(j, "", "path_efficiency");
  t.metrics.overshoots = static_cast<int>(r.integer(j, "", "overshoots"));
  t.metrics.shortest = r.number_or_nan(j, "", "shortest_rad");
  t.metrics.travelled = r.number_or_nan(j, "", "travelled_rad");
  t.metrics.s0 = r.integer(j, "", "s0_sample");
  t.metrics.s1 = r.integer(j, "", "s1_sample");
  t.shown_utime = r.integer(j, "", "shown_utime");
  const json& events = r.array(j, "", "events");
  for (size_t i = 0; i < events.size(); ++i) {
    const std::string p = JsonFields::index("events", i);
    TrialEvent e;
    e.type = r.parsed(p + ".type",
                      [&] { return parse_trial_event_type(r.string(events[i], p, "type")); });
    e.utime = r.integer(events[i], p, "utime");
    e.sample = r.integer(events[i], p, "sample");
    e.phi_rad = r.vec2(events[i], p, "phi_rad");
    t.events.push_back(e);
  }
  return t;
}

const TrialEvent* find_event(const TacTrialRecord& r, TrialEventType type) {
  for (const TrialEvent& e : r.events)
    if (e.type == type) return &e;
  return nullptr;
}

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

std::string trajectory_file_name(int run, int trial) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "trajectories/run%d_trial%02d.csv", run, trial);
  return buf;
}

TacResultsWriter::TacResultsWriter(const std::string& dir, const TacSessionInfo& info,
                                   const TacSchedule& schedule, const MetricsSettings& metrics)
    : dir_(dir),
      info_(info),
      schedule_id_(schedule_id(schedule)),
      task_(schedule.task),
      metrics_(metrics) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "trajectories", ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the session folder: " + ec.message());
  const std::string jsonl_path = dir + "/trials.jsonl";
  if (fs::exists(jsonl_path))
    throw std::runtime_error(jsonl_path +
                             ": already exists; results are never overwritten (use a new folder)");

  save_schedule(schedule, dir + "/schedule.json");
  const json definition = metrics_definition(metrics);
  write_file(dir + "/metrics.json", definition.dump(1) + "\n");

  jsonl_ = open_or_throw(jsonl_path);
  json header = {{"type", "session"},
                 {"format", kFormatName},
                 {"version", kTacResultsVersion},
                 {"session", session_json(info)},
                 {"task", to_string(schedule.task)},
                 {"schedule_id", schedule_id_},
                 {"schedule_file", "schedule.json"},
                 {"metrics", definition}};
  jsonl_ << header.dump() << '\n';
  flush_or_throw(jsonl_, jsonl_path);

  const std::string csv_path = dir + "/trials.csv";
  csv_ = open_or_throw(csv_path);
  csv_ << "# " << kFormatName << ' ' << kTacResultsVersion << "; metrics: " << definition.dump()
       << '\n'
       << kCsvHeader << '\n';
  flush_or_throw(csv_, csv_path);
  write_summary();
}

TacResultsWriter::~TacResultsWriter() = default;

void TacResultsWriter::append(const TacTrialRecord& record) {
  write_trajectory(dir_ + "/" + trajectory_file_name(record.run, record.trial), record.trajectory);
  jsonl_ << trial_json(record, info_, task_, schedule_id_).dump() << '\n';
  flush_or_throw(jsonl_, dir_ + "/trials.jsonl");
  csv_ << trial_csv(record, info_, task_, schedule_id_);
  flush_or_throw(csv_, dir_ + "/trials.csv");
  records_.push_back(record);
  write_summary();
}

void TacResultsWriter::write_summary() {
  json runs = json::array();
  for (const RunSummary& s : summarize_runs(records_)) runs.push_back(summary_json(s));
  const json j = {{"format", "forearm-tac-summary"},      {"version", kTacResultsVersion},
                  {"session", session_json(info_)},       {"task", to_string(task_)},
                  {"schedule_id", schedule_id_},          {"metrics_version", kTacMetricsVersion},
                  {"note", "run 0 is all runs together"}, {"runs", runs}};
  // Write-then-rename: a crash leaves the previous summary, never half of one.
  write_file_atomically(dir_ + "/summary.json", j.dump(1) + "\n");
}

TacTrainingWriter::TacTrainingWriter(const std::string& dir, const TacSessionInfo& info,
                                     TacTask task)
    : dir_(dir + "/training"), info_(info), task_(task) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "trajectories", ec);
  if (ec) throw std::runtime_error(dir_ + ": cannot create the training folder: " + ec.message());
  const std::string path = dir_ + "/targets.jsonl";
  jsonl_ = open_or_throw(path);
  const json header = {{"type", "training"},
                       {"training", true},
                       {"format", "forearm-tac-training"},
                       {"version", kTacResultsVersion},
                       {"session", session_json(info)},
                       {"task", to_string(task)},
                       {"note", "training (thesis 6.3.1): not part of the results"}};
  jsonl_ << header.dump() << '\n';
  flush_or_throw(jsonl_, path);
}

void TacTrainingWriter::append(const TacTrialRecord& record) {
  write_trajectory(dir_ + "/" + trajectory_file_name(record.run, record.trial), record.trajectory);
  json j = trial_json(record, info_, task_, "training");
  j["type"] = "training_target";
  j["training"] = true;
  jsonl_ << j.dump() << '\n';
  flush_or_throw(jsonl_, dir_ + "/targets.jsonl");
}

void TacTrainingWriter::finish(const TrainingTally& t) {
  const json j = {{"format", "forearm-tac-training"},
                  {"version", kTacResultsVersion},
                  {"training", true},
                  {"session", session_json(info_)},
                  {"task", to_string(task_)},
                  {"targets_placed", t.placed},
                  {"reached", t.reached},
                  {"timeouts", t.timeouts},
                  {"aborted", t.aborted},
                  {"duration_s", t.duration_s()},
                  {"began_utime", t.began_utime},
                  {"ended_utime", t.ended_utime}};
  write_file_atomically(dir_ + "/training.json", j.dump(1) + "\n");
}

TacSessionData read_tac_session(const std::string& dir) {
  TacSessionData out;
  out.schedule = load_schedule(dir + "/schedule.json");
  const std::string path = dir + "/trials.jsonl";
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::runtime_error(path + ": cannot open");
  const std::string& all = *text;

  size_t pos = 0;
  for (int64_t n = 1; pos < all.size(); ++n) {
    const size_t nl = all.find('\n', pos);
    const std::string where = path + ":" + std::to_string(n);
    if (nl == std::string::npos) {
      // A line without its newline is one the writer did not finish (killed mid-write).
      out.warnings.push_back(where +
                             ": incomplete last line skipped (the session ended while writing it)");
      break;
    }
    const std::string line = all.substr(pos, nl - pos);
    pos = nl + 1;
    const JsonFields r(where);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      r.fail("", std::string("not valid JSON: ") + e.what());
    }
    const std::string type = r.string(j, "", "type");
    if (n == 1) {
      if (type != "session")
        r.fail("type", "the first line must be the session header, got \"" + type + "\"");
      if (r.string(j, "", "format") != kFormatName)
        r.fail("format", std::string("expected ") + kFormatName);
      const int64_t version = r.integer(j, "", "version");
      if (version < 1 || version > kTacResultsVersion)
        r.fail("version", std::to_string(version) + " is not supported (this build reads 1.." +
                              std::to_string(kTacResultsVersion) + ")");
      const json& s = r.member(j, "", "session");
      out.info.session_id = r.string(s, "session", "session_id");
      out.info.participant_id = r.string(s, "session", "participant_id");
      out.info.group = r.string(s, "session", "group");
      out.info.device = r.string(s, "session", "device");
      const std::string id = r.string(j, "", "schedule_id");
      if (id != schedule_id(out.schedule))
        r.fail("schedule_id",
               id + " is not the id of schedule.json (" + schedule_id(out.schedule) + ")");
      const json& m = r.member(j, "", "metrics");
      out.metrics_version = r.string(m, "metrics", "version");
      out.metrics.first_movement_deg = r.number(r.member(m, "metrics", "first_movement"),
                                                "metrics.first_movement", "threshold_deg");
      // A file without the rule was written under the free one: the participant's click toggled.
      out.metrics.clutch = ClutchRule::kFree;
      if (m.contains("clutch")) {
        const std::string rule =
            r.string(r.member(m, "metrics", "clutch"), "metrics.clutch", "rule");
        out.metrics.clutch =
            r.parsed("metrics.clutch.rule", [&] { return parse_clutch_rule(rule); });
      }
      continue;
    }
    if (type != "trial") r.fail("type", "expected \"trial\", got \"" + type + "\"");
    TacTrialRecord t = read_trial(r, j);
    t.trajectory = read_trajectory(dir + "/" + trajectory_file_name(t.run, t.trial));
    if (static_cast<int64_t>(t.trajectory.size()) != r.integer(j, "", "samples"))
      r.fail("samples", "the line says " + std::to_string(r.integer(j, "", "samples")) + " but " +
                            trajectory_file_name(t.run, t.trial) + " has " +
                            std::to_string(t.trajectory.size()));
    out.trials.push_back(std::move(t));
  }
  if (out.metrics_version.empty()) throw std::runtime_error(path + ": no session header");
  return out;
}

std::vector<TacTrialRecord> recompute_tac_session(const TacSessionData& session) {
  std::vector<TacTrialRecord> out;
  const TrialConfig config = trial_config(session.schedule, session.metrics);
  for (const TacTrialRecord& rec : session.trials) {
    const std::string name =
        "run " + std::to_string(rec.run) + " trial " + std::to_string(rec.trial);
    if (rec.run < 1 || rec.run > static_cast<int>(session.schedule.runs.size()) || rec.trial < 1 ||
        rec.trial > static_cast<int>(session.schedule.runs[rec.run - 1].targets.size()))
      throw std::runtime_error(name + ": not in the schedule");
    const ScheduledTarget& scheduled = session.schedule.runs[rec.run - 1].targets[rec.trial - 1];
    if (scheduled.kind != rec.target.kind || scheduled.centre_deg != rec.target.centre_deg ||
        scheduled.radius_deg != rec.target.radius_deg ||
        scheduled.start_deg != rec.target.start_deg)
      throw std::runtime_error(name + ": its target differs from the schedule's");
    const TrialTarget target = trial_target(scheduled);

    const TrialEvent* start = find_event(rec, TrialEventType::kStart);
    TrialState st = trial_begin(rec.shown_utime);
    for (size_t i = 0; i < rec.trajectory.size(); ++i) {
      TrialInput in;
      in.utime = rec.trajectory[i].utime;
      in.phi_rad = rec.trajectory[i].phi_rad;
      in.start = start && start->sample == static_cast<int64_t>(i);
      trial_step(st, target, config, in);
    }
    if (const TrialEvent* abort = find_event(rec, TrialEventType::kAborted))
      trial_abort(st, abort->utime);
    if (!trial_finished(st))
      throw std::runtime_error(name + ": its trajectory does not end the trial");
    out.push_back(make_trial_record(rec.run, rec.trial, scheduled, st, config));
  }
  return out;
}

std::vector<std::string> compare_trial_records(const TacTrialRecord& a, const TacTrialRecord& b) {
  std::vector<std::string> d;
  const std::string name =
      "run " + std::to_string(a.run) + " trial " + std::to_string(a.trial) + ": ";
  auto num = [&](const char* field, double x, double y) {
    if (!same(x, y)) d.push_back(name + field + " " + fmt_double(x) + " != " + fmt_double(y));
  };
  auto integer = [&](const char* field, int64_t x, int64_t y) {
    if (x != y) d.push_back(name + field + " " + std::to_string(x) + " != " + std::to_string(y));
  };
  integer("run", a.run, b.run);
  integer("trial", a.trial, b.trial);
  if (a.outcome != b.outcome)
    d.push_back(name + "outcome " + to_string(a.outcome) + " != " + to_string(b.outcome));
  integer("shown_utime", a.shown_utime, b.shown_utime);
  num("completion_time_s", a.metrics.completion_time_s, b.metrics.completion_time_s);
  num("path_efficiency", a.metrics.path_efficiency, b.metrics.path_efficiency);
  num("shortest", a.metrics.shortest, b.metrics.shortest);
  num("travelled", a.metrics.travelled, b.metrics.travelled);
  integer("overshoots", a.metrics.overshoots, b.metrics.overshoots);
  integer("s0", a.metrics.s0, b.metrics.s0);
  integer("s1", a.metrics.s1, b.metrics.s1);
  integer("samples", static_cast<int64_t>(a.trajectory.size()),
          static_cast<int64_t>(b.trajectory.size()));
  integer("events", static_cast<int64_t>(a.events.size()), static_cast<int64_t>(b.events.size()));
  for (size_t i = 0; i < std::min(a.events.size(), b.events.size()); ++i) {
    const TrialEvent& x = a.events[i];
    const TrialEvent& y = b.events[i];
    if (x.type != y.type || x.utime != y.utime || x.sample != y.sample ||
        !same(x.phi_rad.x(), y.phi_rad.x()) || !same(x.phi_rad.y(), y.phi_rad.y()))
      d.push_back(name + "event " + std::to_string(i) + " (" + to_string(x.type) + ") differs");
  }
  return d;
}

}  // namespace forearm

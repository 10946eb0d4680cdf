#include "lab/manifest.hpp"

#include "bus/clock.hpp"
#include "lab/json_file.hpp"
#include "lab/supervisor.hpp"
#include "lsl_out/stream_names.hpp"

#include <cstdlib>

namespace fs = std::filesystem;

namespace forearm::lab {

nlohmann::json block_record(const BlockPlan& plan, const std::string& state) {
  const ProtocolBlock& b = plan.block;
  nlohmann::json r = {{"name", b.name}, {"folder", plan.folder}, {"state", state}};
  if (b.kind == BlockKind::kAlignment) {
    r["kind"] = "alignment";
  } else {
    r["kind"] = "task";
    r["task"] = b.task;
    r["device"] = b.device;
    r["training"] = b.training;
    if (b.guided_training)
      r["guided_training"] = {{"planned_targets", b.guided_training->targets},
                              {"schedule", b.guided_training->schedule},
                              {"radius_deg", b.guided_training->radius_deg},
                              {"results", (fs::path("tac") / plan.folder / "training").string()}};
    r["results"] = (fs::path("tac") / plan.folder).string();
    r["task_args"] = plan.task_args;
  }
  return r;
}

Manifest::Manifest(LabSettings settings, std::string source_version, bool headless, fs::path dir)
    : s_(std::move(settings)),
      source_version_(std::move(source_version)),
      headless_(headless),
      dir_(std::move(dir)) {}

void Manifest::plan(const std::vector<BlockPlan>& plans) {
  if (!s_.protocol) return;
  for (const BlockPlan& p : plans) blocks_.push_back(block_record(p, "to do"));
}

void Manifest::block_started(size_t i) {
  current_block_ = int(i);
  if (!s_.protocol) return;
  blocks_[i]["state"] = "running";
  blocks_[i]["started"] = bus::local_time_text("%Y-%m-%dT%H:%M:%S");
}

void Manifest::block_ended(size_t i, const BlockPlan& plan, const std::string& outcome,
                           const nlohmann::json& block_source, const nlohmann::json& alignment) {
  if (!s_.protocol) return;
  nlohmann::json& r = blocks_[i];
  r["state"] = "done";
  r["outcome"] = outcome;
  r["ended"] = bus::local_time_text("%Y-%m-%dT%H:%M:%S");
  r["source"] = block_source;
  if (const nlohmann::json l = read_json(latency_file(dir_, plan)); !l.is_null()) r["latency"] = l;
  if (plan.block.kind == BlockKind::kAlignment && outcome == "accepted") r["alignment"] = alignment;
  // The training phase before the test (forearm-task --training): that it took place, how many
  // targets, how long; its trials are not in the results summary.
  if (const nlohmann::json t = read_json(results_dir(dir_, plan) / "training" / "training.json");
      !t.is_null() && r.contains("guided_training")) {
    for (const char* key : {"targets_placed", "reached", "timeouts", "aborted", "duration_s"})
      r["guided_training"][key] = t.value(key, nlohmann::json());
    r["guided_training"]["took_place"] = true;
  }
  if (const nlohmann::json t = read_json(results_dir(dir_, plan) / "summary.json");
      t.contains("runs")) {
    for (const auto& run : t["runs"])
      if (run.value("run", -1) == 0) r["results_summary"] = run;  // run 0: all runs together
  }
}

void Manifest::node_stopped(const std::string& name, const std::string& command_line,
                            const std::string& exit) {
  nlohmann::json& nodes = (s_.protocol && !session_node(name) && current_block_ >= 0)
                              ? blocks_[current_block_]["nodes"]
                              : nodes_;
  nlohmann::json& r = nodes[name];
  r["command"] = command_line;
  r["exit"] = exit;
}

void Manifest::restarted(const std::string& node, const std::string& status,
                         const std::string& block, int restart) {
  restarts_.push_back({{"node", node},
                       {"status", status},
                       {"time", bus::local_time_text("%Y-%m-%dT%H:%M:%S")},
                       {"block", block},
                       {"restart", restart}});
}

nlohmann::json Manifest::document(const std::string& outcome, const std::string& log_state,
                                  const ManifestMoment& now) {
  nlohmann::json j;
  j["forearm_version"] = "0.1.0";
  j["source_version"] = source_version_;
  j["label"] = s_.label;
  j["outcome"] = outcome;
  j["log"] = {{"file", "session.lcmlog"}, {"state", log_state}};
  j["lcm_url"] = s_.bus.lcm_url;
  j["channel_prefix"] = s_.bus.channel_prefix;
  if (s_.protocol) {
    j["protocol"] = {{"name", s_.protocol->name},
                     {"title", s_.protocol->title},
                     {"source", s_.protocol->source},
                     {"file", "protocol.json"},
                     {"day", s_.day},
                     {"seed", s_.protocol->seed},
                     {"runs_override", s_.runs_override},
                     {"trials_per_run_override", s_.trials_override},
                     {"shortened", s_.runs_override > 0 || s_.trials_override > 0},
                     {"training", s_.training}};
    j["run"] = {{"simulated_participant", s_.simulated_participant},
                {"participant_args", s_.participant_args},
                {"acquire_args", s_.acquire_args},
                {"rate_hz", s_.rate_hz},
                {"q_sb_wxyz", s_.q_sb},
                {"integrator", s_.filter},
                {"headless", headless_},
                {"results", "tac/"}};
  } else if (s_.task.empty()) {
    j["run"] = {{"source", "sim"},         {"motion", "demo"},        {"rate_hz", s_.rate_hz},
                {"motion_s", s_.motion_s}, {"rest_s", s_.rest_s},     {"q_sb_wxyz", s_.q_sb},
                {"integrator", s_.filter}, {"activate", s_.activate}, {"headless", headless_}};
  } else {
    j["run"] = {{"task", s_.task},
                {"device", s_.device},
                {"task_args", s_.task_args},
                {"simulated_participant", s_.simulated_participant},
                {"participant_args", s_.participant_args},
                {"acquire_args", s_.acquire_args},
                {"rate_hz", s_.rate_hz},
                {"q_sb_wxyz", s_.q_sb},
                {"integrator", s_.filter},
                {"headless", headless_},
                {"results", "tac/"}};
  }
  if (!s_.calibration_file.empty()) j["calibration_file"] = s_.calibration_file;
  if (s_.lsl_out) {
    const lsl_out::StreamNames n =
        lsl_out::stream_names(s_.bus.channel_prefix, lsl_out::this_host());
    nlohmann::json streams = nlohmann::json::array();
    for (const lsl_out::StreamName* one : {&n.setpoints, &n.orientation, &n.markers})
      streams.push_back({{"name", one->name}, {"type", one->type}, {"source_id", one->source_id}});
    j["lsl_out"] = {{"streams", streams},
                    {"lslapicfg", std::getenv("LSLAPICFG") ? std::getenv("LSLAPICFG") : ""}};
  }
  if (!s_.participant_id.empty() || s_.protocol) {
    nlohmann::json p = {
        {"id", s_.participant_id}, {"group", s_.group}, {"simulated", s_.simulated_participant}};
    if (!s_.participant_info.empty()) p["info"] = s_.participant_info;
    if (s_.protocol) {
      std::vector<std::string> missing;
      for (const auto& f : s_.protocol->participant_fields)
        if (!s_.participant_info.contains(f)) missing.push_back(f);
      p["fields_missing"] = missing;
    }
    j["participant"] = p;
  }
  if (!now.alignment.is_null()) j["alignment"] = now.alignment;
  if (!now.refused_alignments.empty()) j["refused_alignments"] = now.refused_alignments;
  if (!now.calibration.is_null()) j["calibration"] = now.calibration;
  if (!now.emg_config.is_null()) j["emg_config"] = now.emg_config;
  if (const nlohmann::json l = read_json(dir_ / "latency.json"); !l.is_null()) j["latency"] = l;
  j["source"] = now.source;
  if (!now.rig.is_null()) j["rig"] = now.rig;
  if (s_.protocol && current_block_ >= 0 && blocks_[current_block_]["state"] == "running")
    blocks_[current_block_]["source"] = now.block_source;
  j["nodes"] = nodes_;
  for (const auto& c : now.nodes) {
    if (s_.protocol && !session_node(c.name)) {
      if (current_block_ >= 0) blocks_[current_block_]["nodes"][c.name]["command"] = c.command_line;
      continue;
    }
    j["nodes"][c.name]["command"] = c.command_line;
    if (c.running) j["nodes"][c.name]["nice"] = c.nice;
  }
  if (s_.protocol) j["blocks"] = blocks_;
  if (!restarts_.empty()) j["restarts"] = restarts_;
  if (!failed_node_.empty()) j["failed_node"] = failed_node_;
  return j;
}

void Manifest::write(const std::string& outcome, const std::string& log_state,
                     const ManifestMoment& now) {
  write_json_file(dir_ / "manifest.json", document(outcome, log_state, now));
}

}  // namespace forearm::lab

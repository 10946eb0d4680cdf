#include "lab/rig_link.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "common/latency_stats.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace forearm::lab {

nlohmann::json rig_block_json(const LabSettings& s, const BlockPlan* plan, int index) {
  nlohmann::json j = {{"index", index},
                      {"participant", s.participant_id},
                      {"group", s.group},
                      {"simulated_participant", s.simulated_participant}};
  if (!plan) return j;
  j["name"] = plan->block.name;
  j["folder"] = plan->folder;
  j["kind"] = plan->block.kind == BlockKind::kAlignment ? "alignment" : "task";
  j["task"] = plan->block.task;
  j["device"] = plan->block.device;
  // As the session host would give its own windowed viz; the display host puts the answers
  // file in its own folder.
  j["questionnaire_args"] = questionnaire_viz_arguments(s, "", *plan, false);
  return j;
}

bool rig_block_from_json(const nlohmann::json& j, LabSettings& s, BlockPlan& plan) {
  try {
    s.participant_id = j.at("participant").get<std::string>();
    s.group = j.at("group").get<std::string>();
    s.simulated_participant = j.at("simulated_participant").get<bool>();
    if (!j.contains("name")) return false;
    plan = BlockPlan{};
    plan.block.name = j.at("name").get<std::string>();
    plan.folder = j.at("folder").get<std::string>();
    const std::string kind = j.at("kind").get<std::string>();
    if (kind != "task" && kind != "alignment")
      throw std::invalid_argument("kind '" + kind + "': expected task or alignment");
    plan.block.kind = kind == "task" ? BlockKind::kTask : BlockKind::kAlignment;
    plan.block.task = j.at("task").get<std::string>();
    plan.block.device = j.at("device").get<std::string>();
    return true;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("LAB_STATUS block_json: ") + e.what());
  }
}

std::string format_rig_lines(const nlohmann::json& j) {
  if (!j.value("display_heard", false))
    return fmt::format("  display host '{}'  not heard\n", j.value("display_host", ""));
  const nlohmann::json& rt = j["round_trip_ms"];
  return fmt::format(
      "  display host '{}'  heard {} tracker set-points ({} missing by seq){}\n"
      "    set-point round trip  p50 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms ({} echoes; "
      "one way about half)\n",
      j.value("display_host", ""), j.value("setpoints_heard_on_display", int64_t(0)),
      j.value("setpoints_missing_on_display", int64_t(0)),
      j.value("display_ended", false) ? "" : ", end not confirmed", rt.value("p50", 0.0),
      rt.value("p99", 0.0), rt.value("max", 0.0), rt.value("count", int64_t(0)));
}

RigLink::RigLink(lcm::LCM& lcm, const bus::Channels& channels, std::string host,
                 std::string display_host)
    : lcm_(lcm),
      channel_(channels.lab_status()),
      host_(std::move(host)),
      display_host_(std::move(display_host)) {
  own_.role = "session";
  own_.host = host_;
  own_.state = lab_status_t::STATE_WAITING;
  own_.block = -1;
  own_.viz_block = -1;
  display_.seq = -1;
  bus::subscribe(lcm_, channel_, &RigLink::on_status, this);
}

void RigLink::tick() {
  if (bus::monotonic_s() >= next_publish_s_) publish();
}

void RigLink::block(int index, const nlohmann::json& block) {
  own_.state = lab_status_t::STATE_RUNNING;
  own_.block = index;
  own_.block_json = block.dump();
  publish();
}

void RigLink::end() {
  own_.state = lab_status_t::STATE_ENDED;
  publish();
}

void RigLink::publish() {
  own_.utime = bus::host_utime();
  own_.session = session_;
  lcm_.publish(channel_, &own_);
  ++own_.seq;
  next_publish_s_ = bus::monotonic_s() + 0.1;
}

void RigLink::on_status(const lcm::ReceiveBuffer*, const std::string&, const lab_status_t* m) {
  if (m->role != "display" || m->host != display_host_) return;
  display_ = *m;
  if (m->echo_seq >= 0 && m->echo_utime > 0 && m->echo_seq != last_echo_seq_) {
    last_echo_seq_ = m->echo_seq;
    round_trip_ms_.push_back(
        1e-3 * double(rig_round_trip_us(bus::host_utime(), m->echo_utime, m->echo_hold_us)));
  }
}

nlohmann::json RigLink::json() const {
  const LatencySummary rt = summarize_latencies(round_trip_ms_);
  nlohmann::json j = {
      {"display_host", display_host_},
      {"display_heard", display_heard()},
      {"display_ended", display_ended()},
      {"setpoints_heard_on_display", display_heard() ? display_.setpoints_heard : 0},
      {"setpoints_missing_on_display", display_heard() ? display_.setpoints_missing : 0},
      {"round_trip_ms", {{"count", rt.count}, {"p50", rt.p50}, {"p99", rt.p99}, {"max", rt.max}}},
      {"definition",
       "round trip of a tracker set-point to the display host's lab and its echo on "
       "LAB_STATUS back, on the session host's clock minus the display host's hold time, so "
       "the PCs' clock offset drops out; one way is about half of it"}};
  const nlohmann::json latency = nlohmann::json::parse(display_.viz_latency_json, nullptr, false);
  if (latency.is_object() && !latency.empty()) j["display_latency"] = latency;
  return j;
}

}  // namespace forearm::lab

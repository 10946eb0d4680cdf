#include "lab/rig_display.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "common/sequence_monitor.hpp"
#include "lab/block_plan.hpp"
#include "lab/rig_link.hpp"
#include "lab/supervisor.hpp"

#include "forearm/lab_status_t.hpp"
#include "forearm/setpoint_t.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

namespace fs = std::filesystem;

namespace forearm::lab {
namespace {

class DisplayHost {
 public:
  DisplayHost(const LabSettings& s, std::string host)
      : s_(s),
        host_(std::move(host)),
        channels_(s.bus.channels()),
        lcm_(bus::open_lcm(s.bus.lcm_url)),
        supervisor_({[this](double seconds) { pause(seconds); }, [] {},
                     [](const ChildProcess&, const ExitStatus&) {}}) {
    headless_ = s_.headless || std::getenv("DISPLAY") == nullptr;
    own_.host = host_;
    own_.role = "display";
    own_.state = lab_status_t::STATE_WAITING;
    own_.block = own_.viz_block = -1;
    own_.echo_seq = -1;
    bus::subscribe(*lcm_, channels_.lab_status(), &DisplayHost::on_status, this);
    bus::subscribe(*lcm_, channels_.setpoint(), &DisplayHost::on_setpoint, this);
  }

  int run(double silent_after_s) {
    say(fmt::format("display host '{}': waiting for the session host's lab on {} ({})", host_,
                    s_.bus.lcm_url, channels_.lab_status()));
    while (true) {
      handle(20);
      if (bus::shutdown_requested()) {
        say("stop requested: stopping the viz");
        return end(0);
      }
      if (session_) {
        if (session_->state == lab_status_t::STATE_ENDED) {
          say("the session '" + session_->session + "' ended: stopping the viz");
          return end(0);
        }
        if (bus::monotonic_s() - heard_s_ > silent_after_s) {
          std::fprintf(stderr,
                       "forearm-lab: error: the session host '%s' fell silent for %.0f s: "
                       "stopping the viz\n",
                       session_->host.c_str(), silent_after_s);
          return end(3);
        }
        if (session_->state == lab_status_t::STATE_RUNNING && session_->block != own_.viz_block)
          start_block();
      }
      for (const Supervisor::Exited& e : supervisor_.exited()) {
        const std::string name = e.child->name();
        if (supervisor_.restarts_in_block(name) >= s_.max_restarts) {
          std::fprintf(stderr, "forearm-lab: error: node '%s' %s, restarted %d times: stopping\n",
                       name.c_str(), e.status.describe().c_str(), s_.max_restarts);
          return end(2);
        }
        supervisor_.restart(*e.child, e.status, s_.max_restarts);
        break;  // the children changed
      }
    }
  }

 private:
  void say(const std::string& text) { supervisor_.say(text); }

  void handle(int timeout_ms) {
    lcm_->handleTimeout(timeout_ms);
    if (bus::monotonic_s() >= next_publish_s_) publish();
  }

  void pause(double seconds) {
    const double until = bus::monotonic_s() + seconds;
    while (bus::monotonic_s() < until) handle(10);
  }

  void publish() {
    own_.utime = bus::host_utime();
    own_.session = session_ ? session_->session : "";
    own_.setpoints_heard = setpoints_.received;
    own_.setpoints_missing = setpoints_.missing;
    own_.echo_hold_us = own_.echo_seq >= 0 ? own_.utime - echo_arrival_utime_ : 0;
    lcm_->publish(channels_.lab_status(), &own_);
    ++own_.seq;
    next_publish_s_ = bus::monotonic_s() + 0.1;
  }

  void on_status(const lcm::ReceiveBuffer*, const std::string&, const lab_status_t* m) {
    if (m->role != "session") return;
    if (session_ && m->session != session_->session && !m->session.empty()) return;  // another
    if (!session_) {
      say(fmt::format("heard the session host '{}': session '{}'", m->host, m->session));
      dir_ = fs::path(s_.session_root) / (m->session + "-" + host_);
      std::error_code ec;
      fs::create_directories(dir_, ec);
      if (ec) throw std::runtime_error("cannot create '" + dir_.string() + "': " + ec.message());
    }
    session_ = *m;
    heard_s_ = bus::monotonic_s();
  }

  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    if (m->mode == setpoint_t::MODE_MOUSE) return;  // a mouse's, not the tracker's
    record_sequence(setpoints_, m->seq);
    own_.echo_seq = m->seq;
    own_.echo_utime = m->utime;
    echo_arrival_utime_ = bus::host_utime();
  }

  // The viz of the block the session host runs now (its previous one stops first).
  void start_block() {
    stop_viz();
    supervisor_.new_block();
    const nlohmann::json block = nlohmann::json::parse(session_->block_json, nullptr, false);
    if (block.is_discarded())
      throw std::invalid_argument("LAB_STATUS block_json: not JSON: " + session_->block_json);
    LabSettings s = s_;
    BlockPlan plan;
    const bool is_block = rig_block_from_json(block, s, plan);
    const fs::path frames = is_block ? frames_dir(dir_, plan) : dir_ / "frames";
    const fs::path latency = is_block ? latency_file(dir_, plan) : dir_ / "latency.json";
    std::error_code ec;
    fs::create_directories(latency.parent_path(), ec);
    std::vector<std::string> args =
        viz_arguments(s, is_block ? &plan : nullptr, frames, latency, headless_);
    if (!headless_ && block.contains("questionnaire_args")) {
      std::vector<std::string> q = block["questionnaire_args"].get<std::vector<std::string>>();
      for (size_t i = 0; i + 1 < q.size(); ++i)
        if (q[i] == "--questionnaire-out") q[i + 1] = (dir_ / q[i + 1]).string();
      args.insert(args.end(), q.begin(), q.end());
    }
    own_.viz_questionnaire =
        !headless_ && block.contains("questionnaire_args") && !block["questionnaire_args"].empty();
    viz_latency_ = latency;
    own_.viz_block = session_->block;
    own_.state = lab_status_t::STATE_RUNNING;
    say(fmt::format("block {}{}: starting the viz", session_->block,
                    is_block ? " '" + plan.block.name + "'" : std::string()));
    supervisor_.start("viz", node_command(s_, "forearm-viz", args));
    publish();
  }

  // Stops the viz, and puts the latency.json it wrote at its exit into LAB_STATUS for the
  // session host's manifest.
  void stop_viz() {
    supervisor_.stop("viz", SIGTERM, 5.0);
    if (viz_latency_.empty()) return;
    std::ifstream in(viz_latency_);
    const nlohmann::json l = nlohmann::json::parse(in, nullptr, false);
    if (!l.is_discarded()) latency_[std::to_string(own_.viz_block)] = l;
    own_.viz_latency_json = latency_.dump();
    viz_latency_.clear();
  }

  int end(int code) {
    stop_viz();
    own_.state = lab_status_t::STATE_ENDED;
    own_.viz_block = -1;
    for (int i = 0; i < 3; ++i) pause(0.1);  // the final counts, more than once (UDP)
    say(fmt::format("heard {} tracker set-points ({} missing by seq) in {}", setpoints_.received,
                    setpoints_.missing, dir_.empty() ? "no session" : dir_.string()));
    return code;
  }

  LabSettings s_;
  std::string host_;
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
  Supervisor supervisor_;
  bool headless_ = false;
  lab_status_t own_{};
  std::optional<lab_status_t> session_;
  double heard_s_ = 0, next_publish_s_ = 0;
  SequenceStats setpoints_;
  int64_t echo_arrival_utime_ = 0;
  fs::path dir_;
  fs::path viz_latency_;                               // of the viz that runs
  nlohmann::json latency_ = nlohmann::json::object();  // of the vizs that ran, by block
};

}  // namespace

int run_rig_display(const LabSettings& settings, const std::string& host, double silent_after_s) {
  DisplayHost display(settings, host);
  return display.run(silent_after_s);
}

}  // namespace forearm::lab

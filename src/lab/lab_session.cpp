#include "lab/lab_session.hpp"

#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "lab/child_process.hpp"
#include "lab/session_summary.hpp"

#include "forearm/alignment_t.hpp"
#include "forearm/calibration_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace fs = std::filesystem;

namespace forearm::lab {
namespace {

double now_s() { return double(bus::monotonic_ns()) * 1e-9; }

// <root>/<stamp>-<label>, or for a participant <root>/<id>/<date>/<stamp>-<label>.
fs::path make_session_folder(const LabSettings& s) {
  fs::path root = s.session_root;
  if (!s.participant_id.empty()) root = root / s.participant_id / bus::local_time_text("%Y-%m-%d");
  const fs::path base = root / (bus::local_time_text("%Y%m%d-%H%M%S") + "-" + s.label);
  fs::path dir = base;
  for (int i = 2; fs::exists(dir); ++i) dir = base.string() + "-" + std::to_string(i);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create session folder '" + dir.string() + "': " + ec.message());
  return dir;
}

// Writes `j` to `path` by way of a temporary file, so a crash never leaves half a file.
void write_json_file(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

// Keeps what the tracker settles during a session in the session folder as it happens: the
// accepted sensor-to-forearm alignment (§5.3.2) and the calibration in effect (§5.1).
class SettledWatch {
 public:
  SettledWatch(lcm::LCM& lcm, const bus::Channels& ch, fs::path dir) : dir_(std::move(dir)) {
    bus::subscribe(lcm, ch.alignment(), &SettledWatch::on_alignment, this);
    bus::subscribe(lcm, ch.calibration(), &SettledWatch::on_calibration, this);
  }
  nlohmann::json alignment, calibration;  // null until one arrives
  std::vector<nlohmann::json> refused_alignments;

 private:
  void on_alignment(const lcm::ReceiveBuffer*, const std::string&, const alignment_t* m) {
    nlohmann::json j = {{"utime", m->utime},
                        {"alignment_id", m->alignment_id},
                        {"accepted", m->accepted},
                        {"reason", m->reason},
                        {"q_sb_wxyz", {m->q_sb[0], m->q_sb[1], m->q_sb[2], m->q_sb[3]}},
                        {"axis_angle_deg", m->axis_angle_deg},
                        {"stillness_vertical_rad_s", m->stillness_vertical_rad_s},
                        {"stillness_horizontal_rad_s", m->stillness_horizontal_rad_s}};
    if (!m->accepted) {
      refused_alignments.push_back(j);
      return;
    }
    alignment = j;
    write_json_file(dir_ / "alignment.json", j);
  }
  void on_calibration(const lcm::ReceiveBuffer*, const std::string&, const calibration_t* m) {
    const auto arr = [](const double* v, int n) { return std::vector<double>(v, v + n); };
    calibration = {{"utime", m->utime},
                   {"device_id", m->device_id},
                   {"calibration_id", m->calibration_id},
                   {"file_path", m->file_path},
                   {"accel", {{"T", arr(m->accel_misalignment, 9)}, {"K", arr(m->accel_scale, 3)},
                              {"b_m_s2", arr(m->accel_bias_m_s2, 3)}}},
                   {"gyro", {{"T", arr(m->gyro_misalignment, 9)}, {"K", arr(m->gyro_scale, 3)},
                             {"b_rad_s", arr(m->gyro_bias_rad_s, 3)}}},
                   {"num_poses", m->num_poses},
                   {"note", "T row-major; the calibration file named here is the full record"}};
    write_json_file(dir_ / "calibration.json", calibration);
  }
  fs::path dir_;
};

// Watches TRACKER_STATUS so the lab knows when the tracker is up and tracking.
class TrackerWatch {
 public:
  TrackerWatch(lcm::LCM& lcm, const std::string& channel) {
    bus::subscribe(lcm, channel, &TrackerWatch::on_status, this);
  }
  bool heard = false;
  bool tracking = false;

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    heard = true;
    if (m->state == tracker_status_t::STATE_TRACKING || m->state == tracker_status_t::STATE_ACTIVE) tracking = true;
  }
};

class Session {
 public:
  explicit Session(const LabSettings& s) : s_(s), channels_(s.bus.channels()) {}

  int run() {
    for (char c : s_.bus.channel_prefix) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        throw std::invalid_argument("--channel-prefix '" + s_.bus.channel_prefix +
                                    "': use letters, digits and '_' only");
      }
    }
    headless_ = s_.headless || std::getenv("DISPLAY") == nullptr;
    lcm_ = bus::open_lcm(s_.bus.lcm_url);
    watch_ = std::make_unique<TrackerWatch>(*lcm_, channels_.tracker_status());
    dir_ = make_session_folder(s_);
    settled_ = std::make_unique<SettledWatch>(*lcm_, channels_, dir_);
    partial_log_ = dir_ / "session.lcmlog.partial";
    say(fmt::format("session folder {}", dir_.string()));
    write_manifest("running");

    const std::string url_arg = "--lcm-url=" + bus::with_receive_buffer(s_.bus.lcm_url);
    start("recorder", {(fs::path(s_.bin_dir) / "forearm-record").string(), url_arg,
                       "--channel=" + (s_.bus.channel_prefix.empty() ? std::string(".*") : s_.bus.channel_prefix + ".*"),
                       partial_log_.string()});
    std::vector<std::string> track = {"--q-sb", s_.q_sb, "--integrator", s_.integrator};
    if (!s_.task.empty() && s_.device == "emg4") track.insert(track.end(), {"--scheme", "emg4"});
    start("track", node_command("forearm-track", track));
    if (s_.viz) {
      std::vector<std::string> viz = node_command(
          "forearm-viz", {"--frames-dir", (dir_ / "frames").string(), "--frame-every-s", fmt::format("{}", s_.frame_every_s),
                          "--latency-out", (dir_ / "latency.json").string()});
      if (headless_) viz.push_back("--headless");
      if (!s_.task.empty()) {
        // The participant's device: the pointer in the window, or a simulated participant's
        // mouse on the bus; the tracker's set-points otherwise.
        if (s_.device == "mouse" && s_.simulated_participant)
          viz.insert(viz.end(), {"--setpoints-from", "mouse"});
        else if (s_.device == "mouse")
          viz.insert(viz.end(), {"--input", "mouse"});
        else
          viz.insert(viz.end(), {"--setpoints-from", "tracker"});
        if (!headless_) viz.push_back("--operator-panel");  // the conductor drives the task
        if (!s_.participant_id.empty()) viz.insert(viz.end(), {"--participant", s_.participant_id});
        if (!s_.group.empty()) viz.insert(viz.end(), {"--group", s_.group});
      }
      start("viz", viz);
    }
    if (headless_ && s_.viz) say("no display: the viz renders offscreen (OSMesa) and writes PNG frames");

    // The source starts only once the tracker is listening and the recorder is recording, so
    // that the first sample is both tracked and logged.
    if (!wait_until([&] { return watch_->heard && log_has_data(); }, "the tracker and the recorder to start")) {
      return finish(3);
    }
    if (s_.task.empty()) {
      start("acquire", node_command("forearm-acquire",
                                    {"--rate", fmt::format("{}", s_.rate_hz), "--duration", fmt::format("{}", s_.motion_s),
                                     "--motion-duration", fmt::format("{}", s_.motion_s), "--rest",
                                     fmt::format("{}", s_.rest_s), "--q-sb", s_.q_sb}));
    } else {
      // A simulated participant with the IMU is the IMU itself: its forearm moves the simulator.
      if (!(s_.simulated_participant && s_.device == "imu")) {
        std::vector<std::string> args = {"--rate", fmt::format("{}", s_.rate_hz), "--q-sb", s_.q_sb};
        if (std::find(s_.acquire_args.begin(), s_.acquire_args.end(), "--motion") == s_.acquire_args.end())
          args.insert(args.end(), {"--motion", "static"});
        args.insert(args.end(), s_.acquire_args.begin(), s_.acquire_args.end());
        start("acquire", node_command("forearm-acquire", args));
      }
      std::vector<std::string> task = {"--task", s_.task, "--device", s_.device, "--results", (dir_ / "tac").string()};
      if (!s_.participant_id.empty()) task.insert(task.end(), {"--participant", s_.participant_id});
      if (!s_.group.empty()) task.insert(task.end(), {"--group", s_.group});
      task.insert(task.end(), s_.task_args.begin(), s_.task_args.end());
      if (s_.simulated_participant) {
        std::vector<std::string> person = {"--device", s_.device};
        if (s_.device == "imu") person.insert(person.end(), {"--rate-hz", fmt::format("{}", s_.rate_hz)});
        person.insert(person.end(), s_.participant_args.begin(), s_.participant_args.end());
        start("participant", node_command("forearm-participant", person));
      }
      start("task", node_command("forearm-task", task));
    }

    // The scripted run switches control on itself; in a task, the participant does.
    bool activated = !s_.activate || !s_.task.empty();
    while (true) {
      lcm_->handleTimeout(20);
      if (!activated && watch_->tracking) {
        send_command(control_cmd_t::ACTIVATE);
        say("sent ACTIVATE (control on, during the rest)");
        activated = true;
      }
      if (bus::shutdown_requested()) {
        say("stop requested: stopping the nodes");
        stop_all();
        return finish(0, "stopped on request");
      }
      for (auto& child : children_) {
        const auto status = child->poll();
        if (!status) continue;
        const bool clean = status->code == 0 && status->signal == 0;
        if (s_.task.empty() && child->name() == "acquire" && clean) {
          say("the scripted run is over: stopping the nodes");
          stop_all();
          return finish(0);
        }
        if (child->name() == "participant" && clean) continue;  // it leaves when the task is done
        if (child->name() == "task" && clean) {
          say("the task is done: stopping the nodes");
          stop_all();
          return finish(0);
        }
        std::fprintf(stderr, "forearm-lab: error: node '%s' %s unexpectedly; stopping the others\n",
                     child->name().c_str(), status->describe().c_str());
        failed_node_ = child->name();
        stop_all();
        return finish(2, "node '" + child->name() + "' " + status->describe());
      }
    }
  }

 private:
  // A node's command line: the executable, the bus options, then its own arguments.
  std::vector<std::string> node_command(const std::string& name, std::vector<std::string> args) const {
    std::vector<std::string> argv = {(fs::path(s_.bin_dir) / name).string(), "--lcm-url=" + s_.bus.lcm_url};
    // An empty "--channel-prefix=" would make CLI11 take the next argument as the value.
    if (!s_.bus.channel_prefix.empty()) argv.push_back("--channel-prefix=" + s_.bus.channel_prefix);
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  void say(const std::string& text) {
    std::lock_guard<std::mutex> lock(output_mutex_);
    std::printf("[lab] %s\n", text.c_str());
    std::fflush(stdout);
  }

  // The recorder and the real-time path (source, tracker) run at raised priority where allowed:
  // the tracker's latency is the control loop's.
  static int priority_for(const std::string& name) {
    if (name == "recorder") return -10;
    if (name == "track" || name == "acquire") return -5;
    return 0;
  }

  void start(const std::string& name, std::vector<std::string> argv) {
    children_.push_back(std::make_unique<ChildProcess>(name, std::move(argv), output_mutex_, priority_for(name)));
    say(fmt::format("started {} (pid {}): {}", name, children_.back()->pid(), children_.back()->command_line()));
  }

  ChildProcess* child(const std::string& name) {
    for (auto& c : children_)
      if (c->name() == name) return c.get();
    return nullptr;
  }

  bool log_has_data() const {
    std::error_code ec;
    return fs::exists(partial_log_, ec) && fs::file_size(partial_log_, ec) > 0;
  }

  template <typename Condition>
  bool wait_until(Condition done, const std::string& what) {
    const double deadline = now_s() + s_.startup_timeout_s;
    while (!done()) {
      lcm_->handleTimeout(20);
      for (auto& c : children_) {
        if (const auto status = c->poll()) {
          std::fprintf(stderr, "forearm-lab: error: node '%s' %s while waiting for %s\n", c->name().c_str(),
                       status->describe().c_str(), what.c_str());
          failed_node_ = c->name();
          stop_all();
          return false;
        }
      }
      if (bus::shutdown_requested() || now_s() > deadline) {
        std::fprintf(stderr, "forearm-lab: error: timed out after %.0f s waiting for %s\n",
                     s_.startup_timeout_s, what.c_str());
        stop_all();
        return false;
      }
    }
    return true;
  }

  void send_command(int8_t command) {
    control_cmd_t m{};
    m.utime = bus::host_utime();
    m.seq = command_seq_++;
    m.command = command;
    m.source = "lab:script";
    lcm_->publish(channels_.control_cmd(), &m);
  }

  void pause(double seconds) {
    const double until = now_s() + seconds;
    while (now_s() < until) lcm_->handleTimeout(10);
  }

  // Source first, so nothing new arrives; then the consumers, each of which publishes a final
  // status; the recorder last, so it records those.
  void stop_one(const std::string& name, int sig, double timeout_s) {
    if (ChildProcess* c = child(name)) {
      const bool was_running = !c->poll();
      const ExitStatus st = c->stop(sig, timeout_s);
      if (was_running && st.signal == SIGKILL) say(name + " did not stop in time and was killed");
      exit_codes_[name] = st.describe();
    }
  }

  void stop_all() {
    stop_one("task", SIGTERM, 3.0);  // first: a running trial is kept, as aborted
    stop_one("participant", SIGTERM, 3.0);
    stop_one("acquire", SIGTERM, 3.0);
    pause(0.3);  // the tracker drains the last samples
    if (child("track") && !child("track")->poll()) send_command(control_cmd_t::DEACTIVATE);
    pause(0.1);
    stop_one("track", SIGTERM, 3.0);
    stop_one("viz", SIGTERM, 5.0);
    pause(0.3);  // the recorder receives the final statuses
    stop_one("recorder", SIGINT, 5.0);
  }

  int finish(int code, const std::string& outcome = "completed") {
    int exit_code = code;
    std::string log_state = "missing";
    const fs::path log = dir_ / "session.lcmlog";
    std::error_code ec;
    if (fs::exists(partial_log_, ec)) {
      try {
        const SessionSummary summary = summarize_session_log(partial_log_.string(), channels_);
        fs::rename(partial_log_, log);
        log_state = "complete";
        std::ofstream(dir_ / "summary.json") << summary_json(summary);
        std::lock_guard<std::mutex> lock(output_mutex_);
        std::printf("[lab] summary\n%s", format_summary(summary).c_str());
        std::printf("  frames                 %d PNG in %s\n", count_frames(), (dir_ / "frames").c_str());
        if (const nlohmann::json l = read_latency(); !l.is_null() && l.contains("setpoint_to_frame"))
          std::printf("  set-point -> frame     p50 %.1f ms, p99 %.1f ms, max %.1f ms (frame period %.1f ms)\n",
                      l["setpoint_to_frame"].value("p50_ms", 0.0), l["setpoint_to_frame"].value("p99_ms", 0.0),
                      l["setpoint_to_frame"].value("max_ms", 0.0), l.value("frame_period_ms", 0.0));
        if (!s_.task.empty() && fs::exists(dir_ / "tac" / "trials.jsonl"))
          std::printf("  task results           %s\n", (dir_ / "tac").c_str());
        std::printf("  session folder         %s\n", dir_.c_str());
        std::fflush(stdout);
        if (code == 0 && summary.imu_published < 0) exit_code = 4;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "forearm-lab: error: the log %s cannot be read back (%s); left as .partial\n",
                     partial_log_.c_str(), e.what());
        log_state = "unreadable";
        exit_code = code ? code : 4;
      }
    } else {
      std::fprintf(stderr, "forearm-lab: error: no log was written to %s\n", partial_log_.c_str());
      exit_code = code ? code : 4;
    }
    write_manifest(outcome, log_state);
    return exit_code;
  }

  // The viz's latency figures (forearm-viz --latency-out), or null when there are none.
  nlohmann::json read_latency() const {
    std::ifstream in(dir_ / "latency.json");
    if (!in) return nullptr;
    try {
      return nlohmann::json::parse(in);
    } catch (const std::exception&) {
      return nullptr;
    }
  }

  int count_frames() const {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "frames", ec))
      if (e.path().extension() == ".png") ++n;
    return n;
  }

  void write_manifest(const std::string& outcome, const std::string& log_state = "recording") {
    nlohmann::json j;
    j["forearm_version"] = "0.1.0";
    j["label"] = s_.label;
    j["outcome"] = outcome;
    j["log"] = {{"file", "session.lcmlog"}, {"state", log_state}};
    j["lcm_url"] = s_.bus.lcm_url;
    j["channel_prefix"] = s_.bus.channel_prefix;
    if (s_.task.empty()) {
      j["run"] = {{"source", "sim"}, {"motion", "demo"}, {"rate_hz", s_.rate_hz}, {"motion_s", s_.motion_s},
                  {"rest_s", s_.rest_s}, {"q_sb_wxyz", s_.q_sb}, {"integrator", s_.integrator},
                  {"activate", s_.activate}, {"headless", headless_}};
    } else {
      j["run"] = {{"task", s_.task}, {"device", s_.device}, {"task_args", s_.task_args},
                  {"simulated_participant", s_.simulated_participant}, {"participant_args", s_.participant_args},
                  {"acquire_args", s_.acquire_args}, {"rate_hz", s_.rate_hz}, {"q_sb_wxyz", s_.q_sb},
                  {"integrator", s_.integrator}, {"headless", headless_}, {"results", "tac/"}};
    }
    if (!s_.participant_id.empty()) j["participant"] = {{"id", s_.participant_id}, {"group", s_.group}};
    if (settled_) {
      if (!settled_->alignment.is_null()) j["alignment"] = settled_->alignment;
      if (!settled_->refused_alignments.empty()) j["refused_alignments"] = settled_->refused_alignments;
      if (!settled_->calibration.is_null()) j["calibration"] = settled_->calibration;
    }
    if (const nlohmann::json l = read_latency(); !l.is_null()) j["latency"] = l;
    for (const auto& c : children_) {
      j["nodes"][c->name()] = {{"command", c->command_line()}};
      if (!c->poll()) j["nodes"][c->name()]["nice"] = c->nice_value();
    }
    for (const auto& [name, status] : exit_codes_) j["nodes"][name]["exit"] = status;
    if (!failed_node_.empty()) j["failed_node"] = failed_node_;
    write_json_file(dir_ / "manifest.json", j);
  }

  LabSettings s_;
  bus::Channels channels_;
  bool headless_ = false;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<TrackerWatch> watch_;
  std::unique_ptr<SettledWatch> settled_;
  fs::path dir_, partial_log_;
  std::mutex output_mutex_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
  std::map<std::string, std::string> exit_codes_;
  std::string failed_node_;
  int64_t command_seq_ = 0;
};

}  // namespace

int run_lab_session(const LabSettings& settings) {
  Session session(settings);
  return session.run();
}

}  // namespace forearm::lab

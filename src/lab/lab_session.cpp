#include "lab/lab_session.hpp"

#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "lab/child_process.hpp"
#include "lab/session_source.hpp"
#include "lab/session_summary.hpp"
#include "lsl_out/stream_names.hpp"

#include "forearm/acquire_status_t.hpp"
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

#ifdef FOREARM_GIT_DESCRIBE
constexpr const char* kSourceVersion = FOREARM_GIT_DESCRIBE;
#else
constexpr const char* kSourceVersion = "unknown";
#endif

// <root>/<stamp>-<label>, or for a participant <root>/<id>/<date>/<stamp>-<label>.
fs::path make_session_folder(const LabSettings& s) {
  fs::path root = s.session_root;
  if (!s.participant_id.empty()) root = root / s.participant_id / bus::local_time_text("%Y-%m-%d");
  const fs::path base = root / (bus::local_time_text("%Y%m%d-%H%M%S") + "-" + s.label);
  fs::path dir = base;
  for (int i = 2; fs::exists(dir); ++i) dir = base.string() + "-" + std::to_string(i);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error("cannot create session folder '" + dir.string() +
                             "': " + ec.message());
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
  int accepted_count = 0, refused_count = 0;
  std::string last_refusal;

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
      ++refused_count;
      last_refusal = m->reason;
      return;
    }
    alignment = j;
    ++accepted_count;
    write_json_file(dir_ / "alignment.json", j);
  }
  void on_calibration(const lcm::ReceiveBuffer*, const std::string&, const calibration_t* m) {
    const auto arr = [](const double* v, int n) { return std::vector<double>(v, v + n); };
    calibration = {{"utime", m->utime},
                   {"device_id", m->device_id},
                   {"calibration_id", m->calibration_id},
                   {"file_path", m->file_path},
                   {"accel",
                    {{"T", arr(m->accel_misalignment, 9)},
                     {"K", arr(m->accel_scale, 3)},
                     {"b_m_s2", arr(m->accel_bias_m_s2, 3)}}},
                   {"gyro",
                    {{"T", arr(m->gyro_misalignment, 9)},
                     {"K", arr(m->gyro_scale, 3)},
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
  void reset() { heard = tracking = false; }  // a new tracker

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    heard = true;
    if (m->state == tracker_status_t::STATE_TRACKING || m->state == tracker_status_t::STATE_ACTIVE)
      tracking = true;
  }
};

// What the sources (ACQUIRE_STATUS) and the tracker (TRACKER_STATUS: FLAG_SIMULATED of the
// samples) say, for the whole session and for the current block, for the manifest.
class SourceWatch {
 public:
  SourceWatch(lcm::LCM& lcm, const bus::Channels& ch) {
    bus::subscribe(lcm, ch.acquire_status(), &SourceWatch::on_acquire, this);
    bus::subscribe(lcm, ch.tracker_status(), &SourceWatch::on_tracker, this);
  }
  SessionSource session, block;

 private:
  void on_acquire(const lcm::ReceiveBuffer*, const std::string&, const acquire_status_t* m) {
    session.on_acquire_status(*m);
    block.on_acquire_status(*m);
  }
  void on_tracker(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    session.on_tracker_status(*m);
    block.on_tracker_status(*m);
  }
};

// One block of the session as it runs: the protocol's block, its folder name ("" for a single
// --task session, whose results stay in tac/ and frames/) and forearm-task's options.
struct BlockPlan {
  ProtocolBlock block;
  std::string folder;
  std::vector<std::string> task_args;
};

// Nodes that may be restarted after a crash, and why that is safe (lab_session.hpp).
bool restartable(const std::string& node) {
  return node == "viz" || node == "acquire" || node == "participant" || node == "lsl-out";
}

// Nodes that run for the whole session rather than for one block.
bool session_node(const std::string& node) { return node == "recorder" || node == "lsl-out"; }

class Session {
 public:
  explicit Session(const LabSettings& s) : s_(s), channels_(s.bus.channels()), q_sb_(s.q_sb) {}

  int run() {
    for (char c : s_.bus.channel_prefix) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        throw std::invalid_argument("--channel-prefix '" + s_.bus.channel_prefix +
                                    "': use letters, digits and '_' only");
      }
    }
    plans_ = make_plans();  // fails before anything starts
    headless_ = s_.headless || std::getenv("DISPLAY") == nullptr;
    lcm_ = bus::open_lcm(s_.bus.lcm_url);
    watch_ = std::make_unique<TrackerWatch>(*lcm_, channels_.tracker_status());
    sources_ = std::make_unique<SourceWatch>(*lcm_, channels_);
    dir_ = make_session_folder(s_);
    settled_ = std::make_unique<SettledWatch>(*lcm_, channels_, dir_);
    partial_log_ = dir_ / "session.lcmlog.partial";
    say(fmt::format("session folder {}", dir_.string()));
    if (s_.protocol) {
      write_json_file(dir_ / "protocol.json", s_.protocol->document);
      for (size_t i = 0; i < plans_.size(); ++i)
        block_records_.push_back(block_record(plans_[i], "to do"));
    }
    write_manifest("running");

    const std::string url_arg = "--lcm-url=" + bus::with_receive_buffer(s_.bus.lcm_url);
    start("recorder",
          {(fs::path(s_.bin_dir) / "forearm-record").string(), url_arg,
           "--channel=" +
               (s_.bus.channel_prefix.empty() ? std::string(".*") : s_.bus.channel_prefix + ".*"),
           partial_log_.string()});
    if (s_.lsl_out) start("lsl-out", node_command("forearm-lsl-out", {}));
    if (plans_.empty()) return run_scripted();

    for (size_t i = 0; i < plans_.size(); ++i) {
      const int code = run_block(i);
      if (code == kStopped) {
        stop_all();
        return finish(0, "stopped on request");
      }
      if (code != 0) {
        stop_all();
        return finish(code, outcome_);
      }
    }
    stop_all();
    return finish(0);
  }

 private:
  static constexpr int kStopped = -1;

  std::vector<BlockPlan> make_plans() const {
    std::vector<BlockPlan> plans;
    if (s_.protocol) {
      const Protocol& p = *s_.protocol;
      for (size_t i = 0; i < p.blocks.size(); ++i) {
        BlockPlan plan{p.blocks[i], fmt::format("{:02d}-{}", i + 1, p.blocks[i].name), {}};
        if (plan.block.kind == BlockKind::kTask)
          plan.task_args =
              task_block_arguments(p, plan.block, s_.day, s_.runs_override, s_.trials_override);
        plan.task_args.insert(plan.task_args.end(), s_.task_args.begin(), s_.task_args.end());
        plans.push_back(std::move(plan));
      }
    } else if (!s_.task.empty()) {
      ProtocolBlock b;
      b.name = s_.task + "-" + s_.device;
      b.task = s_.task;
      b.device = s_.device;
      BlockPlan plan{b, "", {"--task", s_.task}};
      plan.task_args.insert(plan.task_args.end(), s_.task_args.begin(), s_.task_args.end());
      plans.push_back(std::move(plan));
    }
    return plans;
  }

  fs::path results_dir(const BlockPlan& plan) const { return dir_ / "tac" / plan.folder; }
  fs::path frames_dir(const BlockPlan& plan) const { return dir_ / "frames" / plan.folder; }
  // Next to the block's results, where forearm-report looks; an alignment block has none.
  fs::path latency_file(const BlockPlan& plan) const {
    if (plan.folder.empty()) return dir_ / "latency.json";
    return (plan.block.kind == BlockKind::kTask ? results_dir(plan) : frames_dir(plan)) /
           "latency.json";
  }

  // A tracker's options: alignment, integrator, and the calibration in effect (a live one of
  // this session, else the given file); a live calibration is saved in the session folder.
  std::vector<std::string> tracker_args() const {
    std::vector<std::string> track = {"--q-sb", q_sb_, "--integrator", s_.integrator};
    const fs::path live = dir_ / "calibration-live.json";
    std::error_code ec;
    if (fs::exists(live, ec))
      track.insert(track.end(), {"--calibration", live.string()});
    else if (!s_.calibration_file.empty())
      track.insert(track.end(), {"--calibration", s_.calibration_file});
    track.insert(track.end(), {"--calibration-out", live.string()});
    return track;
  }

  // The scripted demo run: the source plays a fixed motion; the session ends when it does.
  int run_scripted() {
    start("track", node_command("forearm-track", tracker_args()));
    if (s_.viz) start_viz(nullptr, dir_ / "frames", dir_ / "latency.json");
    if (!wait_for_tracker()) return finish(3, outcome_);
    start("acquire",
          node_command("forearm-acquire", {"--rate", fmt::format("{}", s_.rate_hz), "--duration",
                                           fmt::format("{}", s_.motion_s), "--motion-duration",
                                           fmt::format("{}", s_.motion_s), "--rest",
                                           fmt::format("{}", s_.rest_s), "--q-sb", s_.q_sb}));
    bool activated = !s_.activate;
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
        if (child->name() == "acquire" && status->code == 0 && status->signal == 0) {
          say("the scripted run is over: stopping the nodes");
          stop_all();
          return finish(0);
        }
        node_failed(*child, *status);
        stop_all();
        return finish(2, outcome_);
      }
    }
  }

  // Runs block i of the plan; 0 when it is done, kStopped on a stop request, else the exit code.
  int run_block(size_t i) {
    const BlockPlan& plan = plans_[i];
    const ProtocolBlock& b = plan.block;
    const bool alignment = b.kind == BlockKind::kAlignment;
    const std::string device = alignment ? "imu" : b.device;
    current_block_ = int(i);
    if (s_.protocol) {
      say(fmt::format("block {}/{} '{}': {}", i + 1, plans_.size(), b.name,
                      alignment
                          ? "sensor-to-forearm alignment (§5.3.2)"
                          : b.task + " task with " + device + (b.training ? " (training)" : "")));
      if (!b.instructions.empty()) say("  " + b.instructions);
      block_records_[i]["state"] = "running";
      block_records_[i]["started"] = bus::local_time_text("%Y-%m-%dT%H:%M:%S");
      write_manifest("running");
    }
    restarts_in_block_.clear();
    sources_->block = SessionSource{};

    std::vector<std::string> track = tracker_args();
    if (device == "emg4") track.insert(track.end(), {"--scheme", "emg4"});
    watch_->reset();
    start("track", node_command("forearm-track", track));
    if (s_.viz) {
      std::error_code ec;
      fs::create_directories(latency_file(plan).parent_path(), ec);  // forearm-task adds to it
      start_viz(&plan, frames_dir(plan), latency_file(plan));
    }
    if (headless_ && s_.viz && i == 0)
      say("no display: the viz renders offscreen (OSMesa) and writes PNG frames");
    if (!wait_for_tracker()) return 3;

    // A simulated participant with the IMU is the IMU itself: its forearm moves the simulator.
    const bool person_is_imu = s_.simulated_participant && device == "imu";
    if (!person_is_imu) {
      std::vector<std::string> args = {"--rate", fmt::format("{}", s_.rate_hz), "--q-sb", s_.q_sb};
      if (std::find(s_.acquire_args.begin(), s_.acquire_args.end(), "--motion") ==
          s_.acquire_args.end())
        args.insert(args.end(), {"--motion", "static"});
      args.insert(args.end(), s_.acquire_args.begin(), s_.acquire_args.end());
      start("acquire", node_command("forearm-acquire", args));
    }
    if (s_.simulated_participant)
      start("participant", node_command("forearm-participant", participant_args(device)));
    if (!alignment) {
      std::vector<std::string> task = {"--device", device, "--results", results_dir(plan).string()};
      if (!s_.participant_id.empty()) task.insert(task.end(), {"--participant", s_.participant_id});
      if (!s_.group.empty()) task.insert(task.end(), {"--group", s_.group});
      task.insert(task.end(), plan.task_args.begin(), plan.task_args.end());
      start("task", node_command("forearm-task", task));
    }

    AlignmentAttempts align;
    while (true) {
      lcm_->handleTimeout(20);
      if (bus::shutdown_requested()) {
        say("stop requested: stopping the nodes");
        end_block(i, "stopped on request");
        return kStopped;
      }
      if (alignment) {
        const std::optional<std::string> result = drive_alignment(align);
        if (result) {
          end_block(i, *result);
          return 0;
        }
      }
      for (auto& child : children_) {
        const auto status = child->poll();
        if (!status) continue;
        const bool clean = status->code == 0 && status->signal == 0;
        if (child->name() == "participant" && clean) continue;  // it leaves when the task is done
        if (child->name() == "task" && clean) {
          say(s_.protocol ? "block '" + b.name + "' is done"
                          : "the task is done: stopping the nodes");
          end_block(i, "completed");
          return 0;
        }
        if (restartable(child->name()) && restarts_in_block_[child->name()] < s_.max_restarts) {
          restart(*child, *status);
          break;  // children_ changed
        }
        node_failed(*child, *status);
        end_block(i, outcome_);
        return 2;
      }
    }
  }

  struct AlignmentAttempts {
    int attempts = 0;
    double deadline_s = 0;
    int accepted_before = -1, refused_before = -1;
  };

  // Starts the tracker's guided alignment once it tracks, and again after a refusal or a
  // timeout, up to three attempts. Returns the block's outcome once there is one.
  std::optional<std::string> drive_alignment(AlignmentAttempts& a) {
    constexpr int kAttempts = 3;
    if (a.attempts == 0 || (now_s() > a.deadline_s) || settled_->refused_count > a.refused_before) {
      if (a.attempts > 0) {
        const std::string why =
            settled_->refused_count > a.refused_before
                ? "refused: " + settled_->last_refusal
                : fmt::format("not finished within {:.0f} s", s_.alignment_timeout_s);
        say(fmt::format("alignment attempt {} {}", a.attempts, why));
        if (a.attempts >= kAttempts) {
          std::fprintf(
              stderr,
              "forearm-lab: warning: the alignment was not accepted in %d attempts; the next "
              "blocks use the previous one (q_sb %s). Run the protocol again from this block, or "
              "align "
              "with the operator panel.\n",
              kAttempts, q_sb_.c_str());
          return "not accepted (" + why + ")";
        }
      }
      if (!watch_->tracking) return std::nullopt;  // the tracker refuses to align before it tracks
      a.attempts++;
      a.accepted_before = settled_->accepted_count;
      a.refused_before = settled_->refused_count;
      a.deadline_s = now_s() + s_.alignment_timeout_s;
      send_command(control_cmd_t::ALIGN_START);
      say(
          fmt::format("sent ALIGN_START (attempt {} of {}): hold the forearm vertical, hand down, "
                      "then horizontal",
                      a.attempts, kAttempts));
      return std::nullopt;
    }
    if (settled_->accepted_count > a.accepted_before) {
      const auto& q = settled_->alignment["q_sb_wxyz"];
      q_sb_ = fmt::format("{:.9f},{:.9f},{:.9f},{:.9f}", q[0].get<double>(), q[1].get<double>(),
                          q[2].get<double>(), q[3].get<double>());
      say(
          fmt::format("alignment accepted (measured axes {:.1f}° apart, ideal 90°); the next "
                      "blocks use q_sb {}",
                      settled_->alignment.value("axis_angle_deg", 0.0), q_sb_));
      return std::string("accepted");
    }
    return std::nullopt;
  }

  std::vector<std::string> participant_args(const std::string& device) const {
    std::vector<std::string> person = {"--device", device};
    if (device == "imu") person.insert(person.end(), {"--rate-hz", fmt::format("{}", s_.rate_hz)});
    if (!s_.group.empty()) person.insert(person.end(), {"--group", s_.group});
    const bool has_day = std::find(s_.participant_args.begin(), s_.participant_args.end(),
                                   "--day") != s_.participant_args.end();
    if (s_.day > 0 && !has_day) person.insert(person.end(), {"--day", std::to_string(s_.day)});
    person.insert(person.end(), s_.participant_args.begin(), s_.participant_args.end());
    return person;
  }

  void start_viz(const BlockPlan* plan, const fs::path& frames, const fs::path& latency) {
    std::vector<std::string> viz = node_command(
        "forearm-viz", {"--frames-dir", frames.string(), "--frame-every-s",
                        fmt::format("{}", s_.frame_every_s), "--latency-out", latency.string()});
    if (headless_) viz.push_back("--headless");
    if (plan && plan->block.kind == BlockKind::kTask) {
      // The participant's device: the pointer in the window, or a simulated participant's
      // mouse on the bus; the tracker's set-points otherwise.
      if (plan->block.device == "mouse" && s_.simulated_participant)
        viz.insert(viz.end(), {"--setpoints-from", "mouse"});
      else if (plan->block.device == "mouse")
        viz.insert(viz.end(), {"--input", "mouse"});
      else
        viz.insert(viz.end(), {"--setpoints-from", "tracker"});
      if (!headless_) viz.push_back("--operator-panel");  // the conductor drives the task
    } else if (plan) {
      viz.insert(viz.end(), {"--setpoints-from", "tracker"});
      if (!headless_) viz.push_back("--operator-panel");  // shows the alignment's guidance
    }
    if (plan && !s_.participant_id.empty())
      viz.insert(viz.end(), {"--participant", s_.participant_id});
    if (plan && !s_.group.empty()) viz.insert(viz.end(), {"--group", s_.group});
    start("viz", viz);
  }

  // The source starts only once the tracker is listening and the recorder is recording, so
  // that the first sample is both tracked and logged.
  bool wait_for_tracker() {
    return wait_until([&] { return watch_->heard && log_has_data(); },
                      "the tracker and the recorder to start");
  }

  // A node's command line: the executable, the bus options, then its own arguments.
  std::vector<std::string> node_command(const std::string& name,
                                        std::vector<std::string> args) const {
    std::vector<std::string> argv = {(fs::path(s_.bin_dir) / name).string(),
                                     "--lcm-url=" + s_.bus.lcm_url};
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
    children_.push_back(
        std::make_unique<ChildProcess>(name, argv, output_mutex_, priority_for(name)));
    commands_[name] = std::move(argv);
    say(fmt::format("started {} (pid {}): {}", name, children_.back()->pid(),
                    children_.back()->command_line()));
  }

  void restart(ChildProcess& crashed, const ExitStatus& status) {
    const std::string name = crashed.name();
    const int n = ++restarts_in_block_[name];
    const std::string what = status.describe();
    std::fprintf(
        stderr,
        "forearm-lab: warning: node '%s' %s; restarting it (%d of at most %d in this block)\n",
        name.c_str(), what.c_str(), n, s_.max_restarts);
    restarts_.push_back({{"node", name},
                         {"status", what},
                         {"time", bus::local_time_text("%Y-%m-%dT%H:%M:%S")},
                         {"block", current_block_ >= 0 && current_block_ < int(plans_.size())
                                       ? plans_[current_block_].block.name
                                       : ""},
                         {"restart", n}});
    children_.erase(std::remove_if(children_.begin(), children_.end(),
                                   [&](const auto& c) { return c.get() == &crashed; }),
                    children_.end());
    start(name, commands_[name]);
    write_manifest("running");
  }

  void node_failed(ChildProcess& child, const ExitStatus& status) {
    std::fprintf(stderr, "forearm-lab: error: node '%s' %s unexpectedly; stopping the others\n",
                 child.name().c_str(), status.describe().c_str());
    failed_node_ = child.name();
    outcome_ = "node '" + child.name() + "' " + status.describe();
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
          std::fprintf(stderr, "forearm-lab: error: node '%s' %s while waiting for %s\n",
                       c->name().c_str(), status->describe().c_str(), what.c_str());
          failed_node_ = c->name();
          outcome_ = "node '" + c->name() + "' " + status->describe() + " at start";
          stop_all();
          return false;
        }
      }
      if (bus::shutdown_requested() || now_s() > deadline) {
        std::fprintf(stderr, "forearm-lab: error: timed out after %.0f s waiting for %s\n",
                     s_.startup_timeout_s, what.c_str());
        outcome_ = "timed out waiting for " + what;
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

  // Stops one node and keeps its command and exit in `nodes` (the manifest's record).
  void stop_one(const std::string& name, int sig, double timeout_s) {
    for (auto it = children_.begin(); it != children_.end(); ++it) {
      ChildProcess& c = **it;
      if (c.name() != name) continue;
      const bool was_running = !c.poll();
      const ExitStatus st = c.stop(sig, timeout_s);
      if (was_running && st.signal == SIGKILL) say(name + " did not stop in time and was killed");
      node_record(c)["exit"] = st.describe();
      children_.erase(it);
      return;
    }
  }

  // The manifest's record of a node: the session's "nodes", or the current block's.
  nlohmann::json& node_record(const ChildProcess& c) {
    nlohmann::json& nodes = (s_.protocol && !session_node(c.name()) && current_block_ >= 0)
                                ? block_records_[current_block_]["nodes"]
                                : nodes_;
    nlohmann::json& r = nodes[c.name()];
    r["command"] = c.command_line();
    return r;
  }

  // Source first, so nothing new arrives; then the consumers, each of which publishes a final
  // status. The recorder stays: it records the whole session.
  void stop_block_nodes() {
    stop_one("task", SIGTERM, 3.0);  // first: a running trial is kept, as aborted
    stop_one("participant", SIGTERM, 3.0);
    stop_one("acquire", SIGTERM, 3.0);
    pause(0.3);  // the tracker drains the last samples
    if (child("track") && !child("track")->poll()) send_command(control_cmd_t::DEACTIVATE);
    pause(0.1);
    stop_one("track", SIGTERM, 3.0);
    stop_one("viz", SIGTERM, 5.0);
    pause(
        0.3);  // the recorder receives the final statuses, and nothing of this block is left queued
  }

  void stop_all() {
    stop_block_nodes();
    stop_one("lsl-out", SIGTERM, 3.0);  // after the block's nodes: it pushes their last messages
    stop_one("recorder", SIGINT, 5.0);
  }

  void end_block(size_t i, const std::string& outcome) {
    stop_block_nodes();
    if (!s_.protocol) return;
    nlohmann::json& r = block_records_[i];
    r["state"] = "done";
    r["outcome"] = outcome;
    r["ended"] = bus::local_time_text("%Y-%m-%dT%H:%M:%S");
    r["source"] = sources_->block.json(s_.source);
    if (const nlohmann::json l = read_json(latency_file(plans_[i])); !l.is_null()) r["latency"] = l;
    if (plans_[i].block.kind == BlockKind::kAlignment && outcome == "accepted")
      r["alignment"] = settled_->alignment;
    if (const nlohmann::json t = read_json(results_dir(plans_[i]) / "summary.json");
        t.contains("runs")) {
      for (const auto& run : t["runs"])
        if (run.value("run", -1) == 0) r["results_summary"] = run;  // run 0: all runs together
    }
    write_manifest("running");
  }

  nlohmann::json block_record(const BlockPlan& plan, const std::string& state) const {
    const ProtocolBlock& b = plan.block;
    nlohmann::json r = {{"name", b.name}, {"folder", plan.folder}, {"state", state}};
    if (b.kind == BlockKind::kAlignment) {
      r["kind"] = "alignment";
    } else {
      r["kind"] = "task";
      r["task"] = b.task;
      r["device"] = b.device;
      r["training"] = b.training;
      r["results"] = (fs::path("tac") / plan.folder).string();
      r["task_args"] = plan.task_args;
    }
    return r;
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
        std::printf("  frames                 %d PNG in %s\n", count_frames(),
                    (dir_ / "frames").c_str());
        print_latency("set-point -> frame    ", read_json(dir_ / "latency.json"));
        for (const auto& r : block_records_) print_block(r);
        if (!s_.protocol && !s_.task.empty() && fs::exists(dir_ / "tac" / "trials.jsonl"))
          std::printf("  task results           %s\n", (dir_ / "tac").c_str());
        if (!restarts_.empty())
          std::printf("  restarts               %zu (see the manifest)\n", restarts_.size());
        std::printf("  session folder         %s\n", dir_.c_str());
        std::fflush(stdout);
        if (code == 0 && summary.imu_published < 0) exit_code = 4;
      } catch (const std::exception& e) {
        std::fprintf(stderr,
                     "forearm-lab: error: the log %s cannot be read back (%s); left as .partial\n",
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

  static void print_latency(const char* label, const nlohmann::json& l) {
    if (l.is_null() || !l.contains("setpoint_to_frame")) return;
    std::printf("  %s  p50 %.1f ms, p99 %.1f ms, max %.1f ms (frame period %.1f ms)\n", label,
                l["setpoint_to_frame"].value("p50_ms", 0.0),
                l["setpoint_to_frame"].value("p99_ms", 0.0),
                l["setpoint_to_frame"].value("max_ms", 0.0), l.value("frame_period_ms", 0.0));
  }

  static void print_block(const nlohmann::json& r) {
    std::string line = fmt::format("  block {:<20} {}", r.value("name", ""),
                                   r.value("outcome", r.value("state", "")));
    if (r.contains("results_summary")) {
      const auto& t = r["results_summary"];
      const auto num = [&](const char* key) {
        return t.contains(key) && t[key].is_number() ? t[key].get<double>() : NAN;
      };
      line += fmt::format(": {} trials, {} successes, CT {:.2f} s, PE {:.2f}", t.value("trials", 0),
                          t.value("successes", 0), num("mean_completion_time_s"),
                          num("mean_path_efficiency"));
    }
    std::printf("%s\n", line.c_str());
    if (r.contains("latency")) print_latency("  set-point -> frame", r["latency"]);
  }

  // A JSON file written by a node (latency, results summary), or null when there is none yet.
  static nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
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
    for (const auto& e : fs::recursive_directory_iterator(dir_ / "frames", ec))
      if (e.path().extension() == ".png") ++n;
    return n;
  }

  void write_manifest(const std::string& outcome, const std::string& log_state = "recording") {
    nlohmann::json j;
    j["forearm_version"] = "0.1.0";
    j["source_version"] = kSourceVersion;  // git describe of the build's source tree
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
                       {"shortened", s_.runs_override > 0 || s_.trials_override > 0}};
      j["blocks"] = block_records_;
      j["run"] = {{"simulated_participant", s_.simulated_participant},
                  {"participant_args", s_.participant_args},
                  {"acquire_args", s_.acquire_args},
                  {"rate_hz", s_.rate_hz},
                  {"q_sb_wxyz", s_.q_sb},
                  {"integrator", s_.integrator},
                  {"headless", headless_},
                  {"results", "tac/"}};
    } else if (s_.task.empty()) {
      j["run"] = {{"source", "sim"},
                  {"motion", "demo"},
                  {"rate_hz", s_.rate_hz},
                  {"motion_s", s_.motion_s},
                  {"rest_s", s_.rest_s},
                  {"q_sb_wxyz", s_.q_sb},
                  {"integrator", s_.integrator},
                  {"activate", s_.activate},
                  {"headless", headless_}};
    } else {
      j["run"] = {{"task", s_.task},
                  {"device", s_.device},
                  {"task_args", s_.task_args},
                  {"simulated_participant", s_.simulated_participant},
                  {"participant_args", s_.participant_args},
                  {"acquire_args", s_.acquire_args},
                  {"rate_hz", s_.rate_hz},
                  {"q_sb_wxyz", s_.q_sb},
                  {"integrator", s_.integrator},
                  {"headless", headless_},
                  {"results", "tac/"}};
    }
    if (!s_.calibration_file.empty()) j["calibration_file"] = s_.calibration_file;
    if (s_.lsl_out) {
      const lsl_out::StreamNames n =
          lsl_out::stream_names(s_.bus.channel_prefix, lsl_out::this_host());
      nlohmann::json streams = nlohmann::json::array();
      for (const lsl_out::StreamName* one : {&n.setpoints, &n.orientation, &n.markers})
        streams.push_back(
            {{"name", one->name}, {"type", one->type}, {"source_id", one->source_id}});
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
    if (settled_) {
      if (!settled_->alignment.is_null()) j["alignment"] = settled_->alignment;
      if (!settled_->refused_alignments.empty())
        j["refused_alignments"] = settled_->refused_alignments;
      if (!settled_->calibration.is_null()) j["calibration"] = settled_->calibration;
    }
    if (const nlohmann::json l = read_json(dir_ / "latency.json"); !l.is_null()) j["latency"] = l;
    if (sources_) {
      j["source"] = sources_->session.json(s_.source);
      if (s_.protocol && current_block_ >= 0 &&
          block_records_[current_block_]["state"] == "running")
        block_records_[current_block_]["source"] = sources_->block.json(s_.source);
    }
    j["nodes"] = nodes_;
    for (const auto& c : children_) {
      if (s_.protocol && !session_node(c->name())) {
        if (current_block_ >= 0)
          block_records_[current_block_]["nodes"][c->name()]["command"] = c->command_line();
        continue;
      }
      j["nodes"][c->name()]["command"] = c->command_line();
      if (!c->poll()) j["nodes"][c->name()]["nice"] = c->nice_value();
    }
    if (s_.protocol) j["blocks"] = block_records_;
    if (!restarts_.empty()) j["restarts"] = restarts_;
    if (!failed_node_.empty()) j["failed_node"] = failed_node_;
    write_json_file(dir_ / "manifest.json", j);
  }

  LabSettings s_;
  bus::Channels channels_;
  std::string q_sb_;  // the sensor-to-forearm alignment the next tracker starts with
  bool headless_ = false;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<TrackerWatch> watch_;
  std::unique_ptr<SourceWatch> sources_;
  std::unique_ptr<SettledWatch> settled_;
  fs::path dir_, partial_log_;
  std::mutex output_mutex_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
  std::map<std::string, std::vector<std::string>> commands_;
  std::vector<BlockPlan> plans_;
  std::vector<nlohmann::json> block_records_;
  std::vector<nlohmann::json> restarts_;
  std::map<std::string, int> restarts_in_block_;
  nlohmann::json nodes_ = nlohmann::json::object();
  int current_block_ = -1;
  std::string failed_node_, outcome_ = "failed";
  int64_t command_seq_ = 0;
};

}  // namespace

int run_lab_session(const LabSettings& settings) {
  Session session(settings);
  return session.run();
}

}  // namespace forearm::lab

#include "lab/lab_session.hpp"

#include "bus/clock.hpp"
#include "bus/shutdown.hpp"
#include "lab/alignment_driver.hpp"
#include "lab/block_plan.hpp"
#include "lab/emg_config_keeper.hpp"
#include "lab/json_file.hpp"
#include "lab/manifest.hpp"
#include "lab/questionnaire_relay.hpp"
#include "lab/session_bus.hpp"
#include "lab/session_summary.hpp"
#include "lab/supervisor.hpp"
#include "bus/task_commands.hpp"
#include "questionnaire/questionnaire.hpp"
#include "tac/training_conductor.hpp"

#include "forearm/control_cmd_t.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

namespace fs = std::filesystem;

namespace forearm::lab {
namespace {

#ifdef FOREARM_GIT_DESCRIBE
constexpr const char* kSourceVersion = FOREARM_GIT_DESCRIBE;
#else
constexpr const char* kSourceVersion = "unknown";
#endif

// The composition: the plan (block_plan), run by the supervisor, with the alignment driver for
// alignment blocks, the manifest written at every step.
class Session {
 public:
  explicit Session(const LabSettings& s)
      : s_(s),
        q_sb_(s.q_sb),
        supervisor_({[this](double seconds) { bus_->pause(seconds); },
                     [this] { bus_->send_command(control_cmd_t::DEACTIVATE); },
                     [this](const ChildProcess& c, const ExitStatus& st) {
                       manifest_->node_stopped(c.name(), c.command_line(), st.describe());
                     }}) {}

  int run() {
    for (char c : s_.bus.channel_prefix) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        throw std::invalid_argument("--channel-prefix '" + s_.bus.channel_prefix +
                                    "': use letters, digits and '_' only");
      }
    }
    plans_ = plan_blocks(s_);  // fails before anything starts
    headless_ = s_.headless || std::getenv("DISPLAY") == nullptr;
    // A viz on another PC asks it if that PC has a window (the display lab says so per block).
    const bool no_panel = headless_ && !s_.rig_remote_viz();
    if (!plans_.empty() && !questionnaire_viz_arguments(s_, "", plans_[0], no_panel).empty())
      questionnaire_ = load_questionnaire(s_.questionnaire);  // a bad file fails here too
    bus_ = std::make_unique<SessionBus>(s_.bus);
    dir_ = make_session_folder(s_);
    settled_ = std::make_unique<SettledWatch>(bus_->lcm(), bus_->channels(), dir_);
    emg_watch_ = std::make_unique<EmgConfigWatch>(bus_->lcm(), bus_->channels(), dir_,
                                                  participant_folder(s_));
    emg_started_with_ = emg_config_to_start_with(s_, dir_);
    manifest_ = std::make_unique<Manifest>(s_, kSourceVersion, headless_, dir_);
    partial_log_ = dir_ / "session.lcmlog.partial";
    say(fmt::format("session folder {}", dir_.string()));
    if (s_.rig_remote_viz() && questionnaire_)
      relay_ = std::make_unique<QuestionnaireRelay>(bus_->lcm(), bus_->channels(),
                                                    (dir_ / "questionnaire.jsonl").string(),
                                                    s_.participant_id);
    if (s_.rig_remote_viz() && !connect_display_host()) return finish(3, outcome_);
    if (s_.protocol) {
      write_json_file(dir_ / "protocol.json", s_.protocol->document);
      manifest_->plan(plans_);
    }
    write_manifest("running");

    supervisor_.start("recorder", recorder_command(s_, partial_log_));
    if (s_.lsl_out) supervisor_.start("lsl-out", node_command(s_, "forearm-lsl-out", {}));
    if (plans_.empty()) return run_scripted();

    for (size_t i = 0; i < plans_.size(); ++i) {
      const int code = run_block(i);
      if (code == kStopped) {
        supervisor_.stop_all();
        return finish(0, "stopped on request");
      }
      if (code != 0) {
        supervisor_.stop_all();
        return finish(code, outcome_);
      }
    }
    supervisor_.stop_all();
    return finish(0);
  }

 private:
  static constexpr int kStopped = -1;

  void say(const std::string& text) { supervisor_.say(text); }

  std::vector<std::string> tracker_command(const std::string& device) const {
    std::error_code ec;
    const bool live = fs::exists(dir_ / "calibration-live.json", ec);
    return node_command(
        s_, "forearm-track",
        tracker_arguments(s_, q_sb_, dir_, live, device, emg_config_to_start_with(s_, dir_)));
  }

  // An accepted sEMG adjustment: in the manifest at once (the keeper has kept the files).
  void note_emg_config() {
    if (!emg_watch_->take_changed()) return;
    const nlohmann::json& c = emg_watch_->keeper().accepted();
    say(fmt::format("sEMG config accepted: U_on {} V, U_high {} V, t_s {} s; kept in {}{}",
                    c.value("u_on_v", 0.0), c.value("u_high_v", 0.0), c.value("t_s", 0.0),
                    (dir_ / kEmgConfigFile).string(),
                    s_.participant_id.empty()
                        ? ""
                        : " and " + (participant_folder(s_) / kEmgConfigFile).string()));
    write_manifest("running");
  }

  // The scripted demo run: the source plays a fixed motion; the session ends when it does.
  int run_scripted() {
    supervisor_.start("track", tracker_command("imu"));
    if (s_.viz) start_viz(nullptr, dir_ / "frames", dir_ / "latency.json");
    if (bus_->rig && !show_on_display(nullptr, 0)) return finish(3, outcome_);
    if (!wait_for_tracker()) return finish(3, outcome_);
    supervisor_.start("acquire",
                      node_command(s_, "forearm-acquire", scripted_acquire_arguments(s_)));
    bool activated = !s_.activate;
    while (true) {
      bus_->handle(20);
      note_emg_config();
      if (!activated && bus_->tracker_tracking()) {
        bus_->send_command(control_cmd_t::ACTIVATE);
        say("sent ACTIVATE (control on, during the rest)");
        activated = true;
      }
      if (bus::shutdown_requested()) {
        say("stop requested: stopping the nodes");
        supervisor_.stop_all();
        return finish(0, "stopped on request");
      }
      const auto exited = supervisor_.exited();
      if (exited.empty()) continue;
      const Supervisor::Exited& e = exited.front();
      if (judge_scripted_exit(e.child->name(), e.status) == ExitVerdict::kDone) {
        say("the scripted run is over: stopping the nodes");
        supervisor_.stop_all();
        return finish(0);
      }
      node_failed(e.child->name(), e.status);
      supervisor_.stop_all();
      return finish(2, outcome_);
    }
  }

  // Runs block i of the plan; 0 when it is done, kStopped on a stop request, else the exit code.
  int run_block(size_t i) {
    const BlockPlan& plan = plans_[i];
    const ProtocolBlock& b = plan.block;
    const bool alignment = b.kind == BlockKind::kAlignment;
    const std::string device = block_device(plan);
    manifest_->block_started(i);
    if (s_.protocol) {
      say(fmt::format("block {}/{} '{}': {}", i + 1, plans_.size(), b.name,
                      alignment
                          ? "sensor-to-forearm alignment (§5.3.2)"
                          : b.task + " task with " + device + (b.training ? " (training)" : "")));
      if (!b.instructions.empty()) say("  " + b.instructions);
      if (b.guided_training) {
        const std::string list =
            b.guided_training->schedule.empty()
                ? ""
                : "the " + b.guided_training->schedule + " training list (placed by the task), ";
        say(s_.simulated_participant
                ? fmt::format("  training first: {}{} targets of the simulated conductor, then "
                              "Start test",
                              list, conductor_settings(b).targets)
                : fmt::format("  training first (§6.3.1): {}about {} targets placed in the "
                              "operator panel's miniature, then Start test. {}",
                              list, b.guided_training->targets, b.guided_training->instructions));
      }
      write_manifest("running");
    }
    supervisor_.new_block();
    bus_->block_source = SessionSource{};

    bus_->new_tracker();
    supervisor_.start("track", tracker_command(device));
    if (s_.viz) {
      std::error_code ec;
      fs::create_directories(latency_file(dir_, plan).parent_path(), ec);  // forearm-task adds
      start_viz(&plan, frames_dir(dir_, plan), latency_file(dir_, plan));
    }
    if (bus_->rig && !show_on_display(&plan, int(i))) return 3;
    if (headless_ && s_.viz && i == 0)
      say("no display: the viz renders offscreen (OSMesa) and writes PNG frames");
    if (!wait_for_tracker()) return 3;

    if (!participant_is_the_imu(s_, device))
      supervisor_.start("acquire",
                        node_command(s_, "forearm-acquire", block_acquire_arguments(s_)));
    if (s_.simulated_participant)
      supervisor_.start("participant",
                        node_command(s_, "forearm-participant", participant_arguments(s_, device)));
    bus_->new_task();
    if (!alignment)
      supervisor_.start("task", node_command(s_, "forearm-task", task_arguments(s_, dir_, plan)));
    std::optional<TrainingConductor> conductor;
    if (!alignment && b.guided_training && s_.simulated_participant)
      conductor.emplace(conductor_settings(b));

    AlignmentDriver align(s_.alignment_timeout_s);
    while (true) {
      bus_->handle(20);
      note_emg_config();
      if (conductor) drive_conductor(*conductor);
      if (bus::shutdown_requested()) {
        say("stop requested: stopping the nodes");
        end_block(i, "stopped on request");
        return kStopped;
      }
      if (alignment) {
        if (const std::optional<std::string> result = drive_alignment(align)) {
          end_block(i, *result);
          return 0;
        }
      }
      for (const Supervisor::Exited& e : supervisor_.exited()) {
        const std::string name = e.child->name();
        const ExitVerdict verdict =
            judge_block_exit(name, e.status, supervisor_.restarts_in_block(name), s_.max_restarts);
        if (verdict == ExitVerdict::kIgnore) continue;  // it leaves when the task is done
        if (verdict == ExitVerdict::kDone) {
          if (!wait_for_questionnaire(plan)) {
            say("stop requested: stopping the nodes");
            end_block(i, "stopped on request");
            return kStopped;
          }
          say(s_.protocol ? "block '" + b.name + "' is done"
                          : "the task is done: stopping the nodes");
          end_block(i, "completed");
          return 0;
        }
        if (verdict == ExitVerdict::kRestart) {
          const int n = supervisor_.restart(*e.child, e.status, s_.max_restarts);
          manifest_->restarted(name, e.status.describe(), b.name, n);
          write_manifest("running");
          break;  // the children changed
        }
        node_failed(name, e.status);
        end_block(i, outcome_);
        return 2;
      }
    }
  }

  // The simulated conductor of a block's guided training: the block's number of targets (or
  // --training-targets), spots of a seed of their own (not the test's targets).
  TrainingConductorSettings conductor_settings(const ProtocolBlock& b) const {
    TrainingConductorSettings c;
    c.task = parse_tac_task(b.task);
    c.targets = s_.training_targets >= 0 ? s_.training_targets : b.guided_training->targets;
    c.seed = b.seed.value_or(s_.protocol->seed) + 0x7261696eULL;  // "rain": not the test's
    return c;
  }

  void drive_conductor(TrainingConductor& conductor) {
    const std::optional<task_state_t>& t = bus_->task_state();
    if (!t || conductor.finished()) return;
    const TrainingConductorView view{t->training != 0,
                                     t->training && t->phase == task_state_t::PHASE_IDLE,
                                     t->training_targets, t->training ? t->trials_in_run : 0};
    const TrainingConductorStep st = conductor.step(view, bus::monotonic_s());
    if (st.place_rad) {
      bus_->send_task_command(bus::kTrainingTarget, st.place_rad->x(), st.place_rad->y());
      say(fmt::format("simulated conductor: training target {} at ({:.1f}°, {:.1f}°)",
                      conductor.sent(), rad_to_deg(st.place_rad->x()),
                      rad_to_deg(st.place_rad->y())));
    }
    if (st.start_test) {
      bus_->send_task_command(bus::kTaskStart);
      say(fmt::format("simulated conductor: Start test after {} training targets",
                      conductor.sent()));
    }
  }

  // Applies the alignment driver's step: ALIGN_START when it says, the operator's messages, and
  // the accepted alignment for the next blocks' trackers. Returns the block's outcome once there
  // is one.
  std::optional<std::string> drive_alignment(AlignmentDriver& align) {
    const AlignmentDriver::Step st =
        align.step(bus::monotonic_s(), bus_->tracker_tracking(), *settled_);
    if (!st.ended.empty()) say(fmt::format("alignment attempt {} {}", st.ended_attempt, st.ended));
    if (st.result == AlignmentDriver::Step::Result::kNotAccepted) {
      std::fprintf(stderr,
                   "forearm-lab: warning: the alignment was not accepted in %d attempts; the next "
                   "blocks use the previous one (q_sb %s). Run the protocol again from this block, "
                   "or align "
                   "with the operator panel.\n",
                   AlignmentDriver::kAttempts, q_sb_.c_str());
      return st.outcome();
    }
    if (st.send_align_start) {
      bus_->send_command(control_cmd_t::ALIGN_START);
      say(fmt::format(
          "sent ALIGN_START (attempt {} of {}): hold the forearm vertical, hand down, then "
          "horizontal",
          st.attempt, AlignmentDriver::kAttempts));
      return std::nullopt;
    }
    if (st.result == AlignmentDriver::Step::Result::kAccepted) {
      q_sb_ = q_sb_text(settled_->alignment);
      say(
          fmt::format("alignment accepted (measured axes {:.1f}° apart, ideal 90°); the next "
                      "blocks use q_sb {}",
                      settled_->alignment.value("axis_angle_deg", 0.0), q_sb_));
      return st.outcome();
    }
    return std::nullopt;
  }

  void start_viz(const BlockPlan* plan, const fs::path& frames, const fs::path& latency) {
    std::vector<std::string> args = viz_arguments(s_, plan, frames, latency, headless_);
    if (plan && questionnaire_) {
      const auto q = questionnaire_viz_arguments(s_, dir_, *plan, headless_);
      args.insert(args.end(), q.begin(), q.end());
    }
    supervisor_.start("viz", node_command(s_, "forearm-viz", args));
  }

  // A rig with the viz on another PC: that PC's lab, waiting for a session on LAB_STATUS
  // (rig_display.hpp), must answer before anything starts.
  bool connect_display_host() {
    bus_->rig =
        std::make_unique<RigLink>(bus_->lcm(), bus_->channels(), s_.rig_host, s_.rig_viz_host);
    bus_->rig->set_session(dir_.filename().string());
    const std::string what = "the display host '" + s_.rig_viz_host + "' (forearm-lab --rig " +
                             s_.rig_file + " --host " + s_.rig_viz_host + " on that PC)";
    say("waiting for " + what);
    return wait_until([&] { return bus_->rig->display_heard(); }, what);
  }

  // Asks the display host's lab for block `index`'s viz and waits until it runs.
  bool show_on_display(const BlockPlan* plan, int index) {
    bus_->rig->block(index, rig_block_json(s_, plan, index));
    return wait_until([&] { return bus_->rig->display_shows(index); },
                      "the viz on the display host '" + s_.rig_viz_host + "'");
  }

  // The session's end on LAB_STATUS; the display host stops its viz and answers with its counts.
  void end_on_display() {
    bus_->rig->end();
    const double deadline = bus::monotonic_s() + 5.0;
    while (!bus_->rig->display_ended() && bus::monotonic_s() < deadline) bus_->handle(20);
    if (!bus_->rig->display_ended())
      std::fprintf(stderr,
                   "forearm-lab: warning: the display host '%s' did not confirm the session's "
                   "end within 5 s (is its lab running?)\n",
                   s_.rig_viz_host.c_str());
  }

  // After a block's task: while the operator panel asks the questionnaire's parts after the
  // block (thesis §6.3.1), the block's nodes stay up until the conductor's Done. False on a stop
  // request; a viz that exits ends the wait (its answers so far are in questionnaire.jsonl).
  bool wait_for_questionnaire(const BlockPlan& plan) {
    if (!questionnaire_ || questionnaire_->parts_after(plan.block.name, s_.group).empty())
      return true;
    if (bus_->rig && !bus_->rig->display_asks_questionnaire()) return true;  // no window there
    say("questionnaire: the operator panel asks the part(s) after '" + plan.block.name +
        "'; the block ends on Done");
    while (!bus_->questionnaire_done()) {
      bus_->handle(50);
      if (bus::shutdown_requested()) return false;
      if (bus_->rig && !bus_->rig->display_asks_questionnaire()) {
        say("questionnaire: the display host's viz stopped before Done");
        return true;
      }
      for (const Supervisor::Exited& e : supervisor_.exited())
        if (e.child->name() == "viz") {
          say("questionnaire: the viz " + e.status.describe() + " before Done");
          return true;
        }
    }
    bus_->reset_questionnaire_done();
    say("questionnaire: done (" + (dir_ / "questionnaire.jsonl").string() + ")");
    return true;
  }

  // The source starts only once the tracker is listening and the recorder is recording, so
  // that the first sample is both tracked and logged.
  bool wait_for_tracker() {
    return wait_until([&] { return bus_->tracker_heard() && log_has_data(); },
                      "the tracker and the recorder to start");
  }

  bool log_has_data() const {
    std::error_code ec;
    return fs::exists(partial_log_, ec) && fs::file_size(partial_log_, ec) > 0;
  }

  template <typename Condition>
  bool wait_until(Condition done, const std::string& what) {
    const double deadline = bus::monotonic_s() + s_.startup_timeout_s;
    while (!done()) {
      bus_->handle(20);
      const auto exited = supervisor_.exited();
      if (!exited.empty()) {
        const Supervisor::Exited& e = exited.front();
        std::fprintf(stderr, "forearm-lab: error: node '%s' %s while waiting for %s\n",
                     e.child->name().c_str(), e.status.describe().c_str(), what.c_str());
        manifest_->failed(e.child->name());
        outcome_ = "node '" + e.child->name() + "' " + e.status.describe() + " at start";
        supervisor_.stop_all();
        return false;
      }
      if (bus::shutdown_requested() || bus::monotonic_s() > deadline) {
        std::fprintf(stderr, "forearm-lab: error: timed out after %.0f s waiting for %s\n",
                     s_.startup_timeout_s, what.c_str());
        outcome_ = "timed out waiting for " + what;
        supervisor_.stop_all();
        return false;
      }
    }
    return true;
  }

  void node_failed(const std::string& name, const ExitStatus& status) {
    std::fprintf(stderr, "forearm-lab: error: node '%s' %s unexpectedly; stopping the others\n",
                 name.c_str(), status.describe().c_str());
    manifest_->failed(name);
    outcome_ = "node '" + name + "' " + status.describe();
  }

  void end_block(size_t i, const std::string& outcome) {
    supervisor_.stop_block_nodes();
    if (!s_.protocol) return;
    manifest_->block_ended(i, plans_[i], outcome, bus_->block_source.json(s_.source),
                           settled_->alignment);
    write_manifest("running");
  }

  int finish(int code, const std::string& outcome = "completed") {
    if (bus_->rig) end_on_display();
    int exit_code = code;
    std::string log_state = "missing";
    const fs::path log = dir_ / "session.lcmlog";
    std::error_code ec;
    if (fs::exists(partial_log_, ec)) {
      try {
        const SessionSummary summary =
            summarize_session_log(partial_log_.string(), bus_->channels());
        fs::rename(partial_log_, log);
        log_state = "complete";
        std::ofstream(dir_ / "summary.json") << summary_json(summary);
        std::lock_guard<std::mutex> lock(supervisor_.output_mutex());
        std::printf("[lab] summary\n%s", format_summary(summary).c_str());
        std::printf("  frames                 %d PNG in %s\n", count_frames(),
                    (dir_ / "frames").c_str());
        std::fputs(
            format_latency_line("set-point -> frame    ", read_json(dir_ / "latency.json")).c_str(),
            stdout);
        for (const auto& r : manifest_->blocks()) std::fputs(format_block_lines(r).c_str(), stdout);
        if (bus_->rig) std::fputs(format_rig_lines(bus_->rig->json()).c_str(), stdout);
        if (!s_.protocol && !s_.task.empty() && fs::exists(dir_ / "tac" / "trials.jsonl"))
          std::printf("  task results           %s\n", (dir_ / "tac").c_str());
        if (manifest_->restart_count() > 0)
          std::printf("  restarts               %zu (see the manifest)\n",
                      manifest_->restart_count());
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

  int count_frames() const {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir_ / "frames", ec))
      if (e.path().extension() == ".png") ++n;
    return n;
  }

  void write_manifest(const std::string& outcome, const std::string& log_state = "recording") {
    ManifestMoment now;
    now.alignment = settled_->alignment;
    now.calibration = settled_->calibration;
    now.refused_alignments = settled_->refused_alignments;
    now.emg_config = emg_watch_->keeper().manifest_record(emg_started_with_);
    now.source = bus_->session_source.json(s_.source);
    now.block_source = bus_->block_source.json(s_.source);
    for (const auto& c : supervisor_.children()) {
      const bool running = !c->poll();
      now.nodes.push_back({c->name(), c->command_line(), running, running ? c->nice_value() : 0});
    }
    if (!s_.rig_file.empty()) {
      now.rig = bus_->rig ? bus_->rig->json() : nlohmann::json::object();
      now.rig["file"] = s_.rig_file;
      now.rig["host"] = s_.rig_host;
      if (relay_) now.rig["questionnaire_answers_relayed"] = relay_->appended();
    }
    manifest_->write(outcome, log_state, now);
  }

  LabSettings s_;
  std::string q_sb_;  // the sensor-to-forearm alignment the next tracker starts with
  bool headless_ = false;
  std::unique_ptr<SessionBus> bus_;
  std::unique_ptr<SettledWatch> settled_;
  std::unique_ptr<EmgConfigWatch> emg_watch_;
  std::string emg_started_with_;  // the sEMG config the session started with ("" none)
  std::unique_ptr<Manifest> manifest_;
  Supervisor supervisor_;
  fs::path dir_, partial_log_;
  std::vector<BlockPlan> plans_;
  std::optional<Questionnaire> questionnaire_;  // asked on the panel (questionnaire_viz_arguments)
  std::unique_ptr<QuestionnaireRelay> relay_;   // its answers from a viz on another PC
  std::string outcome_ = "failed";
};

}  // namespace

int run_lab_session(const LabSettings& settings) {
  Session session(settings);
  return session.run();
}

}  // namespace forearm::lab

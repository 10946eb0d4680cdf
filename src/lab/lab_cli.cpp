#include "lab/lab_cli.hpp"

#include "bus/parse.hpp"
#include "bus/shutdown.hpp"
#include "calibration/calibration_file.hpp"
#include "lab/lab_session.hpp"
#include "lab/protocol.hpp"
#include "lab/rig.hpp"
#include "lab/rig_display.hpp"
#include "lab/session_source.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

namespace forearm::lab {

std::string executable_directory(const char* argv0) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(argv0).parent_path().string() : exe.parent_path().string();
}

void add_lab_options(CLI::App& app, LabCliOptions& o) {
  LabSettings& s = o.settings;
  bus::add_node_options(app, s.bus);
  app.add_flag("--demo", o.demo, "the scripted in-silico demo session (label 'demo')");
  app.add_option("--session-root", s.session_root, "folder that receives the session folder")
      ->capture_default_str();
  app.add_option("--label", s.label, "session label, part of the folder name")
      ->capture_default_str();
  app.add_option("--rate", s.rate_hz, "IMU rate in Hz (100 to 1000)")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1000.0));
  app.add_option("--duration", s.motion_s, "length of the scripted motion in s")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--rest", s.rest_s, "rest at the start, during which control is activated, s")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 60.0));
  app.add_option("--q-sb", s.q_sb, "sensor mounting and alignment, quaternion w,x,y,z (B to S)")
      ->capture_default_str();
  app.add_option(
      "--calibration", s.calibration_file,
      "the IMU's calibration file (forearm-calibrate --out), used by every tracker of the session");
  app.add_option("--filter,--integrator", s.filter,
                 "the trackers' orientation filter: euler | exact")
      ->capture_default_str()
      ->check(CLI::IsMember({"euler", "exact"}));
  app.add_flag("--headless", s.headless,
               "render offscreen even with a display (automatic without one)");
  app.add_flag("!--no-viz", s.viz, "run without the viz");
  // The two-monitor lab PC: forearm-viz's options, passed on to every windowed viz.
  app.add_flag_callback(
      "--fullscreen", [&s] { s.display_args.push_back("--fullscreen"); },
      "the participant's window covers its monitor (forearm-viz --fullscreen)");
  app.add_option_function<int>(
         "--monitor",
         [&s](int n) {
           s.display_args.insert(s.display_args.end(), {"--monitor", std::to_string(n)});
         },
         "the participant's monitor, from 0 (forearm-viz --monitor)")
      ->check(CLI::NonNegativeNumber);
  app.add_option_function<int>(
         "--panel-monitor",
         [&s](int n) {
           s.display_args.insert(s.display_args.end(), {"--panel-monitor", std::to_string(n)});
         },
         "the operator panel's monitor (forearm-viz --panel-monitor)")
      ->check(CLI::NonNegativeNumber);
  app.add_option_function<std::string>(
      "--panel-position",
      [&s](const std::string& at) {
        s.display_args.insert(s.display_args.end(), {"--panel-position", at});
      },
      "the operator panel's top-left X,Y on its monitor (forearm-viz --panel-position)");
  app.add_flag("!--no-activate", s.activate, "do not switch control on");
  app.add_option("--frame-every-s", s.frame_every_s, "headless: write a PNG frame this often")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bin-dir", s.bin_dir, "where the forearm-* executables are")
      ->capture_default_str();
  app.add_option("--startup-timeout", s.startup_timeout_s,
                 "seconds to wait for the nodes to come up")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  app.add_option("--task", s.task,
                 "run a TAC task with forearm-task instead of the scripted motion")
      ->check(CLI::IsMember({"cursor", "prosthesis", "single_dof"}));
  app.add_option("--device", s.device, "task input device: imu | emg4 | mouse")
      ->capture_default_str()
      ->check(CLI::IsMember({"imu", "emg4", "mouse"}));
  app.add_option("--participant", s.participant_id,
                 "participant id: the session goes to <root>/<id>/<date>/");
  app.add_option("--group", s.group, "participant group, e.g. able-bodied, prosthesis-user");
  app.add_option("--emg-config", s.emg_config_file,
                 "the participant's four-channel sEMG config (forearm-track --emg-config); "
                 "default: <root>/<id>/emg_config.json, kept there by an accepted adjustment")
      ->check(CLI::ExistingFile);
  app.add_option("--questionnaire", s.questionnaire,
                 "the questionnaire asked on the operator panel around a protocol's blocks (a "
                 "shipped name, a file, or none); answers in <session>/questionnaire.jsonl")
      ->capture_default_str();
  app.add_option("--schedule", o.schedule, "task: a saved schedule instead of the preset");
  app.add_option("--seed", o.seed, "task: seed of the preset schedule");
  app.add_option("--runs", o.runs, "task: runs of the preset schedule");
  app.add_option("--trials-per-run", o.trials, "task: trials per run of the preset schedule");
  app.add_option("--dwell-s", o.dwell, "task: dwell, s");
  app.add_option("--timeout-s", o.timeout, "task: trial timeout, s");
  app.add_option("--break-s", o.break_s, "task: break between runs, s (< 0: wait for Resume)");
  app.add_flag("--autostart", o.autostart, "task: start without the operator's Start");
  app.add_option("--clutch", o.clutch,
                 "task: who may switch control during a trial: one-activation-per-trial (the "
                 "default, thesis 5.5) or free")
      ->check(CLI::IsMember({"one-activation-per-trial", "free"}));
  app.add_flag("--simulated-participant", s.simulated_participant,
               "task: a simulated participant (forearm-participant) does it with the --device");
  app.add_option("--participant-day", o.person_day,
                 "simulated participant: training day (learning)");
  app.add_option("--participant-seed", o.person_seed, "simulated participant: seed");
  app.add_option("--participant-file", o.person_file, "simulated participant: parameters (JSON)");
  app.add_option("--protocol", o.protocol,
                 "run a study protocol: a preset (two-dof, single-dof, long-term) or a "
                 "protocol file; --runs/--trials-per-run then shorten every task block");
  app.add_option("--write-protocol", o.write_protocol,
                 "print a protocol preset (JSON) to edit, and exit");
  app.add_option("--day", s.day,
                 "protocol: the long-term protocol's day (§5.5.3), also the simulated "
                 "participant's training day")
      ->check(CLI::Range(1, 1000));
  app.add_option("--participant-info", o.participant_info,
                 "protocol: the participant's metadata (JSON object: age, sex, dominant_hand, …) "
                 "for the manifest");
  app.add_flag("!--no-training", s.training,
               "protocol: skip the training before the blocks (guided training, the long-term "
               "training list)");
  app.add_option("--training-targets", s.training_targets,
                 "protocol with --simulated-participant: the simulated conductor places this many "
                 "training targets per block, then starts the test (default: the block's)")
      ->check(CLI::Range(0, 100));
  app.add_option("--max-restarts", s.max_restarts,
                 "restarts of a crashed viz, source or simulated participant "
                 "per block before the session stops")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  app.add_option(
         "--source", o.source,
         "the IMU source, forearm-acquire's --source: sim | hid | serial | lsl | replay; "
         "required for a task or protocol with a participant; its options go through --acquire-arg")
      ->check(CLI::IsMember({"sim", "hid", "serial", "lsl", "replay"}));
  app.add_flag("--lsl-out", s.lsl_out,
               "also run forearm-lsl-out: set-points, orientation and task events as LSL outlets "
               "for LabRecorder");
  app.add_option("--acquire-arg", s.acquire_args,
                 "an extra forearm-acquire option, repeatable, as --acquire-arg=--motion=forearm");
  app.add_option("--rig", o.rig,
                 "a rig file (rig.toml, docs/rig.md): which PC runs which node, monitors, source, "
                 "LCM URL; run forearm-lab --rig FILE --host NAME on each PC");
  app.add_option("--host", o.host, "with --rig: this PC's host in the rig file");
}

namespace {

// --rig: the rig file's URL, prefix, source and display options, and this PC's part. The file
// is the one place for them, so the same options on the command line are an error.
void apply_rig(LabCliOptions& o) {
  const Rig rig = load_rig(o.rig);
  const RigHost& host = rig_host(rig, o.host);
  LabSettings& s = o.settings;
  const auto set_in_file = [&](const std::string& option, const std::string& key) {
    return std::invalid_argument(option + " with --rig: " + o.rig + " sets it (" + key + ")");
  };
  if (s.bus.lcm_url != bus::NodeOptions{}.lcm_url) throw set_in_file("--lcm-url", "lcm_url");
  s.bus.lcm_url = rig.lcm_url;
  if (!rig.channel_prefix.empty()) {
    if (!s.bus.channel_prefix.empty()) throw set_in_file("--channel-prefix", "channel_prefix");
    s.bus.channel_prefix = rig.channel_prefix;
  }
  if (!rig.source.empty()) {
    if (!o.source.empty()) throw set_in_file("--source", "source.kind");
    o.source = rig.source;
  }
  s.acquire_args.insert(s.acquire_args.begin(), rig.source_args.begin(), rig.source_args.end());
  if (!s.display_args.empty()) throw set_in_file("--fullscreen/--monitor/--panel-*", "[display]");
  s.display_args = rig_display_args(rig.display);
  s.rig_file = o.rig;
  s.rig_host = host.name;
  s.rig_session_host = rig.session_host;
  s.rig_viz_host = rig.viz_host;
  if (rig.viz_host.empty() || s.rig_remote_viz()) s.viz = false;  // none, or that PC's lab's
  if (s.rig_display_role() && (o.demo || !s.task.empty() || !o.protocol.empty()))
    throw std::invalid_argument("--host " + host.name +
                                " runs the viz only: give the session's options (--demo, --task, "
                                "--protocol, …) to the lab of the session host '" +
                                rig.session_host + "'");
}

}  // namespace

LabSettings lab_settings(const LabCliOptions& given) {
  LabCliOptions o = given;
  if (!o.rig.empty()) apply_rig(o);
  if (o.rig.empty() && !o.host.empty())
    throw std::invalid_argument("--host is a rig option: add --rig FILE");
  LabSettings s = o.settings;
  if (s.rig_display_role()) return s;  // the viz only; the session host checks the session
  std::string runs = o.runs, trials = o.trials;
  if (!o.protocol.empty()) {
    if (!s.task.empty())
      throw std::invalid_argument(
          "--protocol and --task: a protocol names its own tasks; give one");
    s.protocol = load_protocol(o.protocol);
    s.label = s.protocol->name;
    // The protocol's blocks set the schedule; --runs/--trials-per-run shorten them all.
    for (const auto& [flag, value] : {std::pair{"--schedule", &o.schedule}, {"--seed", &o.seed}})
      if (!value->empty())
        throw std::invalid_argument(std::string(flag) +
                                    " with --protocol: set it in the protocol file");
    if (!runs.empty()) s.runs_override = std::stoi(runs);
    if (!trials.empty()) s.trials_override = std::stoi(trials);
    runs.clear();
    trials.clear();
    s.device = "imu";
  }
  if (s.day > 0 && !s.protocol)
    throw std::invalid_argument("--day is a protocol option: add --protocol long-term");
  if (!o.participant_info.empty()) {
    std::ifstream in(o.participant_info);
    if (!in)
      throw std::invalid_argument("--participant-info " + o.participant_info + ": cannot open");
    try {
      s.participant_info = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw std::invalid_argument("--participant-info " + o.participant_info +
                                  ": not valid JSON (" + e.what() + ")");
    }
    if (!s.participant_info.is_object())
      throw std::invalid_argument(
          "--participant-info " + o.participant_info +
          ": expected a JSON object such as {\"age\": 27, \"dominant_hand\": \"right\"}");
  }
  const bool tasks = !s.task.empty() || s.protocol.has_value();
  const std::pair<const char*, const std::string*> pass[] = {
      {"--schedule", &o.schedule},   {"--seed", &o.seed},     {"--runs", &runs},
      {"--trials-per-run", &trials}, {"--dwell-s", &o.dwell}, {"--timeout-s", &o.timeout},
      {"--break-s", &o.break_s},     {"--clutch", &o.clutch}};
  for (const auto& [flag, value] : pass) {
    if (value->empty()) continue;
    if (!tasks)
      throw std::invalid_argument(std::string(flag) +
                                  " is a task option: add --task or --protocol");
    s.task_args.insert(s.task_args.end(), {flag, *value});
  }
  if (o.autostart) s.task_args.push_back("--autostart");
  const std::pair<const char*, const std::string*> person[] = {
      {"--day", &o.person_day}, {"--seed", &o.person_seed}, {"--participant-file", &o.person_file}};
  for (const auto& [flag, value] : person) {
    if (value->empty()) continue;
    if (!s.simulated_participant)
      throw std::invalid_argument("--participant-* options need --simulated-participant");
    s.participant_args.insert(s.participant_args.end(), {flag, *value});
  }
  if (s.training_targets >= 0 && !(s.protocol && s.simulated_participant))
    throw std::invalid_argument(
        "--training-targets is the simulated conductor's: add --protocol and "
        "--simulated-participant (a conductor places the targets on the operator panel)");
  if (s.simulated_participant && !tasks)
    throw std::invalid_argument("--simulated-participant needs --task or --protocol");
  if (s.simulated_participant && (s.device == "imu" || s.protocol) && s.q_sb != "1,0,0,0")
    throw std::invalid_argument(
        "--simulated-participant with --device imu: the simulated forearm "
        "carries the sensor unturned; leave --q-sb at 1,0,0,0");
  if (!s.task.empty() && s.label == "demo") s.label = s.task + "-" + s.device;
  bus::parse_quaternion(s.q_sb, "--q-sb");  // fail here, not in a child
  if (!s.calibration_file.empty()) {
    load_calibration_file(s.calibration_file);  // names the file and the field if it is wrong
    s.calibration_file = std::filesystem::absolute(s.calibration_file).string();
  }
  // Its contents the tracker checks (a wrong field fails the first block's start, naming it).
  if (!s.emg_config_file.empty())
    s.emg_config_file = std::filesystem::absolute(s.emg_config_file).string();
  // Before anything starts: a participant's session names its source (session_source.hpp).
  const SourceChoice choice =
      choose_session_source(o.source, s.acquire_args, tasks && !s.simulated_participant);
  if (!tasks && choice.kind != "sim")
    throw std::invalid_argument("--source " + choice.kind +
                                ": the scripted run (--demo) is the simulator; "
                                "a source is for --task and --protocol sessions");
  if (s.simulated_participant && (s.device == "imu" || s.protocol) && choice.kind != "sim")
    throw std::invalid_argument("--source " + choice.kind +
                                " with --simulated-participant: the simulated "
                                "participant's forearm is the (simulated) IMU");
  if (choice.pass_on) s.acquire_args.push_back("--source=" + choice.kind);
  s.source = choice.kind;
  if (o.demo && s.label.empty()) s.label = "demo";
  return s;
}

int run_lab_cli(const LabCliOptions& o, std::FILE* out) {
  if (!o.write_protocol.empty()) {
    std::fputs(protocol_preset_text(o.write_protocol).c_str(), out);
    return 0;
  }
  const LabSettings s = lab_settings(o);
  bus::install_shutdown_handler();
  if (s.rig_display_role()) return run_rig_display(s, s.rig_host);
  return run_lab_session(s);
}

}  // namespace forearm::lab

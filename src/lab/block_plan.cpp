#include "lab/block_plan.hpp"

#include "lab/emg_config_keeper.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace forearm::lab {

std::vector<BlockPlan> plan_blocks(const LabSettings& s) {
  std::vector<BlockPlan> plans;
  if (s.protocol) {
    const Protocol& p = *s.protocol;
    for (size_t i = 0; i < p.blocks.size(); ++i) {
      if (!s.training && p.blocks[i].training) continue;  // --no-training: folders keep numbers
      BlockPlan plan{p.blocks[i], fmt::format("{:02d}-{}", i + 1, p.blocks[i].name), {}};
      if (!s.training) plan.block.guided_training.reset();
      if (plan.block.kind == BlockKind::kTask)
        plan.task_args =
            task_block_arguments(p, plan.block, s.day, s.runs_override, s.trials_override);
      if (const auto& t = plan.block.guided_training) {
        plan.task_args.insert(plan.task_args.end(), {"--training", "--training-radius-deg",
                                                     fmt::format("{}", t->radius_deg)});
        if (!t->schedule.empty())
          plan.task_args.insert(plan.task_args.end(), {"--training-schedule", t->schedule});
      }
      plan.task_args.insert(plan.task_args.end(), s.task_args.begin(), s.task_args.end());
      plans.push_back(std::move(plan));
    }
  } else if (!s.task.empty()) {
    ProtocolBlock b;
    b.name = s.task + "-" + s.device;
    b.task = s.task;
    b.device = s.device;
    BlockPlan plan{b, "", {"--task", s.task}};
    plan.task_args.insert(plan.task_args.end(), s.task_args.begin(), s.task_args.end());
    plans.push_back(std::move(plan));
  }
  return plans;
}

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

fs::path results_dir(const fs::path& dir, const BlockPlan& plan) {
  return dir / "tac" / plan.folder;
}

fs::path frames_dir(const fs::path& dir, const BlockPlan& plan) {
  return dir / "frames" / plan.folder;
}

fs::path latency_file(const fs::path& dir, const BlockPlan& plan) {
  if (plan.folder.empty()) return dir / "latency.json";
  return (plan.block.kind == BlockKind::kTask ? results_dir(dir, plan) : frames_dir(dir, plan)) /
         "latency.json";
}

std::string block_device(const BlockPlan& plan) {
  return plan.block.kind == BlockKind::kAlignment ? "imu" : plan.block.device;
}

std::vector<std::string> node_command(const LabSettings& s, const std::string& executable,
                                      const std::vector<std::string>& args) {
  std::vector<std::string> argv = {(fs::path(s.bin_dir) / executable).string(),
                                   "--lcm-url=" + s.bus.lcm_url};
  // An empty "--channel-prefix=" would make CLI11 take the next argument as the value.
  if (!s.bus.channel_prefix.empty()) argv.push_back("--channel-prefix=" + s.bus.channel_prefix);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

std::vector<std::string> recorder_command(const LabSettings& s, const fs::path& log) {
  return {(fs::path(s.bin_dir) / "forearm-record").string(),
          "--lcm-url=" + bus::with_receive_buffer(s.bus.lcm_url),
          "--channel=" +
              (s.bus.channel_prefix.empty() ? std::string(".*") : s.bus.channel_prefix + ".*"),
          log.string()};
}

std::vector<std::string> tracker_arguments(const LabSettings& s, const std::string& q_sb,
                                           const fs::path& dir, bool live_calibration_saved,
                                           const std::string& device,
                                           const std::string& emg_config) {
  std::vector<std::string> track = {"--q-sb", q_sb, "--filter", s.filter};
  const fs::path live = dir / "calibration-live.json";
  if (live_calibration_saved)
    track.insert(track.end(), {"--calibration", live.string()});
  else if (!s.calibration_file.empty())
    track.insert(track.end(), {"--calibration", s.calibration_file});
  track.insert(track.end(), {"--calibration-out", live.string()});
  if (device == "emg4") track.insert(track.end(), {"--scheme", "emg4"});
  if (!emg_config.empty()) track.insert(track.end(), {"--emg-config", emg_config});
  track.insert(track.end(), {"--emg-config-out", (dir / kEmgConfigFile).string()});
  return track;
}

std::vector<std::string> scripted_acquire_arguments(const LabSettings& s) {
  return {"--rate",
          fmt::format("{}", s.rate_hz),
          "--duration",
          fmt::format("{}", s.motion_s),
          "--motion-duration",
          fmt::format("{}", s.motion_s),
          "--rest",
          fmt::format("{}", s.rest_s),
          "--q-sb",
          s.q_sb};
}

std::vector<std::string> block_acquire_arguments(const LabSettings& s) {
  std::vector<std::string> args = {"--rate", fmt::format("{}", s.rate_hz), "--q-sb", s.q_sb};
  if (std::find(s.acquire_args.begin(), s.acquire_args.end(), "--motion") == s.acquire_args.end())
    args.insert(args.end(), {"--motion", "static"});
  args.insert(args.end(), s.acquire_args.begin(), s.acquire_args.end());
  return args;
}

bool participant_is_the_imu(const LabSettings& s, const std::string& device) {
  return s.simulated_participant && device == "imu";
}

std::vector<std::string> participant_arguments(const LabSettings& s, const std::string& device) {
  std::vector<std::string> person = {"--device", device};
  if (device == "imu") person.insert(person.end(), {"--rate-hz", fmt::format("{}", s.rate_hz)});
  if (!s.group.empty()) person.insert(person.end(), {"--group", s.group});
  const bool has_day = std::find(s.participant_args.begin(), s.participant_args.end(), "--day") !=
                       s.participant_args.end();
  if (s.day > 0 && !has_day) person.insert(person.end(), {"--day", std::to_string(s.day)});
  person.insert(person.end(), s.participant_args.begin(), s.participant_args.end());
  return person;
}

std::vector<std::string> task_arguments(const LabSettings& s, const fs::path& dir,
                                        const BlockPlan& plan) {
  std::vector<std::string> task = {"--device", block_device(plan), "--results",
                                   results_dir(dir, plan).string()};
  if (!s.participant_id.empty()) task.insert(task.end(), {"--participant", s.participant_id});
  if (!s.group.empty()) task.insert(task.end(), {"--group", s.group});
  task.insert(task.end(), plan.task_args.begin(), plan.task_args.end());
  return task;
}

std::vector<std::string> questionnaire_viz_arguments(const LabSettings& s, const fs::path& dir,
                                                     const BlockPlan& plan, bool headless) {
  if (!s.protocol || s.questionnaire.empty() || s.questionnaire == "none" || headless ||
      s.simulated_participant || s.participant_id.empty())
    return {};
  return {"--questionnaire",
          s.questionnaire,
          "--questionnaire-out",
          (dir / "questionnaire.jsonl").string(),
          "--block",
          plan.block.name};
}

std::vector<std::string> viz_arguments(const LabSettings& s, const BlockPlan* plan,
                                       const fs::path& frames, const fs::path& latency,
                                       bool headless) {
  std::vector<std::string> viz = {"--frames-dir",    frames.string(),
                                  "--frame-every-s", fmt::format("{}", s.frame_every_s),
                                  "--latency-out",   latency.string()};
  if (headless) viz.push_back("--headless");
  if (!headless) viz.insert(viz.end(), s.display_args.begin(), s.display_args.end());
  if (plan && plan->block.kind == BlockKind::kTask) {
    // The participant's device: the pointer in the window, or a simulated participant's
    // mouse on the bus; the tracker's set-points otherwise.
    if (plan->block.device == "mouse" && s.simulated_participant)
      viz.insert(viz.end(), {"--setpoints-from", "mouse"});
    else if (plan->block.device == "mouse")
      viz.insert(viz.end(), {"--input", "mouse"});
    else
      viz.insert(viz.end(), {"--setpoints-from", "tracker"});
    if (!headless) viz.push_back("--operator-panel");  // the conductor drives the task
  } else if (plan) {
    viz.insert(viz.end(), {"--setpoints-from", "tracker"});
    if (!headless) viz.push_back("--operator-panel");  // shows the alignment's guidance
  }
  if (plan && !s.participant_id.empty()) viz.insert(viz.end(), {"--participant", s.participant_id});
  if (plan && !s.group.empty()) viz.insert(viz.end(), {"--group", s.group});
  return viz;
}

}  // namespace forearm::lab

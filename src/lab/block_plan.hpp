#pragma once
// What a forearm-lab session will run, decided before anything starts: its blocks (a protocol's,
// the one --task, or none for the scripted demo), where each block's files go, and every node's
// command line. Plain functions of the settings, so the plan is tested without processes; the
// session runner (lab_session.cpp) only starts what this says.

#include "lab/lab_settings.hpp"
#include "lab/protocol.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace forearm::lab {

// One block of the session as it runs: the protocol's block, its folder name ("" for a single
// --task session, whose results stay in tac/ and frames/) and forearm-task's options.
struct BlockPlan {
  ProtocolBlock block;
  std::string folder;
  std::vector<std::string> task_args;
};

// The protocol's blocks ("01-<name>", …), the one --task block, or none (the scripted run).
// A guided training becomes forearm-task's --training; without settings.training (--no-training)
// the guided trainings are dropped and the training blocks left out (the others keep their
// numbers).
// Throws what task_block_arguments throws, before anything starts.
std::vector<BlockPlan> plan_blocks(const LabSettings& settings);

// <root>/<stamp>-<label>, or for a participant <root>/<id>/<date>/<stamp>-<label>, with "-2",
// "-3", … when that exists; created. Throws std::runtime_error naming the folder.
std::filesystem::path make_session_folder(const LabSettings& settings);

// A block's results, frames and latency file in the session folder `dir`. The latency file is
// next to the block's results, where forearm-report looks; an alignment block has none.
std::filesystem::path results_dir(const std::filesystem::path& dir, const BlockPlan& plan);
std::filesystem::path frames_dir(const std::filesystem::path& dir, const BlockPlan& plan);
std::filesystem::path latency_file(const std::filesystem::path& dir, const BlockPlan& plan);

// The device of a block: an alignment block is done with the IMU.
std::string block_device(const BlockPlan& plan);

// A node's command line: the executable in bin_dir, the bus options, then its own arguments.
std::vector<std::string> node_command(const LabSettings& settings, const std::string& executable,
                                      const std::vector<std::string>& args);

// forearm-record for the whole session: every channel of the session's prefix into `log`.
std::vector<std::string> recorder_command(const LabSettings& settings,
                                          const std::filesystem::path& log);

// A tracker's options: alignment `q_sb`, integrator, and the calibration in effect (a live one
// of this session when `live_calibration_saved`, else the given file); a live calibration is
// saved as calibration-live.json in `dir`. emg4 blocks track the four-channel scheme. The sEMG
// config starts from `emg_config` ("" for the tracker's defaults; emg_config_keeper.hpp) and an
// accepted adjustment is saved as emg_config.json in `dir`.
std::vector<std::string> tracker_arguments(const LabSettings& settings, const std::string& q_sb,
                                           const std::filesystem::path& dir,
                                           bool live_calibration_saved, const std::string& device,
                                           const std::string& emg_config = "");

// The scripted demo's source: a fixed motion of motion_s after rest_s.
std::vector<std::string> scripted_acquire_arguments(const LabSettings& settings);

// A block's source: a static forearm unless the acquire_args name a motion.
std::vector<std::string> block_acquire_arguments(const LabSettings& settings);

// A simulated participant with the IMU is the IMU itself (its forearm moves the simulator), so
// no forearm-acquire runs then.
bool participant_is_the_imu(const LabSettings& settings, const std::string& device);

std::vector<std::string> participant_arguments(const LabSettings& settings,
                                               const std::string& device);

// forearm-task for a task block, its results in results_dir.
std::vector<std::string> task_arguments(const LabSettings& settings,
                                        const std::filesystem::path& dir, const BlockPlan& plan);

// forearm-viz: frames and latency where given; for a block (`plan` not null) the set-points the
// participant's device gives and, with a window, the operator panel.
// The viz's questionnaire options for block `plan` (--questionnaire, --questionnaire-out
// <dir>/questionnaire.jsonl, --block), or none: only in a protocol, with a participant who is
// not simulated, and with the operator panel shown (not headless).
std::vector<std::string> questionnaire_viz_arguments(const LabSettings& settings,
                                                     const std::filesystem::path& dir,
                                                     const BlockPlan& plan, bool headless);

std::vector<std::string> viz_arguments(const LabSettings& settings, const BlockPlan* plan,
                                       const std::filesystem::path& frames,
                                       const std::filesystem::path& latency, bool headless);

}  // namespace forearm::lab

#pragma once
// A study protocol: the sequence of blocks of one participant's session, the way thesis §6.3.1
// describes one (four-channel cursor task, four-channel repositioning task, alignment, IMU
// cursor task, IMU repositioning task, mouse cursor task), with the target lists, the breaks and
// the participant metadata to record. forearm-lab runs it block by block (lab_session.hpp).
//
// A protocol is a JSON file people edit (data/protocols/*.json; the thesis' two-DoF, single-DoF
// and long-term protocols ship compiled in as presets, `forearm-lab --write-protocol NAME` prints
// one to start from). Every error names the file and the field.
//
// Decisions where the thesis is silent:
//  - One seed per protocol (overridable per block): blocks of the same task get the same targets
//    whatever the device, as §5.5.1 requires ("same targets for every input device").
//  - A block's numbers (runs, trials per run, dwell, timeout, break) default to the protocol's,
//    then to forearm-task's presets (Table 5.1); `forearm-lab --runs/--trials-per-run` shorten
//    every task block at once (a pilot, CI), and the manifest records that they did.
//  - The long-term protocol is one day's session; the day comes from the command line.
//  - Guided training (§6.3.1, "guided_training" on a task block): before the block's test,
//    forearm-task runs a training phase where the conductor places targets on the operator
//    panel and ends it with Start test; `targets` is how many the thesis names (about ten; the
//    simulated conductor places that many), `radius_deg` the size of a cursor target placed.
//    "schedule": "long-term" trains on the day's own training list instead (§5.5.3, the
//    long-term preset), placed by the task runner, then the conductor's Start test (targets
//    then defaults to 0). A block with "training": true is a training list of its own, run
//    and recorded as such (kept for protocol files that have one). --no-training skips all.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace forearm::lab {

enum class BlockKind {
  kTask,       // a TAC task with one device, run by forearm-task
  kAlignment,  // the tracker's guided sensor-to-forearm alignment (§5.3.2)
};

struct GuidedTraining {
  int targets = 10;
  std::string schedule;     // "" (the conductor places every target) | "long-term"
  double radius_deg = 5.4;  // the middle of the test targets' U(1.8°, 9°)
  std::string instructions;
};

struct ProtocolBlock {
  std::string name;  // unique within the protocol; part of the block's folder name
  BlockKind kind = BlockKind::kTask;
  std::string instructions;  // for the operator (printed when the block starts)

  // kind == task
  std::string task;    // cursor | prosthesis | single_dof
  std::string device;  // imu | emg4 | mouse
  std::optional<int> runs, trials_per_run;
  std::optional<double> dwell_s, timeout_s, break_s;
  std::optional<uint64_t> seed;
  std::string long_term_list;  // "" | training | test: that list of the session's day
  bool training = false;       // recorded, but not part of the evaluation (§6.3.3)
  std::optional<GuidedTraining> guided_training;  // a training phase before the test (§6.3.1)
};

struct Protocol {
  std::string name, title, source, description;
  std::vector<std::string> participant_fields;  // metadata to record about the participant
  uint64_t seed = 1;
  std::optional<double> dwell_s, timeout_s, break_s;
  std::vector<ProtocolBlock> blocks;
  nlohmann::json document;  // the file as read, copied into the session folder
};

// Parses and validates a protocol document; `where` names its source in error messages.
// Throws std::runtime_error "<where>: <field>: <what is wrong>".
Protocol parse_protocol(const nlohmann::json& document, const std::string& where);

// A preset's name (two-dof, single-dof, long-term) or a protocol file's path.
Protocol load_protocol(const std::string& name_or_path);

std::vector<std::string> protocol_preset_names();
// The preset's JSON text as shipped; throws std::invalid_argument naming the presets.
std::string protocol_preset_text(const std::string& name);

// forearm-task's options for a task block: the schedule (seed, runs, trials, long-term list of
// `day`), dwell, timeout and break. `runs_override`/`trials_override` > 0 shorten the block.
std::vector<std::string> task_block_arguments(const Protocol& protocol, const ProtocolBlock& block,
                                              int day, int runs_override, int trials_override);

}  // namespace forearm::lab

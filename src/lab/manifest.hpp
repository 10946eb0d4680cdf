#pragma once
// The session's manifest.json: what was asked (label, bus, protocol, run options, participant),
// what ran (each node's command line and exit, the restarts, the failed node), what was settled
// (alignment, calibration) and heard (the sources), block by block. It is rewritten whole at
// every step of the session (start, each block's start and end, each restart, the end), so a
// session that dies still leaves a manifest saying how far it got.
//
// The Manifest keeps the records that build up (blocks, nodes, restarts); what the session knows
// only at the moment of a write (the bus's, the children's) comes in a ManifestMoment. No bus and
// no processes here: tested on plain data.

#include "lab/block_plan.hpp"
#include "lab/lab_settings.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace forearm::lab {

// What the session knows at the moment of a write.
struct ManifestMoment {
  nlohmann::json alignment, calibration;  // null: none yet
  std::vector<nlohmann::json> refused_alignments;
  nlohmann::json emg_config;    // EmgConfigKeeper::manifest_record; null: not recorded
  nlohmann::json source;        // the session's (SessionSource::json)
  nlohmann::json block_source;  // the current block's
  struct Node {
    std::string name, command_line;
    bool running = false;
    int nice = 0;
  };
  std::vector<Node> nodes;  // the children now, in the order they were started
  nlohmann::json rig;       // null, or the rig's hosts and the display host's link (RigLink)
};

class Manifest {
 public:
  // `source_version`: git describe of the build's source tree; `headless`: the viz renders
  // offscreen; `dir`: the session folder, where manifest.json goes and the nodes' files are read.
  Manifest(LabSettings settings, std::string source_version, bool headless,
           std::filesystem::path dir);

  // The protocol's blocks, each "to do" until it starts (nothing without a protocol).
  void plan(const std::vector<BlockPlan>& plans);
  // Block i starts: the nodes stopped from now on belong to it.
  void block_started(size_t i);
  // A protocol's block i ended with `outcome`: its source, latency, results summary (run 0 of
  // the block's summary.json), what its guided training did (training/training.json) and, for
  // an accepted alignment block, the alignment.
  void block_ended(size_t i, const BlockPlan& plan, const std::string& outcome,
                   const nlohmann::json& block_source, const nlohmann::json& alignment);
  // A node stopped: its command line and exit, in the session's nodes or the current block's.
  void node_stopped(const std::string& name, const std::string& command_line,
                    const std::string& exit);
  void restarted(const std::string& node, const std::string& status, const std::string& block,
                 int restart);
  void failed(const std::string& node) { failed_node_ = node; }

  const std::vector<nlohmann::json>& blocks() const { return blocks_; }
  size_t restart_count() const { return restarts_.size(); }

  // The document for `outcome` ("running", "completed", …) and the log's state ("recording",
  // "complete", "unreadable", "missing"). Folds the moment's block source and block nodes into
  // the current block's record.
  nlohmann::json document(const std::string& outcome, const std::string& log_state,
                          const ManifestMoment& now);
  // document(), written to <dir>/manifest.json whole or not at all.
  void write(const std::string& outcome, const std::string& log_state, const ManifestMoment& now);

 private:
  LabSettings s_;
  std::string source_version_;
  bool headless_;
  std::filesystem::path dir_;
  std::vector<nlohmann::json> blocks_;
  std::vector<nlohmann::json> restarts_;
  nlohmann::json nodes_ = nlohmann::json::object();
  int current_block_ = -1;
  std::string failed_node_;
};

// A block's record before it runs: name, folder, kind and, for a task, task, device, training,
// results folder and forearm-task's options.
nlohmann::json block_record(const BlockPlan& plan, const std::string& state);

}  // namespace forearm::lab

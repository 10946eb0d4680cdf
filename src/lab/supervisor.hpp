#pragma once
// The session's child processes and the rules for them: started with their priority and output
// forwarding, restarted after a crash where that is safe (up to max_restarts per node and block),
// and stopped in an order that loses nothing: source first, consumers next, recorder last.
//
// The rules (which nodes may restart, what a node's exit means) are plain functions, tested
// without processes; the Supervisor applies them to ChildProcess. Why a node may restart:
// the viz is display only; the IMU source's gap is bridged by the tracker (it freezes the
// set-point and wants a new activation); a simulated participant resumes; forearm-lsl-out's
// streams keep their source ids, so LabRecorder reconnects. The tracker (control state), the
// task runner (the results) and the recorder (the log) may not: their crash ends the session.

#include "lab/child_process.hpp"

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace forearm::lab {

// Nodes that may be restarted after a crash.
bool restartable(const std::string& node);

// Nodes that run for the whole session rather than for one block (recorder, lsl-out).
bool session_node(const std::string& node);

// The recorder and the real-time path (source, tracker) run at raised priority where allowed:
// the tracker's latency is the control loop's. A nice value; 0 for the others.
int priority_for(const std::string& node);

enum class ExitVerdict {
  kIgnore,   // expected: a simulated participant leaves when the task is done
  kDone,     // the block (or the scripted run) is over
  kRestart,  // restart the node
  kFail,     // the session ends with this node as its failed node
};

// What a node's exit during a block means, when it has been restarted `restarts_in_block`
// times in this block already.
ExitVerdict judge_block_exit(const std::string& node, const ExitStatus& status,
                             int restarts_in_block, int max_restarts);

// During the scripted demo run: the source's clean end is the end; any other exit fails it.
ExitVerdict judge_scripted_exit(const std::string& node, const ExitStatus& status);

class Supervisor {
 public:
  // What the supervisor needs from the session while it stops nodes.
  struct Hooks {
    std::function<void(double seconds)> pause;  // keeps the bus served meanwhile
    std::function<void()> deactivate;           // sends DEACTIVATE to the tracker
    std::function<void(const ChildProcess&, const ExitStatus&)> stopped;  // for the manifest
  };
  explicit Supervisor(Hooks hooks) : hooks_(std::move(hooks)) {}

  // A "[lab] …" line, never interleaved with a child's forwarded line.
  void say(const std::string& text);
  // The lock around the terminal, for several lines at once.
  std::mutex& output_mutex() { return output_mutex_; }

  void start(const std::string& name, std::vector<std::string> argv);
  // Starts `crashed` again with its command line; returns how often it has been restarted in
  // this block (1 the first time).
  int restart(ChildProcess& crashed, const ExitStatus& status, int max_restarts);
  // A new block: its nodes' restarts count from zero.
  void new_block() { restarts_in_block_.clear(); }
  int restarts_in_block(const std::string& name) const;

  struct Exited {
    ChildProcess* child;
    ExitStatus status;
  };
  // The children that have exited, in the order they were started.
  std::vector<Exited> exited();
  ChildProcess* child(const std::string& name);
  const std::vector<std::unique_ptr<ChildProcess>>& children() const { return children_; }

  // Stops one node (`sig`, then SIGKILL after `timeout_s`) and tells hooks.stopped.
  void stop(const std::string& name, int sig, double timeout_s);
  // A block's nodes: source first, so nothing new arrives; then the consumers, each of which
  // publishes a final status. The session's nodes stay.
  void stop_block_nodes();
  // Everything: the block's nodes, lsl-out, and the recorder last.
  void stop_all();

 private:
  Hooks hooks_;
  std::mutex output_mutex_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
  std::map<std::string, std::vector<std::string>> commands_;
  std::map<std::string, int> restarts_in_block_;
};

}  // namespace forearm::lab

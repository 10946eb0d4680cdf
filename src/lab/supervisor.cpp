#include "lab/supervisor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdio>

namespace forearm::lab {

bool restartable(const std::string& node) {
  return node == "viz" || node == "acquire" || node == "participant" || node == "lsl-out";
}

bool session_node(const std::string& node) { return node == "recorder" || node == "lsl-out"; }

int priority_for(const std::string& node) {
  if (node == "recorder") return -10;
  if (node == "track" || node == "acquire") return -5;
  return 0;
}

ExitVerdict judge_block_exit(const std::string& node, const ExitStatus& status,
                             int restarts_in_block, int max_restarts) {
  const bool clean = status.code == 0 && status.signal == 0;
  if (node == "participant" && clean) return ExitVerdict::kIgnore;
  if (node == "task" && clean) return ExitVerdict::kDone;
  if (restartable(node) && restarts_in_block < max_restarts) return ExitVerdict::kRestart;
  return ExitVerdict::kFail;
}

ExitVerdict judge_scripted_exit(const std::string& node, const ExitStatus& status) {
  return node == "acquire" && status.code == 0 && status.signal == 0 ? ExitVerdict::kDone
                                                                     : ExitVerdict::kFail;
}

void Supervisor::say(const std::string& text) {
  std::lock_guard<std::mutex> lock(output_mutex_);
  std::printf("[lab] %s\n", text.c_str());
  std::fflush(stdout);
}

void Supervisor::start(const std::string& name, std::vector<std::string> argv) {
  children_.push_back(
      std::make_unique<ChildProcess>(name, argv, output_mutex_, priority_for(name)));
  commands_[name] = std::move(argv);
  say(fmt::format("started {} (pid {}): {}", name, children_.back()->pid(),
                  children_.back()->command_line()));
}

int Supervisor::restart(ChildProcess& crashed, const ExitStatus& status, int max_restarts) {
  const std::string name = crashed.name();
  const int n = ++restarts_in_block_[name];
  std::fprintf(
      stderr,
      "forearm-lab: warning: node '%s' %s; restarting it (%d of at most %d in this block)\n",
      name.c_str(), status.describe().c_str(), n, max_restarts);
  children_.erase(std::remove_if(children_.begin(), children_.end(),
                                 [&](const auto& c) { return c.get() == &crashed; }),
                  children_.end());
  start(name, commands_[name]);
  return n;
}

int Supervisor::restarts_in_block(const std::string& name) const {
  const auto it = restarts_in_block_.find(name);
  return it == restarts_in_block_.end() ? 0 : it->second;
}

std::vector<Supervisor::Exited> Supervisor::exited() {
  std::vector<Exited> out;
  for (auto& c : children_)
    if (const auto status = c->poll()) out.push_back({c.get(), *status});
  return out;
}

ChildProcess* Supervisor::child(const std::string& name) {
  for (auto& c : children_)
    if (c->name() == name) return c.get();
  return nullptr;
}

void Supervisor::stop(const std::string& name, int sig, double timeout_s) {
  for (auto it = children_.begin(); it != children_.end(); ++it) {
    ChildProcess& c = **it;
    if (c.name() != name) continue;
    const bool was_running = !c.poll();
    const ExitStatus st = c.stop(sig, timeout_s);
    if (was_running && st.signal == SIGKILL) say(name + " did not stop in time and was killed");
    hooks_.stopped(c, st);
    children_.erase(it);
    return;
  }
}

void Supervisor::stop_block_nodes() {
  stop("task", SIGTERM, 3.0);  // first: a running trial is kept, as aborted
  stop("participant", SIGTERM, 3.0);
  stop("acquire", SIGTERM, 3.0);
  hooks_.pause(0.3);  // the tracker drains the last samples
  if (child("track") && !child("track")->poll()) hooks_.deactivate();
  hooks_.pause(0.1);
  stop("track", SIGTERM, 3.0);
  stop("viz", SIGTERM, 5.0);
  // The recorder receives the final statuses, and nothing of this block is left queued.
  hooks_.pause(0.3);
}

void Supervisor::stop_all() {
  stop_block_nodes();
  stop("lsl-out", SIGTERM, 3.0);  // after the block's nodes: it pushes their last messages
  stop("recorder", SIGINT, 5.0);
}

}  // namespace forearm::lab

#pragma once
// A supervised child process: started with its output forwarded line by line behind a prefix
// ("[track] …"), polled for exit, stopped with a signal and a deadline. A child dies with the
// lab (PR_SET_PDEATHSIG), so a crashed lab leaves nothing running.

#include <sys/types.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace forearm::lab {

struct ExitStatus {
  int code = 0;    // exit code, or 128 + signal
  int signal = 0;  // 0 when it exited normally
  std::string describe() const;
};

class ChildProcess {
 public:
  // Starts argv[0] (a path) in its own process group, so a terminal's Ctrl-C reaches only the
  // lab, which then stops the children in order. Throws std::runtime_error if it cannot start.
  // `nice` < 0 raises its priority where that is permitted (root, or CAP_SYS_NICE); elsewhere
  // it runs at the lab's own priority. nice_value() says what it got.
  ChildProcess(std::string name, std::vector<std::string> argv, std::mutex& output_mutex,
               int nice = 0);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  std::string command_line() const;
  int nice_value() const;

  // The exit status once it has exited (non-blocking).
  std::optional<ExitStatus> poll();
  // Sends `sig`, waits up to `timeout_s`, then SIGKILL. Returns the final status.
  ExitStatus stop(int sig, double timeout_s);

 private:
  void forward(int fd);

  std::string name_;
  std::vector<std::string> argv_;
  std::mutex& output_mutex_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> exit_;
  std::thread out_thread_, err_thread_;
};

}  // namespace forearm::lab

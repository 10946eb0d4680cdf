#include "lab/child_process.hpp"

#include <cerrno>
#include <fcntl.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace forearm::lab {

std::string ExitStatus::describe() const {
  if (signal != 0)
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with code " + std::to_string(code);
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           std::mutex& output_mutex, int nice)
    : name_(std::move(name)), argv_(std::move(argv)), output_mutex_(output_mutex) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0)
    throw std::runtime_error("pipe: " + std::string(strerror(errno)));
  // The exec error pipe closes on a successful exec; a message on it means exec failed.
  int exec_pipe[2];
  if (pipe2(exec_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(strerror(errno)));
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork: " + std::string(strerror(errno)));
  if (pid_ == 0) {
    setpgid(0, 0);
    if (nice != 0) setpriority(PRIO_PROCESS, 0, nice);  // best effort: EPERM leaves it as it is
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);  // the lab died before prctl took effect
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(err_pipe[0]);
    close(exec_pipe[0]);
    std::vector<char*> args;
    for (auto& a : argv_) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    const int e = errno;
    (void)!write(exec_pipe[1], &e, sizeof e);
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  close(exec_pipe[1]);
  int exec_errno = 0;
  const ssize_t n = read(exec_pipe[0], &exec_errno, sizeof exec_errno);
  close(exec_pipe[0]);
  out_thread_ = std::thread(&ChildProcess::forward, this, out_pipe[0]);
  err_thread_ = std::thread(&ChildProcess::forward, this, err_pipe[0]);
  if (n == sizeof exec_errno) {
    waitpid(pid_, nullptr, 0);
    exit_ = ExitStatus{127, 0};
    throw std::runtime_error("cannot start " + name_ + " (" + argv_[0] +
                             "): " + strerror(exec_errno) +
                             "; build it first ('make build') or pass --bin-dir");
  }
}

ChildProcess::~ChildProcess() {
  if (!exit_) stop(SIGTERM, 2.0);
  if (out_thread_.joinable()) out_thread_.join();
  if (err_thread_.joinable()) err_thread_.join();
}

int ChildProcess::nice_value() const {
  errno = 0;
  const int value = getpriority(PRIO_PROCESS, pid_);
  return errno == 0 ? value : 0;
}

std::string ChildProcess::command_line() const {
  std::string s;
  for (const auto& a : argv_) s += (s.empty() ? "" : " ") + a;
  return s;
}

void ChildProcess::forward(int fd) {
  FILE* in = fdopen(fd, "r");
  if (!in) return;
  char* line = nullptr;
  size_t cap = 0;
  while (getline(&line, &cap, in) > 0) {
    std::lock_guard<std::mutex> lock(output_mutex_);
    std::fprintf(stdout, "[%s] %s", name_.c_str(), line);
    const size_t len = std::strlen(line);
    if (len == 0 || line[len - 1] != '\n') std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  free(line);
  fclose(in);
}

namespace {
ExitStatus decode(int status) {
  if (WIFSIGNALED(status)) return {128 + WTERMSIG(status), WTERMSIG(status)};
  return {WEXITSTATUS(status), 0};
}
}  // namespace

std::optional<ExitStatus> ChildProcess::poll() {
  if (exit_) return exit_;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) exit_ = decode(status);
  return exit_;
}

ExitStatus ChildProcess::stop(int sig, double timeout_s) {
  if (poll()) return *exit_;
  kill(pid_, sig);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (poll()) return *exit_;
    usleep(5000);
  }
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  exit_ = decode(status);
  return *exit_;
}

}  // namespace forearm::lab

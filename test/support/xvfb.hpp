#pragma once
// A windowed test's X server: an Xvfb of its own on a free display, and the X tools (xdotool,
// which sends XTest events, and xwd) that drive and read its windows as a person would. Shared
// by the windowed process tests (test_process_viz_window, test_process_lab_questionnaire_window).

#include "support/run_command.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace forearm::test {

constexpr const char* kXvfb = "/usr/bin/Xvfb";
constexpr const char* kXdotool = "/usr/bin/xdotool";
constexpr const char* kXwd = "/usr/bin/xwd";
constexpr int kScreenW = 1280, kScreenH = 1024;

inline std::string missing_tools() {
  std::string missing;
  for (const char* tool : {kXvfb, kXdotool, kXwd})
    if (!std::filesystem::exists(tool)) missing += std::string(missing.empty() ? "" : ", ") + tool;
  return missing;
}

// An Xvfb of its own: -displayfd makes the server pick a free display number and write it to
// the pipe once it accepts clients. Killed (SIGTERM, then reaped) by the destructor.
class Xvfb {
 public:
  Xvfb() {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      // Xvfb tries display numbers in use and says so on stderr: noise in the test's output.
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) dup2(null, STDERR_FILENO);
      const std::string fd = std::to_string(fds[1]);
      const std::string screen = std::to_string(kScreenW) + "x" + std::to_string(kScreenH) + "x24";
      execl(kXvfb, kXvfb, "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten",
            "tcp", "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::string number;
    char c = 0;
    while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    if (!number.empty()) display_ = ":" + number;
  }
  ~Xvfb() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

// Every process a test starts (viz, xdotool, xwd) talks to this test's Xvfb.
inline CommandResult x_command(const std::vector<std::string>& argv, double timeout_s = 10) {
  CommandOptions o;
  o.timeout_s = timeout_s;
  return run_command(argv, o);
}

inline std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// The X window id of the window named `name`, once it is mapped ("" after 10 s).
inline std::string x_window(const std::string& name) {
  const CommandResult r =
      x_command({kXdotool, "search", "--sync", "--onlyvisible", "--name", name}, 15);
  std::istringstream lines(r.out);
  std::string id;
  std::getline(lines, id);
  return trimmed(id);
}

// x, y, width, height of a window from xdotool getwindowgeometry --shell.
inline std::array<int, 4> x_geometry(const std::string& id) {
  const CommandResult r = x_command({kXdotool, "getwindowgeometry", "--shell", id});
  std::array<int, 4> g{-1, -1, -1, -1};
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    const int value = std::atoi(line.c_str() + eq + 1);
    if (key == "X") g[0] = value;
    if (key == "Y") g[1] = value;
    if (key == "WIDTH") g[2] = value;
    if (key == "HEIGHT") g[3] = value;
  }
  return g;
}

}  // namespace forearm::test

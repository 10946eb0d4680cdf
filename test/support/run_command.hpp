#pragma once
// Running a real executable from a test: arguments, environment changes, captured output, a
// time limit after which it is killed (and the test fails rather than hangs).

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace forearm::test {

struct CommandResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  bool timed_out = false;
  std::string out;
  std::string err;
};

struct CommandOptions {
  double timeout_s = 60.0;
  // Variables to set (value) or unset (nullopt) in the child's environment.
  std::map<std::string, std::optional<std::string>> env;
  // Things to do to the running process, each once, `at_s` seconds after it started.
  struct Action {
    double at_s;
    std::function<void(int pid)> run;
  };
  std::vector<Action> actions;
};

CommandResult run_command(const std::vector<std::string>& argv, const CommandOptions& options = {});

// FOREARM_BIN_DIR "/" name
std::string bin(const std::string& name);

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A multicast URL on a port no other test uses (distinct per test process), so that tests that
// run at once never hear each other.
std::string isolated_lcm_url();

}  // namespace forearm::test

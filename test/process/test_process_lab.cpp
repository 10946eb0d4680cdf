// forearm-lab's supervision with real processes: a node that dies is named and the rest are
// stopped; SIGTERM stops everything cleanly; in both cases nothing is left running and the log
// is complete and readable. Bad input gets one clear line and a non-zero exit.
#include "support/run_command.hpp"
#include "support/session_log.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

// Processes whose command line mentions this prefix, i.e. the nodes of one test's session.
int count_processes_with(const std::string& text) {
  const CommandResult r = run_command({"/usr/bin/pgrep", "-f", "-c", "--", text});
  return std::atoi(r.out.c_str());
}

void kill_processes_with(const std::string& text, const char* sig) {
  run_command({"/usr/bin/pkill", sig, "-f", "--", text});
}

std::vector<std::string> lab_command(const std::string& root, const std::string& prefix,
                                     const std::string& duration) {
  return {bin("forearm-lab"),
          "--session-root",
          root,
          "--duration",
          duration,
          "--no-viz",
          "--lcm-url",
          isolated_lcm_url(),
          "--channel-prefix",
          prefix};
}

TEST(LabProcess, ANodeThatDiesIsNamedAndTheRestAreStopped) {
  TempDir root("lab-death");
  const std::string prefix = "DEATH" + std::to_string(getpid()) + "_";
  CommandOptions options;
  options.timeout_s = 40;
  options.actions.push_back(
      {3.0, [&](int) { kill_processes_with("forearm-track.*" + prefix, "-KILL"); }});
  const CommandResult r = run_command(lab_command(root.path(), prefix, "30"), options);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("node 'track' killed by signal 9"), std::string::npos) << r.err;
  EXPECT_EQ(count_processes_with(prefix), 0);
  const fs::path dir = only_session_folder(root.path());
  ASSERT_TRUE(fs::exists(dir / "session.lcmlog")) << r.out;
  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  EXPECT_GT(log.imu.size(), 100u);  // what was recorded before the failure is kept
}

TEST(LabProcess, SigtermStopsEverythingCleanlyWithACompleteLog) {
  TempDir root("lab-term");
  const std::string prefix = "TERM" + std::to_string(getpid()) + "_";
  CommandOptions options;
  options.timeout_s = 40;
  options.actions.push_back({3.0, [](int pid) { kill(pid, SIGTERM); }});
  const CommandResult r = run_command(lab_command(root.path(), prefix, "30"), options);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("stop requested"), std::string::npos) << r.out;
  EXPECT_EQ(count_processes_with(prefix), 0);
  const fs::path dir = only_session_folder(root.path());
  ASSERT_TRUE(fs::exists(dir / "session.lcmlog"));
  const SessionLog log = read_session_log((dir / "session.lcmlog").string(), bus::Channels{prefix});
  ASSERT_FALSE(log.acquire_status.empty());
  ASSERT_FALSE(log.tracker_status.empty());
  // The source's final status and the tracker's last status, logged after the source stopped,
  // agree on the count: nothing was lost at shutdown.
  EXPECT_EQ(int(log.acquire_status.back().state), int(acquire_status_t::STATE_FINISHED));
  EXPECT_EQ(log.tracker_status.back().samples_received, log.acquire_status.back().imu_published);
  EXPECT_EQ(int64_t(log.imu.size()), log.acquire_status.back().imu_published);
}

TEST(LabProcess, BadInputGetsOneClearLine) {
  struct Case {
    std::vector<std::string> argv;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{bin("forearm-lab"), "--bogus"}, "--bogus"},
      {{bin("forearm-lab"), "--rate", "5000"}, "--rate"},
      {{bin("forearm-acquire"), "--rate", "50"}, "--rate"},
      {{bin("forearm-track"), "--q-sb", "1,2,x,4"}, "--q-sb"},
      {{bin("forearm-track"), "--filter", "rk9"}, "--filter"},
      {{bin("forearm-track"), "--integrator", "rk9"}, "rk9"},  // the old spelling
  };
  for (const Case& c : cases) {
    const CommandResult r = run_command(c.argv, CommandOptions{10.0, {}, {}});
    EXPECT_NE(r.exit_code, 0) << c.argv[1];
    EXPECT_EQ(r.signal, 0);
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

// Without a multicast route (a fresh network namespace has only a downed loopback), each node
// says so in one line and names the fix.
TEST(LabProcess, NoMulticastRouteIsReportedWithTheFix) {
  for (const char* node : {"forearm-acquire", "forearm-track"}) {
    const CommandResult r = run_command({"/usr/bin/unshare", "-n", bin(node), "--duration", "1"},
                                        CommandOptions{10.0, {}, {}});
    ASSERT_NE(r.exit_code, 127) << "unshare failed: " << r.err;
    EXPECT_EQ(r.exit_code, 1) << node << r.err;
    EXPECT_NE(r.err.find("no multicast route"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("ip route add 224.0.0.0/4 dev lo"), std::string::npos);
    int lines = 0;
    for (char ch : r.err) lines += ch == '\n';
    EXPECT_EQ(lines, 1) << r.err;
  }
}

}  // namespace

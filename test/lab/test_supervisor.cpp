// forearm-lab's supervision rules (lab/supervisor.hpp): which node's exit restarts it, ends the
// block or ends the session, tried for every node of a session; and the Supervisor applying them
// to real child processes (/bin/sh, /bin/sleep): the restart count per block and the stop order
// that loses nothing (source first, recorder last).
#include "lab/supervisor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>
#include <vector>

using namespace forearm::lab;

namespace {

const ExitStatus kClean{0, 0};
const ExitStatus kFailed{1, 0};
const ExitStatus kKilled{128 + SIGKILL, SIGKILL};
const char* const kNodes[] = {"recorder", "lsl-out", "track",      "viz",
                              "acquire",  "task",    "participant"};

TEST(RestartPolicy, OnlyDisplayAndReplaceableNodesRestart) {
  // lab_session.hpp: the viz, the IMU source, a simulated participant and lsl-out may restart;
  // the tracker, the task runner and the recorder hold state that a restart would lose.
  for (const char* node : kNodes) {
    const std::string n = node;
    const bool expected = n == "viz" || n == "acquire" || n == "participant" || n == "lsl-out";
    EXPECT_EQ(restartable(n), expected) << n;
    EXPECT_EQ(judge_block_exit(n, kKilled, 0, 3) == ExitVerdict::kRestart, expected) << n;
  }
}

TEST(RestartPolicy, UpToMaxRestartsPerBlockThenTheSessionEnds) {
  for (int done = 0; done < 3; ++done)
    EXPECT_EQ(judge_block_exit("viz", kFailed, done, 3), ExitVerdict::kRestart) << done;
  EXPECT_EQ(judge_block_exit("viz", kFailed, 3, 3), ExitVerdict::kFail);
  EXPECT_EQ(judge_block_exit("acquire", kKilled, 0, 0), ExitVerdict::kFail);  // --max-restarts 0
}

TEST(RestartPolicy, CleanExitsOfTheTaskEndTheBlockAndOfTheParticipantAreExpected) {
  EXPECT_EQ(judge_block_exit("task", kClean, 0, 3), ExitVerdict::kDone);
  EXPECT_EQ(judge_block_exit("participant", kClean, 0, 3), ExitVerdict::kIgnore);
  // A task runner that fails, a tracker or recorder that ends at all, end the session.
  EXPECT_EQ(judge_block_exit("task", kFailed, 0, 3), ExitVerdict::kFail);
  for (const char* node : {"track", "recorder"})
    for (const ExitStatus& st : {kClean, kFailed, kKilled})
      EXPECT_EQ(judge_block_exit(node, st, 0, 3), ExitVerdict::kFail) << node;
  // A source that ends cleanly mid-block is restarted like a crashed one.
  EXPECT_EQ(judge_block_exit("acquire", kClean, 0, 3), ExitVerdict::kRestart);
}

TEST(RestartPolicy, TheScriptedRunEndsWithItsSourceAndRestartsNothing) {
  EXPECT_EQ(judge_scripted_exit("acquire", kClean), ExitVerdict::kDone);
  EXPECT_EQ(judge_scripted_exit("acquire", kFailed), ExitVerdict::kFail);
  for (const char* node : kNodes) {
    if (std::string(node) != "acquire") {
      EXPECT_EQ(judge_scripted_exit(node, kClean), ExitVerdict::kFail) << node;
    }
  }
}

TEST(RestartPolicy, SessionNodesAndPriorities) {
  for (const char* node : kNodes) {
    const std::string n = node;
    EXPECT_EQ(session_node(n), n == "recorder" || n == "lsl-out") << n;
    EXPECT_EQ(priority_for(n), n == "recorder"                    ? -10
                               : (n == "track" || n == "acquire") ? -5
                                                                  : 0)
        << n;
  }
}

// Records what the supervisor asks of the session, in order.
struct Journal {
  std::vector<std::string> events;
  Supervisor::Hooks hooks() {
    return {[this](double s) { events.push_back("pause " + std::to_string(int(s * 1000))); },
            [this] { events.push_back("deactivate"); },
            [this](const ChildProcess& c, const ExitStatus& st) {
              events.push_back("stopped " + c.name() + ": " + st.describe());
            }};
  }
};

const std::vector<std::string> kSleep = {"/bin/sleep", "30"};

TEST(Supervisor, StopsSourceFirstTrackerAfterDeactivateAndRecorderLast) {
  Journal j;
  Supervisor sup(j.hooks());
  // Started in an order unlike the stop order.
  for (const char* node : {"recorder", "lsl-out", "viz", "track", "acquire", "task"})
    sup.start(node, kSleep);
  ASSERT_TRUE(sup.exited().empty());
  sup.stop_all();
  const std::string term = "killed by signal 15 (" + std::string(strsignal(SIGTERM)) + ")";
  const std::string intr = "killed by signal 2 (" + std::string(strsignal(SIGINT)) + ")";
  EXPECT_EQ(j.events,
            (std::vector<std::string>{"stopped task: " + term, "stopped acquire: " + term,
                                      "pause 300", "deactivate", "pause 100",
                                      "stopped track: " + term, "stopped viz: " + term, "pause 300",
                                      "stopped lsl-out: " + term, "stopped recorder: " + intr}));
  EXPECT_TRUE(sup.children().empty());
}

TEST(Supervisor, NoDeactivateForATrackerThatIsGone) {
  Journal j;
  Supervisor sup(j.hooks());
  sup.start("track", {"/bin/sh", "-c", "exit 0"});
  while (sup.exited().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  sup.stop_block_nodes();
  EXPECT_EQ(j.events, (std::vector<std::string>{"pause 300", "pause 100",
                                                "stopped track: exited with code 0", "pause 300"}));
}

TEST(Supervisor, ARestartRunsTheSameCommandAndCountsPerBlock) {
  Journal j;
  Supervisor sup(j.hooks());
  const std::vector<std::string> crash = {"/bin/sh", "-c", "exit 3"};
  sup.start("viz", crash);
  sup.start("track", kSleep);
  for (int expected = 1; expected <= 2; ++expected) {
    std::vector<Supervisor::Exited> e;
    while ((e = sup.exited()).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].child->name(), "viz");
    EXPECT_EQ(e[0].status.code, 3);
    EXPECT_EQ(sup.restart(*e[0].child, e[0].status, 3), expected);
    EXPECT_EQ(sup.restarts_in_block("viz"), expected);
    ASSERT_NE(sup.child("viz"), nullptr);
    EXPECT_EQ(sup.child("viz")->command_line(), "/bin/sh -c exit 3");
  }
  EXPECT_EQ(sup.restarts_in_block("track"), 0);
  sup.new_block();
  EXPECT_EQ(sup.restarts_in_block("viz"), 0);
  sup.stop_all();
  EXPECT_EQ(sup.child("viz"), nullptr);
}

}  // namespace

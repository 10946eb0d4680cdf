// forearm-viz as a user meets it: run the built binary and check exit codes and messages.
// No display here, so a run without --headless must fail with one line that says what to do;
// a headless run must write real PNG frames and exit 0, on --duration-s and on SIGTERM.
// Every run uses memq:// so no test touches the network.

#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#pragma GCC diagnostic pop

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

const std::string kViz = std::string(FOREARM_BIN_DIR) + "/forearm-viz";

struct RunResult {
  int exit_code = -1;  // -1 if killed by a signal
  bool timed_out = false;
  std::string out, err;
};

struct RunOptions {
  bool unset_display = true;
  std::string display;          // if not empty, DISPLAY is set to this instead
  double sigterm_after_s = -1;  // send SIGTERM to the child after this long (if >= 0)
  double timeout_s = 10;        // then SIGKILL, and the test fails
};

// fork/exec with stdout and stderr captured; the environment minus DISPLAY, so the binary
// sees no display even where the tests run on a desktop.
RunResult run(const std::vector<std::string>& args, const RunOptions& opt = {}) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (!(opt.unset_display && std::strncmp(*e, "DISPLAY=", 8) == 0)) env.emplace_back(*e);
  if (!opt.display.empty()) env.push_back("DISPLAY=" + opt.display);
  std::vector<char*> argv, envp;
  argv.push_back(const_cast<char*>(kViz.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) {
    ADD_FAILURE() << "pipe failed";
    return {};
  }
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);

  RunResult result;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  bool term_sent = false;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  while (open_fds > 0) {
    if (opt.sigterm_after_s >= 0 && !term_sent && elapsed() >= opt.sigterm_after_s) {
      kill(pid, SIGTERM);
      term_sent = true;
    }
    if (elapsed() > opt.timeout_s) {
      kill(pid, SIGKILL);
      result.timed_out = true;
      break;
    }
    if (poll(fds, 2, 20) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof(buf));
      if (n > 0) {
        (i == 0 ? result.out : result.err).append(buf, std::size_t(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  int status = 0;
  waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

std::string temp_dir() {
  char pattern[] = "/tmp/forearm_viz_process_XXXXXX";
  const char* dir = mkdtemp(pattern);
  return dir ? dir : "";
}

TEST(VizProcess, WithoutDisplayAndWithoutHeadlessFailsWithOneLine) {
  const RunResult r = run({"--lcm-url", "memq://"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--headless"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("forearm-viz: error: no display", 0), 0u) << r.err;
}

TEST(VizProcess, UnreachableDisplayFailsWithOneLine) {
  RunOptions opt;
  opt.display = ":87";  // no X server answers there
  const RunResult r = run({"--lcm-url", "memq://"}, opt);
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--headless"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(":87"), std::string::npos) << r.err;
}

TEST(VizProcess, UnknownOptionFails) {
  const RunResult r = run({"--headless", "--no-such-option"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
}

TEST(VizProcess, MalformedTargetDegFailsNamingTheOption) {
  for (const char* bad : {"abc", "30,20", "30,20,6,1", "30,,6", "30;20;6", "100,0,5", "0,0,-1",
                          "0,0,0", "nan,0,5", "1e999,0,5"}) {
    const RunResult r = run({"--headless", "--lcm-url", "memq://", "--duration-s", "0.2",
                             "--target-deg", bad});
    ASSERT_FALSE(r.timed_out) << bad;
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.err.find("--target-deg"), std::string::npos) << bad << ": " << r.err;
  }
}

TEST(VizProcess, BadNumbersForOtherOptionsFail) {
  for (std::vector<std::string> args : {std::vector<std::string>{"--fps", "0"},
                                        {"--width", "-5"},
                                        {"--duration-s", "-1"},
                                        {"--frame-every-s", "soon"}}) {
    args.insert(args.begin(), "--headless");
    const RunResult r = run(args);
    ASSERT_FALSE(r.timed_out);
    EXPECT_NE(r.exit_code, 0) << args[1];
    EXPECT_NE(r.err.find(args[1]), std::string::npos) << r.err;
  }
}

TEST(VizProcess, BinaryDoesNotLinkLibGL) {
  // libGL's gl* symbols would shadow OSMesa's and headless frames would come out black; a
  // window's libGL comes in through GLFW's dlopen instead.
  const std::string command = "ldd '" + kViz + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), pipe)) out += buf;
  pclose(pipe);
  ASSERT_NE(out.find("libOSMesa"), std::string::npos) << out;
  EXPECT_EQ(out.find("libGL.so"), std::string::npos) << out;
  EXPECT_EQ(out.find("libGLX"), std::string::npos) << out;
  EXPECT_EQ(out.find("libOpenGL"), std::string::npos) << out;
}

TEST(VizProcess, HelpShowsAnExample) {
  const RunResult r = run({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("forearm-viz --headless --frames-dir"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--target-deg"), std::string::npos);
}

void expect_valid_png(const fs::path& path, int width, int height) {
  int w = 0, h = 0, c = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &c, 4);
  ASSERT_NE(pixels, nullptr) << path << ": " << stbi_failure_reason();
  EXPECT_EQ(w, width);
  EXPECT_EQ(h, height);
  // Not a black frame (the failure mode when GL calls go to the wrong library).
  long sum = 0;
  for (int i = 0; i < w * h * 4; i += 4) sum += pixels[i] + pixels[i + 1] + pixels[i + 2];
  EXPECT_GT(sum / (w * h), 300) << path << " is (nearly) black";
  stbi_image_free(pixels);
}

TEST(VizProcess, HeadlessRunWritesPngFramesAndExitsZero) {
  const std::string dir = temp_dir();
  ASSERT_FALSE(dir.empty());
  const RunResult r = run({"--headless", "--lcm-url", "memq://", "--duration-s", "1",
                           "--frames-dir", dir + "/frames", "--width", "320", "--height", "240"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const fs::path first = fs::path(dir) / "frames" / "frame_000000.png";
  ASSERT_TRUE(fs::exists(first)) << r.out;
  expect_valid_png(first, 320, 240);
  EXPECT_NE(r.out.find("rendered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set-points"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(VizProcess, SigtermEndsAHeadlessRunCleanly) {
  const std::string dir = temp_dir();
  RunOptions opt;
  opt.sigterm_after_s = 0.7;
  const RunResult r = run({"--headless", "--lcm-url", "memq://", "--frames-dir", dir,
                           "--frame-every-s", "0.2"},
                          opt);
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "frame_000001.png"));
  fs::remove_all(dir);
}

}  // namespace

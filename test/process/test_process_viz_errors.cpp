// forearm-viz as a user meets it: run the built binary and check exit codes and messages.
// No display here, so a run without --headless must fail with one line that says what to do;
// a headless run must write real PNG frames and exit 0, on --duration-s and on SIGTERM.
// Every run uses memq:// so no test touches the network.

#include "support/png_read.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using forearm::test::CommandOptions;
using forearm::test::CommandResult;
using forearm::test::TempDir;

const std::string kViz = forearm::test::bin("forearm-viz");

// The environment minus DISPLAY, so the binary sees no display even where the tests run on a
// desktop; killed (and the test fails) after 10 s.
CommandOptions without_display() {
  CommandOptions options;
  options.timeout_s = 10;
  options.env = {{"DISPLAY", std::nullopt}};
  return options;
}

// forearm-viz with `args`, stdout and stderr captured.
CommandResult run(const std::vector<std::string>& args,
                  const CommandOptions& options = without_display()) {
  std::vector<std::string> argv{kViz};
  argv.insert(argv.end(), args.begin(), args.end());
  return forearm::test::run_command(argv, options);
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

TEST(VizProcess, WithoutDisplayAndWithoutHeadlessFailsWithOneLine) {
  const CommandResult r = run({"--lcm-url", "memq://"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--headless"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("forearm-viz: error: no display", 0), 0u) << r.err;
}

TEST(VizProcess, UnreachableDisplayFailsWithOneLine) {
  CommandOptions opt = without_display();
  opt.env["DISPLAY"] = ":87";  // no X server answers there
  const CommandResult r = run({"--lcm-url", "memq://"}, opt);
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--headless"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(":87"), std::string::npos) << r.err;
}

TEST(VizProcess, UnknownOptionFails) {
  const CommandResult r = run({"--headless", "--no-such-option"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
}

TEST(VizProcess, MalformedTargetDegFailsNamingTheOption) {
  for (const char* bad : {"abc", "30,20", "30,20,6,1", "30,,6", "30;20;6", "100,0,5", "0,0,-1",
                          "0,0,0", "nan,0,5", "1e999,0,5"}) {
    const CommandResult r =
        run({"--headless", "--lcm-url", "memq://", "--duration-s", "0.2", "--target-deg", bad});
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
    const CommandResult r = run(args);
    ASSERT_FALSE(r.timed_out);
    EXPECT_NE(r.exit_code, 0) << args[1];
    EXPECT_NE(r.err.find(args[1]), std::string::npos) << r.err;
  }
}

TEST(VizProcess, BinaryDoesNotLinkLibGL) {
  // libGL's gl* symbols would shadow OSMesa's and headless frames would come out black; a
  // window's libGL comes in through GLFW's dlopen instead.
  const CommandResult r =
      forearm::test::run_command({"/usr/bin/ldd", kViz}, CommandOptions{10.0, {}, {}});
  ASSERT_FALSE(r.timed_out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = r.out + r.err;
  ASSERT_NE(out.find("libOSMesa"), std::string::npos) << out;
  EXPECT_EQ(out.find("libGL.so"), std::string::npos) << out;
  EXPECT_EQ(out.find("libGLX"), std::string::npos) << out;
  EXPECT_EQ(out.find("libOpenGL"), std::string::npos) << out;
}

TEST(VizProcess, HelpShowsAnExample) {
  const CommandResult r = run({"--help"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("forearm-viz --headless --frames-dir"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--target-deg"), std::string::npos);
}

void expect_valid_png(const fs::path& path, int width, int height) {
  const forearm::test::PngImage png = forearm::test::read_png(path.string());
  EXPECT_EQ(png.width, width);
  EXPECT_EQ(png.height, height);
  ASSERT_GT(png.width * png.height, 0) << path;
  // Not a black frame (the failure mode when GL calls go to the wrong library).
  long sum = 0;
  for (std::size_t i = 0; i < png.rgba.size(); i += 4)
    sum += png.rgba[i] + png.rgba[i + 1] + png.rgba[i + 2];
  EXPECT_GT(sum / (png.width * png.height), 300) << path << " is (nearly) black";
}

TEST(VizProcess, HeadlessRunWritesPngFramesAndExitsZero) {
  const TempDir tmp("viz-headless");
  const std::string dir = tmp.path();
  const CommandResult r =
      run({"--headless", "--lcm-url", "memq://", "--duration-s", "1", "--frames-dir",
           dir + "/frames", "--width", "320", "--height", "240"});
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const fs::path first = fs::path(dir) / "frames" / "frame_000000.png";
  ASSERT_TRUE(fs::exists(first)) << r.out;
  expect_valid_png(first, 320, 240);
  EXPECT_NE(r.out.find("rendered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set-points"), std::string::npos) << r.out;
}

TEST(VizProcess, SigtermEndsAHeadlessRunCleanly) {
  const TempDir tmp("viz-sigterm");
  const std::string dir = tmp.path();
  CommandOptions opt = without_display();
  opt.actions.push_back({0.7, [](int pid) { kill(pid, SIGTERM); }});
  const CommandResult r = run(
      {"--headless", "--lcm-url", "memq://", "--frames-dir", dir, "--frame-every-s", "0.2"}, opt);
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "frame_000001.png"));
}

}  // namespace

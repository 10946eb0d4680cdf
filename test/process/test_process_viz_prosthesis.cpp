// forearm-viz --scene prosthesis (and its operator panel) as a user runs it headless: real PNG
// frames of the virtual hand and of the panel, and clear errors for bad option values.
// memq:// keeps it off the network.

#include "support/png_read.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using forearm::test::CommandResult;
using forearm::test::PngImage;

CommandResult run(const std::vector<std::string>& args) {
  std::vector<std::string> argv{forearm::test::bin("forearm-viz")};
  argv.insert(argv.end(), args.begin(), args.end());
  forearm::test::CommandOptions options;
  options.timeout_s = 30;
  options.env = {{"DISPLAY", std::nullopt}};
  return forearm::test::run_command(argv, options);
}

// Pixels far from `r, g, b` (any channel off by more than 40).
int pixels_unlike(const PngImage& im, int r, int g, int b) {
  int n = 0;
  for (std::size_t i = 0; i + 3 < im.rgba.size(); i += 4)
    n += std::abs(im.rgba[i] - r) > 40 || std::abs(im.rgba[i + 1] - g) > 40 ||
         std::abs(im.rgba[i + 2] - b) > 40;
  return n;
}

TEST(VizProsthesisProcess, HeadlessRunWritesHandAndPanelFrames) {
  forearm::test::TempDir dir("viz_prosthesis");
  const CommandResult r =
      run({"--headless", "--scene", "prosthesis", "--operator-panel", "--participant", "P01",
           "--frames-dir", dir.path(), "--frame-every-s", "0.5", "--duration-s", "1.2", "--lcm-url",
           "memq://"});
  ASSERT_FALSE(r.timed_out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("operator panel"), std::string::npos) << r.out;
  for (const char* name : {"frame_000000.png", "frame_000001.png", "panel_000000.png"})
    ASSERT_TRUE(fs::exists(dir.path() + "/" + name)) << name;

  const PngImage frame = forearm::test::read_png(dir.path() + "/frame_000001.png");
  EXPECT_EQ(frame.width, 640);
  EXPECT_EQ(frame.height, 480);
  // The background is kProsthesisBackgroundColour (196, 204, 216); the socket and hand cover
  // a good part of the frame.
  EXPECT_GT(pixels_unlike(frame, 196, 204, 216), 640 * 480 / 20);
  // The lower-left square: green, since the hand is at neutral and so is the default target.
  const std::size_t sq = (std::size_t(480 - 50) * 640 + 50) * 4;
  EXPECT_LT(frame.rgba[sq], 100);
  EXPECT_GT(frame.rgba[sq + 1], 130);

  const PngImage panel = forearm::test::read_png(dir.path() + "/panel_000000.png");
  EXPECT_EQ(panel.width, 560);
  const std::size_t corner = std::size_t(panel.height - 1) * panel.width * 4;  // bottom-left
  EXPECT_GT(
      pixels_unlike(panel, panel.rgba[corner], panel.rgba[corner + 1], panel.rgba[corner + 2]), 300)
      << "the panel shows text and buttons";
}

TEST(VizProsthesisProcess, BadSceneOrInputNamesTheOption) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--headless", "--scene", "hand"},
        std::vector<std::string>{"--headless", "--input", "joystick"}}) {
    const CommandResult r = run(args);
    ASSERT_FALSE(r.timed_out);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find(args[1]), std::string::npos) << r.err;
  }
}

}  // namespace

// forearm-viz's options to the viz node's options, parsed as the app parses them (no surface).

#include "viz/viz_cli.hpp"
#include "common/quaternion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace forearm;
using namespace forearm::viz;

namespace {

VizCliOptions parse(std::vector<std::string> args) {
  CLI::App app{"test", "forearm-viz"};
  VizCliOptions o;
  add_viz_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return o;
}

}  // namespace

TEST(VizCli, Defaults) {
  const VizNodeOptions n = viz_node_options(parse({}));
  EXPECT_EQ(n.scene, SceneChoice::kFromTask);
  EXPECT_EQ(n.input, InputDevice::kTracker);
  EXPECT_EQ(n.show_setpoints, SetpointSource::kAny);
  EXPECT_NEAR(n.default_target.centre_rad.x(), 30.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(n.default_target.radius_rad, 6.0 * kPi / 180.0, 1e-12);
}

TEST(VizCli, OptionsReachTheNode) {
  const VizCliOptions o =
      parse({"--scene", "prosthesis", "--input", "keyboard-emg", "--setpoints-from", "mouse",
             "--target-deg", "-10,5,3", "--fps", "25", "--participant", "P07", "--headless",
             "--width", "320", "--channel-prefix", "V_"});
  const VizNodeOptions n = viz_node_options(o);
  EXPECT_EQ(n.scene, SceneChoice::kProsthesis);
  EXPECT_EQ(n.input, InputDevice::kKeyboardEmg);
  EXPECT_EQ(n.show_setpoints, SetpointSource::kMouse);
  EXPECT_NEAR(n.default_target.centre_rad.x(), -10.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(n.default_target.centre_rad.y(), 5.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(n.default_target.radius_rad, 3.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(n.fps, 25.0);
  EXPECT_EQ(n.participant_id, "P07");
  EXPECT_TRUE(o.headless);
  EXPECT_EQ(o.width, 320);
  EXPECT_EQ(o.bus.channel_prefix, "V_");
}

TEST(VizCli, BadTargetIsRefusedByTheParser) {
  EXPECT_THROW(parse({"--target-deg", "10,5"}), CLI::ValidationError);
}

TEST(VizCli, DisplayOptionsMakeTheWindows) {
  const VizCliOptions o =
      parse({"--fullscreen", "--monitor", "1", "--operator-panel", "--panel-monitor", "0",
             "--panel-position", "40,-20", "--msaa", "0", "--no-vsync", "--free-pointer"});
  const WindowSettings p = participant_window(o), panel = panel_window(o);
  EXPECT_TRUE(p.fullscreen);
  EXPECT_EQ(p.monitor, 1);
  EXPECT_FALSE(p.vsync);
  EXPECT_EQ(p.msaa_samples, 0);
  EXPECT_FALSE(p.position.has_value());
  EXPECT_FALSE(panel.fullscreen);
  EXPECT_EQ(panel.monitor, 0);
  ASSERT_TRUE(panel.position.has_value());
  EXPECT_EQ((*panel.position)[0], 40);
  EXPECT_EQ((*panel.position)[1], -20);
  EXPECT_EQ(panel.monitor_option, "--panel-monitor");
  EXPECT_FALSE(o.fps_given);  // a window then runs at its monitor's refresh
  EXPECT_FALSE(viz_node_options(o).confine_pointer_in_trial);
  EXPECT_TRUE(parse({"--fps", "50"}).fps_given);
  // Without display options: a window where the window system puts it, confined in trials.
  const VizCliOptions d = parse({});
  EXPECT_FALSE(participant_window(d).fullscreen);
  EXPECT_EQ(participant_window(d).monitor, -1);
  EXPECT_TRUE(participant_window(d).vsync);
  EXPECT_FALSE(panel_window(d).vsync);  // one window waits for the refresh, not both
  EXPECT_TRUE(viz_node_options(d).confine_pointer_in_trial);
}

TEST(VizCli, PanelPositionIsTwoIntegers) {
  EXPECT_EQ(parse_position("1920,0"), (std::array<int, 2>{1920, 0}));
  for (const char* bad : {"", "10", "10,", "10,20,30", "a,b", "10;20", "10,20x"})
    EXPECT_FALSE(parse_position(bad).has_value()) << bad;
  EXPECT_THROW(parse({"--panel-position", "10"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--monitor", "-1"}), CLI::ValidationError);
}

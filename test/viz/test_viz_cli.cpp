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

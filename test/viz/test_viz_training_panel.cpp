// The operator panel during a training phase (§6.3.1), in one process on memq:// with injected
// input: the miniature appears only while TASK_STATE says training, a click in it publishes
// training:target with the spot's φ (computed here from the documented mapping), and Start test
// publishes task:start.

#include "viz/viz_node.hpp"

#include "support/scripted_surface.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace forearm::viz {
namespace {

struct Commands {
  std::vector<forearm::control_cmd_t> messages;
  void on(const lcm::ReceiveBuffer*, const std::string&, const forearm::control_cmd_t* m) {
    messages.push_back(*m);
  }
};

TEST(TrainingPanel, AClickInTheMiniaturePlacesTheTargetAndStartTestEndsTheTraining) {
  lcm::LCM lcm("memq://");
  Commands commands;
  lcm.subscribe("CONTROL_CMD", &Commands::on, &commands);
  test::ScriptedSurface surface(640, 480), panel_surface(640, 720);
  VizNode node(lcm, bus::Channels{}, surface, VizNodeOptions{}, &panel_surface);
  forearm::task_state_t ts{};
  ts.task = "cursor";
  ts.device = "imu";
  ts.phase = forearm::task_state_t::PHASE_IDLE;
  lcm.publish("TASK_STATE", &ts);
  node.step();
  EXPECT_FALSE(node.panel()->training_miniature()) << "no training, no miniature";

  ts.training = true;
  lcm.publish("TASK_STATE", &ts);
  node.step();
  const auto r = node.panel()->training_miniature();
  ASSERT_TRUE(r);
  ASSERT_LT(r->top_px + r->side_px, 720) << "on the panel";
  // The spot of (30°, −45°): 120/180 of the side from the left, 135/180 from the top.
  const double x = r->left_px + 120.0 / 180.0 * r->side_px;
  const double y = r->top_px + 135.0 / 180.0 * r->side_px;
  const auto frame = [&] { node.step(); };
  panel_surface.click(x, y, frame);
  while (lcm.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 1u);
  const forearm::control_cmd_t& placed = commands.messages[0];
  EXPECT_EQ(placed.command, kTaskCommand);
  EXPECT_EQ(placed.argument, "training:target");
  EXPECT_EQ(placed.source, kPanelSource);
  EXPECT_NEAR(rad_to_deg(placed.setpoint_rad[0]), 30.0, 1e-3);
  EXPECT_NEAR(rad_to_deg(placed.setpoint_rad[1]), -45.0, 1e-3);

  const auto start = node.panel()->button_rect(PanelAction::kStartTest);
  ASSERT_TRUE(start);
  const double sx = ((*start)[0] + (*start)[2]) / 2, sy = ((*start)[1] + (*start)[3]) / 2;
  panel_surface.click(sx, sy, frame);
  while (lcm.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 2u);
  EXPECT_EQ(commands.messages[1].argument, "task:start");
}

}  // namespace
}  // namespace forearm::viz

// The node's new paths, in one process on memq:// with injected input (test/support/
// scripted_surface.hpp): the scene follows TASK_STATE.task; the mouse publishes MODE_MOUSE
// set-points; keyboard sEMG publishes EMG; the tracker's guidance becomes a banner; simulated
// samples (TRACKER_STATUS imu_simulated / emg_simulated) the SIMULATED SENSOR strip in both scenes
// and on the panel; the operator panel renders offscreen with text, counts TRIAL_RESULTs, its
// buttons publish CONTROL_CMD, and the sEMG proposal's fields, typed into, change what Accept
// sends.

#include "viz/scenes/status_overlay.hpp"
#include "viz/viz_node.hpp"

#include "support/scripted_surface.hpp"

#include "forearm/emg_sample_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace forearm::viz {
namespace {

using Kind = SurfaceEvent::Kind;

template <class T>
struct Log {
  std::vector<T> messages;
  void on(const lcm::ReceiveBuffer*, const std::string&, const T* msg) { messages.push_back(*msg); }
};

class NodePaths : public ::testing::Test {
 protected:
  NodePaths() : lcm_("memq://"), surface_(640, 480) {}
  void publish_task(const std::string& task) {
    forearm::task_state_t ts{};
    ts.task = task;
    ts.device = "mouse";
    ts.run = 2;
    ts.trial = 5;
    ts.trials_in_run = 20;
    ts.phase = forearm::task_state_t::PHASE_RUNNING;
    ts.target_radius_rad = deg_to_rad(9);
    lcm_.publish("TASK_STATE", &ts);
  }
  // A click in the middle of `rect` on the panel: move, press, release, one step each (ImGui
  // reads the state per frame).
  static void click(VizNode& node, test::ScriptedSurface& panel,
                    const std::optional<std::array<float, 4>>& rect) {
    ASSERT_TRUE(rect);
    const double x = ((*rect)[0] + (*rect)[2]) / 2, y = ((*rect)[1] + (*rect)[3]) / 2;
    ASSERT_LT(y, panel.height_px());  // on the panel
    panel.inject(Kind::kMouseMove, x, y);
    node.step();
    panel.inject(Kind::kMousePress, x, y, 0);
    node.step();
    panel.inject(Kind::kMouseRelease, x, y, 0);
    node.step();
  }
  lcm::LCM lcm_;
  test::ScriptedSurface surface_;
};

TEST_F(NodePaths, SceneFollowsTheTaskUnlessForced) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  node.step();
  EXPECT_FALSE(node.showing_prosthesis()) << "the cursor until a task runner speaks";
  publish_task("prosthesis");
  node.step();
  EXPECT_TRUE(node.showing_prosthesis());
  EXPECT_NEAR(node.prosthesis_state().tolerance_rad, deg_to_rad(9), 1e-12);
  publish_task("single_dof");
  node.step();
  EXPECT_FALSE(node.showing_prosthesis());

  VizNodeOptions forced;
  forced.scene = SceneChoice::kProsthesis;
  VizNode forced_node(lcm_, bus::Channels{}, surface_, forced);
  forced_node.step();
  EXPECT_TRUE(forced_node.showing_prosthesis());
}

TEST_F(NodePaths, MouseMotionPublishesMouseSetPointsAndIgnoresOthers) {
  Log<forearm::setpoint_t> log;
  lcm_.subscribe("SETPOINT", &Log<forearm::setpoint_t>::on, &log);
  VizNodeOptions options;
  options.input = InputDevice::kMouse;
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  node.step();
  lcm_.handleTimeout(0);
  EXPECT_TRUE(log.messages.empty()) << "no set-point before the pointer is seen";

  surface_.inject(Kind::kMouseMove, 350 + 60, 230 - 40);  // (30°, 20°)
  node.step();
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(log.messages.size(), 1u);
  const forearm::setpoint_t& sp = log.messages.back();
  EXPECT_NEAR(rad_to_deg(sp.phi_rad[0]), 30, 1e-9);
  EXPECT_NEAR(rad_to_deg(sp.phi_rad[1]), 20, 1e-9);
  EXPECT_EQ(
      sp.mode,
      int8_t(forearm::setpoint_t::MODE_MOUSE));  // a copy: lcm-gen constants are never defined
  EXPECT_TRUE(sp.active);
  EXPECT_EQ(sp.source, kMouseSetpointSource);
  EXPECT_NEAR(rad_to_deg(node.scene_state().cursor_rad.x()), 30, 1e-9) << "shown at once";

  // A tracker's set-point does not move the mouse's cursor; in single-DoF φ2 is held at 0.
  forearm::setpoint_t other{};
  other.phi_rad[0] = 1.0;
  lcm_.publish("SETPOINT", &other);
  publish_task("single_dof");
  node.step();
  EXPECT_NEAR(rad_to_deg(node.scene_state().cursor_rad.x()), 30, 1e-9);
  EXPECT_NEAR(node.scene_state().cursor_rad.y(), 0, 1e-12);
}

TEST_F(NodePaths, MouseMovesTheHandOnFromTheStartTheTaskRunnerSets) {
  Log<forearm::setpoint_t> log;
  lcm_.subscribe("SETPOINT", &Log<forearm::setpoint_t>::on, &log);
  VizNodeOptions options;
  options.input = InputDevice::kMouse;
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  surface_.inject(Kind::kMouseMove, 350 + 60, 230 - 40);  // (30°, 20°)
  node.step();
  // The runner's SET_SETPOINT for a prosthesis trial starting at (−40°, 10°).
  forearm::control_cmd_t cmd{};
  cmd.command = forearm::control_cmd_t::SET_SETPOINT;
  cmd.setpoint_rad[0] = deg_to_rad(-40);
  cmd.setpoint_rad[1] = deg_to_rad(10);
  lcm_.publish("CONTROL_CMD", &cmd);
  node.step();
  node.step();
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_FALSE(log.messages.empty());
  EXPECT_NEAR(rad_to_deg(log.messages.back().phi_rad[0]), -40, 1e-9);
  EXPECT_NEAR(rad_to_deg(log.messages.back().phi_rad[1]), 10, 1e-9);
  // 10 px right and 6 px up (5°, 3°) moves it on from there.
  surface_.inject(Kind::kMouseMove, 350 + 70, 230 - 46);
  node.step();
  while (lcm_.handleTimeout(0) > 0) {}
  EXPECT_NEAR(rad_to_deg(log.messages.back().phi_rad[0]), -35, 1e-9);
  EXPECT_NEAR(rad_to_deg(log.messages.back().phi_rad[1]), 13, 1e-9);
}

TEST_F(NodePaths, KeyboardEmgPublishesRisingEnvelopes) {
  Log<forearm::emg_sample_t> log;
  lcm_.subscribe("EMG", &Log<forearm::emg_sample_t>::on, &log);
  VizNodeOptions options;
  options.input = InputDevice::kKeyboardEmg;
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  node.step();
  surface_.inject(Kind::kKeyPress, 0, 0, 75);  // K: channel 2
  for (int i = 0; i < 5; ++i) node.step();
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(log.messages.size(), 6u);
  const forearm::emg_sample_t& last = log.messages.back();
  ASSERT_EQ(last.num_channels, 2);
  EXPECT_EQ(last.device_id, kKeyboardEmgDeviceId);
  EXPECT_DOUBLE_EQ(last.envelope_v[0], kKeyboardEmgRestV);
  EXPECT_GT(last.envelope_v[1], kKeyboardEmgRestV);
  EXPECT_GT(last.device_time_us, log.messages.front().device_time_us);
}

TEST_F(NodePaths, TrackerGuidanceIsABannerInTheParticipantView) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  auto banner_pixels = [&] {
    RgbaImage im;
    surface_.read_pixels(im);
    int n = 0;
    for (int x = 0; x < 640; ++x) {
      // The banner is a dark box over the light plot (only its 2-px frame lines are as dark).
      const Rgba8 c = im.at_top_left(x, int(kBannerTopPx) + 4);
      n += c.r < 90 && c.g < 90;
    }
    return n;
  };
  node.step();
  EXPECT_LT(banner_pixels(), 50);
  forearm::tracker_status_t st{};
  st.state = forearm::tracker_status_t::STATE_ALIGNING;
  st.step_done = 0;
  st.step_total = 2;
  st.guidance = "hold the forearm vertical, hand up, and keep still";
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  EXPECT_GT(banner_pixels(), 400);
  st.state = forearm::tracker_status_t::STATE_TRACKING;
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  EXPECT_LT(banner_pixels(), 50);
}

// Pixels of the SIMULATED SENSOR colour in rows [y0, y1) of an image.
int simulated_pixels(const RgbaImage& im, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Rgba8 c = im.at_top_left(x, y);
      n += std::abs(c.r - kSimulatedColour.r) < 12 && std::abs(c.g - kSimulatedColour.g) < 12 &&
           std::abs(c.b - kSimulatedColour.b) < 12;
    }
  return n;
}

TEST_F(NodePaths, SimulatedSamplesShowTheSimulatedSensorStripInBothScenesAndOnThePanel) {
  test::ScriptedSurface panel_surface(560, 440);
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{}, &panel_surface);
  const int strip_top = 480 - int(kSimulatedStripPx);
  const int strip_area = 640 * int(kSimulatedStripPx);
  auto participant = [&] {
    RgbaImage im;
    surface_.read_pixels(im);
    return im;
  };
  auto panel = [&] {
    RgbaImage im;
    panel_surface.read_pixels(im);
    return simulated_pixels(im, 0, im.height);
  };
  forearm::tracker_status_t st{};
  st.state = forearm::tracker_status_t::STATE_TRACKING;
  st.samples_received = 10;
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  EXPECT_EQ(simulated_pixels(participant(), 0, 480), 0) << "a real sensor: no strip";
  EXPECT_EQ(panel(), 0);

  for (const char* task : {"cursor", "prosthesis"}) {
    SCOPED_TRACE(task);
    publish_task(task);
    st.imu_simulated = true;
    lcm_.publish("TRACKER_STATUS", &st);
    node.step();
    const RgbaImage im = participant();
    // Most of the strip is its colour (the rest is the white words); the frame's sides too.
    EXPECT_GT(simulated_pixels(im, strip_top, 480), strip_area * 6 / 10);
    EXPECT_LT(simulated_pixels(im, strip_top, 480), strip_area * 97 / 100) << "no words";
    int sides = 0;
    for (int y = 0; y < strip_top; ++y) {
      sides += im.at_top_left(1, y).r == kSimulatedColour.r &&
               im.at_top_left(1, y).b == kSimulatedColour.b;
      sides += im.at_top_left(638, y).r == kSimulatedColour.r &&
               im.at_top_left(638, y).b == kSimulatedColour.b;
    }
    EXPECT_GT(sides, 2 * strip_top * 9 / 10);
    EXPECT_GT(panel(), 560 * 10) << "a strip across the panel";
  }
  // Simulated EMG alone shows it too; then a real sensor again: gone.
  st.imu_simulated = false;
  st.emg_simulated = true;
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  EXPECT_GT(simulated_pixels(participant(), strip_top, 480), strip_area * 6 / 10);
  st.emg_simulated = false;
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  EXPECT_EQ(simulated_pixels(participant(), 0, 480), 0);
  EXPECT_EQ(panel(), 0);
}

TEST(SimulatedSensorText, SaysWhichSensorIsSimulated) {
  EXPECT_EQ(simulated_sensor_text(false, false), "");
  EXPECT_EQ(simulated_sensor_text(true, false), "SIMULATED SENSOR (IMU)");
  EXPECT_EQ(simulated_sensor_text(false, true), "SIMULATED SENSOR (EMG)");
  EXPECT_EQ(simulated_sensor_text(true, true), "SIMULATED SENSOR (IMU, EMG)");
}

TEST_F(NodePaths, OperatorPanelShowsTextCountsTrialsAndItsButtonsPublish) {
  Log<forearm::control_cmd_t> commands;
  lcm_.subscribe("CONTROL_CMD", &Log<forearm::control_cmd_t>::on, &commands);
  test::ScriptedSurface panel_surface(560, 440);
  VizNodeOptions options;
  options.participant_id = "P07";
  VizNode node(lcm_, bus::Channels{}, surface_, options, &panel_surface);
  ASSERT_NE(node.panel(), nullptr);
  forearm::trial_result_t r{};
  r.success = true;
  r.completion_time_s = 2.5;
  r.path_efficiency = 0.8;
  r.overshoots = 1;
  lcm_.publish("TRIAL_RESULT", &r);
  node.step();
  EXPECT_EQ(node.panel_info().tally.trials, 1);
  EXPECT_EQ(node.panel_info().tally.overshoots, 1);

  // Text: light pixels on the dark panel.
  RgbaImage im;
  panel_surface.read_pixels(im);
  int light = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) light += im.at_top_left(x, y).r > 150;
  EXPECT_GT(light, 300);

  click(node, panel_surface, node.panel()->button_rect(PanelAction::kTaskStart));
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 1u);
  EXPECT_EQ(commands.messages[0].command, kTaskCommand);
  EXPECT_EQ(commands.messages[0].argument, "task:start");
  EXPECT_EQ(commands.messages[0].source, kPanelSource);

  // A press and release in the same poll still clicks (Calibrate → CALIBRATE_START).
  const auto cal = node.panel()->button_rect(PanelAction::kCalibrateStart);
  ASSERT_TRUE(cal);
  const double kx = ((*cal)[0] + (*cal)[2]) / 2, ky = ((*cal)[1] + (*cal)[3]) / 2;
  panel_surface.inject(Kind::kMouseMove, kx, ky);
  node.step();
  panel_surface.inject(Kind::kMousePress, kx, ky, 0);
  panel_surface.inject(Kind::kMouseRelease, kx, ky, 0);
  node.step();
  node.step();
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 2u);
  EXPECT_EQ(commands.messages[1].command, int8_t(forearm::control_cmd_t::CALIBRATE_START));
}

TEST(EmgBar, SpansAQuarterBeyondUHigh) {
  const EmgBar b = emg_bar(0.25, 0.1, 0.4);
  EXPECT_FLOAT_EQ(b.fill, 0.5f);  // 0.25 / (1.25 · 0.4)
  EXPECT_FLOAT_EQ(b.u_on, 0.2f);
  EXPECT_FLOAT_EQ(b.u_high, 0.8f);
  EXPECT_FLOAT_EQ(emg_bar(2.0, 0.1, 0.4).fill, 1.0f);
  EXPECT_FLOAT_EQ(emg_bar(NAN, 0.1, 0.4).fill, 0.0f);
}

// The sEMG adjustment on the panel: the status' envelopes and thresholds reach it, and its
// buttons publish EMG_ADJUST_START / ACCEPT / CANCEL.
TEST_F(NodePaths, OperatorPanelAdjustsTheFourChannelControl) {
  Log<forearm::control_cmd_t> commands;
  lcm_.subscribe("CONTROL_CMD", &Log<forearm::control_cmd_t>::on, &commands);
  test::ScriptedSurface panel_surface(640, 520);
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{}, &panel_surface);
  forearm::tracker_status_t st{};
  st.state = forearm::tracker_status_t::STATE_ADJUSTING_EMG;
  st.step_done = st.step_total = 5;
  st.guidance = "sEMG adjustment proposed: U_on 0.065 V; accept or adjust";
  st.emg_envelope_v[0] = 0.3;
  st.emg_envelope_v[1] = 0.02;
  st.emg_u_on_v = 0.065;
  st.emg_u_high_v = 0.44;
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  ASSERT_TRUE(node.panel_info().tracker);
  EXPECT_EQ(node.panel_info().tracker->emg_u_high_v, 0.44);

  click(node, panel_surface, node.panel()->button_rect(PanelAction::kEmgAdjustStart));
  click(node, panel_surface, node.panel()->button_rect(PanelAction::kEmgAdjustAccept));
  click(node, panel_surface, node.panel()->button_rect(PanelAction::kEmgAdjustCancel));
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 3u);
  EXPECT_EQ(commands.messages[0].command, int8_t(forearm::control_cmd_t::EMG_ADJUST_START));
  EXPECT_EQ(commands.messages[1].command, int8_t(forearm::control_cmd_t::EMG_ADJUST_ACCEPT));
  EXPECT_EQ(commands.messages[2].command, int8_t(forearm::control_cmd_t::EMG_ADJUST_CANCEL));
  EXPECT_EQ(commands.messages[1].source, kPanelSource);
}

forearm::tracker_status_t proposal_status(double u_on, double u_high, double t_s) {
  forearm::tracker_status_t st{};
  st.state = forearm::tracker_status_t::STATE_ADJUSTING_EMG;
  st.step_done = st.step_total = 5;
  st.emg_u_on_v = u_on;
  st.emg_u_high_v = u_high;
  st.emg_t_s = t_s;
  return st;
}

TEST(EmgAdjustmentEdit, FilledFromAWaitingProposalAndKeptWhileEdited) {
  EmgAdjustmentEdit e;
  forearm::tracker_status_t running = proposal_status(0.1, 0.6, 0.8);
  running.step_done = 3;  // still recording
  e.update(running);
  EXPECT_FALSE(e.shown);
  EXPECT_EQ(emg_accept_argument(e), "");
  e.update(proposal_status(0.065, 0.44, 0.7));
  ASSERT_TRUE(e.shown);
  EXPECT_EQ(e.u_on_v, 0.065);
  EXPECT_EQ(e.u_high_v, 0.44);
  EXPECT_EQ(e.t_s, 0.7);
  e.u_high_v = 0.5;                             // the conductor's change ...
  e.update(proposal_status(0.065, 0.44, 0.7));  // ... survives the next status
  EXPECT_EQ(e.u_high_v, 0.5);
  const nlohmann::json a = nlohmann::json::parse(emg_accept_argument(e));
  EXPECT_EQ(a, (nlohmann::json{{"u_on_v", 0.065}, {"u_high_v", 0.5}, {"t_s", 0.7}}));
  e.update(proposal_status(0.07, 0.45, 0.6));  // a new proposal fills again
  EXPECT_EQ(e.u_high_v, 0.45);
  e.update(forearm::tracker_status_t{});  // accepted: the fields go
  EXPECT_FALSE(e.shown);
  e.update(proposal_status(0.07, 0.45, 0.6));  // the same values proposed again fill again
  EXPECT_EQ(e.u_high_v, 0.45);
  // Shortest exact decimals: what the conductor sees is what the tracker gets.
  e.u_on_v = 0.1 + 0.2;
  EXPECT_EQ(nlohmann::json::parse(emg_accept_argument(e))["u_on_v"].get<double>(), 0.1 + 0.2);
}

// The conductor types a new U_high into the panel's field and accepts: EMG_ADJUST_ACCEPT carries
// the proposal with that change.
TEST_F(NodePaths, TheConductorChangesTheProposalInThePanelBeforeAccepting) {
  Log<forearm::control_cmd_t> commands;
  lcm_.subscribe("CONTROL_CMD", &Log<forearm::control_cmd_t>::on, &commands);
  test::ScriptedSurface panel_surface(640, 560);
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{}, &panel_surface);
  EXPECT_FALSE(node.panel()->emg_field_rect(EmgField::kUHigh));
  const forearm::tracker_status_t st = proposal_status(0.065, 0.44, 0.7);
  lcm_.publish("TRACKER_STATUS", &st);
  node.step();
  node.step();
  ASSERT_TRUE(node.panel()->emg_adjustment_edit().shown);
  click(node, panel_surface, node.panel()->emg_field_rect(EmgField::kUHigh));
  panel_surface.inject(Kind::kKeyPress, 0, 0, 269);  // End
  panel_surface.inject(Kind::kKeyRelease, 0, 0, 269);
  node.step();
  for (int i = 0; i < 12; ++i) {
    panel_surface.inject(Kind::kKeyPress, 0, 0, 259);  // Backspace
    node.step();
    panel_surface.inject(Kind::kKeyRelease, 0, 0, 259);
    node.step();
  }
  panel_surface.type_text("0.52");
  node.step();
  node.step();
  EXPECT_DOUBLE_EQ(node.panel()->emg_adjustment_edit().u_high_v, 0.52);

  click(node, panel_surface, node.panel()->button_rect(PanelAction::kEmgAdjustAccept));
  while (lcm_.handleTimeout(0) > 0) {}
  ASSERT_EQ(commands.messages.size(), 1u);
  EXPECT_EQ(commands.messages[0].command, int8_t(forearm::control_cmd_t::EMG_ADJUST_ACCEPT));
  const nlohmann::json a = nlohmann::json::parse(commands.messages[0].argument);
  EXPECT_EQ(a["u_on_v"].get<double>(), 0.065);
  EXPECT_EQ(a["u_high_v"].get<double>(), 0.52);
  EXPECT_EQ(a["t_s"].get<double>(), 0.7);
}

}  // namespace
}  // namespace forearm::viz

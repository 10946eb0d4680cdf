// The viz node's bus glue, in one process on LCM's in-memory provider (memq://): set-points
// move the cursor, TASK_STATE replaces the target, a left click publishes ACTIVATE/DEACTIVATE
// from the last set-point's flag, CAPTURE_FRAME and the periodic frames write PNGs. Clicks are
// injected through a surface wrapping the offscreen one, since there is no window here.

#include "bus/clock.hpp"
#include "viz/gl/osmesa_surface.hpp"
#include "viz/viz_node.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace forearm::viz {
namespace {

namespace fs = std::filesystem;

// An offscreen surface that reports the clicks a test injects.
class ClickableSurface final : public RenderSurface {
 public:
  ClickableSurface(int w, int h) : inner_(make_osmesa_surface(w, h)) {}
  void click(int button, double x, double y) {
    SurfaceEvent e;
    e.kind = SurfaceEvent::Kind::kMousePress;
    e.button = button;
    e.x_px = x;
    e.y_px = y;
    pending_.push_back(e);
  }
  std::string backend_name() const override { return "test"; }
  const GlFunctions& gl() const override { return inner_->gl(); }
  int width_px() const override { return inner_->width_px(); }
  int height_px() const override { return inner_->height_px(); }
  void poll_events(std::vector<SurfaceEvent>& out) override {
    out = pending_;
    pending_.clear();
  }
  bool close_requested() const override { return false; }
  void present() override { inner_->present(); }
  void confine_pointer(bool on) override { confined_ = on; }
  bool pointer_confined() const override { return confined_; }

 private:
  std::unique_ptr<RenderSurface> inner_;
  std::vector<SurfaceEvent> pending_;
  bool confined_ = false;
};

struct CommandLog {
  std::vector<forearm::control_cmd_t> commands;
  void on(const lcm::ReceiveBuffer*, const std::string&, const forearm::control_cmd_t* msg) {
    commands.push_back(*msg);
  }
};

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

class VizNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/forearm_viz_node_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    ASSERT_TRUE(lcm_.good());
  }
  void TearDown() override { fs::remove_all(dir_); }

  void publish_setpoint(double phi1_deg, double phi2_deg, bool active,
                        const std::string& channel = "SETPOINT") {
    forearm::setpoint_t sp{};
    sp.phi_rad[0] = deg_to_rad(phi1_deg);
    sp.phi_rad[1] = deg_to_rad(phi2_deg);
    sp.active = active;
    sp.source = "test";
    lcm_.publish(channel, &sp);
  }

  lcm::LCM lcm_{"memq://"};
  ClickableSurface surface_{320, 240};
  std::string dir_;
};

TEST_F(VizNodeTest, SetPointMovesTheCursorAndSetsTheControlFlag) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  publish_setpoint(10, -20, true);
  node.step();
  EXPECT_NEAR(rad_to_deg(node.scene_state().cursor_rad.x()), 10, 1e-9);
  EXPECT_NEAR(rad_to_deg(node.scene_state().cursor_rad.y()), -20, 1e-9);
  EXPECT_TRUE(node.scene_state().control_active);
  EXPECT_EQ(node.stats().setpoints_received, 1);
  EXPECT_EQ(node.stats().frames_rendered, 1);
}

TEST_F(VizNodeTest, LatencyIsMeasuredFromTheShownSetPointToItsFrame) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  node.step();
  EXPECT_TRUE(node.stats().setpoint_to_frame_ms.empty()) << "no set-point, nothing to time";
  // Published 20 ms ago, from a sample 30 ms ago: the frame that shows it is at least that late.
  forearm::setpoint_t sp{};
  sp.utime = bus::host_utime() - 20'000;
  sp.sample_utime = sp.utime - 10'000;
  lcm_.publish("SETPOINT", &sp);
  sp.utime += 5'000;  // a newer one in the same frame: only the shown (newest) one counts
  sp.sample_utime += 5'000;
  lcm_.publish("SETPOINT", &sp);
  node.step();
  ASSERT_EQ(node.stats().setpoint_to_frame_ms.size(), 1u);
  ASSERT_EQ(node.stats().sample_to_frame_ms.size(), 1u);
  EXPECT_GE(node.stats().setpoint_to_frame_ms[0], 15.0);
  EXPECT_LT(node.stats().setpoint_to_frame_ms[0], 20.0 + 5000.0);
  EXPECT_GE(node.stats().sample_to_frame_ms[0], 25.0);
  node.step();  // nothing new shown: nothing counted
  EXPECT_EQ(node.stats().setpoint_to_frame_ms.size(), 1u);
  const nlohmann::json latency = nlohmann::json::parse(node.latency_json());
  EXPECT_EQ(latency["format"], "forearm-viz-latency");
  EXPECT_EQ(latency["setpoint_to_frame"]["count"], 1) << latency.dump(1);
  EXPECT_NEAR(latency["setpoint_to_frame"]["p50_ms"].get<double>(),
              node.stats().setpoint_to_frame_ms[0], 5e-4);
  EXPECT_EQ(latency["sample_to_frame"]["count"], 1);
}

TEST_F(VizNodeTest, AllPendingMessagesAreHandledInOneFrame) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  for (int i = 0; i < 50; ++i) publish_setpoint(i, 0, false);
  node.step();
  EXPECT_EQ(node.stats().setpoints_received, 50);
  EXPECT_NEAR(rad_to_deg(node.scene_state().cursor_rad.x()), 49, 1e-9);  // the last one wins
}

TEST_F(VizNodeTest, DefaultTargetUntilTaskStateGivesOne) {
  VizNodeOptions options;
  options.default_target = TargetSpec{Vec2(deg_to_rad(-10), deg_to_rad(5)), deg_to_rad(4)};
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  node.step();
  EXPECT_NEAR(rad_to_deg(node.scene_state().target_rad.x()), -10, 1e-9);
  EXPECT_NEAR(rad_to_deg(node.scene_state().target_radius_rad), 4, 1e-9);

  forearm::task_state_t ts{};
  ts.task = "cursor";
  ts.run = 1;
  ts.trial = 3;
  ts.trials_in_run = 30;
  ts.phase = forearm::task_state_t::PHASE_RUNNING;
  ts.target_rad[0] = deg_to_rad(-40);
  ts.target_rad[1] = deg_to_rad(30);
  ts.target_radius_rad = deg_to_rad(5);
  lcm_.publish("TASK_STATE", &ts);
  node.step();
  EXPECT_NEAR(rad_to_deg(node.scene_state().target_rad.x()), -40, 1e-9);
  EXPECT_NEAR(rad_to_deg(node.scene_state().target_rad.y()), 30, 1e-9);
  EXPECT_NEAR(rad_to_deg(node.scene_state().target_radius_rad), 5, 1e-9);
  EXPECT_EQ(node.stats().task_states_received, 1);
  EXPECT_NE(node.scene_state().status_detail.find("trial 3/30"), std::string::npos);
  ts.message = "click to start";
  lcm_.publish("TASK_STATE", &ts);
  node.step();
  EXPECT_NE(node.scene_state().status_detail.find("click to start"), std::string::npos)
      << "the runner's words for the participant are shown";
}

TEST_F(VizNodeTest, LeftClickTogglesFromTheLastSetPoint) {
  CommandLog log;
  lcm_.subscribe("CONTROL_CMD", &CommandLog::on, &log);
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});

  surface_.click(0, 100, 100);  // no set-point yet: control is off, so activate
  node.step();
  node.step();  // delivers what the first step published
  ASSERT_EQ(log.commands.size(), 1u);
  EXPECT_EQ(log.commands[0].command, int8_t(forearm::control_cmd_t::ACTIVATE));
  EXPECT_EQ(log.commands[0].source, "viz:click");
  EXPECT_EQ(log.commands[0].seq, 0);
  EXPECT_GT(log.commands[0].utime, 0);

  publish_setpoint(0, 0, true);
  node.step();
  surface_.click(0, 10, 10);
  node.step();
  node.step();
  ASSERT_EQ(log.commands.size(), 2u);
  EXPECT_EQ(log.commands[1].command, int8_t(forearm::control_cmd_t::DEACTIVATE));
  EXPECT_EQ(log.commands[1].seq, 1);

  surface_.click(1, 10, 10);  // right button: nothing
  node.step();
  node.step();
  EXPECT_EQ(log.commands.size(), 2u);
  EXPECT_EQ(node.stats().commands_published, 2);
}

TEST_F(VizNodeTest, ChannelPrefixKeepsRigsApart) {
  VizNode node(lcm_, bus::Channels{"RIG2_"}, surface_, VizNodeOptions{});
  publish_setpoint(40, 0, false, "SETPOINT");
  node.step();
  EXPECT_EQ(node.stats().setpoints_received, 0);
  publish_setpoint(40, 0, false, "RIG2_SETPOINT");
  node.step();
  EXPECT_EQ(node.stats().setpoints_received, 1);
}

TEST_F(VizNodeTest, CaptureFrameWritesTheNextFrame) {
  VizNode node(lcm_, bus::Channels{}, surface_, VizNodeOptions{});
  forearm::control_cmd_t cmd{};
  cmd.command = forearm::control_cmd_t::CAPTURE_FRAME;
  cmd.source = "test";
  cmd.argument = dir_ + "/captured.png";
  lcm_.publish("CONTROL_CMD", &cmd);
  node.step();
  EXPECT_TRUE(is_png(dir_ + "/captured.png"));
  EXPECT_EQ(node.stats().captures_written, 1);

  // A capture that cannot be written is reported, and the display goes on.
  cmd.argument = dir_ + "/no/such/dir/x.png";
  lcm_.publish("CONTROL_CMD", &cmd);
  EXPECT_NO_THROW(node.step());
  EXPECT_EQ(node.stats().capture_failures, 1);
}

TEST_F(VizNodeTest, PeriodicFramesAreNumberedAndSpaced) {
  VizNodeOptions options;
  options.frames_dir = dir_ + "/frames";  // created by the node
  options.frame_every_s = 3600;           // only the first one within this test
  {
    VizNode node(lcm_, bus::Channels{}, surface_, options);
    for (int i = 0; i < 3; ++i) node.step();
    EXPECT_EQ(node.stats().frames_written, 1);
  }
  EXPECT_TRUE(is_png(options.frames_dir + "/frame_000000.png"));

  options.frame_every_s = 0;  // every frame
  options.frames_dir = dir_ + "/every";
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  for (int i = 0; i < 3; ++i) node.step();
  EXPECT_EQ(node.stats().frames_written, 3);
  EXPECT_TRUE(is_png(options.frames_dir + "/frame_000002.png"));
}

TEST_F(VizNodeTest, FramesDirThatCannotBeCreatedIsAnError) {
  std::ofstream(dir_ + "/file") << "x";
  VizNodeOptions options;
  options.frames_dir = dir_ + "/file/frames";
  try {
    VizNode node(lcm_, bus::Channels{}, surface_, options);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--frames-dir"), std::string::npos) << e.what();
  }
}

TEST_F(VizNodeTest, ThePointerIsConfinedWhileATrialRunsAndFreeOtherwise) {
  using T = forearm::task_state_t;
  for (const bool confine : {true, false}) {
    VizNodeOptions options;
    options.confine_pointer_in_trial = confine;  // false: --free-pointer
    VizNode node(lcm_, bus::Channels{}, surface_, options);
    node.step();
    EXPECT_FALSE(surface_.pointer_confined()) << "no task runner heard";
    const std::pair<int8_t, bool> phases[] = {{T::PHASE_IDLE, false},   {T::PHASE_WAITING, true},
                                              {T::PHASE_RUNNING, true}, {T::PHASE_IN_TARGET, true},
                                              {T::PHASE_SUCCESS, true}, {T::PHASE_TIMEOUT, true},
                                              {T::PHASE_BREAK, false},  {T::PHASE_DONE, false}};
    for (const auto& [phase, in_trial] : phases) {
      T ts{};
      ts.task = "cursor";
      ts.phase = phase;
      ts.target_radius_rad = 0.1;
      lcm_.publish("TASK_STATE", &ts);
      node.step();
      EXPECT_EQ(surface_.pointer_confined(), confine && in_trial) << "phase " << int(phase);
    }
  }
}

TEST_F(VizNodeTest, RunStopsAfterTheDurationAtAboutTheFrameRate) {
  VizNodeOptions options;
  options.fps = 20;
  options.duration_s = 0.5;
  VizNode node(lcm_, bus::Channels{}, surface_, options);
  node.run();
  EXPECT_GE(node.stats().frames_rendered, 4);  // low bound loose: a loaded CI machine is slow
  EXPECT_LE(node.stats().frames_rendered, 12);
  EXPECT_NEAR(node.stats().elapsed_s, 0.5, 0.2);
  EXPECT_NE(node.summary().find("rendered"), std::string::npos);
  // Every interval between two presents is counted for the frame-time figures.
  EXPECT_EQ(int64_t(node.pacing().interval_ms().size()), node.stats().frames_rendered - 1);
  const nlohmann::json latency = nlohmann::json::parse(node.latency_json());
  EXPECT_EQ(latency["frames"]["rendered"], node.stats().frames_rendered);
  EXPECT_EQ(latency["frames"]["interval"]["count"], node.stats().frames_rendered - 1);
}

}  // namespace
}  // namespace forearm::viz

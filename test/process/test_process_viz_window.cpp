// forearm-viz in real windows on a real X server (Xvfb), driven by real X input (xdotool, which
// sends XTest events): the participant window appears, a click activates control, the pointer
// is the mouse device, J/K are the keyboard's sEMG, the panel's Start starts a task runner, Esc
// closes, --fullscreen covers the screen, the pointer is confined to the window while a trial
// runs, and a screenshot (xwd) is the headless OSMesa render of the same state. Each test starts
// its own Xvfb on a free display (-displayfd) and its own bus (ttl=0, a channel prefix of its
// own). Skipped, saying so, where Xvfb, xdotool or xwd are not installed (scripts/setup.sh
// installs them).

#include "bus/lcm_connection.hpp"
#include "support/background_bus.hpp"
#include "support/background_process.hpp"
#include "support/png_read.hpp"
#include "support/run_command.hpp"
#include "support/xvfb.hpp"
#include "viz/panel/operator_panel.hpp"
#include "viz/gl/osmesa_surface.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/questionnaire_answer_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace forearm;
using namespace forearm::test;

namespace {

namespace fs = std::filesystem;

// What the test hears on its bus.
class Bus {
 public:
  Bus(const std::string& url, const std::string& prefix)
      : prefix_(prefix), io_(url, prefix, mutex) {
    io_.lcm().subscribe(prefix + "CONTROL_CMD", &Bus::on_command, this);
    io_.lcm().subscribe(prefix + "SETPOINT", &Bus::on_setpoint, this);
    io_.lcm().subscribe(prefix + "EMG", &Bus::on_emg, this);
    io_.lcm().subscribe(prefix + "TASK_STATE", &Bus::on_task_state, this);
    io_.lcm().subscribe(prefix + "QUESTIONNAIRE_ANSWER", &Bus::on_answer, this);
    io_.start();
  }
  template <class Pred>
  bool wait_for(Pred pred, double timeout_s) {
    return io_.wait_for(pred, timeout_s);
  }
  template <class Msg>
  void publish(const std::string& channel, const Msg& m) {
    io_.lcm().publish(prefix_ + channel, &m);
  }

  void on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    commands.push_back(*m);
  }
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    setpoint = *m;
    ++setpoints;
  }
  void on_emg(const lcm::ReceiveBuffer*, const std::string&, const emg_sample_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    emg = *m;
    ++emgs;
  }
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    task = *m;
    ++task_states;
  }

  void on_answer(const lcm::ReceiveBuffer*, const std::string&, const questionnaire_answer_t* m) {
    std::lock_guard<std::mutex> l(mutex);
    answers.push_back(m->line);
  }

  std::mutex mutex;
  std::vector<control_cmd_t> commands;
  std::vector<std::string> answers;  // QUESTIONNAIRE_ANSWER lines
  setpoint_t setpoint{};
  emg_sample_t emg{};
  task_state_t task{};
  int64_t setpoints = 0, emgs = 0, task_states = 0;

 private:
  std::string prefix_;
  BackgroundBus io_;  // last: its thread stops before the data above goes
};

class VizWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string missing = missing_tools(); !missing.empty())
      GTEST_SKIP() << "windowed tests need Xvfb, xdotool and xwd (scripts/setup.sh installs "
                      "xvfb, xdotool, x11-apps); missing: "
                   << missing;
    xvfb_ = std::make_unique<Xvfb>();
    ASSERT_FALSE(xvfb_->display().empty()) << "Xvfb did not start";
    setenv("DISPLAY", xvfb_->display().c_str(), 1);  // the children inherit it
    static int test_number = 0;
    prefix_ = "VIZWIN" + std::to_string(getpid()) + "_" + std::to_string(++test_number) + "_";
    bus_ = std::make_unique<Bus>(url_, prefix_);
  }
  void TearDown() override {
    for (auto& viz : viz_)
      if (viz->pid() > 0) kill(viz->pid(), SIGTERM);  // (one that has ended: no such process)
    viz_.clear();
    bus_.reset();
    xvfb_.reset();
  }

  // forearm-viz on this test's bus and display, with `args`.
  Background& start_viz(std::vector<std::string> args, double duration_s = 20) {
    std::vector<std::string> argv{bin("forearm-viz"),        "--lcm-url", url_,
                                  "--channel-prefix",        prefix_,     "--duration-s",
                                  std::to_string(duration_s)};
    argv.insert(argv.end(), args.begin(), args.end());
    viz_.push_back(std::make_unique<Background>(argv, duration_s + 10));
    return *viz_.back();
  }

  std::string window(const std::string& name) { return x_window(name); }
  std::array<int, 4> geometry(const std::string& id) { return x_geometry(id); }

  std::array<int, 2> pointer() {
    const CommandResult r = x_command({kXdotool, "getmouselocation", "--shell"});
    std::array<int, 2> p{-1, -1};
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("X=", 0) == 0) p[0] = std::atoi(line.c_str() + 2);
      if (line.rfind("Y=", 0) == 0) p[1] = std::atoi(line.c_str() + 2);
    }
    return p;
  }

  // A TASK_STATE of the cursor task in `phase`, with a target, as a task runner sends it.
  void publish_task_state(int8_t phase) {
    task_state_t t{};
    t.utime = 1;
    t.task = "cursor";
    t.device = "imu";
    t.phase = phase;
    t.run = 1;
    t.trial = 2;
    t.trials_in_run = 10;
    t.target_rad[0] = 0.5;
    t.target_rad[1] = -0.2;
    t.target_radius_rad = 0.1;
    bus_->publish("TASK_STATE", t);
  }

  std::string url_ = isolated_lcm_url();
  std::string prefix_;
  std::unique_ptr<Xvfb> xvfb_;
  std::unique_ptr<Bus> bus_;
  std::vector<std::unique_ptr<Background>> viz_;
};

constexpr const char* kParticipant = "forearm-viz: participant";
constexpr const char* kPanel = "forearm-viz: operator panel";

TEST_F(VizWindowTest, WindowAppearsAndAClickSwitchesControlOn) {
  Background& viz = start_viz({"--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty()) << "no participant window";
  const std::array<int, 4> g = geometry(w);
  EXPECT_EQ(g[2], 640);
  EXPECT_EQ(g[3], 480);
  x_command({kXdotool, "mousemove", "--window", w, "320", "240", "click", "1"});
  EXPECT_TRUE(bus_->wait_for(
      [&] {
        for (const control_cmd_t& c : bus_->commands)
          if (c.command == control_cmd_t::ACTIVATE && c.source == "viz:click") return true;
        return false;
      },
      5))
      << "no ACTIVATE from viz:click on CONTROL_CMD";
  kill(viz.pid(), SIGTERM);
  EXPECT_EQ(viz.join().exit_code, 0) << viz.join().err;
}

TEST_F(VizWindowTest, MouseSetpointsFollowThePointer) {
  start_viz({"--input", "mouse", "--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  // The documented mapping at 640x480 (src/viz/input/mouse_input.hpp): 2 px/deg around the plot's
  // centre; the plot is the 360 px square left 90 + (520 - 360) / 2 = 170, top 50 (the margins
  // 90, 30, 50, 70 of cursor_scene.hpp), so its centre is (350, 230).
  for (const auto& [x, y] : {std::pair<int, int>{400, 200}, {250, 330}, {350, 230}}) {
    x_command({kXdotool, "mousemove", "--window", w, std::to_string(x), std::to_string(y)});
    const double phi1 = (x - 350) / 2.0 * M_PI / 180, phi2 = (230 - y) / 2.0 * M_PI / 180;
    EXPECT_TRUE(bus_->wait_for(
        [&] {
          return bus_->setpoints > 0 && bus_->setpoint.source == "forearm-viz:mouse" &&
                 std::abs(bus_->setpoint.phi_rad[0] - phi1) < 1e-6 &&
                 std::abs(bus_->setpoint.phi_rad[1] - phi2) < 1e-6;
        },
        5))
        << "pointer at " << x << "," << y << ": set-point " << bus_->setpoint.phi_rad[0] << ", "
        << bus_->setpoint.phi_rad[1] << " rad, expected " << phi1 << ", " << phi2;
  }
}

TEST_F(VizWindowTest, JAndKKeysMakeEmg) {
  start_viz({"--input", "keyboard-emg", "--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  x_command({kXdotool, "windowfocus", "--sync", w});
  ASSERT_TRUE(bus_->wait_for([&] { return bus_->emgs > 3; }, 5)) << "no EMG samples";
  {
    std::lock_guard<std::mutex> l(bus_->mutex);
    EXPECT_NEAR(bus_->emg.envelope_v[0], 0.02, 1e-9);  // at rest (keyboard_emg.hpp)
  }
  for (int channel = 0; channel < 2; ++channel) {
    const std::string key = channel == 0 ? "j" : "k";
    x_command({kXdotool, "keydown", "--window", w, key});
    // Rises at 0.4 V/s: past 0.2 V within ~0.5 s; the other channel stays at rest.
    EXPECT_TRUE(bus_->wait_for(
        [&] {
          return bus_->emg.envelope_v.size() == 2 && bus_->emg.envelope_v[channel] > 0.2 &&
                 bus_->emg.envelope_v[1 - channel] < 0.05;
        },
        5))
        << key << " held: channel " << channel + 1 << " did not rise alone";
    x_command({kXdotool, "keyup", "--window", w, key});
    EXPECT_TRUE(bus_->wait_for([&] { return bus_->emg.envelope_v[channel] < 0.05; }, 5))
        << key << " released: channel " << channel + 1 << " did not relax";
  }
}

TEST_F(VizWindowTest, PanelStartStartsTheTaskRunnersSchedule) {
  TempDir results("viz_window_task");
  Background task(
      {bin("forearm-task"), "--lcm-url", url_, "--channel-prefix", prefix_, "--task", "cursor",
       "--runs", "1", "--trials-per-run", "2", "--results", results.path(), "--duration-s", "20"},
      30);
  start_viz({"--operator-panel", "--panel-position", "660,0", "--msaa", "0"});
  const std::string p = window(kPanel);
  ASSERT_FALSE(p.empty()) << "no operator panel window";
  const std::array<int, 4> g = geometry(p);
  EXPECT_EQ(g[0], 660);
  EXPECT_EQ(g[1], 0);
  ASSERT_TRUE(bus_->wait_for([&] { return bus_->task_states > 0; }, 10)) << "no task runner";
  {
    std::lock_guard<std::mutex> l(bus_->mutex);
    ASSERT_EQ(bus_->task.phase, int8_t(task_state_t::PHASE_IDLE)) << "started before Start";
  }
  // Where the panel draws Start (the same layout offscreen: a task runner heard, no tracker).
  auto surface = viz::make_osmesa_surface(g[2], g[3]);
  viz::OperatorPanel layout(*surface);
  viz::PanelInfo info;
  {
    std::lock_guard<std::mutex> l(bus_->mutex);
    info.task = bus_->task;
  }
  layout.frame(info, 0.0);
  const auto start = layout.button_rect(viz::PanelAction::kTaskStart);
  ASSERT_TRUE(start.has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the viz heard TASK_STATE too
  x_command({kXdotool, "mousemove", "--window", p,
             std::to_string(int(((*start)[0] + (*start)[2]) / 2)),
             std::to_string(int(((*start)[1] + (*start)[3]) / 2)), "click", "1"});
  EXPECT_TRUE(bus_->wait_for(
      [&] {
        for (const control_cmd_t& c : bus_->commands)
          if (c.source == "forearm-viz:panel" && c.argument == "task:start") return true;
        return false;
      },
      5))
      << "no task:start from the panel";
  EXPECT_TRUE(bus_->wait_for([&] { return bus_->task.phase != task_state_t::PHASE_IDLE; }, 5))
      << "the task runner's schedule did not start";
  kill(task.pid(), SIGINT);
  task.join();
}

TEST_F(VizWindowTest, EscClosesCleanly) {
  Background& viz = start_viz({"--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  x_command({kXdotool, "key", "--window", w, "Escape"});
  const CommandResult& r = viz.join();
  EXPECT_FALSE(r.timed_out) << "Esc did not close the window";
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("forearm-viz: rendered"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dropped frames"), std::string::npos) << r.out;
}

TEST_F(VizWindowTest, FullscreenCoversTheScreen) {
  start_viz({"--fullscreen", "--monitor", "0", "--msaa", "0", "--fps", "10"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  const std::array<int, 4> g = geometry(w);
  EXPECT_EQ(g[0], 0);
  EXPECT_EQ(g[1], 0);
  EXPECT_EQ(g[2], kScreenW);
  EXPECT_EQ(g[3], kScreenH);
}

TEST_F(VizWindowTest, AMonitorThatIsNotThereIsAOneLineError) {
  const CommandResult r = x_command({bin("forearm-viz"), "--lcm-url", "memq://", "--monitor", "3"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--monitor 3: only 1 monitor is connected"), std::string::npos) << r.err;
  const CommandResult p = x_command(
      {bin("forearm-viz"), "--lcm-url", "memq://", "--operator-panel", "--panel-monitor", "1"});
  EXPECT_NE(p.exit_code, 0);
  EXPECT_NE(p.err.find("--panel-monitor 1"), std::string::npos) << p.err;
}

TEST_F(VizWindowTest, PointerIsConfinedToTheWindowWhileATrialRuns) {
  start_viz({"--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  const std::array<int, 4> g = geometry(w);  // 640x480 at the screen's top-left
  const auto inside = [&](const std::array<int, 2>& p) {
    return p[0] >= g[0] && p[0] < g[0] + g[2] && p[1] >= g[1] && p[1] < g[1] + g[3];
  };
  // No trial: the pointer goes anywhere.
  x_command({kXdotool, "mousemove", "1000", "900"});
  EXPECT_EQ(pointer(), (std::array<int, 2>{1000, 900}));
  // A trial runs: moved towards the same place, it stops at the window's edge.
  x_command({kXdotool, "mousemove", "--window", w, "300", "200"});
  bool confined = false;
  for (int i = 0; i < 50 && !confined; ++i) {
    publish_task_state(task_state_t::PHASE_RUNNING);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    x_command({kXdotool, "mousemove", "1000", "900"});
    confined = inside(pointer());
  }
  EXPECT_TRUE(confined) << "pointer at " << pointer()[0] << "," << pointer()[1];
  // A break: free again.
  bool freed = false;
  for (int i = 0; i < 50 && !freed; ++i) {
    publish_task_state(task_state_t::PHASE_BREAK);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    x_command({kXdotool, "mousemove", "1100", "950"});
    freed = pointer() == std::array<int, 2>{1100, 950};
  }
  EXPECT_TRUE(freed);
}

// The conductor's key (viz/input/pointer_hold.hpp): with one mouse, F12 in the participant's window
// frees the pointer during a run so the operator panel can be reached; a second F12 holds it.
TEST_F(VizWindowTest, F12FreesThePointerDuringATrialAndASecondF12HoldsItAgain) {
  start_viz({"--msaa", "0"});
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  const std::array<int, 4> g = geometry(w);
  const auto inside = [&](const std::array<int, 2>& p) {
    return p[0] >= g[0] && p[0] < g[0] + g[2] && p[1] >= g[1] && p[1] < g[1] + g[3];
  };
  // Until the pointer, sent to (x, y) outside the window, stays in it (held) or gets there.
  const auto held_after_move = [&](bool want_held, int x, int y) {
    for (int i = 0; i < 50; ++i) {
      publish_task_state(task_state_t::PHASE_RUNNING);  // the trial goes on throughout
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      x_command({kXdotool, "mousemove", std::to_string(x), std::to_string(y)});
      const std::array<int, 2> p = pointer();
      if (want_held ? inside(p) : p == std::array<int, 2>{x, y}) return true;
    }
    return false;
  };
  x_command({kXdotool, "mousemove", "--window", w, "300", "200"});
  ASSERT_TRUE(held_after_move(true, 1000, 900)) << "not held in the trial";
  x_command({kXdotool, "windowfocus", "--sync", w});
  x_command({kXdotool, "key", "--window", w, "F12"});
  EXPECT_TRUE(held_after_move(false, 1100, 950)) << "F12 did not free the pointer";
  x_command({kXdotool, "mousemove", "--window", w, "300", "200"});
  x_command({kXdotool, "key", "--window", w, "F12"});
  EXPECT_TRUE(held_after_move(true, 1000, 900)) << "a second F12 did not hold it again";
}

// The real viz's questionnaire answered with real keys on its panel: each line it appends to
// --questionnaire-out is on the bus (QUESTIONNAIRE_ANSWER) as it is written, byte for byte, which
// is what a rig's session host appends to the session's file (docs/rig.md).
TEST_F(VizWindowTest, QuestionnaireAnswersTypedOnThePanelAreOnTheBusAsWritten) {
  TempDir dir("viz-window-questionnaire");
  const std::string instrument = dir.path() + "/q.json", out = dir.path() + "/answers.jsonl";
  std::ofstream(instrument) << R"({"format": "forearm-questionnaire", "version": 1, "name": "t",
    "title": "t", "groups": ["g"], "scales": {"yes-no": {"options": ["Yes", "No"]}},
    "parts": [{"id": "about", "title": "About", "asked": {"before_block": "b"}, "questions": [
      {"id": "age", "type": "number", "text": "Age"},
      {"id": "note", "type": "text", "text": "Anything to add?"}]}]})";
  start_viz({"--operator-panel", "--panel-position", "660,0", "--msaa", "0", "--questionnaire",
             instrument, "--questionnaire-out", out, "--block", "b", "--participant", "P01"});
  const std::string p = window(kPanel);
  ASSERT_FALSE(p.empty()) << "no operator panel window";
  x_command({kXdotool, "windowfocus", "--sync", p});
  const auto lines_in_file = [&] {
    std::ifstream in(out);
    size_t n = 0;
    for (std::string l; std::getline(in, l);) ++n;
    return n;
  };
  const std::vector<std::string> typed = {"34", "the wrist, a little"};
  for (size_t i = 0; i < typed.size(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the field takes the keys
    x_command({kXdotool, "type", "--window", p, typed[i]});
    x_command({kXdotool, "key", "--window", p, "Return"});
    for (int k = 0; k < 50 && lines_in_file() < i + 1; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_EQ(lines_in_file(), i + 1) << "answer " << i + 1 << " not written";
  }
  ASSERT_TRUE(bus_->wait_for([&] { return bus_->answers.size() >= typed.size(); }, 5));
  std::ifstream in(out, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), {});
  std::lock_guard<std::mutex> l(bus_->mutex);
  EXPECT_EQ(bus_->answers.size(), typed.size()) << "each line once";
  std::string heard;
  for (const std::string& line : bus_->answers) heard += line + "\n";
  EXPECT_EQ(heard, file);
  EXPECT_NE(file.find("\"answer\":34.0,"), std::string::npos) << file;
  EXPECT_NE(file.find("\"answer\":\"the wrist, a little\""), std::string::npos) << file;
}

// An xwd dump (X Window Dump, file version 7: a big-endian header of 25 CARD32, the window
// name, the colour map, then the ZPixmap rows) as RGB rows top-down.
struct XwdImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

bool read_xwd(const std::string& path, XwdImage& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> d((std::istreambuf_iterator<char>(in)), {});
  const auto be32 = [&](size_t at) {
    return uint32_t(d[at]) << 24 | uint32_t(d[at + 1]) << 16 | uint32_t(d[at + 2]) << 8 | d[at + 3];
  };
  if (d.size() < 100) return error = "shorter than its header", false;
  const uint32_t header = be32(0), version = be32(4), format = be32(8);
  out.width = int(be32(16));
  out.height = int(be32(20));
  const uint32_t byte_order = be32(28), bpp = be32(44), line = be32(48);
  const uint32_t masks[3] = {be32(56), be32(60), be32(64)};
  const uint32_t ncolors = be32(76);
  if (version != 7 || format != 2 || bpp != 32)
    return error = "not a 32-bit ZPixmap xwd, version 7", false;
  const size_t pixels = size_t(header) + size_t(ncolors) * 12;
  if (d.size() < pixels + size_t(line) * out.height) return error = "truncated", false;
  out.rgb.resize(size_t(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const size_t at = pixels + size_t(y) * line + size_t(x) * 4;
      const uint32_t v = byte_order == 0 ? uint32_t(d[at]) | uint32_t(d[at + 1]) << 8 |
                                               uint32_t(d[at + 2]) << 16 | uint32_t(d[at + 3]) << 24
                                         : be32(at);
      for (int c = 0; c < 3; ++c) {
        const uint32_t m = masks[c];
        int shift = 0;
        while (shift < 32 && !((m >> shift) & 1)) ++shift;
        out.rgb[(size_t(y) * out.width + x) * 3 + c] = uint8_t((v & m) >> shift);
      }
    }
  return true;
}

TEST_F(VizWindowTest, ScreenshotEqualsTheHeadlessRenderOfTheSameState) {
  // The same messages to a window and to a headless viz, each on a prefix of its own.
  const std::string headless_prefix = prefix_ + "H_";
  Bus headless_bus(url_, headless_prefix);
  TempDir dir("viz_window_shot");
  start_viz({"--msaa", "0", "--fps", "20"});
  std::vector<std::string> headless{
      bin("forearm-viz"), "--headless",   "--lcm-url", url_,    "--channel-prefix",
      headless_prefix,    "--duration-s", "20",        "--fps", "20"};
  viz_.push_back(std::make_unique<Background>(headless, 30));
  const std::string w = window(kParticipant);
  ASSERT_FALSE(w.empty());
  task_state_t t{};
  t.task = "cursor";
  t.device = "imu";
  t.phase = task_state_t::PHASE_BREAK;  // the pointer stays free (no grab needed for the shot)
  t.run = 1;
  t.trial = 3;
  t.trials_in_run = 10;
  t.target_rad[0] = 0.4;
  t.target_rad[1] = -0.3;
  t.target_radius_rad = 0.12;
  setpoint_t s{};
  s.phi_rad[0] = -0.25;
  s.phi_rad[1] = 0.35;
  s.active = true;
  s.mode = setpoint_t::MODE_IMU_ORIENTATION;
  s.source = "test";
  for (int i = 0; i < 10; ++i) {  // repeated: both have surely heard them, and drawn a frame
    for (Bus* b : {bus_.get(), &headless_bus}) {
      b->publish("TASK_STATE", t);
      b->publish("SETPOINT", s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string xwd = dir.path() + "/window.xwd", png = dir.path() + "/headless.png";
  const CommandResult shot = x_command({kXwd, "-id", w, "-silent", "-out", xwd});
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  control_cmd_t capture{};
  capture.command = control_cmd_t::CAPTURE_FRAME;
  capture.source = "test";
  capture.argument = png;
  headless_bus.publish("CONTROL_CMD", capture);
  ASSERT_TRUE(headless_bus.wait_for([&] { return fs::exists(png); }, 5)) << "no headless frame";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // and written to the end

  XwdImage window_image;
  std::string error;
  ASSERT_TRUE(read_xwd(xwd, window_image, error)) << xwd << ": " << error;
  const PngImage frame = read_png(png);
  ASSERT_EQ(window_image.width, frame.width);
  ASSERT_EQ(window_image.height, frame.height);
  // Pixels whose colour differs by more than a rounding step in any channel.
  int differing = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const int a = window_image.rgb[(size_t(y) * frame.width + x) * 3 + c];
        const int b = frame.rgba[(size_t(y) * frame.width + x) * 4 + c];
        if (std::abs(a - b) > 8) {
          ++differing;
          break;
        }
      }
  // The frame is not blank: the target, cursor, axes and text differ from the background.
  int not_background = 0;
  for (size_t i = 0; i < frame.rgba.size(); i += 4)
    not_background += frame.rgba[i] != frame.rgba[0] || frame.rgba[i + 1] != frame.rgba[1];
  EXPECT_GT(not_background, 2000);
  EXPECT_LT(differing, frame.width * frame.height / 200)  // under 0.5 % of the pixels
      << differing << " pixels differ";
}

}  // namespace

#include "viz/viz_cli.hpp"

#include "bus/cli.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "common/atomic_file.hpp"
#include "viz/gl/glfw_surface.hpp"
#include "viz/gl/osmesa_surface.hpp"
#include "viz/scenes/target_spec.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace forearm::viz {

void add_viz_options(CLI::App& app, VizCliOptions& o) {
  app.add_flag("--headless", o.headless,
               "render offscreen with OSMesa (no display needed); use --frames-dir to see frames");
  app.add_option("--width", o.width, "frame width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  app.add_option("--height", o.height, "frame height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  app.add_option("--fps", o.node.fps,
                 "frames per second (default: in a window, the monitor's refresh rate, with "
                 "vsync, or 60 when the display reports none; headless 30)")
      ->check(CLI::Range(0.1, 1000.0))
      ->each([&o](const std::string&) { o.fps_given = true; });
  app.add_flag("--fullscreen", o.fullscreen,
               "the participant's window covers its monitor (at the monitor's current mode)");
  app.add_option("--monitor", o.monitor,
                 "the participant's monitor, numbered from 0 in the window system's order "
                 "(default: the primary); the window goes to its top-left corner")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--panel-monitor", o.panel_monitor,
                 "the operator panel's monitor (numbered like --monitor), so the conductor's "
                 "view is on a screen of its own")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--panel-position", o.panel_position,
                 "the operator panel's top-left corner X,Y in pixels from its monitor's "
                 "top-left (the primary unless --panel-monitor)")
      ->check(CLI::Validator(
          [](std::string& text) {
            return parse_position(text) ? std::string()
                                        : "expected X,Y (two integers), got '" + text + "'";
          },
          "X,Y"));
  app.add_flag("--no-vsync", o.no_vsync, "do not wait for the monitor's refresh on each frame");
  app.add_option("--msaa", o.msaa,
                 "samples per pixel of the windows' multisampling; 0 draws exactly as the "
                 "headless render does (and is much faster on software GL, e.g. Xvfb)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  app.add_flag("!--free-pointer", o.node.confine_pointer_in_trial,
               "do not confine the pointer to the participant's window while a trial runs "
               "(without it, F12 in that window frees the pointer until the run's trials end)");
  app.add_option("--frames-dir", o.node.frames_dir,
                 "write frames as PNG into this directory (frame_000000.png, …); created if "
                 "missing");
  app.add_option("--frame-every-s", o.node.frame_every_s,
                 "seconds between written frames; 0 writes every frame")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--duration-s", o.node.duration_s,
                 "stop after this many seconds (default: "
                 "run until SIGINT/SIGTERM or the window is closed)")
      ->check(CLI::PositiveNumber);
  app.add_option("--target-deg", o.target_deg,
                 "default target X,Y,R in degrees (centre φ1, φ2 and radius), until a "
                 "TASK_STATE message gives one")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {
            std::string error;
            return parse_target_deg(text, error) ? std::string() : error;
          },
          "X,Y,R"));
  app.add_option("--scene", o.scene,
                 "task | cursor | prosthesis: the scene TASK_STATE names (the cursor until a "
                 "task runner speaks), or always this one")
      ->capture_default_str()
      ->check(CLI::IsMember({"task", "cursor", "prosthesis"}));
  app.add_option("--input", o.input,
                 "tracker | mouse | keyboard-emg. tracker: show the tracker's set-points. mouse: "
                 "the pointer sets φ1, φ2 (2 px/° at 640x480, the cursor plot's scale) and "
                 "the viz publishes them on SETPOINT. keyboard-emg: hold J / K for sEMG "
                 "channel 1 / 2 (with Shift: a fast contraction, switching to flexion), "
                 "published on EMG")
      ->capture_default_str()
      ->check(CLI::IsMember({"tracker", "mouse", "keyboard-emg"}));
  app.add_option("--setpoints-from", o.setpoints_from,
                 "with --input tracker, show the set-points of: any | tracker | mouse (a simulated "
                 "participant's mouse on the bus)")
      ->capture_default_str()
      ->check(CLI::IsMember({"any", "tracker", "mouse"}));
  app.add_flag("--operator-panel", o.operator_panel,
               "open the test conductor's panel in a second window (headless: rendered offscreen "
               "and written as panel_NNNNNN.png next to the frames)");
  app.add_option("--panel-width", o.panel_width, "operator panel width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(200, 8192));
  app.add_option("--panel-height", o.panel_height, "operator panel height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(200, 8192));
  app.add_option("--latency-out", o.latency_out,
                 "at exit, write the set-point-to-frame latency figures here (JSON, ms)");
  app.add_option("--participant", o.node.participant_id, "participant id, for the panel");
  app.add_option("--group", o.node.group, "participant group, for the panel");
  app.add_option("--questionnaire", o.node.questionnaire,
                 "questionnaire instrument (a shipped name, e.g. thesis_appendix_a, or a file) "
                 "asked on the operator panel before/after --block");
  app.add_option("--questionnaire-out", o.node.questionnaire_out,
                 "the session's questionnaire.jsonl: answers appended as they are entered");
  app.add_option("--block", o.node.block, "the protocol block shown (the questionnaire's parts)");
  bus::add_node_options(app, o.bus);
}

VizNodeOptions viz_node_options(const VizCliOptions& o) {
  VizNodeOptions options = o.node;
  std::string error;
  options.default_target = *parse_target_deg(o.target_deg, error);  // validated by the option
  options.scene = o.scene == "cursor"       ? SceneChoice::kCursor
                  : o.scene == "prosthesis" ? SceneChoice::kProsthesis
                                            : SceneChoice::kFromTask;
  options.input = o.input == "mouse"          ? InputDevice::kMouse
                  : o.input == "keyboard-emg" ? InputDevice::kKeyboardEmg
                                              : InputDevice::kTracker;
  options.show_setpoints = o.setpoints_from == "tracker" ? SetpointSource::kTracker
                           : o.setpoints_from == "mouse" ? SetpointSource::kMouse
                                                         : SetpointSource::kAny;
  return options;
}

std::optional<std::array<int, 2>> parse_position(const std::string& text) {
  int x = 0, y = 0, used = 0;
  if (std::sscanf(text.c_str(), "%d,%d%n", &x, &y, &used) != 2 || used != int(text.size()))
    return std::nullopt;
  return std::array<int, 2>{x, y};
}

WindowSettings participant_window(const VizCliOptions& o) {
  WindowSettings w;
  w.width_px = o.width;
  w.height_px = o.height;
  w.title = "forearm-viz: participant";
  w.vsync = !o.no_vsync;
  w.msaa_samples = o.msaa;
  w.fullscreen = o.fullscreen;
  w.monitor = o.monitor;
  return w;
}

WindowSettings panel_window(const VizCliOptions& o) {
  WindowSettings w;
  w.width_px = o.panel_width;
  w.height_px = o.panel_height;
  w.title = "forearm-viz: operator panel";
  w.vsync = false;  // the participant's window paces the frames
  w.msaa_samples = o.msaa;
  w.monitor = o.panel_monitor;
  w.position = parse_position(o.panel_position);
  w.monitor_option = "--panel-monitor";
  return w;
}

int run_viz(const VizCliOptions& o) {
  VizNodeOptions options = viz_node_options(o);
  if (!options.questionnaire.empty() && (!o.operator_panel || options.questionnaire_out.empty()))
    throw std::runtime_error(
        "--questionnaire is asked on the operator panel and saved to a file: give "
        "--operator-panel and --questionnaire-out too");
  // The surface first: without a display that is the error worth reporting, not the bus.
  std::unique_ptr<RenderSurface> surface = o.headless ? make_osmesa_surface(o.width, o.height)
                                                      : make_glfw_surface(participant_window(o));
  // A window's frames come at its monitor's refresh, each swap waiting for it (vsync).
  if (!o.headless && !o.fps_given)
    options.fps = surface->refresh_hz() > 0 ? surface->refresh_hz() : kDefaultWindowFps;
  std::unique_ptr<RenderSurface> panel;
  if (o.operator_panel)
    panel = o.headless ? make_osmesa_surface(o.panel_width, o.panel_height)
                       : make_glfw_surface(panel_window(o));
  std::unique_ptr<lcm::LCM> lcm = bus::open_lcm(o.bus.lcm_url);
  VizNode viz_node(*lcm, o.bus.channels(), *surface, options, panel.get());

  bus::install_shutdown_handler();
  viz_node.run();
  std::printf("forearm-viz: %s\n", viz_node.summary().c_str());
  if (!o.latency_out.empty()) {
    try {
      write_file_atomically(o.latency_out, viz_node.latency_json());
    } catch (const AtomicFileError& e) {
      throw std::runtime_error(std::string("--latency-out: ") + e.what());
    }
  }
  return 0;
}

}  // namespace forearm::viz

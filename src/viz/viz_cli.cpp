#include "viz/viz_cli.hpp"

#include "bus/cli.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "common/atomic_file.hpp"
#include "viz/glfw_surface.hpp"
#include "viz/osmesa_surface.hpp"
#include "viz/target_spec.hpp"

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
  app.add_option("--fps", o.node.fps, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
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

int run_viz(const VizCliOptions& o) {
  const VizNodeOptions options = viz_node_options(o);
  if (!options.questionnaire.empty() && (!o.operator_panel || options.questionnaire_out.empty()))
    throw std::runtime_error(
        "--questionnaire is asked on the operator panel and saved to a file: give "
        "--operator-panel and --questionnaire-out too");
  // The surface first: without a display that is the error worth reporting, not the bus.
  std::unique_ptr<RenderSurface> surface =
      o.headless ? make_osmesa_surface(o.width, o.height)
                 : make_glfw_surface(o.width, o.height, "forearm-viz: participant");
  std::unique_ptr<RenderSurface> panel;
  if (o.operator_panel)
    panel = o.headless ? make_osmesa_surface(o.panel_width, o.panel_height)
                       : make_glfw_surface(o.panel_width, o.panel_height,
                                           "forearm-viz: operator panel", /*vsync=*/false);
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

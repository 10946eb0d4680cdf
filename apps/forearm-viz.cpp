// forearm-viz: the participant's display. Shows the cursor task (thesis Fig. 5.10) or the
// virtual prosthesis (Fig. 5.11) for the set-points on the bus, turns clicks into
// ACTIVATE/DEACTIVATE, takes the mouse or the keyboard (sEMG emulation) as input device, opens
// the operator panel for the test conductor, and renders offscreen with OSMesa when run
// --headless (CI, recordings, machines without a display).

#include "bus/cli.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/node_options.hpp"
#include "bus/shutdown.hpp"
#include "viz/glfw_surface.hpp"
#include "viz/osmesa_surface.hpp"
#include "viz/target_spec.hpp"
#include "viz/viz_node.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
  using namespace forearm;
  CLI::App app{
      "Participant display of the TAC tasks: the cursor task or the virtual prosthesis "
      "for the wrist set-points (φ1 rotation, φ2 flexion); a left click in the window "
      "activates or deactivates control. Optionally the mouse or the keyboard as input "
      "device and an operator panel for the test conductor.",
      "forearm-viz"};
  bus::NodeOptions node;
  viz::VizNodeOptions options;
  bool headless = false;
  int width = 640, height = 480;
  std::string target_deg = "30,20,6";
  bool operator_panel = false;
  int panel_width = 560, panel_height = 440;

  app.add_flag("--headless", headless,
               "render offscreen with OSMesa (no display needed); use --frames-dir to see frames");
  app.add_option("--width", width, "frame width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  app.add_option("--height", height, "frame height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  app.add_option("--fps", options.fps, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--frames-dir", options.frames_dir,
                 "write frames as PNG into this directory (frame_000000.png, …); created if "
                 "missing");
  app.add_option("--frame-every-s", options.frame_every_s,
                 "seconds between written frames; 0 writes every frame")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--duration-s", options.duration_s,
                 "stop after this many seconds (default: "
                 "run until SIGINT/SIGTERM or the window is closed)")
      ->check(CLI::PositiveNumber);
  app.add_option("--target-deg", target_deg,
                 "default target X,Y,R in degrees (centre φ1, φ2 and radius), until a "
                 "TASK_STATE message gives one")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {
            std::string error;
            return viz::parse_target_deg(text, error) ? std::string() : error;
          },
          "X,Y,R"));
  std::string scene = "task", input = "tracker";
  app.add_option("--scene", scene,
                 "task | cursor | prosthesis: the scene TASK_STATE names (the cursor until a "
                 "task runner speaks), or always this one")
      ->capture_default_str()
      ->check(CLI::IsMember({"task", "cursor", "prosthesis"}));
  app.add_option("--input", input,
                 "tracker | mouse | keyboard-emg. tracker: show the tracker's set-points. mouse: "
                 "the pointer sets φ1, φ2 (2 px/° at 640x480, the cursor plot's scale) and "
                 "the viz publishes them on SETPOINT. keyboard-emg: hold J / K for sEMG "
                 "channel 1 / 2 (with Shift: a fast contraction, switching to flexion), "
                 "published on EMG")
      ->capture_default_str()
      ->check(CLI::IsMember({"tracker", "mouse", "keyboard-emg"}));
  std::string setpoints_from = "any";
  app.add_option("--setpoints-from", setpoints_from,
                 "with --input tracker, show the set-points of: any | tracker | mouse (a simulated "
                 "participant's mouse on the bus)")
      ->capture_default_str()
      ->check(CLI::IsMember({"any", "tracker", "mouse"}));
  app.add_flag("--operator-panel", operator_panel,
               "open the test conductor's panel in a second window (headless: rendered offscreen "
               "and written as panel_NNNNNN.png next to the frames)");
  app.add_option("--panel-width", panel_width, "operator panel width, pixels")
      ->capture_default_str()
      ->check(CLI::Range(200, 8192));
  app.add_option("--panel-height", panel_height, "operator panel height, pixels")
      ->capture_default_str()
      ->check(CLI::Range(200, 8192));
  std::string latency_out;
  app.add_option("--latency-out", latency_out,
                 "at exit, write the set-point-to-frame latency figures here (JSON, ms)");
  app.add_option("--participant", options.participant_id, "participant id, for the panel");
  app.add_option("--group", options.group, "participant group, for the panel");
  bus::add_node_options(app, node);
  app.footer(
      "Examples:\n"
      "  forearm-viz                      window on $DISPLAY; click to (de)activate control\n"
      "  forearm-viz --headless --frames-dir /tmp/frames --duration-s 5\n"
      "                                   offscreen, one PNG per second, stop after 5 s\n"
      "  forearm-viz --scene prosthesis --input mouse\n"
      "                                   the virtual prosthesis, driven by the mouse\n"
      "  forearm-viz --input keyboard-emg --operator-panel --participant P07 --group amputee\n"
      "                                   J/K as sEMG electrodes, and the conductor's panel\n"
      "  forearm-viz --headless --scene prosthesis --operator-panel --frames-dir /tmp/f\n"
      "                                   frame_NNNNNN.png and panel_NNNNNN.png, once a second\n"
      "Operator panel buttons publish CONTROL_CMD (source forearm-viz:panel): Start / Pause /\n"
      "Resume / Abort as command 0 with argument task:start / task:pause / task:resume /\n"
      "task:abort for the task runner; Align sensor / Calibrate as ALIGN_START / CALIBRATE_START.\n"
      "A CONTROL_CMD CAPTURE_FRAME message writes the next frame as PNG (to its argument, or\n"
      "capture_NNNNNN.png in --frames-dir or the current directory).\n");

  return bus::run_main(app, argc, argv, [&] {
    std::string error;
    options.default_target = *viz::parse_target_deg(target_deg, error);  // validated above
    options.scene = scene == "cursor"       ? viz::SceneChoice::kCursor
                    : scene == "prosthesis" ? viz::SceneChoice::kProsthesis
                                            : viz::SceneChoice::kFromTask;
    options.input = input == "mouse"          ? viz::InputDevice::kMouse
                    : input == "keyboard-emg" ? viz::InputDevice::kKeyboardEmg
                                              : viz::InputDevice::kTracker;

    options.show_setpoints = setpoints_from == "tracker" ? viz::SetpointSource::kTracker
                             : setpoints_from == "mouse" ? viz::SetpointSource::kMouse
                                                         : viz::SetpointSource::kAny;
    // The surface first: without a display that is the error worth reporting, not the bus.
    std::unique_ptr<viz::RenderSurface> surface =
        headless ? viz::make_osmesa_surface(width, height)
                 : viz::make_glfw_surface(width, height, "forearm-viz: participant");
    std::unique_ptr<viz::RenderSurface> panel;
    if (operator_panel)
      panel = headless ? viz::make_osmesa_surface(panel_width, panel_height)
                       : viz::make_glfw_surface(panel_width, panel_height,
                                                "forearm-viz: operator panel", /*vsync=*/false);
    std::unique_ptr<lcm::LCM> lcm = bus::open_lcm(node.lcm_url);
    viz::VizNode viz_node(*lcm, node.channels(), *surface, options, panel.get());

    bus::install_shutdown_handler();
    viz_node.run();
    std::printf("forearm-viz: %s\n", viz_node.summary().c_str());
    if (!latency_out.empty()) {
      std::FILE* f = std::fopen(latency_out.c_str(), "w");
      const std::string json = viz_node.latency_json();
      if (f == nullptr || std::fwrite(json.data(), 1, json.size(), f) != json.size() ||
          std::fclose(f) != 0)
        throw std::runtime_error("--latency-out " + latency_out + ": cannot write");
    }
    return 0;
  });
}

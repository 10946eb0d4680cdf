// forearm-viz: the participant's display. Shows the cursor task (thesis Fig. 5.10) for the
// set-points on the bus, turns clicks into ACTIVATE/DEACTIVATE, and renders offscreen with
// OSMesa when run --headless (CI, recordings, machines without a display).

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
#include <string>

int main(int argc, char** argv) {
  using namespace forearm;
  CLI::App app{"Cursor-task display: shows the wrist set-points (φ1 rotation, φ2 flexion) and "
               "the target; a left click in the window activates or deactivates control.",
               "forearm-viz"};
  bus::NodeOptions node;
  viz::VizNodeOptions options;
  bool headless = false;
  int width = 640, height = 480;
  std::string target_deg = "30,20,6";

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
  app.add_option("--duration-s", options.duration_s, "stop after this many seconds (default: "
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
  bus::add_node_options(app, node);
  app.footer(
      "Examples:\n"
      "  forearm-viz                      window on $DISPLAY; click to (de)activate control\n"
      "  forearm-viz --headless --frames-dir /tmp/frames --duration-s 5\n"
      "                                   offscreen, one PNG per second, stop after 5 s\n"
      "A CONTROL_CMD CAPTURE_FRAME message writes the next frame as PNG (to its argument, or\n"
      "capture_NNNNNN.png in --frames-dir or the current directory).\n");

  return bus::run_main(app, argc, argv, [&] {
    std::string error;
    options.default_target = *viz::parse_target_deg(target_deg, error);  // validated above

    // The surface first: without a display that is the error worth reporting, not the bus.
    std::unique_ptr<viz::RenderSurface> surface =
        headless ? viz::make_osmesa_surface(width, height)
                 : viz::make_glfw_surface(width, height, "forearm-viz: cursor task");
    std::unique_ptr<lcm::LCM> lcm = bus::open_lcm(node.lcm_url);
    viz::VizNode viz_node(*lcm, node.channels(), *surface, options);

    bus::install_shutdown_handler();
    viz_node.run();
    std::printf("forearm-viz: %s\n", viz_node.summary().c_str());
    return 0;
  });
}

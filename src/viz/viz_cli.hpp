#pragma once
// forearm-viz's options and what they build: the viz node's options (scene, input device, which
// set-points to show, the default target), the surfaces (a window, or OSMesa when headless; the
// operator panel's), and the run. Kept next to the node so the mapping is tested directly.

#include "bus/node_options.hpp"
#include "viz/gl/glfw_surface.hpp"
#include "viz/viz_node.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <optional>
#include <string>

namespace forearm::viz {

struct VizCliOptions {
  bus::NodeOptions bus;
  VizNodeOptions node;  // the options that map one to one bind here
  bool headless = false;
  int width = 640, height = 480;
  std::string target_deg = "30,20,6";
  bool operator_panel = false;
  int panel_width = 560, panel_height = 440;
  std::string scene = "task", input = "tracker", setpoints_from = "any";
  std::string latency_out;  // the set-point-to-frame latency figures at exit (JSON)
  bool fps_given = false;   // --fps was given; otherwise a window runs at its monitor's refresh
  // Displays (windows only): the participant's full screen on a monitor, the panel's placement.
  bool fullscreen = false;
  int monitor = -1;  // -1: the primary monitor
  int panel_monitor = -1;
  std::string panel_position;  // "X,Y" from the panel monitor's top-left; "" unplaced
  bool no_vsync = false;
  int msaa = 4;
};

// A window's frame rate when --fps is not given and the display reports no refresh rate
// (Xvfb's modes have none).
inline constexpr double kDefaultWindowFps = 60.0;

// "X,Y" as two integers (pixels, screen coordinates), or nullopt.
std::optional<std::array<int, 2>> parse_position(const std::string& text);

// The participant's and the panel's windows for what was parsed.
WindowSettings participant_window(const VizCliOptions& options);
WindowSettings panel_window(const VizCliOptions& options);

void add_viz_options(CLI::App& app, VizCliOptions& options);

// The node's options for what was parsed (the target is validated by add_viz_options).
VizNodeOptions viz_node_options(const VizCliOptions& options);

// forearm-viz: opens the surfaces (the display's error first, before the bus's), runs the node
// until stopped or the window is closed, prints its summary and writes --latency-out.
int run_viz(const VizCliOptions& options);

}  // namespace forearm::viz

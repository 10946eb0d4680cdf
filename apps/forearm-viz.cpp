// forearm-viz: the participant's display. Shows the cursor task (thesis Fig. 5.10) or the
// virtual prosthesis (Fig. 5.11) for the set-points on the bus, turns clicks into
// ACTIVATE/DEACTIVATE, takes the mouse or the keyboard (sEMG emulation) as input device, opens
// the operator panel for the test conductor, and renders offscreen with OSMesa when run
// --headless (CI, recordings, machines without a display).
// The options and the run are viz/viz_cli.hpp.

#include "bus/cli.hpp"
#include "viz/viz_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "Participant display of the TAC tasks: the cursor task or the virtual prosthesis "
      "for the wrist set-points (φ1 rotation, φ2 flexion); a left click in the window "
      "activates or deactivates control. Optionally the mouse or the keyboard as input "
      "device and an operator panel for the test conductor.",
      "forearm-viz"};
  viz::VizCliOptions o;
  viz::add_viz_options(app, o);
  app.footer(
      "Examples:\n"
      "  forearm-viz                      window on $DISPLAY; click to (de)activate control\n"
      "  forearm-viz --headless --frames-dir /tmp/frames --duration-s 5\n"
      "                                   offscreen, one PNG per second, stop after 5 s\n"
      "  forearm-viz --scene prosthesis --input mouse\n"
      "                                   the virtual prosthesis, driven by the mouse\n"
      "  forearm-viz --input keyboard-emg --operator-panel --participant P07 --group amputee\n"
      "                                   J/K as sEMG electrodes, and the conductor's panel\n"
      "  forearm-viz --fullscreen --monitor 1 --operator-panel --panel-monitor 0\n"
      "                                   two monitors: the task full screen on 1, the panel on 0\n"
      "  forearm-viz --headless --scene prosthesis --operator-panel --frames-dir /tmp/f\n"
      "                                   frame_NNNNNN.png and panel_NNNNNN.png, once a second\n"
      "Operator panel buttons publish CONTROL_CMD (source forearm-viz:panel): Start / Pause /\n"
      "Resume / Abort as command 0 with argument task:start / task:pause / task:resume /\n"
      "task:abort for the task runner; Align sensor / Calibrate as ALIGN_START / CALIBRATE_START.\n"
      "A CONTROL_CMD CAPTURE_FRAME message writes the next frame as PNG (to its argument, or\n"
      "capture_NNNNNN.png in --frames-dir or the current directory).\n");

  return bus::run_main(app, argc, argv, [&] { return viz::run_viz(o); });
}

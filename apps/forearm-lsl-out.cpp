// forearm-lsl-out: forearm's set-points, orientation and task events as LSL outlets, for
// LabRecorder to record with the lab's other streams in one XDF file.

#include "bus/cli.hpp"
#include "bus/shutdown.hpp"
#include "lsl_out/lsl_out_node.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-lsl-out: publish forearm's own signals on the Lab Streaming Layer: the set-points "
      "(SETPOINT), the tracker's orientation (ORIENTATION) and markers for the task's and the "
      "control's events (TASK_STATE, TRIAL_RESULT, CONTROL_CMD, SETPOINT's active flag, "
      "TRACKER_STATUS), each stamped with its bus time on LSL's clock",
      "forearm-lsl-out"};
  app.footer(
      "Examples:\n"
      "  forearm-lsl-out                        # outlets forearm-setpoints, forearm-orientation, "
      "forearm-markers\n"
      "  forearm-lsl-out --channel-prefix RIG2_ --rig-id lab-pc-3\n"
      "      (outlets RIG2_forearm-setpoints, …; source ids forearm:lab-pc-3:RIG2_setpoints, …)\n"
      "  forearm-lab --task cursor --participant P01 --lsl-out   # the lab starts it with the "
      "session\n"
      "Then pick the streams in LabRecorder. Channels and the marker format: README 'Recording "
      "forearm with\n"
      "LabRecorder'; LSL on one machine or a lab LAN (LSLAPICFG): docs/lsl.md.\n");
  lsl_out::LslOutSettings s;
  bus::add_node_options(app, s.bus);
  app.add_option("--rig-id", s.rig_id,
                 "part of every source id, so LabRecorder finds the streams again after a "
                 "restart (default: the hostname)");
  app.add_flag("!--no-orientation", s.orientation, "no orientation outlet");
  app.add_option("--duration", s.duration_s, "stop after this many seconds (0: until stopped)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 604800.0));
  return bus::run_main(app, argc, argv, [&] {
    bus::install_shutdown_handler();
    const lsl_out::LslOutReport r = lsl_out::run_lsl_out_node(s);
    std::printf("forearm-lsl-out: pushed %lld set-points, %lld orientations, %lld markers\n",
                (long long)r.setpoints, (long long)r.orientations, (long long)r.markers);
    return 0;
  });
}

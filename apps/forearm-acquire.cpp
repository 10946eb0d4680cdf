// forearm-acquire: the one place where samples enter the system. Publishes IMU, IMU_TRUTH (the
// simulator's ground truth), EMG and ACQUIRE_STATUS.

#include "acquisition/acquire_node.hpp"
#include "acquisition/hid_cli.hpp"
#include "acquisition/lsl_cli.hpp"
#include "acquisition/replay_cli.hpp"
#include "acquisition/serial_cli.hpp"
#include "acquisition/sim_cli.hpp"
#include "bus/cli.hpp"
#include "bus/shutdown.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-acquire: publish IMU samples from a simulated forearm IMU, a USB HID IMU board, an "
      "LSL stream or a recording",
      "forearm-acquire"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --rate 1000 --motion demo --duration 8\n"
      "  forearm-acquire --preset bmx055 --motion calibration --poses 20 --tremor-deg-s 1.7\n"
      "  forearm-acquire --list                                   # HID boards plugged in\n"
      "  forearm-acquire --source hid --duration 5 --silent-after 0.2   # any source ends at "
      "--duration\n"
      "  forearm-acquire --source hid --device 1209:A055 --hid-capture raw.hidcap\n"
      "  forearm-acquire --source hid --hid-replay raw.hidcap     # the same reports again\n"
      "  forearm-acquire --source serial --port /dev/ttyACM0      # docs/serial_protocol.md\n"
      "  forearm-acquire --source serial --port /dev/ttyUSB0 --baud 460800 --serial-format csv "
      "--csv-units deg/s,g\n"
      "  forearm-acquire --list --source lsl                      # LSL streams visible from here\n"
      "  forearm-acquire --source lsl --lsl-imu \"name='ArmIMU'\"   # a device's LSL app\n"
      "  forearm-acquire --source lsl --device-profile generic-imu --lsl-emg \"type='EMG'\"\n"
      "  forearm-acquire --replay session.lcmlog                  # a recorded session, in real "
      "time\n"
      "  forearm-acquire --replay rec.csv --speed 0               # a CSV, as fast as possible\n"
      "  forearm-acquire --replay session.lcmlog --replay-channel RIG2_IMU --channel-prefix SIM_\n"
      "  forearm-acquire --replay session.lcmlog --export-csv imu.csv   # the IMU channel to CSV\n"
      "  forearm-acquire --replay lab.xdf --xdf-stream name=ArmIMU       # a LabRecorder file's "
      "IMU\n"
      "  lcm-spy   # or forearm-track, to see the IMU channel\n");
  AcquireNodeSettings s;
  SimCliOptions sim;
  bus::add_node_options(app, s.bus);
  add_acquire_node_options(app, s);
  add_sim_options(app, sim);
  std::string source_kind = "sim";
  bool list = false;
  HidCliOptions hid;
  app.add_option("--source", source_kind,
                 "where samples come from: sim | hid (docs/hid_protocol.md) | serial (--port) | "
                 "lsl (Lab Streaming Layer) | replay (--replay FILE)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "hid", "serial", "lsl", "replay"}));
  app.add_flag(
      "--list", list,
      "list the forearm HID boards plugged in (with --source lsl: the LSL streams), and exit");
  add_hid_options(app, hid);
  LslCliOptions lsl;
  add_lsl_options(app, lsl);
  ReplayCliOptions replay;
  add_replay_options(app, replay);
  SerialCliOptions serial;
  add_serial_options(app, serial);

  return bus::run_main(app, argc, argv, [&] {
    if (list)
      return source_kind == "lsl" ? list_lsl_streams(lsl, stdout) : list_hid_devices(hid, stdout);
    if (!replay.file.empty() && app.count("--source") == 0) source_kind = "replay";
    replay.xdf.device_profile = lsl.device_profile;  // one --device-profile for LSL and XDF streams
    check_replay_options(replay, source_kind);
    check_serial_options(serial, source_kind);
    if (!replay.export_csv.empty()) return run_replay_export(replay, s.bus, stdout, stderr);
    if (source_kind == "sim") {
      // The simulator counts its samples (duration·rate + 1, in simulated time), so it ends itself.
      sim.duration_s = s.duration_s;
      s.duration_s = 0.0;
    }
    std::unique_ptr<SampleSource> source =
        source_kind == "hid" ? make_hid_source(hid)
        : source_kind == "serial"
            ? make_serial_source(serial, hid.backoff_initial_s, hid.backoff_max_s)
        : source_kind == "lsl"    ? make_lsl_source(lsl)
        : source_kind == "replay" ? make_replay_source(replay, s.bus, &s.motion_name)
                                  : make_sim_source(sim, &s.motion_name);
    bus::install_shutdown_handler();
    const AcquireNodeReport r = run_acquire_node(s, *source);
    std::printf("forearm-acquire: published %lld IMU samples in %.2f s (%lld late wake-ups)\n",
                (long long)r.published, r.elapsed_s, (long long)r.late_wakeups);
    report_replay_end(*source, stderr);
    return 0;
  });
}

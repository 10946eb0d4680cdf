#include "acquisition/acquire_cli.hpp"

#include "bus/cli.hpp"
#include "bus/shutdown.hpp"

#include <cstdio>

namespace forearm {

void add_acquire_options(CLI::App& app, AcquireCliOptions& o) {
  bus::add_node_options(app, o.node.bus);
  add_acquire_node_options(app, o.node);
  add_sim_options(app, o.sim);
  app.add_option("--source", o.source,
                 "where samples come from: sim | hid (docs/hid_protocol.md) | serial (--port) | "
                 "lsl (Lab Streaming Layer) | replay (--replay FILE)")
      ->default_str("sim")
      ->check(CLI::IsMember({"sim", "hid", "serial", "lsl", "replay"}));
  app.add_flag(
      "--list", o.list,
      "list the forearm HID boards plugged in (with --source lsl: the LSL streams), and exit");
  add_hid_options(app, o.hid);
  add_lsl_options(app, o.lsl);
  add_replay_options(app, o.replay);
  add_serial_options(app, o.serial);
}

std::string acquire_source_kind(const AcquireCliOptions& o) {
  if (!o.source.empty()) return o.source;
  return o.replay.file.empty() ? "sim" : "replay";
}

int run_acquire(const AcquireCliOptions& options) {
  AcquireCliOptions o = options;
  const std::string source_kind = acquire_source_kind(o);
  if (o.list)
    return source_kind == "lsl" ? list_lsl_streams(o.lsl, stdout) : list_hid_devices(o.hid, stdout);
  o.replay.xdf.device_profile = o.lsl.device_profile;  // one --device-profile for LSL and XDF
  check_replay_options(o.replay, source_kind);
  check_serial_options(o.serial, source_kind);
  AcquireNodeSettings& s = o.node;
  if (!o.replay.export_csv.empty()) return run_replay_export(o.replay, s.bus, stdout, stderr);
  if (source_kind == "sim") {
    // The simulator counts its samples (duration·rate + 1, in simulated time), so it ends itself.
    o.sim.duration_s = s.duration_s;
    s.duration_s = 0.0;
  }
  std::unique_ptr<SampleSource> source =
      source_kind == "hid" ? make_hid_source(o.hid)
      : source_kind == "serial"
          ? make_serial_source(o.serial, o.hid.backoff_initial_s, o.hid.backoff_max_s)
      : source_kind == "lsl"    ? make_lsl_source(o.lsl)
      : source_kind == "replay" ? make_replay_source(o.replay, s.bus, &s.motion_name)
                                : make_sim_source(o.sim, &s.motion_name);
  bus::install_shutdown_handler();
  const AcquireNodeReport r = run_acquire_node(s, *source);
  std::printf("forearm-acquire: published %lld IMU samples in %.2f s (%lld late wake-ups)\n",
              (long long)r.published, r.elapsed_s, (long long)r.late_wakeups);
  report_replay_end(*source, stderr);
  return 0;
}

}  // namespace forearm

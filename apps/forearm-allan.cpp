// forearm-allan: offline noise analysis of a static IMU record (thesis §3.6, §6.1.1–6.1.2,
// §6.2.2–6.2.3; IEEE Std 952; NIST SP 1065). Reads an lcm-logger log, a CSV, raw float64
// rows or an XDF file's IMU stream; writes adev.csv, noise.json, drift.csv, drift_end.csv,
// position_paths.csv, temperature.csv (when the record has temperature) and PNG plots into
// --out; prints a summary. The run is tools/allan_tool.hpp, the options tools/allan_cli.hpp.

#include "bus/cli.hpp"
#include "tools/allan_cli.hpp"

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-allan: Allan deviation, noise terms and drift prediction of a static IMU record",
      "forearm-allan"};
  app.footer(
      "INPUT: an lcm-logger log (imu_sample_t on --channel), a CSV with a header\n"
      "(t,ax,ay,az,gx,gy,gz[,temp_c]; SI units), raw little-endian float64 rows (.f64/.bin,\n"
      "with --columns and, without a t column, --rate) or an XDF file (LabRecorder; its IMU\n"
      "stream's channels by label gx..az with units, or --device-profile; t = the clock-corrected\n"
      "XDF timestamps).\n"
      "Examples:\n"
      "  forearm-allan static-12h.lcmlog --out results/allan\n"
      "  forearm-allan lab.xdf --xdf-stream name=ArmIMU --out results/allan\n"
      "  forearm-allan record.csv --taus octave --out /tmp/allan\n"
      "  forearm-allan imu.f64 --columns 6 --rate 100 --taus log:92 --out /tmp/allan\n");
  AllanCliOptions o;
  add_allan_options(app, o);
  return bus::run_main(app, argc, argv, [&] { return run_allan_tool(allan_tool_settings(o)); });
}

#include "acquisition/replay_cli.hpp"

#include "acquisition/replay_source.hpp"
#include "bus/cli.hpp"

#include <stdexcept>

namespace forearm {

void add_replay_options(CLI::App& app, ReplayCliOptions& o) {
  const char* group = "Replay (--source replay)";
  app.add_option(
         "--replay", o.file,
         "recording to replay: an lcm-logger / forearm-record log, a CSV with the header "
         "t,ax,ay,az,gx,gy,gz[,temp_c] (s, m/s^2, rad/s, degC; '#' comments) or an XDF file's IMU "
         "stream (LabRecorder); implies --source replay")
      ->check(CLI::ExistingFile)
      ->group(group);
  app.add_option("--speed", o.speed,
                 "replay speed factor: 1 real time, 2 twice as fast, 0 as fast as possible")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  app.add_option(
         "--replay-channel", o.channel,
         "IMU channel in the log (default: <channel-prefix>IMU); IMU_TRUTH and EMG are taken from "
         "beside it")
      ->group(group);
  app.add_option(
         "--export-csv", o.export_csv,
         "write the IMU samples of --replay to this CSV (the columns above) instead of publishing, "
         "and exit")
      ->group(group);
  // --device-profile is the LSL source's option (lsl_cli), which forearm-acquire copies here.
  bus::add_xdf_options(app, o.xdf.stream, nullptr, group);
}

std::string replay_imu_channel(const ReplayCliOptions& o, const bus::NodeOptions& node) {
  return o.channel.empty() ? node.channels().imu() : o.channel;
}

void check_replay_options(const ReplayCliOptions& o, const std::string& source_kind) {
  if (!o.export_csv.empty() && o.file.empty()) {
    throw std::invalid_argument("--export-csv needs the recording to export: --replay FILE");
  }
  if (source_kind == "replay" && o.file.empty()) {
    throw std::invalid_argument("--source replay needs the recording: --replay FILE");
  }
  if (source_kind != "replay" && !o.file.empty() && o.export_csv.empty()) {
    throw std::invalid_argument("--replay is for --source replay, not --source " + source_kind);
  }
}

std::unique_ptr<SampleSource> make_replay_source(const ReplayCliOptions& o,
                                                 const bus::NodeOptions& node,
                                                 std::string* motion_name) {
  if (o.file.empty())
    throw std::invalid_argument("--source replay needs the recording: --replay FILE");
  std::unique_ptr<ReplayReader> reader = open_replay(o.file, replay_imu_channel(o, node), o.xdf);
  if (motion_name) *motion_name = reader->motion();
  return std::make_unique<ReplaySource>(std::move(reader), o.speed);
}

int run_replay_export(const ReplayCliOptions& o, const bus::NodeOptions& node, std::FILE* out,
                      std::FILE* err) {
  const std::string channel = replay_imu_channel(o, node);
  const CsvExportReport r = export_replay_csv(o.file, channel, o.export_csv, o.xdf);
  const bool log_in = detect_replay_format(o.file) == ReplayFormat::kLcmLog;
  std::fprintf(out, "forearm-acquire: exported %lld IMU samples from '%s'%s%s to %s (%lld gaps)\n",
               (long long)r.rows, o.file.c_str(), log_in ? " channel " : "",
               log_in ? channel.c_str() : "", o.export_csv.c_str(), (long long)r.gaps);
  if (!r.damage.empty()) {
    std::fprintf(err, "forearm-acquire: warning: exported %lld IMU samples; %s\n",
                 (long long)r.rows, r.damage.c_str());
  }
  return 0;
}

void report_replay_end(const SampleSource& source, std::FILE* err) {
  const auto* replay = dynamic_cast<const ReplaySource*>(&source);
  if (replay && !replay->warning().empty())
    std::fprintf(err, "forearm-acquire: warning: %s\n", replay->warning().c_str());
}

}  // namespace forearm

#include "lab/recorder_cli.hpp"

#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"

namespace forearm::lab {

void add_recorder_options(CLI::App& app, RecorderSettings& s) {
  if (s.lcm_url.empty()) s.lcm_url = bus::kDefaultLcmUrl;
  app.add_option("--lcm-url", s.lcm_url, "LCM provider URL")->capture_default_str();
  app.add_option("--channel", s.channel_regex, "channels to record (a regular expression)")
      ->capture_default_str();
  app.add_option("--flush-period-s", s.flush_period_s, "flush to disk this often")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-unwritten-mb", s.max_unwritten_mb, "memory for events not yet on disk")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("FILE", s.path, "the log file to write (overwritten)")->required();
}

int run_recorder_cli(const RecorderSettings& s, std::FILE* out) {
  bus::install_shutdown_handler();
  const RecorderReport r = run_recorder(s);
  std::fprintf(out, "forearm-record: %lld events (%.1f MB) written to %s, %lld dropped\n",
               (long long)r.events, double(r.bytes) / 1e6, s.path.c_str(), (long long)r.dropped);
  return r.dropped == 0 ? 0 : 3;
}

}  // namespace forearm::lab

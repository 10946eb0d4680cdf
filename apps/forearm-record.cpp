// forearm-record: record the bus into an LCM log (the lcm-logger format), without drops.

#include "bus/cli.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "lab/recorder.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{"forearm-record: record LCM channels into an LCM event log (lcm-logger format)",
               "forearm-record"};
  app.footer(
      "Example:\n"
      "  forearm-record --channel 'RIG2_.*' session.lcmlog     # Ctrl-C to stop\n"
      "  lcm-logplayer session.lcmlog                          # replay it\n"
      "Unlike lcm-logger it queues 10 s of messages per subscription, so a busy CPU loses "
      "nothing.\n");
  lab::RecorderSettings s;
  s.lcm_url = bus::kDefaultLcmUrl;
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
  return bus::run_main(app, argc, argv, [&] {
    bus::install_shutdown_handler();
    const lab::RecorderReport r = lab::run_recorder(s);
    std::printf("forearm-record: %lld events (%.1f MB) written to %s, %lld dropped\n",
                (long long)r.events, double(r.bytes) / 1e6, s.path.c_str(), (long long)r.dropped);
    return r.dropped == 0 ? 0 : 3;
  });
}

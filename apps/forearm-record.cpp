// forearm-record: record the bus into an LCM log (the lcm-logger format), without drops.

#include "bus/cli.hpp"
#include "lab/recorder_cli.hpp"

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
  lab::RecorderSettings settings;
  lab::add_recorder_options(app, settings);
  return bus::run_main(app, argc, argv, [&] { return lab::run_recorder_cli(settings); });
}

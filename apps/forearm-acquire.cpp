// forearm-acquire: the one place where samples enter the system. Publishes IMU, IMU_TRUTH (the
// simulator's ground truth), EMG and ACQUIRE_STATUS.

#include "acquisition/acquire_node.hpp"
#include "acquisition/sim_cli.hpp"
#include "bus/cli.hpp"
#include "bus/shutdown.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{"forearm-acquire: publish IMU samples from a simulated forearm IMU", "forearm-acquire"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --rate 1000 --motion demo --duration 8\n"
      "  forearm-acquire --preset bmx055 --motion calibration --poses 20 --tremor-deg-s 1.7\n"
      "  lcm-spy   # or forearm-track, to see the IMU channel\n");
  AcquireNodeSettings s;
  SimCliOptions sim;
  bus::add_node_options(app, s.bus);
  add_sim_options(app, sim);

  return bus::run_main(app, argc, argv, [&] {
    std::unique_ptr<SampleSource> source = make_sim_source(sim, &s.motion_name);
    bus::install_shutdown_handler();
    const AcquireNodeReport r = run_acquire_node(s, *source);
    std::printf("forearm-acquire: published %lld IMU samples in %.2f s (%lld late wake-ups)\n",
                (long long)r.published, r.elapsed_s, (long long)r.late_wakeups);
    return 0;
  });
}

// forearm-acquire: the one place where IMU samples enter the system. Today: the simulated
// forearm IMU, publishing IMU, IMU_TRUTH and ACQUIRE_STATUS.

#include "acquisition/acquire_node.hpp"
#include "acquisition/simulated_source.hpp"
#include "bus/cli.hpp"
#include "bus/parse.hpp"
#include "bus/shutdown.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{"forearm-acquire: publish IMU samples from a simulated forearm IMU", "forearm-acquire"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --rate 1000 --motion demo --duration 8\n"
      "  lcm-spy   # or forearm-track, to see the IMU channel\n");
  AcquireNodeSettings s;
  SimulatedImuSettings sim;
  double duration_s = 0.0;
  std::string motion = "demo";
  std::string q_sb = "1,0,0,0";
  double rest_s = 1.5;
  double motion_duration_s = 8.0;
  bus::add_node_options(app, s.bus);
  app.add_option("--rate", sim.rate_hz, "output rate in Hz (100 to 1000)")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1000.0));
  app.add_option("--duration", duration_s, "stop after this many seconds (0: run until stopped)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--motion", motion, "motion script: demo | static")
      ->capture_default_str()
      ->check(CLI::IsMember({"demo", "static"}));
  app.add_option("--motion-duration", motion_duration_s, "length of the demo motion in s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--rest", rest_s, "rest at the start of the demo motion in s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--q-sb", q_sb, "sensor mounting: quaternion w,x,y,z mapping forearm B to sensor S")
      ->capture_default_str();
  app.add_option("--gyro-noise", sim.gyro_noise_density, "gyro white noise density, rad/s/sqrt(Hz)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--accel-noise", sim.accel_noise_density, "accelerometer noise density, m/s^2/sqrt(Hz)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", sim.seed, "noise seed")->capture_default_str();
  app.add_option("--g", sim.g, "local gravity, m/s^2")->capture_default_str()->check(CLI::PositiveNumber);

  return bus::run_main(app, argc, argv, [&] {
    sim.q_sb = bus::parse_quaternion(q_sb, "--q-sb");
    sim.motion = motion == "demo" ? demo_motion_script(motion_duration_s, rest_s) : MotionScript{};
    s.motion_name = sim.motion.name;
    SimulatedSource source(sim, duration_s);
    bus::install_shutdown_handler();
    const AcquireNodeReport r = run_acquire_node(s, source);
    std::printf("forearm-acquire: published %lld IMU samples in %.2f s (%lld late wake-ups)\n",
                (long long)r.published, r.elapsed_s, (long long)r.late_wakeups);
    return 0;
  });
}

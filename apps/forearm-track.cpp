// forearm-track: orientation tracking and the orientation-based control law (thesis §5.3).

#include "bus/cli.hpp"
#include "bus/parse.hpp"
#include "bus/shutdown.hpp"
#include "tracker/tracker_node.hpp"

#include <cstdio>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{"forearm-track: IMU orientation tracking and wrist set-points (thesis eq. 5.13-5.21)",
               "forearm-track"};
  app.footer(
      "Example:\n"
      "  forearm-acquire --duration 10 &\n"
      "  forearm-track --integrator exact --gain 5\n"
      "Activate control with a CONTROL_CMD (forearm-viz: click in the window).\n");
  TrackerNodeSettings s;
  std::string integrator = "euler";
  std::string q_sb = "1,0,0,0";
  double limit_deg = 90.0;
  double stale_ms = 50.0;
  bus::add_node_options(app, s.bus);
  app.add_option("--integrator", integrator, "euler (thesis eq. 5.13-5.14) | exact (eq. 3.9-3.12)")
      ->capture_default_str()
      ->check(CLI::IsMember({"euler", "exact"}));
  app.add_option("--gain", s.tracker.control.gain, "control gain k of eq. 5.21")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 50.0));
  app.add_option("--q-sb", q_sb, "sensor-to-forearm alignment: quaternion w,x,y,z mapping B to S")
      ->capture_default_str();
  app.add_option("--joint-limit-deg", limit_deg, "symmetric limit of both wrist joints, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 180.0));
  app.add_option("--stale-ms", stale_ms, "freeze the set-point when no IMU sample came for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_flag("--rotation-only", s.tracker.control.rotation_only, "single-DoF: hold flexion at zero");
  app.add_option("--duration", s.duration_s, "stop after this many seconds (0: until stopped)")
      ->check(CLI::NonNegativeNumber);

  return bus::run_main(app, argc, argv, [&] {
    s.tracker.integrator = parse_integrator(integrator);
    s.tracker.q_sb = bus::parse_quaternion(q_sb, "--q-sb");
    s.tracker.stale_after_s = stale_ms * 1e-3;
    s.tracker.control.limits.min_rad = Vec2::Constant(-deg_to_rad(limit_deg));
    s.tracker.control.limits.max_rad = Vec2::Constant(deg_to_rad(limit_deg));
    bus::install_shutdown_handler();
    const TrackerNodeReport r = run_tracker_node(s);
    std::printf("forearm-track: received %lld IMU samples, %lld gaps (%lld missing), %lld rejected\n",
                (long long)r.received, (long long)r.gaps, (long long)r.missing, (long long)r.rejected);
    return 0;
  });
}

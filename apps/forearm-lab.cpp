// forearm-lab: runs one session — recorder, tracker, viz and source — into one session folder.

#include "bus/cli.hpp"
#include "bus/parse.hpp"
#include "bus/shutdown.hpp"
#include "lab/lab_session.hpp"

#include <filesystem>
#include <unistd.h>

using namespace forearm;

namespace {
std::string own_directory(const char* argv0) {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(argv0).parent_path().string() : exe.parent_path().string();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"forearm-lab: run one session (simulated IMU, tracker, viz, recorder) into a session folder",
               "forearm-lab"};
  app.footer(
      "Example:\n"
      "  forearm-lab --demo --session-root sessions\n"
      "  lcm-logplayer sessions/<folder>/session.lcmlog   # replay it onto the bus\n");
  lab::LabSettings s;
  s.bin_dir = own_directory(argv[0]);
  bool demo = false;
  bus::add_node_options(app, s.bus);
  app.add_flag("--demo", demo, "the scripted in-silico demo session (label 'demo')");
  app.add_option("--session-root", s.session_root, "folder that receives the session folder")->capture_default_str();
  app.add_option("--label", s.label, "session label, part of the folder name")->capture_default_str();
  app.add_option("--rate", s.rate_hz, "IMU rate in Hz (100 to 1000)")->capture_default_str()->check(CLI::Range(100.0, 1000.0));
  app.add_option("--duration", s.motion_s, "length of the scripted motion in s")->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  app.add_option("--rest", s.rest_s, "rest at the start, during which control is activated, s")->capture_default_str()->check(CLI::Range(0.5, 60.0));
  app.add_option("--q-sb", s.q_sb, "sensor mounting and alignment, quaternion w,x,y,z (B to S)")->capture_default_str();
  app.add_option("--integrator", s.integrator, "euler | exact")->capture_default_str()->check(CLI::IsMember({"euler", "exact"}));
  app.add_flag("--headless", s.headless, "render offscreen even with a display (automatic without one)");
  app.add_flag("!--no-viz", s.viz, "run without the viz");
  app.add_flag("!--no-activate", s.activate, "do not switch control on");
  app.add_option("--frame-every-s", s.frame_every_s, "headless: write a PNG frame this often")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--bin-dir", s.bin_dir, "where the forearm-* executables are")->capture_default_str();
  app.add_option("--startup-timeout", s.startup_timeout_s, "seconds to wait for the nodes to come up")->capture_default_str()->check(CLI::PositiveNumber);

  return bus::run_main(app, argc, argv, [&] {
    bus::parse_quaternion(s.q_sb, "--q-sb");  // fail here, not in a child
    if (demo && s.label.empty()) s.label = "demo";
    bus::install_shutdown_handler();
    return lab::run_lab_session(s);
  });
}

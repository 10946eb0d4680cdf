// A rig across two PCs (docs/rig.md), each PC a network namespace of its own joined by a veth
// pair, with a route for 224.0.0.0/4 on the veth so LCM's multicast (ttl=1) goes across it and
// nowhere else. The acquisition "PC" runs forearm-lab --rig … --host acq (a cursor task with the
// simulated participant's IMU), the display "PC" forearm-lab --rig … --host disp (headless viz).
// The session completes on both; every tracker set-point in the session's log reached the
// display host (its count equals the log's, nothing missing by seq), every LAB_STATUS the
// display host sent in the session is in the acquisition host's log without a seq gap, the
// display's viz drew set-points from across (its latency.json reached the session's manifest),
// and the round trip was measured.
#include "bus/log_reader.hpp"
#include "tac/tac_results.hpp"
#include "support/run_command.hpp"
#include "support/background_process.hpp"
#include "support/session_log.hpp"

#include "forearm/lab_status_t.hpp"
#include "forearm/setpoint_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

// iproute2's ip (setup.sh installs it), wherever the distribution puts it.
std::string ip_path() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (fs::exists(p)) return p;
  return "ip";
}

CommandResult ip(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {ip_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  CommandOptions o;
  o.timeout_s = 10;
  return run_command(argv, o);
}

// Two namespaces "PCs" with a veth between them, removed again by the destructor (also when
// the test fails). `error` is set when they cannot be made (no root, no CAP_NET_ADMIN).
struct TwoPcs {
  std::string a, d, error;
  explicit TwoPcs(const std::string& tag) : a("fa" + tag + "a"), d("fa" + tag + "d") {
    const std::string va = "va" + tag, vd = "vd" + tag;
    const std::vector<std::vector<std::string>> steps = {
        {"netns", "add", a},
        {"netns", "add", d},
        {"link", "add", va, "netns", a, "type", "veth", "peer", "name", vd, "netns", d},
        {"-n", a, "addr", "add", "10.213.0.1/24", "dev", va},
        {"-n", d, "addr", "add", "10.213.0.2/24", "dev", vd},
        {"-n", a, "link", "set", "lo", "up"},
        {"-n", d, "link", "set", "lo", "up"},
        {"-n", a, "link", "set", va, "up"},
        {"-n", d, "link", "set", vd, "up"},
        {"-n", a, "route", "add", "224.0.0.0/4", "dev", va},
        {"-n", d, "route", "add", "224.0.0.0/4", "dev", vd},
    };
    for (const auto& step : steps) {
      const CommandResult r = ip(step);
      if (r.exit_code != 0) {
        std::string line;
        for (const auto& s : step) line += " " + s;
        error = "ip" + line + ": " + r.err;
        return;
      }
    }
  }
  ~TwoPcs() {
    ip({"netns", "del", a});
    ip({"netns", "del", d});
  }
  std::vector<std::string> on(const std::string& ns, std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {ip_path(), "netns", "exec", ns});
    return argv;
  }
};

}  // namespace

TEST(RigProcess, ASessionAcrossTwoPcsCompletesWithNothingDropped) {
  const std::string tag = std::to_string(getpid() % 100000);
  TwoPcs pcs(tag);
  if (!pcs.error.empty())
    GTEST_SKIP() << "cannot create network namespaces (needs root or CAP_NET_ADMIN): " << pcs.error;

  TempDir dir("rig");
  const std::string url = isolated_lcm_url();
  const std::string port = url.substr(url.rfind(':') + 1, url.find('?') - url.rfind(':') - 1);
  const std::string rig = dir.path() + "/rig.toml";
  std::ofstream(rig) << "format = \"forearm-rig\"\nversion = 1\nname = \"test\"\n"
                     << "lcm_url = \"udpm://239.255.77.1:" << port << "?ttl=1\"\n"
                     << "channel_prefix = \"RIG" << tag << "_\"\n"
                     << "[source]\nkind = \"sim\"\n"
                     << "[hosts.acq]\nnodes = [\"record\", \"acquire\", \"track\", \"task\", "
                        "\"participant\"]\n"
                     << "[hosts.disp]\nnodes = [\"viz\"]\n";
  const std::string acq_root = dir.path() + "/acq", disp_root = dir.path() + "/disp";

  Background display(pcs.on(pcs.d, {bin("forearm-lab"), "--rig", rig, "--host", "disp",
                                    "--session-root", disp_root, "--headless"}),
                     90);
  CommandOptions o;
  o.timeout_s = 90;
  const CommandResult session = run_command(
      pcs.on(pcs.a, {bin("forearm-lab"), "--rig", rig, "--host", "acq", "--session-root", acq_root,
                     "--task", "cursor", "--device", "imu", "--simulated-participant", "--runs",
                     "1", "--trials-per-run", "2", "--autostart", "--startup-timeout", "20"}),
      o);
  const CommandResult shown = display.join();
  ASSERT_FALSE(session.timed_out) << session.out << session.err;
  EXPECT_EQ(session.exit_code, 0) << session.out << session.err;
  EXPECT_FALSE(shown.timed_out) << shown.out << shown.err;
  EXPECT_EQ(shown.exit_code, 0) << shown.out << shown.err;
  EXPECT_NE(shown.out.find("ended: stopping the viz"), std::string::npos) << shown.out;

  const fs::path folder = only_session_folder(acq_root);
  std::ifstream manifest_in(folder / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(manifest_in);
  EXPECT_EQ(manifest.value("outcome", ""), "completed");
  const nlohmann::json& link = manifest.at("rig");
  EXPECT_EQ(link.value("host", ""), "acq");
  EXPECT_TRUE(link.value("display_ended", false)) << link.dump();

  // Counted on the acquisition side, in its recorder's log.
  const std::string prefix = "RIG" + tag + "_";
  int64_t tracker_setpoints = 0, display_statuses = 0, display_missing = 0, last_seq = -1;
  bus::for_each_log_event((folder / "session.lcmlog").string(), [&](const bus::LogEvent& e) {
    if (*e.channel == prefix + "SETPOINT") {
      setpoint_t m;
      if (bus::decode(e, m) && m.mode != setpoint_t::MODE_MOUSE) ++tracker_setpoints;
    } else if (*e.channel == prefix + "LAB_STATUS") {
      lab_status_t m;
      if (!bus::decode(e, m) || m.role != "display") return;
      ++display_statuses;
      if (last_seq >= 0) display_missing += m.seq - last_seq - 1;
      last_seq = m.seq;
    }
  });
  EXPECT_GT(tracker_setpoints, 200);  // 2 trials at 100 Hz
  // Heard on the display side: every one of them.
  EXPECT_EQ(link.value("setpoints_heard_on_display", int64_t(-1)), tracker_setpoints);
  EXPECT_EQ(link.value("setpoints_missing_on_display", int64_t(-1)), 0);
  EXPECT_NE(shown.out.find("heard " + std::to_string(tracker_setpoints) + " tracker set-points"),
            std::string::npos)
      << shown.out;
  // And back: the display host's statuses (10 Hz) in the log, none skipped.
  EXPECT_GT(display_statuses, 20);
  EXPECT_EQ(display_missing, 0);
  EXPECT_GT(link["round_trip_ms"].value("count", 0), 20) << link.dump();
  EXPECT_GT(link["round_trip_ms"].value("p50", 0.0), 0.0);

  // The display PC's viz drew the tracker's set-points, in its own folder.
  const fs::path shown_dir = fs::path(disp_root) / (folder.filename().string() + "-disp");
  std::ifstream latency_in(shown_dir / "latency.json");
  ASSERT_TRUE(latency_in) << shown_dir;
  const nlohmann::json latency = nlohmann::json::parse(latency_in);
  EXPECT_GT(latency["setpoint_to_frame"].value("count", 0), 10) << latency.dump();
  // and sent its figures back at the viz's stop: in the session's manifest, as written there.
  ASSERT_TRUE(link.contains("display_latency")) << link.dump();
  ASSERT_EQ(link["display_latency"].size(), 1u) << link.dump();
  EXPECT_EQ(link["display_latency"].begin().value(), latency);
  EXPECT_GT(link["display_latency"].begin().value()["frames"].value("rendered", 0), 10);
  EXPECT_EQ(read_tac_session((folder / "tac").string()).trials.size(), 2u);
}

// Sessions never run on simulated data by accident, through the real processes: a participant's
// forearm-lab session without a source is a one-line error before anything starts; with --source
// sim the samples in the log carry FLAG_SIMULATED, the tracker reports it, the headless viz's
// frames show the SIMULATED SENSOR strip and the manifest names the source; a replay of a recording
// without the flag (a CSV) shows no strip and the manifest says so. Each session is stopped with
// SIGTERM after a few seconds: the task (IMU control, nobody clicking) would wait for its first
// click.
#include "support/png_read.hpp"
#include "support/run_command.hpp"
#include "support/session_log.hpp"
#include "viz/scenes/status_overlay.hpp"

#include "forearm/imu_sample_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

// The strip's colour, within the rasteriser's rounding.
bool simulated_colour(const PngImage& im, int x, int y) {
  const unsigned char* p = &im.rgba[(size_t(y) * size_t(im.width) + size_t(x)) * 4];
  const viz::Rgba8 c = viz::kSimulatedColour;
  return std::abs(p[0] - c.r) < 12 && std::abs(p[1] - c.g) < 12 && std::abs(p[2] - c.b) < 12;
}

struct StripCount {
  int strip = 0;  // strip-coloured pixels in the strip's rows
  int text = 0;   // white pixels there (the words)
  int frame = 0;  // strip-coloured pixels in the left and right frame columns
};

StripCount count_strip(const PngImage& im) {
  StripCount n;
  const int top = im.height - int(viz::kSimulatedStripPx);
  for (int y = top; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const unsigned char* p = &im.rgba[(size_t(y) * size_t(im.width) + size_t(x)) * 4];
      n.strip += simulated_colour(im, x, y);
      n.text += p[0] > 230 && p[1] > 230 && p[2] > 230;
    }
  for (int y = 0; y < top; ++y)
    n.frame += simulated_colour(im, 1, y) + simulated_colour(im, im.width - 2, y);
  return n;
}

struct Session {
  CommandResult result;
  fs::path dir;
  nlohmann::json manifest;
  SessionLog log;
  PngImage last_frame;
};

// forearm-lab --task cursor with a participant and `source_args`, stopped after `run_s`.
Session run_session(const TempDir& root, const std::string& tag,
                    const std::vector<std::string>& source_args) {
  const std::string prefix = "LABSRC" + std::to_string(getpid()) + tag + "_";
  std::vector<std::string> argv = {bin("forearm-lab"),
                                   "--session-root",
                                   root.path(),
                                   "--task",
                                   "cursor",
                                   "--device",
                                   "imu",
                                   "--participant",
                                   "P01",
                                   "--runs",
                                   "1",
                                   "--trials-per-run",
                                   "2",
                                   "--headless",
                                   "--frame-every-s",
                                   "0.5",
                                   "--rate",
                                   "200",
                                   "--lcm-url",
                                   isolated_lcm_url(),
                                   "--channel-prefix",
                                   prefix};
  argv.insert(argv.end(), source_args.begin(), source_args.end());
  CommandOptions options;
  options.timeout_s = 60;
  options.env = {{"DISPLAY", std::nullopt}};
  options.actions.push_back({6.0, [](int pid) { kill(pid, SIGTERM); }});
  Session s;
  s.result = run_command(argv, options);
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(root.path()))
    if (e.path().filename() == "manifest.json") found.push_back(e.path().parent_path());
  if (found.size() != 1) {
    ADD_FAILURE() << "expected one session folder, found " << found.size() << "\n"
                  << s.result.out << s.result.err;
    return s;
  }
  s.dir = found[0];
  s.manifest = nlohmann::json::parse(std::ifstream(s.dir / "manifest.json"));
  s.log = read_session_log((s.dir / "session.lcmlog").string(), bus::Channels{prefix});
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(s.dir / "frames"))
    if (e.path().extension() == ".png") frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) {
    ADD_FAILURE() << "no frames in " << (s.dir / "frames");
    return s;
  }
  s.last_frame = read_png(frames.back().string());
  return s;
}

TEST(LabSourceProcess, AParticipantsSessionWithoutASourceStopsBeforeAnythingStarts) {
  TempDir root("labsrc-none");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--task", "cursor", "--device", "imu", "--participant", "P01"},
        {"--protocol", "two-dof", "--participant", "P01", "--group", "able-bodied"},
        {"--task", "cursor", "--acquire-arg=--motion=forearm"}}) {
    std::vector<std::string> argv = {bin("forearm-lab"), "--session-root", root.path(),
                                     "--headless",       "--lcm-url",      isolated_lcm_url()};
    argv.insert(argv.end(), args.begin(), args.end());
    const CommandResult r =
        run_command(argv, CommandOptions{30.0, {{"DISPLAY", std::nullopt}}, {}});
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_EQ(r.err,
              "forearm-lab: error: a session with a participant needs its IMU source: --source "
              "hid|serial|lsl|replay "
              "(its options as --acquire-arg=...), or --source sim for a simulated sensor (then a "
              "SIMULATED "
              "SENSOR banner is shown)\n");
    EXPECT_EQ(r.out.find("started"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(fs::is_empty(root.path())) << "no session folder";

  // --acquire-arg --source=KIND (two arguments) says the source too: here a replay without its
  // file, the next error, still before anything starts.
  const CommandResult r = run_command({bin("forearm-lab"), "--session-root", root.path(), "--task",
                                       "cursor", "--participant", "P01", "--acquire-arg",
                                       "--source=replay", "--lcm-url", isolated_lcm_url()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--source replay needs the recording: add --acquire-arg=--replay=FILE"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_empty(root.path()));
}

TEST(LabSourceProcess, SimulatedSourceIsFlaggedInTheLogShownAndRecorded) {
  TempDir root("labsrc-sim");
  const Session s = run_session(root, "s", {"--source", "sim"});
  ASSERT_EQ(s.result.exit_code, 0) << s.result.out << s.result.err;
  ASSERT_FALSE(s.log.imu.empty());
  for (const imu_sample_t& m : s.log.imu)
    ASSERT_TRUE(m.flags & imu_sample_t::FLAG_SIMULATED) << "seq " << m.seq;
  const bool reported = std::any_of(s.log.tracker_status.begin(), s.log.tracker_status.end(),
                                    [](const tracker_status_t& t) { return t.imu_simulated; });
  EXPECT_TRUE(reported) << "TRACKER_STATUS.imu_simulated";

  const nlohmann::json& src = s.manifest["source"];
  EXPECT_EQ(src["requested"], "sim");
  EXPECT_EQ(src["kind"], "sim");
  EXPECT_EQ(src["device_ids"], nlohmann::json::array({s.log.imu.front().device_id}));
  EXPECT_EQ(src["simulated"], true);
  EXPECT_NE(s.manifest["nodes"]["acquire"]["command"].get<std::string>().find("--source=sim"),
            std::string::npos);

  const StripCount n = count_strip(s.last_frame);
  const int strip_area = s.last_frame.width * int(viz::kSimulatedStripPx);
  EXPECT_GT(n.strip, strip_area * 6 / 10) << "the strip along the bottom edge";
  EXPECT_GT(n.text, 150) << "its words in white";
  EXPECT_GT(n.frame, 2 * (s.last_frame.height - int(viz::kSimulatedStripPx)) * 9 / 10)
      << "the frame's sides";
}

TEST(LabSourceProcess, ReplayOfARecordingWithoutTheFlagShowsNoBanner) {
  TempDir root("labsrc-replay");
  // A static record at 200 Hz, longer than the session, as a CSV: no FLAG_SIMULATED.
  const std::string csv = root.path() + "/rest.csv";
  {
    std::ofstream out(csv);
    out << "t,ax,ay,az,gx,gy,gz\n";
    for (int k = 0; k < 200 * 40; ++k) out << k * 0.005 << ",0,0,9.81,0.001,-0.002,0.0005\n";
  }
  TempDir sessions("labsrc-replay-sessions");
  const Session s =
      run_session(sessions, "r", {"--source", "replay", "--acquire-arg=--replay=" + csv});
  ASSERT_EQ(s.result.exit_code, 0) << s.result.out << s.result.err;
  ASSERT_FALSE(s.log.imu.empty());
  for (const imu_sample_t& m : s.log.imu)
    ASSERT_FALSE(m.flags & imu_sample_t::FLAG_SIMULATED) << "seq " << m.seq;
  const nlohmann::json& src = s.manifest["source"];
  EXPECT_EQ(src["kind"], "replay");
  EXPECT_EQ(src["device_ids"], nlohmann::json::array({"csv:rest.csv"}));
  EXPECT_EQ(src["simulated"], false);
  const StripCount n = count_strip(s.last_frame);
  EXPECT_LT(n.strip, 10);
  EXPECT_LT(n.frame, 10);
}

}  // namespace

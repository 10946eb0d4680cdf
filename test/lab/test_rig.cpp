// Rig files (lab/rig.hpp): the shipped ones parse to what they say, forearm-lab --rig maps them
// onto each PC's part, and every kind of mistake is one line naming the file and the key; the
// link says what the display host's viz does (RigLink).
#include "lab/lab_cli.hpp"
#include "lab/rig.hpp"
#include "lab/rig_link.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

using namespace forearm::lab;
using Args = std::vector<std::string>;

namespace {

const std::string kRigs = std::string(FOREARM_SOURCE_DIR) + "/data/rigs/";

const std::string kGood = R"(format = "forearm-rig"
version = 1
lcm_url = "udpm://239.255.9.9:7901?ttl=1"
[source]
kind = "sim"
[hosts.acq]
nodes = ["record", "acquire", "track", "task"]
[hosts.screen]
nodes = ["viz"]
)";

std::string error_of(const std::string& text) {
  try {
    parse_rig(text, "r.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// kGood with `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string t = kGood;
  const size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

LabSettings settings_of(Args args) {
  CLI::App app{"test", "forearm-lab"};
  LabCliOptions o;
  add_lab_options(app, o);
  args.insert(args.begin(), "forearm-lab");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  app.parse(int(argv.size()), argv.data());
  return lab_settings(o);
}

}  // namespace

TEST(Rig, TheShippedTwoPcRigPlacesTheVizOnTheDisplayPc) {
  const Rig rig = load_rig(kRigs + "two-pc.toml");
  EXPECT_EQ(rig.name, "two-pc");
  EXPECT_EQ(rig.lcm_url, "udpm://239.255.76.67:7667?ttl=1");
  EXPECT_EQ(rig.session_host, "acquisition");
  EXPECT_EQ(rig.viz_host, "display");
  EXPECT_EQ(rig.source, "hid");
  ASSERT_EQ(rig.hosts.size(), 2u);
  EXPECT_EQ(rig.hosts[1].address, "192.168.50.2");
  EXPECT_EQ(rig_display_args(rig.display),
            (Args{"--fullscreen", "--monitor", "1", "--panel-monitor", "0", "--panel-position",
                  "40,40", "--msaa", "4"}));
}

TEST(Rig, TheShippedOnePcRigRunsEverythingOnOneHost) {
  const Rig rig = load_rig(kRigs + "one-pc.toml");
  EXPECT_EQ(rig.session_host, "lab");
  EXPECT_EQ(rig.viz_host, "lab");
  EXPECT_EQ(rig_host(rig, "").name, "lab");  // one host: --host may be left out
}

TEST(Rig, EachMistakeIsOneLineNamingTheFileAndTheKey) {
  const std::string moved_task = edited("\"track\", \"task\"]\n[hosts.screen]\nnodes = [\"viz\"]",
                                        "\"track\"]\n[hosts.screen]\nnodes = [\"viz\", \"task\"]");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edited("version = 1", "version = "), "r.toml:2:"},  // TOML syntax: line and column
      {edited("version = 1", "version = 2"), "r.toml: version: expected 1..1, got 2"},
      {edited("?ttl=1", "?ttl=0"), "r.toml: lcm_url: expected ttl=1 for a rig of 2 hosts"},
      {edited("239.255.9.9", "10.0.0.1"), "r.toml: lcm_url: expected a multicast group"},
      {edited("kind = \"sim\"", "kind = \"usb\""),
       "r.toml: source.kind: expected one of sim, hid, serial, lsl, replay, got 'usb'"},
      {edited("[\"viz\"]", "[\"vis\"]"), "r.toml: hosts.screen.nodes: unknown node 'vis'"},
      {moved_task, "r.toml: hosts.screen.nodes: 'task' must run on the host of 'record' ('acq')"},
      {edited("[\"record\",", "[\"viz\", \"record\","),
       "r.toml: hosts.screen.nodes: 'viz' is already on host 'acq'"},
      {edited("version", "versoin"), "r.toml: versoin: unknown key"},
      {edited("[\"viz\"]", "\"viz\""), "r.toml: hosts.screen.nodes: expected an array of strings"},
      {edited("\"udpm://239.255.9.9:7901?ttl=1\"", "7901"),
       "r.toml: lcm_url: expected a string in double quotes"},
      {edited("[hosts.screen]\nnodes = [\"viz\"]\n", ""), "r.toml: display: no host runs 'viz'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    std::string text = cases[i].first;
    if (i + 1 == cases.size()) text += "[display]\nfullscreen = true\n";
    const std::string e = error_of(text);
    EXPECT_EQ(e.rfind(cases[i].second, 0), 0u) << "case " << i << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(error_of(kGood), "no error");
}

TEST(Rig, ForearmLabTakesEachPcsPartFromTheRig) {
  const std::string file = kRigs + "two-pc.toml";
  const LabSettings acq = settings_of({"--rig", file, "--host", "acquisition", "--task", "cursor"});
  EXPECT_EQ(acq.bus.lcm_url, "udpm://239.255.76.67:7667?ttl=1");
  EXPECT_EQ(acq.source, "hid");
  EXPECT_TRUE(acq.rig_remote_viz());
  EXPECT_FALSE(acq.rig_display_role());
  EXPECT_FALSE(acq.viz);  // the display PC's lab runs it
  const LabSettings display = settings_of({"--rig", file, "--host", "display"});
  EXPECT_TRUE(display.rig_display_role());
  EXPECT_EQ(display.display_args.front(), "--fullscreen");

  const auto error = [](const Args& args) {
    try {
      settings_of(args);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      error({"--rig", file}),
      "--rig " + file + " has 2 hosts (acquisition, display): name this PC's with --host NAME");
  EXPECT_EQ(error({"--rig", file, "--host", "viz"}).rfind("--host viz: not a host of", 0), 0u);
  EXPECT_EQ(error({"--rig", file, "--host", "display", "--task", "cursor"})
                .rfind("--host display runs the viz only", 0),
            0u);
  EXPECT_EQ(error({"--rig", file, "--host", "acquisition", "--lcm-url", "udpm://239.1.1.1:1"})
                .rfind("--lcm-url with --rig", 0),
            0u);
  EXPECT_EQ(error({"--host", "display"}), "--host is a rig option: add --rig FILE");
}

TEST(RigLink, ABlockTravelsToTheDisplayHostAsItsVizNeedsIt) {
  LabSettings s;
  s.participant_id = "P01";
  s.group = "able-bodied";
  BlockPlan plan;
  plan.block.name = "cursor-imu";
  plan.block.task = "cursor";
  plan.block.device = "mouse";
  plan.folder = "02-cursor-imu";
  LabSettings there;
  BlockPlan got;
  ASSERT_TRUE(rig_block_from_json(rig_block_json(s, &plan, 1), there, got));
  EXPECT_EQ(there.participant_id, "P01");
  EXPECT_EQ(got.block.device, "mouse");
  EXPECT_EQ(got.folder, "02-cursor-imu");
  // The same viz command line the session host would have built for its own viz.
  EXPECT_EQ(viz_arguments(there, &got, "f", "l", false), viz_arguments(s, &plan, "f", "l", false));
  EXPECT_FALSE(rig_block_from_json(rig_block_json(s, nullptr, -1), there, got));  // scripted
  EXPECT_THROW(rig_block_from_json(nlohmann::json{{"participant", 1}}, there, got),
               std::invalid_argument);
}

TEST(RigLink, TheRoundTripDropsTheClockOffsetBetweenThePcs) {
  // A set-point published at 1000 µs (session clock) arrives on the display 300 µs later; the
  // display's clock runs 5 s ahead and it holds the echo 40 ms; the echo takes 300 µs back.
  const int64_t published = 1000, offset = 5'000'000, hold = 40'000, one_way = 300;
  const int64_t arrival_display = published + one_way + offset;
  const int64_t sent_display = arrival_display + hold;
  const int64_t arrival_session = sent_display - offset + one_way;
  EXPECT_EQ(rig_round_trip_us(arrival_session, published, sent_display - arrival_display),
            2 * one_way);
}

// The session host's lab waits for the panel's Done only while the display host says its viz of
// the current block asks the questionnaire (a window there); the display viz's latency.json
// reaches the manifest's rig.display_latency as the display lab sent it.
TEST(RigLink, TheDisplaySaysWhetherItsVizAsksTheQuestionnaireAndSendsItsLatency) {
  lcm::LCM lcm("memq://");
  const forearm::bus::Channels channels{"T_"};
  RigLink link(lcm, channels, "acq", "disp");
  link.block(1, nlohmann::json::object());
  while (lcm.handleTimeout(0) > 0) {}
  EXPECT_FALSE(link.display_asks_questionnaire()) << "not heard yet";
  forearm::lab_status_t d{};
  d.role = "display";
  d.host = "disp";
  d.viz_block = 1;
  d.echo_seq = -1;
  d.viz_questionnaire = true;
  d.viz_latency_json = R"({"0": {"frames": {"rendered": 42}}})";
  const auto hear = [&](const forearm::lab_status_t& m) {
    lcm.publish(channels.lab_status(), &m);
    while (lcm.handleTimeout(0) > 0) {}
  };
  hear(d);
  EXPECT_TRUE(link.display_asks_questionnaire());
  EXPECT_EQ(link.json()["display_latency"]["0"]["frames"]["rendered"], 42);
  d.viz_questionnaire = false;  // a headless display: no panel, no questionnaire
  hear(d);
  EXPECT_FALSE(link.display_asks_questionnaire());
  d.viz_questionnaire = true;
  d.viz_block = 0;  // still the previous block's viz
  hear(d);
  EXPECT_FALSE(link.display_asks_questionnaire());
  d.viz_block = 1;
  hear(d);
  EXPECT_TRUE(link.display_asks_questionnaire());
  d.host = "other";  // another rig's display: not ours
  d.viz_questionnaire = false;
  hear(d);
  EXPECT_TRUE(link.display_asks_questionnaire());
}

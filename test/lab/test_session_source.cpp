// forearm-lab's source rule (a participant's session names its IMU source) and the manifest's
// record of what the session heard, directly on the functions forearm-lab uses.
#include "lab/session_source.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

using namespace forearm;
using namespace forearm::lab;

namespace {

std::string error_of(const std::string& source, const std::vector<std::string>& acquire_args,
                     bool participant) {
  try {
    choose_session_source(source, acquire_args, participant);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SessionSourceChoice, AParticipantsSessionWithoutASourceIsAnErrorNamingTheOptions) {
  const std::string e = error_of("", {}, true);
  for (const char* word :
       {"--source hid|serial|lsl|replay", "--source sim", "SIMULATED SENSOR", "participant"})
    EXPECT_NE(e.find(word), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line";
  // Options of the simulator alone do not name a source.
  EXPECT_FALSE(error_of("", {"--motion=forearm", "--preset", "thesis"}, true).empty());
}

TEST(SessionSourceChoice, SourceOrAcquireArgCountsAsNamed) {
  for (const char* kind : {"sim", "hid", "lsl"}) {
    SourceChoice c = choose_session_source(kind, {}, true);
    EXPECT_EQ(c.kind, kind);
    EXPECT_TRUE(c.named);
    EXPECT_TRUE(c.pass_on) << "forearm-acquire must be told";
    c = choose_session_source("", {std::string("--source=") + kind}, true);
    EXPECT_EQ(c.kind, kind);
    EXPECT_TRUE(c.named);
    EXPECT_FALSE(c.pass_on) << "already in the acquire arguments";
    c = choose_session_source("", {"--device=/dev/hidraw3", "--source", kind}, true);
    EXPECT_EQ(c.kind, kind);
    EXPECT_FALSE(c.pass_on);
  }
  // The same source said both ways is one source, passed once.
  const SourceChoice both = choose_session_source("hid", {"--source=hid"}, true);
  EXPECT_EQ(both.kind, "hid");
  EXPECT_FALSE(both.pass_on);
  // forearm-acquire replays a --replay file without --source.
  const SourceChoice replay = choose_session_source("", {"--replay=old.lcmlog"}, true);
  EXPECT_EQ(replay.kind, "replay");
  EXPECT_TRUE(replay.named);
}

TEST(SessionSourceChoice, WithoutAParticipantTheSimulatorIsTheDefault) {
  const SourceChoice c = choose_session_source("", {"--motion=forearm"}, false);
  EXPECT_EQ(c.kind, "sim");
  EXPECT_FALSE(c.named);
  EXPECT_FALSE(c.pass_on) << "the simulated-participant and demo commands stay as they were";
}

TEST(SessionSourceChoice, BadOrConflictingSourcesAreOneLineErrors) {
  EXPECT_NE(error_of("", {"--source=usb"}, true).find("'usb': expected sim, hid, lsl or replay"),
            std::string::npos);
  EXPECT_NE(error_of("bogus", {}, false).find("--source 'bogus'"), std::string::npos);
  EXPECT_NE(error_of("hid", {"--source=sim"}, true).find("two different sources"),
            std::string::npos);
  EXPECT_NE(error_of("replay", {}, true).find("--acquire-arg=--replay=FILE"), std::string::npos);
  EXPECT_EQ(error_of("replay", {"--replay", "x.csv"}, true), "");
}

TEST(SessionSourceRecord, KindsDeviceIdsAndTheSimulatedFlag) {
  SessionSource s;
  nlohmann::json j = s.json("hid");
  EXPECT_EQ(j["requested"], "hid");
  EXPECT_EQ(j["kind"], "none");
  EXPECT_TRUE(j["simulated"].is_null()) << "nothing heard yet: unknown, not false";

  acquire_status_t a{};
  a.source = "hid";
  a.device_id = "FA0001";
  s.on_acquire_status(a);
  s.on_acquire_status(a);  // every status repeats them: recorded once
  tracker_status_t t{};
  t.samples_received = 100;
  s.on_tracker_status(t);
  j = s.json("hid");
  EXPECT_EQ(j["kind"], "hid");
  EXPECT_EQ(j["device_ids"], nlohmann::json::array({"FA0001"}));
  EXPECT_EQ(j["simulated"], false);

  // A simulated participant's EMG in the same block: the block was (partly) simulated.
  a.source = "sim";
  a.device_id = "sim:1";
  s.on_acquire_status(a);
  t.emg_simulated = true;
  s.on_tracker_status(t);
  t.emg_simulated = false;
  s.on_tracker_status(t);  // once simulated, the record says so
  j = s.json("hid");
  EXPECT_EQ(j["kind"], "hid+sim");
  EXPECT_EQ(j["device_ids"], nlohmann::json::array({"FA0001", "sim:1"}));
  EXPECT_EQ(j["simulated"], true);
  EXPECT_EQ(j["emg_simulated"], true);
  EXPECT_EQ(j["imu_simulated"], false);
}

}  // namespace

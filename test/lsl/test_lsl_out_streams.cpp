// forearm-lsl-out's mapping without the bus: stream names and source ids, the channel metadata
// as an LSL inlet reads it back, one sample per message, the timestamps, and the markers of a
// scripted sequence of task, command, set-point and tracker messages, written out by hand here.

#include "lsl/lsl.hpp"
#include "lsl_out/lsl_out_streams.hpp"
#include "support/lsl_scope.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

using lsl_out::EventMarkers;
using lsl_out::Marker;

TEST(LslOutStreams, NamesCarryThePrefixAndSourceIdsStayTheSameAcrossRestarts) {
  const lsl_out::StreamNames a = lsl_out::stream_names("RIG2_", "lab-pc-3");
  EXPECT_EQ(a.setpoints.name, "RIG2_forearm-setpoints");
  EXPECT_EQ(a.orientation.name, "RIG2_forearm-orientation");
  EXPECT_EQ(a.markers.name, "RIG2_forearm-markers");
  EXPECT_EQ(a.setpoints.source_id, "forearm:lab-pc-3:RIG2_setpoints");
  EXPECT_EQ(a.markers.type, "Markers");
  EXPECT_EQ(a.orientation.type, "MoCap");
  const lsl_out::StreamNames b = lsl_out::stream_names("RIG2_", "lab-pc-3");
  EXPECT_EQ(a.setpoints.source_id, b.setpoints.source_id);
  EXPECT_EQ(a.orientation.source_id, b.orientation.source_id);
  EXPECT_NE(a.setpoints.source_id, lsl_out::stream_names("", "lab-pc-3").setpoints.source_id);
  EXPECT_NE(a.setpoints.source_id, lsl_out::stream_names("RIG2_", "lab-pc-4").setpoints.source_id);
  EXPECT_EQ(lsl_out::stream_names("", "h").setpoints.name, "forearm-setpoints");
  EXPECT_FALSE(lsl_out::this_host().empty());
}

TEST(LslOutStreams, AnInletReadsTheChannelMetadataBack) {
  test::use_machine_scope_lsl("test_lsl_out_streams");
  const lsl_out::StreamNames n = lsl_out::stream_names("META_", "test-rig");
  lsl::Outlet sp(lsl_out::setpoint_spec(n)), ori(lsl_out::orientation_spec(n)),
      mk(lsl_out::marker_spec(n));
  const auto describe = [](const std::string& name) {
    const auto found = lsl::resolve("name='" + name + "'", 5.0);
    EXPECT_EQ(found.size(), 1u) << name;
    lsl::Inlet in(found.at(0));
    return in.full_info(5.0).describe();
  };
  const lsl::StreamDescription s = describe("META_forearm-setpoints");
  EXPECT_EQ(s.type, "Setpoints");
  EXPECT_EQ(s.source_id, "forearm:test-rig:META_setpoints");
  EXPECT_EQ(s.nominal_rate_hz, 0.0);
  EXPECT_EQ(s.format, lsl::ChannelFormat::kDouble64);
  ASSERT_EQ(s.channels.size(), size_t(lsl_out::kSetpointChannels));
  const std::vector<std::pair<std::string, std::string>> sp_expected = {
      {"phi1", "rad"}, {"phi2", "rad"}, {"active", ""},
      {"frozen", ""},  {"mode", ""},    {"input_age", "s"}};
  for (size_t i = 0; i < sp_expected.size(); ++i) {
    EXPECT_EQ(s.channels[i].label, sp_expected[i].first);
    EXPECT_EQ(s.channels[i].unit, sp_expected[i].second);
  }
  const lsl::StreamDescription o = describe("META_forearm-orientation");
  ASSERT_EQ(o.channels.size(), 8u);
  const char* labels[] = {"q_nb_w", "q_nb_x", "q_nb_y", "q_nb_z",
                          "q_ns_w", "q_ns_x", "q_ns_y", "q_ns_z"};
  const char* types[] = {"OrientationA", "OrientationB", "OrientationC", "OrientationD"};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(o.channels[i].label, labels[i]);
    EXPECT_EQ(o.channels[i].type, types[i % 4]);
  }
  const lsl::StreamDescription m = describe("META_forearm-markers");
  EXPECT_EQ(m.type, "Markers");
  EXPECT_EQ(m.format, lsl::ChannelFormat::kString);
  EXPECT_EQ(m.channel_count, 1);
}

TEST(LslOutStreams, OneSamplePerMessageStampedAsDocumented) {
  setpoint_t sp{};
  sp.utime = 1700000000123456;
  sp.sample_utime = 1700000000122956;  // 500 µs earlier
  sp.phi_rad[0] = 0.125;
  sp.phi_rad[1] = -0.5;
  sp.active = true;
  sp.mode = setpoint_t::MODE_IMU_ORIENTATION;
  const auto x = lsl_out::setpoint_sample(sp);
  EXPECT_EQ(x[0], 0.125);
  EXPECT_EQ(x[1], -0.5);
  EXPECT_EQ(x[2], 1.0);
  EXPECT_EQ(x[3], 0.0);
  EXPECT_EQ(x[4], 1.0);
  EXPECT_NEAR(x[5], 500e-6, 1e-12);
  EXPECT_EQ(lsl_out::setpoint_stamp_utime(sp), sp.utime);  // a command: when it was issued

  orientation_t o{};
  o.utime = 1700000000200000;
  o.sample_utime = 1700000000199000;
  const double q_nb[4] = {0.5, 0.5, -0.5, 0.5}, q_ns[4] = {1, 0, 0, 0};
  std::copy(q_nb, q_nb + 4, o.q_nb);
  std::copy(q_ns, q_ns + 4, o.q_ns);
  const auto q = lsl_out::orientation_sample(o);
  EXPECT_EQ(std::vector<double>(q.begin(), q.end()),
            (std::vector<double>{0.5, 0.5, -0.5, 0.5, 1, 0, 0, 0}));
  EXPECT_EQ(lsl_out::orientation_stamp_utime(o), o.sample_utime);  // the estimate of that sample
  o.sample_utime = 0;
  EXPECT_EQ(lsl_out::orientation_stamp_utime(o), o.utime);

  // 1.7e9 s since the epoch, an LSL clock 1.2e5 s since boot: the offset is their difference.
  const double offset = 1700000000.0 - 120000.0;
  EXPECT_NEAR(lsl_out::to_lsl_time(1700000000123456, offset), 120000.123456, 1e-6);
}

TEST(LslOutStreams, MarkerValuesAreBareOrQuoted) {
  EXPECT_EQ(lsl_out::marker_value("viz:click"), "viz:click");
  EXPECT_EQ(lsl_out::marker_value("stale input"), "\"stale input\"");
  EXPECT_EQ(lsl_out::marker_value(""), "\"\"");
  EXPECT_EQ(lsl_out::marker_value("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(lsl_out::marker_value("k=v"), "\"k=v\"");
  EXPECT_EQ(lsl_out::marker_value("c:\\x"), "\"c:\\\\x\"");
  EXPECT_EQ(lsl_out::marker_number(0.25), "0.25");
  EXPECT_EQ(lsl_out::marker_number(-1.0 / 3.0), "-0.333333333");
  EXPECT_EQ(lsl_out::marker_number(NAN), "nan");
  EXPECT_EQ(lsl_out::marker_text("e", {{"a", "1"}, {"b", "x y"}}), "e a=1 b=\"x y\"");
}

task_state_t state(int64_t utime, int run, int trial, int8_t phase) {
  task_state_t m{};
  m.utime = utime;
  m.task = "cursor";
  m.device = "imu";
  m.run = run;
  m.trial = trial;
  m.phase = phase;
  m.target_rad[0] = 0.25;
  m.target_rad[1] = -0.125;
  m.target_radius_rad = 0.05;
  m.timeout_s = 15;
  return m;
}

std::vector<std::string> texts(const std::vector<Marker>& v) {
  std::vector<std::string> out;
  for (const Marker& m : v) out.push_back(m.text);
  return out;
}

TEST(LslOutStreams, TaskStatesGiveOneMarkerPerChangeAndOnePerNewTrial) {
  EventMarkers e;
  std::vector<Marker> all;
  const auto feed = [&](const task_state_t& m) {
    for (const Marker& x : e.on_task_state(m)) all.push_back(x);
  };
  feed(state(100, 0, 0, task_state_t::PHASE_IDLE));
  feed(state(110, 0, 0, task_state_t::PHASE_IDLE));  // a repeat: nothing
  feed(state(200, 1, 1, task_state_t::PHASE_WAITING));
  feed(state(210, 1, 1, task_state_t::PHASE_WAITING));
  feed(state(300, 1, 1, task_state_t::PHASE_RUNNING));
  feed(state(400, 1, 1, task_state_t::PHASE_SUCCESS));
  feed(state(500, 1, 2, task_state_t::PHASE_WAITING));
  feed(state(600, 1, 2, task_state_t::PHASE_TIMEOUT));
  feed(state(700, 1, 2, task_state_t::PHASE_BREAK));
  feed(state(800, 1, 2, task_state_t::PHASE_DONE));
  const std::string target =
      " task=cursor device=imu target_phi1_rad=0.25 target_phi2_rad=-0.125 target_radius_rad=0.05 "
      "start_phi1_rad=0 start_phi2_rad=0 origin_target=0 timeout_s=15";
  EXPECT_EQ(texts(all), (std::vector<std::string>{
                            "task_phase phase=idle run=0 trial=0",
                            "trial_start run=1 trial=1" + target,
                            "task_phase phase=waiting run=1 trial=1",
                            "task_phase phase=running run=1 trial=1",
                            "task_phase phase=success run=1 trial=1",
                            "trial_start run=1 trial=2" + target,
                            "task_phase phase=waiting run=1 trial=2",
                            "task_phase phase=timeout run=1 trial=2",
                            "task_phase phase=break run=1 trial=2",
                            "task_phase phase=done run=1 trial=2",
                        }));
  const std::vector<int64_t> stamps = {100, 200, 200, 300, 400, 500, 500, 600, 700, 800};
  for (size_t i = 0; i < all.size() && i < stamps.size(); ++i)
    EXPECT_EQ(all[i].utime, stamps[i]) << i;
}

TEST(LslOutStreams, ResultsCommandsSetpointsAndTrackerStatesAsMarkers) {
  EventMarkers e;
  trial_result_t r{};
  r.utime = 42;
  r.run = 2;
  r.trial = 5;
  r.success = true;
  r.completion_time_s = 1.5;
  r.path_efficiency = 0.75;
  r.overshoots = 1;
  r.t_first_move_s = 0.5;
  r.t_end_s = 3.0;
  const Marker m = e.on_trial_result(r);
  EXPECT_EQ(m.utime, 42);
  EXPECT_EQ(
      m.text,
      "trial_end run=2 trial=5 success=1 completion_time_s=1.5 path_efficiency=0.75 overshoots=1 "
      "t_first_move_s=0.5 t_end_s=3");

  control_cmd_t c{};
  c.utime = 7;
  c.command = control_cmd_t::ACTIVATE;
  c.source = "viz:click";
  EXPECT_EQ(e.on_control_cmd(c).text, "command name=activate source=viz:click");
  c.command = control_cmd_t::SET_SETPOINT;
  c.setpoint_rad[0] = 0.5;
  c.setpoint_rad[1] = -0.25;
  c.source = "forearm-task";
  EXPECT_EQ(e.on_control_cmd(c).text,
            "command name=set_setpoint source=forearm-task phi1_rad=0.5 phi2_rad=-0.25");
  control_cmd_t t{};
  t.command = 0;
  t.argument = "task:start";
  t.source = "viz:panel";
  EXPECT_EQ(e.on_control_cmd(t).text, "command name=task:start source=viz:panel");

  setpoint_t sp{};
  sp.mode = setpoint_t::MODE_IMU_ORIENTATION;
  sp.utime = 1000;
  EXPECT_FALSE(e.on_setpoint(sp));  // off before the first: nothing changed
  sp.active = true;
  sp.utime = 2000;
  const auto on = e.on_setpoint(sp);
  ASSERT_TRUE(on);
  EXPECT_EQ(on->text, "control_on mode=imu");
  EXPECT_EQ(on->utime, 2000);
  sp.utime = 3000;
  EXPECT_FALSE(e.on_setpoint(sp));
  setpoint_t mouse{};
  mouse.mode = setpoint_t::MODE_MOUSE;
  mouse.active = true;
  mouse.utime = 3500;
  ASSERT_TRUE(e.on_setpoint(mouse));  // a mode of its own
  EXPECT_FALSE(e.on_setpoint(sp));    // the tracker's state is unchanged by the mouse's
  sp.active = false;
  sp.utime = 4000;
  const auto off = e.on_setpoint(sp);
  ASSERT_TRUE(off);
  EXPECT_EQ(off->text, "control_off mode=imu");

  tracker_status_t s{};
  s.utime = 10;
  s.state = tracker_status_t::STATE_TRACKING;
  s.reason = "first IMU sample";
  ASSERT_TRUE(e.on_tracker_status(s));
  EXPECT_FALSE(e.on_tracker_status(s));
  s.state = tracker_status_t::STATE_FROZEN;
  s.reason = "stale input";
  const auto frozen = e.on_tracker_status(s);
  ASSERT_TRUE(frozen);
  EXPECT_EQ(frozen->text, "tracker_state state=frozen reason=\"stale input\"");
}

}  // namespace
}  // namespace forearm

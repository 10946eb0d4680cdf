#include "lsl_out/lsl_out_node.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "lsl/lsl.hpp"
#include "lsl_out/lsl_out_streams.hpp"

#include <cstdio>
#include <memory>

namespace forearm::lsl_out {
namespace {

class LslOutNode {
 public:
  explicit LslOutNode(const LslOutSettings& s)
      : settings_(s),
        channels_(s.bus.channels()),
        names_(stream_names(s.bus.channel_prefix, s.rig_id.empty() ? this_host() : s.rig_id)),
        lcm_(bus::open_lcm(s.bus.lcm_url)),
        setpoints_(setpoint_spec(names_)),
        markers_(marker_spec(names_)) {
    if (s.orientation) orientation_ = std::make_unique<lsl::Outlet>(orientation_spec(names_));
    offset_s_ = lsl::epoch_minus_local_clock_s();
    bus::subscribe(*lcm_, channels_.setpoint(), &LslOutNode::on_setpoint, this);
    if (s.orientation)
      bus::subscribe(*lcm_, channels_.orientation(), &LslOutNode::on_orientation, this);
    bus::subscribe(*lcm_, channels_.task_state(), &LslOutNode::on_task_state, this);
    bus::subscribe(*lcm_, channels_.trial_result(), &LslOutNode::on_trial_result, this);
    bus::subscribe(*lcm_, channels_.control_cmd(), &LslOutNode::on_control_cmd, this);
    bus::subscribe(*lcm_, channels_.tracker_status(), &LslOutNode::on_tracker_status, this);
    for (const StreamName* n :
         {&names_.setpoints, s.orientation ? &names_.orientation : nullptr, &names_.markers})
      if (n)
        std::fprintf(stderr, "forearm-lsl-out: outlet '%s' (type %s, source_id %s)\n",
                     n->name.c_str(), n->type.c_str(), n->source_id.c_str());
  }

  LslOutReport run() {
    const int64_t start_ns = bus::monotonic_ns();
    int64_t next_offset_ns = start_ns + 1000000000;
    while (!bus::shutdown_requested()) {
      lcm_->handleTimeout(20);
      const int64_t now = bus::monotonic_ns();
      if (now >= next_offset_ns) {
        offset_s_ = lsl::epoch_minus_local_clock_s();
        next_offset_ns = now + 1000000000;
      }
      if (settings_.duration_s > 0 && double(now - start_ns) * 1e-9 >= settings_.duration_s) break;
    }
    // What is already queued still goes out, so the last messages of a session are not lost.
    while (lcm_->handleTimeout(20) > 0) {}
    return report_;
  }

 private:
  double stamp(int64_t utime) const { return to_lsl_time(utime, offset_s_); }

  void marker(const Marker& m) {
    markers_.push_strings({m.text}, stamp(m.utime));
    ++report_.markers;
  }

  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    const auto x = setpoint_sample(*m);
    setpoints_.push(x.data(), stamp(setpoint_stamp_utime(*m)));
    ++report_.setpoints;
    if (const auto e = events_.on_setpoint(*m)) marker(*e);
  }
  void on_orientation(const lcm::ReceiveBuffer*, const std::string&, const orientation_t* m) {
    const auto x = orientation_sample(*m);
    orientation_->push(x.data(), stamp(orientation_stamp_utime(*m)));
    ++report_.orientations;
  }
  void on_task_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    for (const Marker& e : events_.on_task_state(*m)) marker(e);
  }
  void on_trial_result(const lcm::ReceiveBuffer*, const std::string&, const trial_result_t* m) {
    marker(events_.on_trial_result(*m));
  }
  void on_control_cmd(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
    marker(events_.on_control_cmd(*m));
  }
  void on_tracker_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    if (const auto e = events_.on_tracker_status(*m)) marker(*e);
  }

  LslOutSettings settings_;
  bus::Channels channels_;
  StreamNames names_;
  std::unique_ptr<lcm::LCM> lcm_;
  lsl::Outlet setpoints_, markers_;
  std::unique_ptr<lsl::Outlet> orientation_;
  EventMarkers events_;
  double offset_s_ = 0.0;
  LslOutReport report_;
};

}  // namespace

LslOutReport run_lsl_out_node(const LslOutSettings& settings) {
  LslOutNode node(settings);
  return node.run();
}

}  // namespace forearm::lsl_out

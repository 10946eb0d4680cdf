#pragma once
// A test conductor for the four-channel adjustment on a real bus: sends CONTROL_CMD, keeps the
// TRACKER_STATUS messages, and plays a participant going through the adjustment
// (emg_adjustment_script) on EMG faster than real time (the procedure runs on the device clock),
// while the pure procedure sees the same samples, so a test knows the proposal to expect.

#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"
#include "orientation/four_channel_adjustment.hpp"
#include "support/emg_adjustment_script.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/emg_sample_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace forearm::test {

class EmgConductor {
 public:
  EmgConductor(const std::string& url, const std::string& prefix)
      : channels_{prefix}, lcm_(bus::open_lcm(url)) {
    bus::subscribe(*lcm_, channels_.tracker_status(), &EmgConductor::on_status, this);
  }
  bool wait_for(const std::function<bool()>& pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred() && std::chrono::steady_clock::now() < end) lcm_->handleTimeout(5);
    return pred();
  }
  void command(int8_t what, const std::string& argument = "") {
    control_cmd_t m{};
    m.command = what;
    m.source = "test:conductor";
    m.argument = argument;
    lcm_->publish(channels_.control_cmd(), &m);
  }
  // Whether the last TRACKER_STATUS gives this reason (tracker_status_t::REASON_*).
  bool status_is(int8_t reason_code) const {
    return !statuses.empty() && statuses.back().reason_code == reason_code;
  }

  // Publishes the adjustment script (seed `seed`) at rate_hz until the procedure here proposes
  // (or 80 s of device time); returns the procedure's state.
  FourChannelAdjustmentState play_adjustment(uint64_t seed, double rate_hz = 250.0) {
    SimulatedEmg emg(adjustment_script(), seed);
    const FourChannelAdjustmentSettings settings;  // the tracker's defaults
    FourChannelAdjustmentState own;
    four_channel_adjustment_start(own);
    emg_sample_t m{};
    m.device_id = "test:emg";
    m.num_channels = 2;
    for (int64_t k = 0; own.step != AdjustmentStep::kProposed && k < int64_t(80 * rate_hz); ++k) {
      m.seq = k;
      m.device_time_us = k * int64_t(1e6 / rate_hz);
      m.utime = m.device_time_us;
      m.envelope_v = emg.sample(double(m.device_time_us) * 1e-6);
      lcm_->publish(channels_.emg(), &m);
      lcm_->handleTimeout(0);  // keep up with the statuses
      four_channel_adjustment_step(settings, own, double(m.device_time_us) * 1e-6, m.envelope_v[0],
                                   m.envelope_v[1]);
      if (k % 8 == 7) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return own;
  }

  std::vector<tracker_status_t> statuses;

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    statuses.push_back(*m);
  }
  bus::Channels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
};

}  // namespace forearm::test

#pragma once
// A test participant for TAC sessions who clicks (CONTROL_CMD ACTIVATE) once per trial, when the
// runner reports the set-point at the trial's start (prosthesis task) or, with when_asked, when
// the runner asks for it ("click to start": the cursor task's targets have no start
// configuration), and again if nothing happened within 0.5 s; it never moves. It counts its
// clicks, the switch-offs and the PHASE_DONE states it saw.

#include "bus/channels.hpp"
#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"

#include "forearm/control_cmd_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/task_state_t.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <string>

namespace forearm::test {

class ClickingParticipant {
 public:
  ClickingParticipant(const std::string& url, const bus::Channels& ch, bool when_asked = false)
      : lcm_(bus::open_lcm(url)), ch_(ch), when_asked_(when_asked) {
    bus::subscribe(*lcm_, ch_.task_state(), &ClickingParticipant::on_state, this);
    bus::subscribe(*lcm_, ch_.setpoint(), &ClickingParticipant::on_setpoint, this);
  }
  void run_until(const std::atomic<bool>& stop) {
    while (!stop) lcm_->handleTimeout(10);
  }
  int clicks = 0, switched_off = 0, done_states = 0;

 private:
  void on_state(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) {
    if (m->phase == task_state_t::PHASE_DONE) ++done_states;
    const int key = m->run * 1000 + m->trial;
    const double off =
        std::hypot(m->cursor_rad[0] - m->start_rad[0], m->cursor_rad[1] - m->start_rad[1]);
    if (m->phase != task_state_t::PHASE_WAITING) return;
    if (when_asked_ ? m->message != "click to start" : off > 1e-6) return;
    // Like a person, click again if nothing happened (e.g. the tracker was not tracking yet).
    const int64_t now = bus::host_utime();
    if (key == clicked_key_ && now - clicked_utime_ < 500'000) return;
    clicked_key_ = key;
    clicked_utime_ = now;
    control_cmd_t c{};
    c.utime = bus::host_utime();
    c.command = control_cmd_t::ACTIVATE;
    c.source = "test:click";  // the participant's own switch (bus::is_participant_click)
    lcm_->publish(ch_.control_cmd(), &c);
    ++clicks;
  }
  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    if (was_active_ && !m->active) ++switched_off;
    was_active_ = m->active;
  }
  std::unique_ptr<lcm::LCM> lcm_;
  bus::Channels ch_;
  bool when_asked_ = false;
  int clicked_key_ = -1;
  int64_t clicked_utime_ = 0;
  bool was_active_ = false;
};

}  // namespace forearm::test

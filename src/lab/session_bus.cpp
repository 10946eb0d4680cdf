#include "lab/session_bus.hpp"

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/task_commands.hpp"

#include "forearm/control_cmd_t.hpp"

namespace forearm::lab {

SessionBus::SessionBus(const bus::NodeOptions& options)
    : channels_(options.channels()), lcm_(bus::open_lcm(options.lcm_url)) {
  bus::subscribe(*lcm_, channels_.tracker_status(), &SessionBus::on_tracker, this);
  bus::subscribe(*lcm_, channels_.acquire_status(), &SessionBus::on_acquire, this);
  bus::subscribe(*lcm_, channels_.control_cmd(), &SessionBus::on_command, this);
  bus::subscribe(*lcm_, channels_.task_state(), &SessionBus::on_task_state, this);
}

void SessionBus::on_task_state(const lcm::ReceiveBuffer*, const std::string&,
                               const task_state_t* m) {
  task_state_ = *m;
}

void SessionBus::send_task_command(const std::string& argument, double phi1_rad, double phi2_rad) {
  control_cmd_t m{};
  m.utime = bus::host_utime();
  m.seq = command_seq_++;
  m.command = bus::kTaskCommand;
  m.setpoint_rad[0] = phi1_rad;
  m.setpoint_rad[1] = phi2_rad;
  m.source = "lab:conductor";
  m.argument = argument;
  lcm_->publish(channels_.control_cmd(), &m);
}

void SessionBus::on_command(const lcm::ReceiveBuffer*, const std::string&, const control_cmd_t* m) {
  if (m->command == bus::kTaskCommand && m->argument == bus::kQuestionnaireDone)
    questionnaire_done_ = true;
}

void SessionBus::pause(double seconds) {
  const double until = bus::monotonic_s() + seconds;
  while (bus::monotonic_s() < until) handle(10);
}

void SessionBus::send_command(int8_t command) {
  control_cmd_t m{};
  m.utime = bus::host_utime();
  m.seq = command_seq_++;
  m.command = command;
  m.source = "lab:script";
  lcm_->publish(channels_.control_cmd(), &m);
}

void SessionBus::on_acquire(const lcm::ReceiveBuffer*, const std::string&,
                            const acquire_status_t* m) {
  session_source.on_acquire_status(*m);
  block_source.on_acquire_status(*m);
}

void SessionBus::on_tracker(const lcm::ReceiveBuffer*, const std::string&,
                            const tracker_status_t* m) {
  tracker_heard_ = true;
  if (m->state == tracker_status_t::STATE_TRACKING || m->state == tracker_status_t::STATE_ACTIVE)
    tracker_tracking_ = true;
  session_source.on_tracker_status(*m);
  block_source.on_tracker_status(*m);
}

}  // namespace forearm::lab

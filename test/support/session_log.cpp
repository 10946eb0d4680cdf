#include "support/session_log.hpp"

#include "bus/log_reader.hpp"

#include <stdexcept>

namespace forearm::test {

namespace {
template <typename T>
void decode_into(const bus::LogEvent& e, std::vector<T>& out) {
  T m;
  if (!bus::decode(e, m)) throw std::runtime_error("undecodable event on " + *e.channel);
  out.push_back(std::move(m));
}
}  // namespace

SessionLog read_session_log(const std::string& path, const bus::Channels& ch) {
  SessionLog log;
  log.events = bus::for_each_log_event(path, [&](const bus::LogEvent& e) {
    if (*e.channel == ch.imu())
      decode_into(e, log.imu);
    else if (*e.channel == ch.emg())
      decode_into(e, log.emg);
    else if (*e.channel == ch.setpoint())
      decode_into(e, log.setpoints);
    else if (*e.channel == ch.tracker_status())
      decode_into(e, log.tracker_status);
    else if (*e.channel == ch.acquire_status())
      decode_into(e, log.acquire_status);
    else if (*e.channel == ch.task_state())
      decode_into(e, log.task_state);
  });
  return log;
}

std::filesystem::path only_session_folder(const std::string& root) {
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(root))
    if (e.is_directory()) found.push_back(e.path());
  if (found.size() != 1)
    throw std::runtime_error("expected one session folder in " + root + ", found " +
                             std::to_string(found.size()));
  return found.front();
}

}  // namespace forearm::test

#include "lab/session_source.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace forearm::lab {
namespace {

bool known_kind(const std::string& kind) {
  return std::find(std::begin(kSourceKinds), std::end(kSourceKinds), kind) !=
         std::end(kSourceKinds);
}

// The value of option `name` in an argument list: "--name=V" or "--name" "V" (the last one
// wins, as in forearm-acquire's parser); nullopt when it is not there.
std::optional<std::string> option_value(const std::vector<std::string>& args,
                                        const std::string& name) {
  std::optional<std::string> value;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind(name + "=", 0) == 0)
      value = args[i].substr(name.size() + 1);
    else if (args[i] == name)
      value = i + 1 < args.size() ? args[i + 1] : "";
  }
  return value;
}

void add_once(std::vector<std::string>& list, const std::string& value) {
  if (!value.empty() && std::find(list.begin(), list.end(), value) == list.end())
    list.push_back(value);
}

}  // namespace

SourceChoice choose_session_source(const std::string& source,
                                   const std::vector<std::string>& acquire_args,
                                   bool participant_present) {
  if (!source.empty() && !known_kind(source))
    throw std::invalid_argument("--source '" + source + "': expected sim, hid, lsl or replay");
  const std::optional<std::string> passed = option_value(acquire_args, "--source");
  if (passed && !known_kind(*passed))
    throw std::invalid_argument("--acquire-arg --source '" + *passed +
                                "': expected sim, hid, lsl or replay");
  if (passed && !source.empty() && *passed != source)
    throw std::invalid_argument("--source " + source + " and --acquire-arg --source=" + *passed +
                                ": two different sources; give one");
  const bool replay_file = option_value(acquire_args, "--replay").has_value();
  SourceChoice c;
  if (!source.empty()) {
    c = {source, true, !passed};
  } else if (passed) {
    c = {*passed, true, false};
  } else if (replay_file) {
    c = {"replay", true, false};  // forearm-acquire replays a --replay file without --source
  } else {
    c = {"sim", false, false};
  }
  if (participant_present && !c.named)
    throw std::invalid_argument(
        "a session with a participant needs its IMU source: --source hid|serial|lsl|replay (its "
        "options as "
        "--acquire-arg=...), or --source sim for a simulated sensor (then a SIMULATED SENSOR "
        "banner is shown)");
  if (c.kind == "replay" && !replay_file)
    throw std::invalid_argument(
        "--source replay needs the recording: add --acquire-arg=--replay=FILE");
  return c;
}

void SessionSource::on_acquire_status(const acquire_status_t& m) {
  add_once(kinds_, m.source);
  add_once(device_ids_, m.device_id);
}

void SessionSource::on_tracker_status(const tracker_status_t& m) {
  if (m.samples_received > 0) samples_heard_ = true;
  imu_simulated_ = imu_simulated_ || m.imu_simulated;
  emg_simulated_ = emg_simulated_ || m.emg_simulated;
}

nlohmann::json SessionSource::json(const std::string& requested) const {
  std::string kind;
  for (const std::string& k : kinds_) kind += (kind.empty() ? "" : "+") + k;
  nlohmann::json j = {{"requested", requested},
                      {"kind", kind.empty() ? "none" : kind},
                      {"device_ids", device_ids_},
                      {"imu_simulated", imu_simulated_},
                      {"emg_simulated", emg_simulated_}};
  j["simulated"] = samples_heard_ || imu_simulated_ || emg_simulated_
                       ? nlohmann::json(imu_simulated_ || emg_simulated_)
                       : nlohmann::json(nullptr);
  return j;
}

}  // namespace forearm::lab

#include "lab/emg_config_keeper.hpp"

#include "bus/lcm_connection.hpp"
#include "common/atomic_file.hpp"
#include "common/text_file.hpp"
#include "orientation/four_channel_config.hpp"

#include <cstdio>

namespace fs = std::filesystem;

namespace forearm::lab {

fs::path participant_folder(const LabSettings& s) {
  if (s.participant_id.empty()) return {};
  return fs::path(s.session_root) / s.participant_id;
}

std::string emg_config_to_start_with(const LabSettings& s, const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / kEmgConfigFile, ec)) return (dir / kEmgConfigFile).string();
  if (!s.emg_config_file.empty()) return s.emg_config_file;
  const fs::path participant = participant_folder(s);
  if (!participant.empty() && fs::exists(participant / kEmgConfigFile, ec))
    return (participant / kEmgConfigFile).string();
  return "";
}

std::optional<nlohmann::json> EmgConfigKeeper::check() {
  const fs::path file = dir_ / kEmgConfigFile;
  std::error_code ec;
  const fs::file_time_type written = fs::last_write_time(file, ec);
  if (ec || (seen_ && *seen_ == written)) return std::nullopt;
  seen_ = written;
  const std::optional<std::string> text = read_text_file(file.string());
  const nlohmann::json j = text ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
  if (j.is_discarded() || !j.is_object()) {
    std::fprintf(stderr, "forearm-lab: warning: %s is not a JSON object; not kept\n", file.c_str());
    return std::nullopt;
  }
  // The tracker's own format (orientation/four_channel_config.hpp): a file that would not start
  // the next session's tracker is not passed on to it.
  try {
    parse_four_channel_config(*text, file.string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forearm-lab: warning: %s; not kept\n", e.what());
    return std::nullopt;
  }
  accepted_ = j;
  if (!participant_dir_.empty()) {
    const fs::path copy = participant_dir_ / kEmgConfigFile;
    try {
      fs::create_directories(participant_dir_);
      write_file_atomically(copy.string(), *text);
      participant_copy_ = copy.string();
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "forearm-lab: error: the accepted sEMG config was not copied to %s (%s); it is "
                   "in %s\n",
                   copy.c_str(), e.what(), file.c_str());
    }
  }
  return j;
}

nlohmann::json EmgConfigKeeper::manifest_record(const std::string& started_with) const {
  nlohmann::json j = {{"started_with", started_with.empty() ? nlohmann::json(nullptr)
                                                            : nlohmann::json(started_with)}};
  if (!accepted_.is_null()) {
    j["accepted"] = accepted_;
    j["file"] = kEmgConfigFile;
    if (!participant_copy_.empty()) j["participant_copy"] = participant_copy_;
  }
  return j;
}

EmgConfigWatch::EmgConfigWatch(lcm::LCM& lcm, const bus::Channels& ch, fs::path dir,
                               fs::path participant_dir)
    : keeper_(std::move(dir), std::move(participant_dir)) {
  bus::subscribe(lcm, ch.tracker_status(), &EmgConfigWatch::on_status, this);
}

void EmgConfigWatch::on_status(const lcm::ReceiveBuffer*, const std::string&,
                               const tracker_status_t*) {
  if (keeper_.check()) changed_ = true;
}

}  // namespace forearm::lab

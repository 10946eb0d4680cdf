#pragma once
// The participant's four-channel sEMG config (thesis §3.2, §6.3.1) across a session and the
// next: which file a block's tracker starts with, and, once the conductor accepts an adjustment,
// the accepted file kept in the session folder (the tracker writes it there: --emg-config-out),
// recorded in the manifest and copied into the participant's folder, so that the participant's
// next session starts with it without being asked.
//
// Files: <session>/emg_config.json (forearm-track's format, orientation/four_channel_config.hpp, with the
// rule and the levels measured) and <root>/<id>/emg_config.json (the same bytes). A tracker
// starts with the first of: this session's accepted file, the lab's --emg-config, the
// participant's file, none (the tracker's defaults).

#include "bus/channels.hpp"
#include "lab/lab_settings.hpp"

#include "forearm/tracker_status_t.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace forearm::lab {

inline constexpr const char* kEmgConfigFile = "emg_config.json";

// <root>/<id>, or empty without a participant id.
std::filesystem::path participant_folder(const LabSettings& settings);
// The file a tracker of the session in `dir` starts with (see the top); "" for none.
std::string emg_config_to_start_with(const LabSettings& settings, const std::filesystem::path& dir);

// Looks at <dir>/emg_config.json: when it is new or rewritten since the last look, reads it,
// copies it to `participant_dir` (if not empty) and returns its contents. Plain files, so tested
// without a bus; a file that is not in forearm-track's format (not JSON, or a field of the wrong
// type) is reported once on stderr and not copied.
class EmgConfigKeeper {
 public:
  EmgConfigKeeper(std::filesystem::path dir, std::filesystem::path participant_dir)
      : dir_(std::move(dir)), participant_dir_(std::move(participant_dir)) {}
  std::optional<nlohmann::json> check();
  const nlohmann::json& accepted() const { return accepted_; }  // null until one
  // The manifest's "emg_config": what the trackers started with, the accepted config and
  // where it was kept.
  nlohmann::json manifest_record(const std::string& started_with) const;

 private:
  std::filesystem::path dir_, participant_dir_;
  std::optional<std::filesystem::file_time_type> seen_;
  nlohmann::json accepted_;
  std::string participant_copy_;
};

// The keeper on the session's bus: it looks whenever TRACKER_STATUS arrives (the tracker
// publishes one right after it saved an accepted adjustment). take_changed() is true once per
// accepted config.
class EmgConfigWatch {
 public:
  EmgConfigWatch(lcm::LCM& lcm, const bus::Channels& ch, std::filesystem::path dir,
                 std::filesystem::path participant_dir);
  const EmgConfigKeeper& keeper() const { return keeper_; }
  bool take_changed() {
    const bool c = changed_;
    changed_ = false;
    return c;
  }

 private:
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t*);
  EmgConfigKeeper keeper_;
  bool changed_ = false;
};

}  // namespace forearm::lab

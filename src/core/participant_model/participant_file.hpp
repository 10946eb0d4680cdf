#pragma once
// The simulated participant's parameter file (data/participant/default.json): every parameter
// of participant_settings.hpp with its value, unit and source, so a reader can check each number
// against its reference and a study can record exactly whom it simulated.
//
//   { "format": "forearm-participant", "version": 2, "name": "...", "description": "...",
//     "reaction_time_mean_s": {"value": 0.25, "unit": "s", "source": "Luce 1986 ..."},
//     "imu": {"fitts_a_s": {...}, ...}, ...,
//     "groups": {"able-bodied": {"emg4_prior_sessions": {...}, ...}, "prosthesis-user": {...}} }
//
// The file describes both groups; which one a person belongs to is ParticipantSettings::group
// (forearm-participant --group), not a file field. participant_settings_values() records it.
//
// Every field is required and unknown fields are errors (a typo must not silently fall back to a
// default); "unit" and "source" must be non-empty strings. Angles are degrees in the file
// (`_deg`, docs/design.md: files for people) and rad in the struct. Errors are one
// std::runtime_error "<file>: <field path>: <what is wrong>", including validate()'s range checks.

#include "participant_model/participant_settings.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace forearm {

inline constexpr const char* kParticipantFileFormat = "forearm-participant";
inline constexpr int kParticipantFileVersion = 2;  // 2: the "groups" section

ParticipantSettings load_participant_settings(const std::string& path);
ParticipantSettings participant_settings_from_json_text(const std::string& text,
                                                        const std::string& source_name);

// The values alone, in the file's layout and units ({"imu": {"fitts_a_s": 0.55, ...}, ...,
// "groups": {...}, "group": "able-bodied"}), for session manifests and for comparing settings.
nlohmann::json participant_settings_values(const ParticipantSettings& settings);

}  // namespace forearm

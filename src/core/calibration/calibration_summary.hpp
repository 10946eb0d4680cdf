#pragma once
// forearm-calibrate's JSON summary (--summary): everything a calibration found, for a person
// checking it and for the lab's records: the static poses detected and the thresholds tried,
// both fitted models with their 1-sigma uncertainties, residuals and conditioning, and the
// held-out errors (thesis eq. 6.1). The calibration file itself is calibration_file.hpp.

#include "calibration/calibrate_imu.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace forearm {

// `settings`: those the result was computed with (its g and static detector are reported);
// `input`: the recording's path; `has_temperature`: whether it had a temperature column.
nlohmann::json calibration_summary_json(const CalibrationResult& result,
                                        const ImuCalibration& calibration,
                                        const CalibrationSettings& settings,
                                        const std::string& input, bool has_temperature);

// Writes the summary as indented JSON; throws naming the path when it cannot.
void write_calibration_summary(const std::string& path, const nlohmann::json& summary);

}  // namespace forearm

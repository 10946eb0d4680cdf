#pragma once
// What forearm-allan writes about a static record: noise.json (the schema: input, ADEV settings,
// per-axis noise terms with their fits, drift verification, position error propagation,
// temperature bias), the CSV files the plots are drawn from (adev.csv, drift.csv, drift_end.csv,
// position_paths.csv, temperature.csv) and the summary a person reads. Plain functions over the
// analysis result (noise_analysis.hpp), so the report's fields are tested without a process.

#include "noise/noise_analysis.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace forearm {

// Everything one analysis found, as the report needs it.
struct NoiseReport {
  std::string input;  // the record's path, as given
  RecordFormat format = RecordFormat::kCsv;
  int64_t samples = 0;
  double rate_hz = 0.0;
  std::array<bool, kRecordCols> present{};  // the record's columns
  NoiseAnalysisSettings settings;
  std::vector<AxisNoise> axes;
  std::optional<DriftReport> drift;
  std::string drift_note;  // why the drift verification was skipped, or a remark on it
  std::optional<PositionErrorResult> position;
  std::string position_note;  // why the position error propagation was skipped
  std::optional<TemperatureBiasCurve> temperature;  // when the record has temperature
};

// "ax", "gz", "temp": the axis names of the report's files.
const char* noise_axis_label(int column);

// "csv", "f64", "lcmlog", "xdf": noise.json's input.format.
const char* record_format_label(RecordFormat format);

// noise.json without its "plots" field (which says what the plotter made of it).
nlohmann::json noise_report_json(const NoiseReport& report);

// adev.csv, and drift.csv + drift_end.csv, position_paths.csv, temperature.csv for what the
// report has, into dir (which must exist). Throws naming the file it cannot write.
void write_noise_csv_files(const std::filesystem::path& dir, const NoiseReport& report);

// The summary for stdout: the record and the ADEV run (analysis_s: its time), one line per axis
// with its terms, the drift ratios, the position error, then `plots` and `out_dir`.
std::string noise_report_summary(const NoiseReport& report, double analysis_s,
                                 const std::string& plots, const std::string& out_dir);

}  // namespace forearm

#pragma once
// A static IMU record as the noise analysis reads it: rows of time, specific force, rate and
// temperature in a fixed canonical order (SI units), delivered chunk by chunk so that records of
// 10⁸ samples and more never need to be held as read. The readers (noise_record_files.hpp for
// CSV and raw float64, bus/imu_log_import.hpp for lcm-logger logs, xdf_record.hpp for XDF
// files) all produce this form, and all
// reject what the analysis cannot use with the file and the line/row/field named: NaN or
// infinite values, timestamps that go backwards or skip samples, unknown columns.

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace forearm {

// Canonical column order of a row.
enum RecordColumn : int {
  kColTime = 0,
  kColAx,
  kColAy,
  kColAz,
  kColGx,
  kColGy,
  kColGz,
  kColTemp,
  kRecordCols
};

// "t_s", "ax_m_s2", … "temp_c": the names used in messages and output files.
const char* record_column_name(int column);
inline bool is_accel_column(int c) { return c >= kColAx && c <= kColAz; }
inline bool is_gyro_column(int c) { return c >= kColGx && c <= kColGz; }

enum class RecordFormat { kCsv, kRawF64, kLcmLog, kXdf };

struct RecordInfo {
  std::string path;
  RecordFormat format = RecordFormat::kCsv;
  int64_t rows = 0;
  double rate_hz = 0.0;            // given, or from the timestamps
  bool present[kRecordCols] = {};  // which canonical columns the file has
  std::string device_id;           // when the format carries one (LCM logs)
};

// Called with n rows of kRecordCols doubles (absent columns NaN), the first being row first_row
// (0-based) of the record.
using RecordSink = std::function<void(const double* rows, int64_t n, int64_t first_row)>;

// Checks a stream of timestamps against the nominal period: strictly increasing and, unless
// gaps are allowed (replay republishes a record with its gaps), no step longer than
// `gap_factor` periods. `where` names the row for the message.
struct TimestampCheck {
  double period_s = 0.0;
  double gap_factor = 1.5;
  bool reject_gaps = true;
  double last_t = NAN;
};

// Throws std::runtime_error "<where>: …" on a step back or a gap.
void check_timestamp(TimestampCheck& check, double t_s, const std::string& where);

// Median of the first steps of a timestamp sequence → rate; throws when they are not increasing.
double rate_from_timestamps(const std::vector<double>& t_s, const std::string& what);

}  // namespace forearm

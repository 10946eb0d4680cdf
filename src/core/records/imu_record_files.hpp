#pragma once
// Readers of static IMU records from files into the canonical rows of noise_record.hpp:
//  - CSV with a header naming its columns: t (s), ax ay az (m/s²), gx gy gz (rad/s) and
//    optionally temp_c (°C), in any order and subset (long names t_s, ax_m_s2, gx_rad_s,
//    temp, temperature_c also accepted). An unknown column name is an error listing the known
//    ones. Lines starting with '#' are comments, before the header or between rows.
//  - raw little-endian float64 rows (.f64 / .bin) of `columns` values, named by `names` (the
//    same names, "-" to skip a column); default names by count: 6 = ax,ay,az,gx,gy,gz;
//    7 = t,ax,…,gz; 8 = t,ax,…,gz,temp_c. Without a t column the rate must be given.
// Both stream the file in chunks (one buffer of chunk_rows rows is all that is held) and name
// the file and line (CSV) or row (raw) of any bad value.

#include "records/imu_record.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace forearm {

struct RecordReadSettings {
  double rate_hz = 0.0;                // 0: from the timestamps (required when there are none)
  int raw_columns = 0;                 // raw: values per row
  std::vector<std::string> raw_names;  // raw: column names; empty: the default for raw_columns
  int64_t chunk_rows = 1 << 16;
  double gap_factor = 1.5;  // a timestamp step longer than this many periods is a gap
  bool reject_gaps = true;  // false: gaps pass (replay); steps back are still errors
};

// By extension: .csv, .f64/.bin, otherwise an lcm-logger log when the file starts with the LCM
// log magic, an XDF file (streams/xdf_record.hpp) when it starts with "XDF:"; else an error naming
// the accepted kinds.
RecordFormat detect_record_format(const std::string& path);

// Canonical column of a name ("t", "gx", "gx_rad_s", "temp_c", …); -1 for "-" (skip); throws
// std::invalid_argument for an unknown name, listing the known ones.
int parse_record_column(const std::string& name, const std::string& where);

// Header, rate and (an upper bound of) the row count, without reading the whole file.
RecordInfo probe_csv(const std::string& path, const RecordReadSettings& settings);
// All rows in order; returns the number of rows. Throws std::runtime_error naming file:line.
int64_t stream_csv(const RecordInfo& info, const RecordReadSettings& settings,
                   const RecordSink& sink);

// The same reader, pulled a few rows at a time (replay takes rows as their time comes).
class CsvRecordStream {
 public:
  CsvRecordStream(const RecordInfo& info, const RecordReadSettings& settings);
  ~CsvRecordStream();
  CsvRecordStream(const CsvRecordStream&) = delete;
  CsvRecordStream& operator=(const CsvRecordStream&) = delete;

  // Up to max_rows rows of kRecordCols doubles into `rows`; 0 at the end. Throws naming file:line.
  int64_t read(double* rows, int64_t max_rows);
  int64_t line() const;  // file line number of the last row read

 private:
  struct State;
  RecordInfo info_;
  std::unique_ptr<State> state_;
};

// Writes canonical rows as the CSV reader above reads them: '#' comment lines, the header
// t,ax,ay,az,gx,gy,gz[,temp_c], then one row per line with every value in the shortest form
// that reads back as the same double (std::to_chars), so that writing and reading again is
// exact and the file stays readable.
class CsvRecordWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  CsvRecordWriter(const std::string& path, bool with_temperature,
                  const std::vector<std::string>& comments);
  ~CsvRecordWriter();
  CsvRecordWriter(const CsvRecordWriter&) = delete;
  CsvRecordWriter& operator=(const CsvRecordWriter&) = delete;

  void write(const double* row);  // kRecordCols values in canonical order
  void close();                   // flushes; throws naming the file on a write error
  int64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool with_temperature_;
  int64_t rows_ = 0;
};

RecordInfo probe_raw(const std::string& path, const RecordReadSettings& settings);
int64_t stream_raw(const RecordInfo& info, const RecordReadSettings& settings,
                   const RecordSink& sink);

}  // namespace forearm

#pragma once
// Readers of static IMU records from files into the canonical rows of noise_record.hpp:
//  - CSV with a header naming its columns: t (s), ax ay az (m/s²), gx gy gz (rad/s) and
//    optionally temp_c (°C), in any order and subset (long names t_s, ax_m_s2, gx_rad_s,
//    temperature_c also accepted). An unknown column name is an error listing the known ones.
//  - raw little-endian float64 rows (.f64 / .bin) of `columns` values, named by `names` (the
//    same names, "-" to skip a column); default names by count: 6 = ax,ay,az,gx,gy,gz;
//    7 = t,ax,…,gz; 8 = t,ax,…,gz,temp_c. Without a t column the rate must be given.
// Both stream the file in chunks (one buffer of chunk_rows rows is all that is held) and name
// the file and line (CSV) or row (raw) of any bad value.

#include "core/noise_record.hpp"

#include <string>
#include <vector>

namespace forearm {

struct RecordReadSettings {
  double rate_hz = 0.0;                // 0: from the timestamps (required when there are none)
  int raw_columns = 0;                 // raw: values per row
  std::vector<std::string> raw_names;  // raw: column names; empty: the default for raw_columns
  int64_t chunk_rows = 1 << 16;
  double gap_factor = 1.5;             // a timestamp step longer than this many periods is a gap
};

// By extension: .csv, .f64/.bin, otherwise an lcm-logger log when the file starts with the LCM
// log magic; else an error naming the accepted kinds.
RecordFormat detect_record_format(const std::string& path);

// Canonical column of a name ("t", "gx", "gx_rad_s", "temp_c", …); -1 for "-" (skip); throws
// std::invalid_argument for an unknown name, listing the known ones.
int parse_record_column(const std::string& name, const std::string& where);

// Header, rate and (an upper bound of) the row count, without reading the whole file.
RecordInfo probe_csv(const std::string& path, const RecordReadSettings& settings);
// All rows in order; returns the number of rows. Throws std::runtime_error naming file:line.
int64_t stream_csv(const RecordInfo& info, const RecordReadSettings& settings, const RecordSink& sink);

RecordInfo probe_raw(const std::string& path, const RecordReadSettings& settings);
int64_t stream_raw(const RecordInfo& info, const RecordReadSettings& settings, const RecordSink& sink);

}  // namespace forearm

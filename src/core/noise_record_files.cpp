#include "core/noise_record_files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace forearm {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_file(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  return f;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// One line without its newline; false at end of file.
bool read_line(std::FILE* f, std::string& line) {
  line.clear();
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f)) {
    line += buf;
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
  }
  return !line.empty();
}

void set_rate(RecordInfo& info, const RecordReadSettings& s, const std::vector<double>& times) {
  if (info.present[kColTime]) {
    const double from_t = rate_from_timestamps(times, "'" + info.path + "'");
    if (s.rate_hz > 0 && std::fabs(from_t - s.rate_hz) > 0.01 * s.rate_hz) {
      std::ostringstream o;
      o << "'" << info.path << "': --rate " << s.rate_hz << " Hz disagrees with the timestamps (" << from_t
        << " Hz); leave --rate out to use the timestamps";
      throw std::runtime_error(o.str());
    }
    info.rate_hz = from_t;
  } else {
    if (!(s.rate_hz > 0)) {
      throw std::runtime_error("'" + info.path + "' has no time column: give the sample rate (--rate HZ)");
    }
    info.rate_hz = s.rate_hz;
  }
}

std::vector<int> raw_layout(const RecordReadSettings& s, const std::string& path) {
  std::vector<std::string> names = s.raw_names;
  if (s.raw_columns < 1) throw std::runtime_error("'" + path + "': raw float64 input needs --columns N");
  if (names.empty()) {
    if (s.raw_columns == 6) names = {"ax", "ay", "az", "gx", "gy", "gz"};
    else if (s.raw_columns == 7) names = {"t", "ax", "ay", "az", "gx", "gy", "gz"};
    else if (s.raw_columns == 8) names = {"t", "ax", "ay", "az", "gx", "gy", "gz", "temp_c"};
    else {
      throw std::runtime_error("'" + path + "': " + std::to_string(s.raw_columns) +
                               " raw columns have no default names: give --names (e.g. t,gx,gy,gz)");
    }
  }
  if (static_cast<int>(names.size()) != s.raw_columns) {
    throw std::runtime_error("--names has " + std::to_string(names.size()) + " names for " +
                             std::to_string(s.raw_columns) + " columns");
  }
  std::vector<int> layout;
  for (const auto& n : names) layout.push_back(parse_record_column(n, "--names"));
  return layout;
}

}  // namespace

int parse_record_column(const std::string& raw, const std::string& where) {
  const std::string n = trim(raw);
  if (n == "-") return -1;
  static const struct {
    const char* name;
    int col;
  } known[] = {{"t", kColTime},        {"t_s", kColTime},     {"time_s", kColTime},  {"ax", kColAx},
               {"ay", kColAy},         {"az", kColAz},        {"ax_m_s2", kColAx},   {"ay_m_s2", kColAy},
               {"az_m_s2", kColAz},    {"gx", kColGx},        {"gy", kColGy},        {"gz", kColGz},
               {"gx_rad_s", kColGx},   {"gy_rad_s", kColGy},  {"gz_rad_s", kColGz},  {"temp_c", kColTemp},
               {"temperature_c", kColTemp}, {"temperature", kColTemp}};
  for (const auto& k : known) {
    if (n == k.name) return k.col;
  }
  throw std::invalid_argument(where + ": unknown column '" + n +
                              "' (known: t, ax, ay, az, gx, gy, gz, temp_c; also t_s, ax_m_s2, gx_rad_s, "
                              "temperature_c; '-' skips a raw column)");
}

RecordFormat detect_record_format(const std::string& path) {
  if (ends_with(path, ".csv")) return RecordFormat::kCsv;
  if (ends_with(path, ".f64") || ends_with(path, ".bin")) return RecordFormat::kRawF64;
  File f = open_file(path);
  unsigned char magic[4] = {};
  if (std::fread(magic, 1, 4, f.get()) == 4 && magic[0] == 0xED && magic[1] == 0xA1 && magic[2] == 0xDA &&
      magic[3] == 0x01) {
    return RecordFormat::kLcmLog;
  }
  throw std::runtime_error("'" + path +
                           "': not a .csv, a .f64/.bin raw float64 file, nor an lcm-logger log (no LCM log "
                           "magic at the start)");
}

RecordInfo probe_csv(const std::string& path, const RecordReadSettings& s) {
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kCsv;
  File f = open_file(path);
  std::string line;
  if (!read_line(f.get(), line)) throw std::runtime_error(path + ":1: empty file, expected a header line");
  std::stringstream header(line);
  std::string name;
  int col = 0;
  while (std::getline(header, name, ',')) {
    ++col;
    const int c = parse_record_column(name, path + ":1: column " + std::to_string(col));
    if (c < 0) throw std::runtime_error(path + ":1: column " + std::to_string(col) + ": '-' is for raw files only");
    if (info.present[c]) throw std::runtime_error(path + ":1: column '" + trim(name) + "' appears twice");
    info.present[c] = true;
  }
  std::vector<double> times;
  int64_t lines = 0;
  // Times of the first rows for the rate; the rest only counted.
  int t_index = -1;
  {
    std::stringstream h2(line);
    int i = 0;
    while (std::getline(h2, name, ',')) {
      if (parse_record_column(name, "") == kColTime) t_index = i;
      ++i;
    }
  }
  while (lines < 2000 && read_line(f.get(), line)) {
    ++lines;
    if (t_index >= 0) {
      const char* p = line.c_str();
      for (int i = 0; i < t_index && p; ++i) {
        p = std::strchr(p, ',');
        if (p) ++p;
      }
      if (p) times.push_back(std::strtod(p, nullptr));
    }
  }
  char buf[1 << 16];
  size_t got;
  bool last_newline = true;
  while ((got = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    for (size_t i = 0; i < got; ++i) lines += buf[i] == '\n';
    last_newline = buf[got - 1] == '\n';
  }
  if (!last_newline) ++lines;
  info.rows = lines;
  if (lines == 0) throw std::runtime_error(path + ": no data rows after the header");
  set_rate(info, s, times);
  return info;
}

int64_t stream_csv(const RecordInfo& info, const RecordReadSettings& s, const RecordSink& sink) {
  File f = open_file(info.path);
  std::string line;
  read_line(f.get(), line);
  std::vector<int> layout;
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) layout.push_back(parse_record_column(name, info.path + ":1"));
  }
  std::vector<std::string> names;
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) names.push_back(trim(name));
  }
  const int64_t chunk = std::max<int64_t>(1, s.chunk_rows);
  std::vector<double> rows(chunk * kRecordCols, NAN);
  int64_t in_chunk = 0, row = 0, line_no = 1, first_row = 0;
  TimestampCheck tc;
  tc.period_s = 1.0 / info.rate_hz;
  tc.gap_factor = s.gap_factor;
  while (read_line(f.get(), line)) {
    ++line_no;
    const std::string where = "";
    if (trim(line).empty()) {
      // blank lines only at the very end
      std::string rest;
      while (read_line(f.get(), rest)) {
        ++line_no;
        if (!trim(rest).empty()) {
          throw std::runtime_error(info.path + ":" + std::to_string(line_no) + ": data after a blank line");
        }
      }
      break;
    }
    double* out = rows.data() + in_chunk * kRecordCols;
    for (int c = 0; c < kRecordCols; ++c) out[c] = NAN;
    const char* p = line.c_str();
    for (size_t i = 0; i < layout.size(); ++i) {
      auto bad = [&](const std::string& why) {
        return std::runtime_error(info.path + ":" + std::to_string(line_no) + ": field '" + names[i] + "' " + why);
      };
      while (*p == ' ' || *p == '\t') ++p;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p) {
        if (*p == ',' || *p == '\0') throw bad("is empty");
        throw bad("is not a number: '" + std::string(p, std::strcspn(p, ",")) + "'");
      }
      if (std::isnan(v)) throw bad("is NaN");
      if (!std::isfinite(v)) throw bad("is infinite");
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (i + 1 < layout.size()) {
        if (*p != ',') {
          if (*p == '\0') {
            throw std::runtime_error(info.path + ":" + std::to_string(line_no) + ": " + std::to_string(i + 1) +
                                     " fields, the header has " + std::to_string(layout.size()));
          }
          throw bad("is not a number: has '" + std::string(p, std::strcspn(p, ",")) + "' after it");
        }
        ++p;
      } else if (*p != '\0') {
        if (*p == ',') {
          throw std::runtime_error(info.path + ":" + std::to_string(line_no) + ": more fields than the " +
                                   std::to_string(layout.size()) + " of the header");
        }
        throw bad("is not a number: has '" + std::string(p) + "' after it");
      }
      out[layout[i]] = v;
    }
    if (info.present[kColTime]) check_timestamp(tc, out[kColTime], info.path + ":" + std::to_string(line_no));
    ++row;
    if (++in_chunk == chunk) {
      sink(rows.data(), in_chunk, first_row);
      first_row = row;
      in_chunk = 0;
    }
  }
  if (in_chunk > 0) sink(rows.data(), in_chunk, first_row);
  return row;
}

RecordInfo probe_raw(const std::string& path, const RecordReadSettings& s) {
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kRawF64;
  const std::vector<int> layout = raw_layout(s, path);
  for (int c : layout) {
    if (c >= 0) {
      if (info.present[c]) throw std::runtime_error("--names: column '" + std::string(record_column_name(c)) + "' twice");
      info.present[c] = true;
    }
  }
  File f = open_file(path);
  std::fseek(f.get(), 0, SEEK_END);
  const long long bytes = std::ftell(f.get());
  const long long row_bytes = 8LL * s.raw_columns;
  if (bytes % row_bytes != 0) {
    throw std::runtime_error("'" + path + "': " + std::to_string(bytes) + " bytes is not a whole number of rows of " +
                             std::to_string(s.raw_columns) + " float64 values (row " +
                             std::to_string(bytes / row_bytes) + " is cut off after " +
                             std::to_string(bytes % row_bytes) + " bytes)");
  }
  info.rows = bytes / row_bytes;
  if (info.rows == 0) throw std::runtime_error("'" + path + "': empty file");
  std::vector<double> times;
  int t_col = -1;
  for (size_t i = 0; i < layout.size(); ++i) {
    if (layout[i] == kColTime) t_col = static_cast<int>(i);
  }
  if (t_col >= 0) {
    std::fseek(f.get(), 0, SEEK_SET);
    std::vector<double> row(s.raw_columns);
    for (int64_t r = 0; r < std::min<int64_t>(info.rows, 2000); ++r) {
      if (std::fread(row.data(), 8, row.size(), f.get()) != row.size()) break;
      times.push_back(row[t_col]);
    }
  }
  set_rate(info, s, times);
  return info;
}

int64_t stream_raw(const RecordInfo& info, const RecordReadSettings& s, const RecordSink& sink) {
  const std::vector<int> layout = raw_layout(s, info.path);
  const int cols = s.raw_columns;
  File f = open_file(info.path);
  const int64_t chunk = std::max<int64_t>(1, s.chunk_rows);
  std::vector<double> in(chunk * cols), rows(chunk * kRecordCols, NAN);
  TimestampCheck tc;
  tc.period_s = 1.0 / info.rate_hz;
  tc.gap_factor = s.gap_factor;
  int64_t row = 0;
  while (row < info.rows) {
    const int64_t want = std::min<int64_t>(chunk, info.rows - row);
    const size_t got = std::fread(in.data(), sizeof(double) * cols, want, f.get());
    if (static_cast<int64_t>(got) != want) {
      throw std::runtime_error("'" + info.path + "': read failed at row " + std::to_string(row + got));
    }
    for (int64_t r = 0; r < want; ++r) {
      const double* src = in.data() + r * cols;
      double* out = rows.data() + r * kRecordCols;
      for (int c = 0; c < cols; ++c) {
        const int dst = layout[c];
        if (dst < 0) continue;
        const double v = src[c];
        if (!std::isfinite(v)) {
          throw std::runtime_error("'" + info.path + "': row " + std::to_string(row + r + 1) + ", column " +
                                   std::to_string(c + 1) + " (" + record_column_name(dst) + ") is " +
                                   (std::isnan(v) ? "NaN" : "infinite"));
        }
        out[dst] = v;
      }
      if (info.present[kColTime]) {
        check_timestamp(tc, out[kColTime], "'" + info.path + "': row " + std::to_string(row + r + 1));
      }
    }
    sink(rows.data(), want, row);
    row += want;
  }
  return row;
}

}  // namespace forearm

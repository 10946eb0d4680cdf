#include "records/imu_record_files.hpp"

#include "common/lcm_log_magic.hpp"
#include "common/text.hpp"

#include <charconv>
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
      o << "'" << info.path << "': --rate " << s.rate_hz << " Hz disagrees with the timestamps ("
        << from_t << " Hz); leave --rate out to use the timestamps";
      throw std::runtime_error(o.str());
    }
    info.rate_hz = from_t;
  } else {
    if (!(s.rate_hz > 0)) {
      throw std::runtime_error("'" + info.path +
                               "' has no time column: give the sample rate (--rate HZ)");
    }
    info.rate_hz = s.rate_hz;
  }
}

std::vector<int> raw_layout(const RecordReadSettings& s, const std::string& path) {
  std::vector<std::string> names = s.raw_names;
  if (s.raw_columns < 1)
    throw std::runtime_error("'" + path + "': raw float64 input needs --columns N");
  if (names.empty()) {
    if (s.raw_columns == 6)
      names = {"ax", "ay", "az", "gx", "gy", "gz"};
    else if (s.raw_columns == 7)
      names = {"t", "ax", "ay", "az", "gx", "gy", "gz"};
    else if (s.raw_columns == 8)
      names = {"t", "ax", "ay", "az", "gx", "gy", "gz", "temp_c"};
    else {
      throw std::runtime_error(
          "'" + path + "': " + std::to_string(s.raw_columns) +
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
  } known[] = {{"t", kColTime},
               {"t_s", kColTime},
               {"time_s", kColTime},
               {"ax", kColAx},
               {"ay", kColAy},
               {"az", kColAz},
               {"ax_m_s2", kColAx},
               {"ay_m_s2", kColAy},
               {"az_m_s2", kColAz},
               {"gx", kColGx},
               {"gy", kColGy},
               {"gz", kColGz},
               {"gx_rad_s", kColGx},
               {"gy_rad_s", kColGy},
               {"gz_rad_s", kColGz},
               {"temp_c", kColTemp},
               {"temperature_c", kColTemp},
               {"temperature", kColTemp},
               {"temp", kColTemp}};
  for (const auto& k : known) {
    if (n == k.name) return k.col;
  }
  throw std::invalid_argument(
      where + ": unknown column '" + n +
      "' (known: t, ax, ay, az, gx, gy, gz, temp_c; also t_s, ax_m_s2, gx_rad_s, "
      "temp, temperature_c; '-' skips a raw column)");
}

RecordFormat detect_record_format(const std::string& path) {
  if (ends_with(path, ".csv")) return RecordFormat::kCsv;
  if (ends_with(path, ".f64") || ends_with(path, ".bin")) return RecordFormat::kRawF64;
  if (ends_with(path, ".xdf")) return RecordFormat::kXdf;  // the reader says so if it is not
  if (ends_with(path, ".xdfz") || ends_with(path, ".xdf.gz")) {
    throw std::runtime_error(
        "'" + path + "': a compressed XDF file: decompress it first (zcat FILE > FILE.xdf)");
  }
  File f = open_file(path);
  unsigned char magic[4] = {};
  const size_t got = std::fread(magic, 1, 4, f.get());
  if (starts_with_lcm_log_magic(magic, got)) return RecordFormat::kLcmLog;
  if (std::memcmp(magic, "XDF:", 4) == 0) return RecordFormat::kXdf;
  throw std::runtime_error(
      "'" + path +
      "': not a .csv, a .f64/.bin raw float64 file, an lcm-logger log nor an XDF file (no "
      "LCM log or XDF magic at the start)");
}

namespace {

bool is_comment_or_blank(const std::string& line) {
  const size_t a = line.find_first_not_of(" \t\r");
  return a == std::string::npos || line[a] == '#';
}

bool is_comment(const std::string& line) {
  const size_t a = line.find_first_not_of(" \t\r");
  return a != std::string::npos && line[a] == '#';
}

// The header: the first line that is not a comment (nor blank). Returns its line number.
int64_t read_header(std::FILE* f, const std::string& path, std::string& header) {
  int64_t line_no = 0;
  while (read_line(f, header)) {
    ++line_no;
    if (!is_comment_or_blank(header)) return line_no;
  }
  throw std::runtime_error(path + ":" + std::to_string(line_no + 1) +
                           ": no header line, expected column names such as t,ax,ay,az,gx,gy,gz");
}

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> names;
  std::stringstream h(header);
  std::string name;
  while (std::getline(h, name, ',')) names.push_back(trim(name));
  return names;
}

}  // namespace

RecordInfo probe_csv(const std::string& path, const RecordReadSettings& s) {
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kCsv;
  File f = open_file(path);
  std::string line;
  const int64_t header_line = read_header(f.get(), path, line);
  const std::string here = path + ":" + std::to_string(header_line);
  const std::vector<std::string> names = split_header(line);
  int t_index = -1;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string col = "column " + std::to_string(i + 1);
    const int c = parse_record_column(names[i], here + ": " + col);
    if (c < 0) throw std::runtime_error(here + ": " + col + ": '-' is for raw files only");
    if (info.present[c])
      throw std::runtime_error(here + ": column '" + names[i] + "' appears twice");
    info.present[c] = true;
    if (c == kColTime) t_index = int(i);
  }
  // Times of the first rows for the rate; the rest only counted (comments included: an upper
  // bound is all the probe promises).
  std::vector<double> times;
  int64_t lines = 0;
  while (times.size() < 2000 && read_line(f.get(), line)) {
    if (is_comment_or_blank(line)) continue;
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

struct CsvRecordStream::State {
  File file;
  std::vector<int> layout;
  std::vector<std::string> names;
  TimestampCheck tc;
  int64_t line_no = 0;
  bool done = false;
};

CsvRecordStream::CsvRecordStream(const RecordInfo& info, const RecordReadSettings& s)
    : info_(info), state_(std::make_unique<State>()) {
  State& st = *state_;
  st.file = open_file(info.path);
  std::string line;
  st.line_no = read_header(st.file.get(), info.path, line);
  st.names = split_header(line);
  for (const auto& n : st.names)
    st.layout.push_back(parse_record_column(n, info.path + ":" + std::to_string(st.line_no)));
  st.tc.period_s = 1.0 / info.rate_hz;
  st.tc.gap_factor = s.gap_factor;
  st.tc.reject_gaps = s.reject_gaps;
}

CsvRecordStream::~CsvRecordStream() = default;

int64_t CsvRecordStream::line() const { return state_->line_no; }

int64_t CsvRecordStream::read(double* rows, int64_t max_rows) {
  State& st = *state_;
  const std::string& path = info_.path;
  int64_t n = 0;
  std::string line;
  while (n < max_rows && !st.done && read_line(st.file.get(), line)) {
    ++st.line_no;
    if (is_comment(line)) continue;
    if (trim(line).empty()) {
      // Blank lines (and comments) only at the very end.
      std::string rest;
      while (read_line(st.file.get(), rest)) {
        ++st.line_no;
        if (!is_comment_or_blank(rest)) {
          throw std::runtime_error(path + ":" + std::to_string(st.line_no) +
                                   ": data after a blank line");
        }
      }
      st.done = true;
      break;
    }
    const std::string here = path + ":" + std::to_string(st.line_no);
    double* out = rows + n * kRecordCols;
    for (int c = 0; c < kRecordCols; ++c) out[c] = NAN;
    const char* p = line.c_str();
    const size_t fields = st.layout.size();
    for (size_t i = 0; i < fields; ++i) {
      auto bad = [&](const std::string& why) {
        return std::runtime_error(here + ": field '" + st.names[i] + "' " + why);
      };
      while (*p == ' ' || *p == '\t') ++p;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p) {
        if (*p == ',' || *p == '\0') throw bad("is empty, expected a number");
        throw bad("is not a number: '" + std::string(p, std::strcspn(p, ",")) + "'");
      }
      if (std::isnan(v)) throw bad("is NaN, expected a finite number");
      if (!std::isfinite(v)) throw bad("is infinite, expected a finite number");
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (i + 1 < fields) {
        if (*p != ',') {
          if (*p == '\0') {
            throw std::runtime_error(here + ": " + std::to_string(i + 1) + " fields, expected " +
                                     std::to_string(fields) + " as in the header");
          }
          throw bad("is not a number: has '" + std::string(p, std::strcspn(p, ",")) + "' after it");
        }
        ++p;
      } else if (*p != '\0') {
        if (*p == ',') {
          throw std::runtime_error(here + ": more fields than the " + std::to_string(fields) +
                                   " of the header");
        }
        throw bad("is not a number: has '" + std::string(p) + "' after it");
      }
      out[st.layout[i]] = v;
    }
    if (info_.present[kColTime]) check_timestamp(st.tc, out[kColTime], here);
    ++n;
  }
  return n;
}

int64_t stream_csv(const RecordInfo& info, const RecordReadSettings& s, const RecordSink& sink) {
  CsvRecordStream stream(info, s);
  const int64_t chunk = std::max<int64_t>(1, s.chunk_rows);
  std::vector<double> rows(chunk * kRecordCols, NAN);
  int64_t row = 0;
  while (const int64_t n = stream.read(rows.data(), chunk)) {
    sink(rows.data(), n, row);
    row += n;
  }
  return row;
}

CsvRecordWriter::CsvRecordWriter(const std::string& path, bool with_temperature,
                                 const std::vector<std::string>& comments)
    : path_(path), with_temperature_(with_temperature) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  for (const auto& c : comments) std::fprintf(file_, "# %s\n", c.c_str());
  std::fputs(with_temperature ? "t,ax,ay,az,gx,gy,gz,temp_c\n" : "t,ax,ay,az,gx,gy,gz\n", file_);
}

CsvRecordWriter::~CsvRecordWriter() {
  if (file_) std::fclose(file_);
}

void CsvRecordWriter::write(const double* row) {
  char line[kRecordCols * 32];
  char* p = line;
  char* const end = line + sizeof line;
  const int last = with_temperature_ ? kColTemp : kColGz;
  for (int c = 0; c <= last; ++c) {
    if (c > 0) *p++ = ',';
    p = std::to_chars(p, end, row[c]).ptr;  // shortest round-trip form
  }
  *p++ = '\n';
  std::fwrite(line, 1, size_t(p - line), file_);
  ++rows_;
}

void CsvRecordWriter::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (failed || rc != 0)
    throw std::runtime_error("writing '" + path_ + "' failed: " + std::strerror(errno));
}

RecordInfo probe_raw(const std::string& path, const RecordReadSettings& s) {
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kRawF64;
  const std::vector<int> layout = raw_layout(s, path);
  for (int c : layout) {
    if (c >= 0) {
      if (info.present[c])
        throw std::runtime_error("--names: column '" + std::string(record_column_name(c)) +
                                 "' twice");
      info.present[c] = true;
    }
  }
  File f = open_file(path);
  std::fseek(f.get(), 0, SEEK_END);
  const long long bytes = std::ftell(f.get());
  const long long row_bytes = 8LL * s.raw_columns;
  if (bytes % row_bytes != 0) {
    throw std::runtime_error("'" + path + "': " + std::to_string(bytes) +
                             " bytes is not a whole number of rows of " +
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
  tc.reject_gaps = s.reject_gaps;
  int64_t row = 0;
  while (row < info.rows) {
    const int64_t want = std::min<int64_t>(chunk, info.rows - row);
    const size_t got = std::fread(in.data(), sizeof(double) * cols, want, f.get());
    if (static_cast<int64_t>(got) != want) {
      throw std::runtime_error("'" + info.path + "': read failed at row " +
                               std::to_string(row + got));
    }
    for (int64_t r = 0; r < want; ++r) {
      const double* src = in.data() + r * cols;
      double* out = rows.data() + r * kRecordCols;
      for (int c = 0; c < cols; ++c) {
        const int dst = layout[c];
        if (dst < 0) continue;
        const double v = src[c];
        if (!std::isfinite(v)) {
          throw std::runtime_error("'" + info.path + "': row " + std::to_string(row + r + 1) +
                                   ", column " + std::to_string(c + 1) + " (" +
                                   record_column_name(dst) + ") is " +
                                   (std::isnan(v) ? "NaN" : "infinite"));
        }
        out[dst] = v;
      }
      if (info.present[kColTime]) {
        check_timestamp(tc, out[kColTime],
                        "'" + info.path + "': row " + std::to_string(row + r + 1));
      }
    }
    sink(rows.data(), want, row);
    row += want;
  }
  return row;
}

}  // namespace forearm

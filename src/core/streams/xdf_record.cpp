#include "streams/xdf_record.hpp"

#include "common/text.hpp"
#include "streams/device_profiles.hpp"
#include "streams/stream_layout.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace forearm {

namespace {

std::string list_streams(const std::vector<const XdfStream*>& streams) {
  std::string out;
  for (const XdfStream* s : streams) out += (out.empty() ? "" : "; ") + s->describe();
  return out.empty() ? std::string("no streams") : out;
}

constexpr const char* kPickHint =
    "pick one with --xdf-stream name=NAME (or type=, source_id=, id=)";

// The stream, its layout and its rate: what the probe finds and the stream needs again.
struct Opened {
  XdfFile file;
  const XdfStream* stream = nullptr;
  ImuLayout layout;
};

Opened open_imu(const std::string& path, const XdfStreamSettings& s) {
  Opened o;
  o.file = probe_xdf(path);
  o.stream = &select_xdf_stream(o.file, s.stream);
  const XdfStream& st = *o.stream;
  const std::string what = "'" + path + "': stream " + st.describe();
  if (st.format == XdfFormat::kString)
    throw std::runtime_error(what + " holds strings (markers), not IMU samples; " + kPickHint);
  std::optional<ImuProfile> profile;
  if (!s.device_profile.empty()) {
    const DeviceProfile p = find_device_profile(s.device_profile);
    if (!p.imu)
      throw std::runtime_error(s.device_profile +
                               ": imu: the device profile has no \"imu\" section");
    profile = p.imu;
  }
  StreamShape shape;
  shape.name = st.name;
  shape.channel_count = st.channel_count;
  for (const auto& c : st.channels) shape.channels.push_back({c.label, c.unit});
  try {
    o.layout = imu_layout(shape, profile ? &*profile : nullptr);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("'" + path + "': " + e.what() +
                             (profile ? "" : " (--device-profile FILE)"));
  }
  return o;
}

}  // namespace

bool is_xdf_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char magic[4] = {};
  const bool yes = std::fread(magic, 1, 4, f) == 4 && std::memcmp(magic, "XDF:", 4) == 0;
  std::fclose(f);
  return yes;
}

const XdfStream& select_xdf_stream(const XdfFile& file, const std::string& selection) {
  std::string key = "type", value = "IMU";
  if (!selection.empty()) {
    const size_t eq = selection.find('=');
    key = eq == std::string::npos ? "" : to_lower(selection.substr(0, eq));
    value = eq == std::string::npos ? "" : selection.substr(eq + 1);
    if ((key != "name" && key != "type" && key != "source_id" && key != "id") || value.empty()) {
      throw std::invalid_argument(
          "--xdf-stream '" + selection +
          "': expected name=NAME, type=TYPE, source_id=ID or id=N (the stream id in the file)");
    }
  }
  std::vector<const XdfStream*> all, match;
  for (const auto& s : file.streams) {
    all.push_back(&s);
    const std::string have = key == "name"        ? s.name
                             : key == "type"      ? s.type
                             : key == "source_id" ? s.source_id
                                                  : std::to_string(s.id);
    if (to_lower(have) == to_lower(value)) match.push_back(&s);
  }
  const std::string criterion = key + "=" + value + (selection.empty() ? " (the default)" : "");
  if (match.empty()) {
    throw std::runtime_error("'" + file.path + "': no stream matches " + criterion +
                             "; the file has " + list_streams(all) + "; " + kPickHint);
  }
  if (match.size() > 1) {
    throw std::runtime_error("'" + file.path + "': " + std::to_string(match.size()) +
                             " streams match " + criterion + ": " + list_streams(match) + "; " +
                             kPickHint);
  }
  return *match.front();
}

struct XdfRecordStream::State {
  Opened opened;
  std::unique_ptr<XdfSampleReader> reader;
  XdfSamples samples;
  size_t at = 0;  // next sample of `samples`
  TimestampCheck tc;
  int64_t row = 0;
};

XdfRecordStream::XdfRecordStream(const RecordInfo& info, const RecordReadSettings& s,
                                 const XdfStreamSettings& xdf)
    : state_(std::make_unique<State>()) {
  State& st = *state_;
  st.opened = open_imu(info.path, xdf);
  st.reader = std::make_unique<XdfSampleReader>(st.opened.file, st.opened.stream->id);
  st.tc.period_s = info.rate_hz > 0 ? 1.0 / info.rate_hz : 0.0;
  st.tc.gap_factor = s.gap_factor;
  st.tc.reject_gaps = s.reject_gaps;
}

XdfRecordStream::~XdfRecordStream() = default;

const XdfStream& XdfRecordStream::stream() const { return *state_->opened.stream; }

int64_t XdfRecordStream::read(double* rows, int64_t max_rows) {
  State& st = *state_;
  const XdfStream& stream = *st.opened.stream;
  const ImuLayout& layout = st.opened.layout;
  const size_t nch = size_t(stream.channel_count);
  int64_t n = 0;
  while (n < max_rows) {
    if (st.at == st.samples.t_s.size()) {
      st.samples.clear();
      st.at = 0;
      if (st.reader->read(st.samples, 1024) == 0) break;
    }
    const double* values = st.samples.values.data() + st.at * nch;
    const double t = st.samples.t_s[st.at];
    ++st.at;
    const ImuSample x = imu_sample(layout, values);
    double* r = rows + n * kRecordCols;
    r[kColTime] = t;
    for (int k = 0; k < 3; ++k) {
      r[kColAx + k] = x.accel_m_s2[k];
      r[kColGx + k] = x.gyro_rad_s[k];
    }
    r[kColTemp] = layout.temperature >= 0 ? x.temperature_c : NAN;
    // The place is spelled out only for a message.
    const auto where = [&] {
      return st.reader->where() + ", sample " + std::to_string(st.row + 1) + " of the stream";
    };
    for (int c = kColAx; c <= (layout.temperature >= 0 ? kColTemp : kColGz); ++c) {
      if (!std::isfinite(r[c])) {
        throw std::runtime_error(where() + ": " + record_column_name(c) + " is " +
                                 (std::isnan(r[c]) ? "NaN" : "infinite"));
      }
    }
    try {
      check_timestamp(st.tc, t, "");
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where() + e.what());
    }
    ++st.row;
    ++n;
  }
  return n;
}

RecordInfo probe_xdf_record(const std::string& path, const RecordReadSettings& s,
                            const XdfStreamSettings& xdf) {
  const Opened o = open_imu(path, xdf);
  const XdfStream& st = *o.stream;
  RecordInfo info;
  info.path = path;
  info.format = RecordFormat::kXdf;
  info.rows = st.samples;
  // LSL's source_id is the device's serial where the device has one: the calibration's key.
  info.device_id = st.source_id.empty() ? "xdf:" + st.name : st.source_id;
  for (int c = kColTime; c <= kColGz; ++c) info.present[c] = true;
  info.present[kColTemp] = o.layout.temperature >= 0;
  if (st.samples < 2) {
    throw std::runtime_error("'" + path + "': stream " + st.describe() +
                             " has fewer than 2 samples");
  }
  XdfSampleReader reader(o.file, st.id);
  XdfSamples first;
  while (first.t_s.size() < 2000 && reader.read(first, 2000 - int64_t(first.t_s.size())) > 0) {}
  const std::string what = "'" + path + "' stream '" + st.name + "'";
  const double from_t = rate_from_timestamps(first.t_s, what);
  if (s.rate_hz > 0 && std::fabs(from_t - s.rate_hz) > 0.01 * s.rate_hz) {
    std::ostringstream m;
    m << what << ": --rate " << s.rate_hz << " Hz disagrees with the timestamps (" << from_t
      << " Hz)";
    throw std::runtime_error(m.str());
  }
  info.rate_hz = from_t;
  return info;
}

int64_t stream_xdf_record(const RecordInfo& info, const RecordReadSettings& s,
                          const XdfStreamSettings& xdf, const RecordSink& sink) {
  XdfRecordStream stream(info, s, xdf);
  const int64_t chunk = std::max<int64_t>(1, s.chunk_rows);
  std::vector<double> rows(size_t(chunk) * kRecordCols, NAN);
  int64_t total = 0, got;
  while ((got = stream.read(rows.data(), chunk)) > 0) {
    sink(rows.data(), got, total);
    total += got;
  }
  return total;
}

}  // namespace forearm

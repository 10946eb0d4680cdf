#include "lsl/lsl.hpp"

#include "lsl/lsl_c_api.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

namespace forearm::lsl {
namespace {

lsl_channel_format_t to_lsl(ChannelFormat f) {
  switch (f) {
    case ChannelFormat::kFloat32:
      return cft_float32;
    case ChannelFormat::kDouble64:
      return cft_double64;
    case ChannelFormat::kString:
      return cft_string;
    case ChannelFormat::kInt32:
      return cft_int32;
    case ChannelFormat::kInt16:
      return cft_int16;
    case ChannelFormat::kInt8:
      return cft_int8;
    case ChannelFormat::kInt64:
      return cft_int64;
    case ChannelFormat::kUndefined:
      break;
  }
  return cft_undefined;
}

ChannelFormat from_lsl(lsl_channel_format_t f) {
  switch (f) {
    case cft_float32:
      return ChannelFormat::kFloat32;
    case cft_double64:
      return ChannelFormat::kDouble64;
    case cft_string:
      return ChannelFormat::kString;
    case cft_int32:
      return ChannelFormat::kInt32;
    case cft_int16:
      return ChannelFormat::kInt16;
    case cft_int8:
      return ChannelFormat::kInt8;
    case cft_int64:
      return ChannelFormat::kInt64;
    default:
      return ChannelFormat::kUndefined;
  }
}

std::string text(const char* s) { return s ? std::string(s) : std::string(); }

[[noreturn]] void fail(const std::string& what) {
  const char* why = lsl_last_error();
  throw std::runtime_error("liblsl: " + what +
                           (why && *why ? std::string(": ") + why : std::string()));
}

std::vector<StreamInfo> take(lsl_streaminfo* buf, int32_t n) {
  std::vector<StreamInfo> out;
  for (int32_t i = 0; i < n; ++i) out.emplace_back(buf[i]);
  return out;
}

double realtime_s() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

std::string to_string(ChannelFormat f) {
  switch (f) {
    case ChannelFormat::kFloat32:
      return "float32";
    case ChannelFormat::kDouble64:
      return "double64";
    case ChannelFormat::kString:
      return "string";
    case ChannelFormat::kInt32:
      return "int32";
    case ChannelFormat::kInt16:
      return "int16";
    case ChannelFormat::kInt8:
      return "int8";
    case ChannelFormat::kInt64:
      return "int64";
    case ChannelFormat::kUndefined:
      break;
  }
  return "undefined";
}

void StreamInfo::Deleter::operator()(lsl_streaminfo_struct_* p) const {
  if (p) lsl_destroy_streaminfo(p);
}

StreamInfo::StreamInfo(lsl_streaminfo_struct_* handle) : handle_(handle) {
  if (!handle) fail("no stream info");
}
StreamInfo::StreamInfo(const StreamInfo& other) : handle_(lsl_copy_streaminfo(other.handle())) {}
StreamInfo& StreamInfo::operator=(const StreamInfo& other) {
  if (this != &other) handle_.reset(lsl_copy_streaminfo(other.handle()));
  return *this;
}
StreamInfo::~StreamInfo() = default;

StreamDescription StreamInfo::describe() const {
  lsl_streaminfo h = handle();
  StreamDescription d;
  d.name = text(lsl_get_name(h));
  d.type = text(lsl_get_type(h));
  d.source_id = text(lsl_get_source_id(h));
  d.uid = text(lsl_get_uid(h));
  d.hostname = text(lsl_get_hostname(h));
  d.channel_count = lsl_get_channel_count(h);
  d.nominal_rate_hz = lsl_get_nominal_srate(h);
  d.format = from_lsl(lsl_get_channel_format(h));
  lsl_xml_ptr channels = lsl_child(lsl_get_desc(h), "channels");
  if (!lsl_empty(channels)) {
    for (lsl_xml_ptr c = lsl_child(channels, "channel"); !lsl_empty(c);
         c = lsl_next_sibling_n(c, "channel")) {
      d.channels.push_back({text(lsl_child_value_n(c, "label")), text(lsl_child_value_n(c, "unit")),
                            text(lsl_child_value_n(c, "type"))});
    }
  }
  return d;
}

std::vector<StreamInfo> resolve(const std::string& predicate, double timeout_s, int minimum) {
  lsl_streaminfo buf[64];
  const int32_t n = lsl_resolve_bypred(buf, 64, predicate.c_str(), minimum, timeout_s);
  if (n < 0)
    fail("cannot resolve '" + predicate + "' (is it an XPath 1.0 predicate such as type='IMU'?)");
  return take(buf, n);
}

std::vector<StreamInfo> resolve_all(double wait_s) {
  lsl_streaminfo buf[256];
  const int32_t n = lsl_resolve_all(buf, 256, wait_s);
  if (n < 0) fail("cannot list the streams");
  return take(buf, n);
}

double local_clock() { return lsl_local_clock(); }

double epoch_minus_local_clock_s() {
  // The smallest bracket of three readings is the best estimate (a preemption only widens it).
  double best_width = INFINITY, offset = 0.0;
  for (int i = 0; i < 16; ++i) {
    const double a = lsl_local_clock();
    const double wall = realtime_s();
    const double b = lsl_local_clock();
    if (b - a < best_width) {
      best_width = b - a;
      offset = wall - 0.5 * (a + b);
    }
  }
  return offset;
}

std::string library_info() { return text(lsl_library_info()); }
int library_version() { return lsl_library_version(); }

Inlet::Inlet(const StreamInfo& info, double max_buffer_s, bool recover)
    : handle_(
          lsl_create_inlet(info.handle(), int32_t(std::ceil(max_buffer_s)), 0, recover ? 1 : 0)),
      channels_(lsl_get_channel_count(info.handle())) {
  if (!handle_) fail("cannot open an inlet");
}

Inlet::~Inlet() {
  if (handle_) lsl_destroy_inlet(handle_);
}

StreamInfo Inlet::full_info(double timeout_s) {
  int32_t ec = 0;
  lsl_streaminfo info = lsl_get_fullinfo(handle_, timeout_s, &ec);
  if (ec != 0 || !info)
    fail(ec == lsl_lost_error ? "stream lost while reading its info" : "no stream info in time");
  return StreamInfo(info);
}

void Inlet::open(double timeout_s) {
  int32_t ec = 0;
  lsl_open_stream(handle_, timeout_s, &ec);
  if (ec != 0)
    fail(ec == lsl_lost_error ? "stream lost while opening" : "stream did not open in time");
}

double Inlet::time_correction(double timeout_s, double* uncertainty_s) {
  int32_t ec = 0;
  double remote = 0.0, uncertainty = 0.0;
  const double c = lsl_time_correction_ex(handle_, &remote, &uncertainty, timeout_s, &ec);
  if (ec != 0)
    fail(ec == lsl_lost_error ? "stream lost while measuring the time correction"
                              : "no time correction in time");
  if (uncertainty_s) *uncertainty_s = uncertainty;
  return c;
}

PullStatus Inlet::pull_chunk(std::vector<double>& values, std::vector<double>& timestamps,
                             double timeout_s) {
  constexpr size_t kSamples = 1024;
  const size_t channels = size_t(std::max(channels_, 1));
  data_buf_.resize(kSamples * channels);
  stamp_buf_.resize(kSamples);
  int32_t ec = 0;
  // Wait for the first sample alone: lsl_pull_chunk_d with a timeout waits until its whole buffer
  // is full, which would hold every sample back by up to the timeout.
  if (timeout_s > 0.0) {
    const double t =
        lsl_pull_sample_d(handle_, data_buf_.data(), int32_t(channels_), timeout_s, &ec);
    if (ec == lsl_lost_error) return PullStatus::kLost;
    if (ec != 0) fail("cannot read the stream");
    if (t == 0.0) return PullStatus::kOk;  // nothing in time
    values.insert(values.end(), data_buf_.begin(), data_buf_.begin() + long(channels_));
    timestamps.push_back(t);
  }
  const unsigned long n = lsl_pull_chunk_d(handle_, data_buf_.data(), stamp_buf_.data(),
                                           data_buf_.size(), stamp_buf_.size(), 0.0, &ec);
  const size_t samples = channels_ > 0 ? n / size_t(channels_) : 0;
  values.insert(values.end(), data_buf_.begin(),
                data_buf_.begin() + long(samples * size_t(channels_)));
  timestamps.insert(timestamps.end(), stamp_buf_.begin(), stamp_buf_.begin() + long(samples));
  if (ec == lsl_lost_error) return PullStatus::kLost;
  if (ec != 0) fail("cannot read the stream");
  return PullStatus::kOk;
}

bool Inlet::pull_string(std::vector<std::string>& sample, double& timestamp, double timeout_s,
                        PullStatus& status) {
  std::vector<char*> buf(size_t(std::max(channels_, 1)), nullptr);
  int32_t ec = 0;
  timestamp = lsl_pull_sample_str(handle_, buf.data(), int32_t(buf.size()), timeout_s, &ec);
  status = ec == lsl_lost_error ? PullStatus::kLost : PullStatus::kOk;
  if (ec != 0 && ec != lsl_lost_error) fail("cannot read the marker stream");
  if (timestamp == 0.0) return false;
  sample.clear();
  for (char* s : buf) {
    sample.push_back(text(s));
    if (s) lsl_destroy_string(s);
  }
  return true;
}

Outlet::Outlet(const OutletSpec& spec, int chunk_size, int max_buffered_s)
    : channels_(int(spec.channels.size())) {
  lsl_streaminfo info =
      lsl_create_streaminfo(spec.name.c_str(), spec.type.c_str(), int32_t(channels_),
                            spec.nominal_rate_hz, to_lsl(spec.format), spec.source_id.c_str());
  if (!info) fail("cannot describe stream '" + spec.name + "'");
  StreamInfo owned(info);
  lsl_xml_ptr desc = lsl_get_desc(info);
  lsl_xml_ptr channels = lsl_append_child(desc, "channels");
  for (const ChannelInfo& c : spec.channels) {
    lsl_xml_ptr ch = lsl_append_child(channels, "channel");
    lsl_append_child_value(ch, "label", c.label.c_str());
    if (!c.unit.empty()) lsl_append_child_value(ch, "unit", c.unit.c_str());
    if (!c.type.empty()) lsl_append_child_value(ch, "type", c.type.c_str());
  }
  if (!spec.manufacturer.empty()) {
    lsl_append_child_value(lsl_append_child(desc, "acquisition"), "manufacturer",
                           spec.manufacturer.c_str());
  }
  handle_ = lsl_create_outlet(info, chunk_size, max_buffered_s);
  if (!handle_) fail("cannot open outlet '" + spec.name + "'");
}

Outlet::~Outlet() {
  if (handle_) lsl_destroy_outlet(handle_);
}

void Outlet::push(const double* sample, double timestamp, bool pushthrough) {
  if (lsl_push_sample_dtp(handle_, sample, timestamp, pushthrough ? 1 : 0) != 0)
    fail("cannot push a sample");
}

void Outlet::push_chunk(const double* samples, const double* timestamps, size_t n,
                        bool pushthrough) {
  if (n == 0) return;
  if (lsl_push_chunk_dtnp(handle_, samples, (unsigned long)(n * size_t(channels_)), timestamps,
                          pushthrough ? 1 : 0) != 0) {
    fail("cannot push a chunk");
  }
}

void Outlet::push_strings(const std::vector<std::string>& sample, double timestamp) {
  std::vector<const char*> p;
  for (const std::string& s : sample) p.push_back(s.c_str());
  if (int(p.size()) != channels_)
    throw std::invalid_argument("push_strings: sample size differs from the channel count");
  if (lsl_push_sample_strtp(handle_, p.data(), timestamp, 1) != 0) fail("cannot push a marker");
}

bool Outlet::wait_for_consumers(double timeout_s) {
  return lsl_wait_for_consumers(handle_, timeout_s) != 0;
}
bool Outlet::has_consumers() { return lsl_have_consumers(handle_) != 0; }

}  // namespace forearm::lsl

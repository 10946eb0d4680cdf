#pragma once
// A small C++ face on liblsl (the Lab Streaming Layer library every LSL app and LabRecorder use):
// owning handles for stream infos, inlets and outlets, resolving by predicate, the channel
// metadata of a stream (desc/channels/channel: label, unit, type, as the XDF meta-data
// conventions name them), and the mapping of LSL's clock to the bus's.
//
// Errors are exceptions (std::runtime_error) with liblsl's own words; "the stream was lost" is
// not an error but a state the caller is told about, because a source must survive it.
//
// Scope: liblsl's default discovery reaches the LAN. Tests and the demo run it with a config
// file (LSLAPICFG) that sets ResolveScope = machine; see docs/lsl.md.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct lsl_streaminfo_struct_;
struct lsl_inlet_struct_;
struct lsl_outlet_struct_;

namespace forearm::lsl {

enum class ChannelFormat {
  kUndefined,
  kFloat32,
  kDouble64,
  kString,
  kInt32,
  kInt16,
  kInt8,
  kInt64
};
std::string to_string(ChannelFormat format);

struct ChannelInfo {
  std::string label;
  std::string unit;
  std::string type;
};

// What a stream says about itself (its stream info, with the extended description).
struct StreamDescription {
  std::string name, type, source_id, uid, hostname;
  int channel_count = 0;
  double nominal_rate_hz = 0.0;  // 0: irregular rate
  ChannelFormat format = ChannelFormat::kUndefined;
  std::vector<ChannelInfo> channels;  // empty when the stream has no desc/channels
};

// An owned lsl_streaminfo.
class StreamInfo {
 public:
  explicit StreamInfo(lsl_streaminfo_struct_* handle);  // takes ownership
  StreamInfo(const StreamInfo& other);
  StreamInfo& operator=(const StreamInfo& other);
  StreamInfo(StreamInfo&&) noexcept = default;
  StreamInfo& operator=(StreamInfo&&) noexcept = default;
  ~StreamInfo();

  lsl_streaminfo_struct_* handle() const { return handle_.get(); }
  StreamDescription describe() const;

 private:
  struct Deleter {
    void operator()(lsl_streaminfo_struct_* p) const;
  };
  std::unique_ptr<lsl_streaminfo_struct_, Deleter> handle_;
};

// The streams matching an XPath 1.0 predicate on the stream info (e.g. "type='IMU'",
// "name='ArmIMU' and hostname='lab1'"); waits up to timeout_s for at least `minimum` of them.
// Throws on a malformed predicate.
std::vector<StreamInfo> resolve(const std::string& predicate, double timeout_s, int minimum = 1);
// Every stream visible within wait_s.
std::vector<StreamInfo> resolve_all(double wait_s);

// LSL's clock (lsl_local_clock(): the monotonic clock, in seconds).
double local_clock();
// Seconds to add to an LSL time of this host to get seconds since the epoch (the bus's utime
// convention): the wall clock minus LSL's clock, measured by bracketing one against the other.
double epoch_minus_local_clock_s();
std::string library_info();
int library_version();

enum class PullStatus { kOk, kLost };

// An inlet on a resolved stream. recover = false: the caller re-resolves after a loss, because
// liblsl's own recovery only finds an outlet with the same source_id.
class Inlet {
 public:
  Inlet(const StreamInfo& info, double max_buffer_s = 360.0, bool recover = false);
  ~Inlet();
  Inlet(const Inlet&) = delete;
  Inlet& operator=(const Inlet&) = delete;

  // The full info, with desc (channel metadata); throws on timeout.
  StreamInfo full_info(double timeout_s);
  void open(double timeout_s);
  // Seconds to add to the outlet's timestamps to get this host's LSL clock; throws on timeout.
  double time_correction(double timeout_s, double* uncertainty_s = nullptr);

  // Appends whole samples (channel_count values each, as double) and their timestamps; waits
  // up to timeout_s for the first. kLost when the outlet went away.
  PullStatus pull_chunk(std::vector<double>& values, std::vector<double>& timestamps,
                        double timeout_s);
  // One string-format sample (a marker); false when none arrived in time.
  bool pull_string(std::vector<std::string>& sample, double& timestamp, double timeout_s,
                   PullStatus& status);

  int channel_count() const { return channels_; }

 private:
  lsl_inlet_struct_* handle_ = nullptr;
  int channels_ = 0;
  std::vector<double> data_buf_, stamp_buf_;
};

// What an outlet announces.
struct OutletSpec {
  std::string name, type, source_id;
  double nominal_rate_hz = 0.0;
  ChannelFormat format = ChannelFormat::kDouble64;
  std::vector<ChannelInfo> channels;  // channel count = channels.size(); written to desc/channels
  std::string manufacturer;           // desc/acquisition/manufacturer, if set
};

class Outlet {
 public:
  explicit Outlet(const OutletSpec& spec, int chunk_size = 0, int max_buffered_s = 360);
  ~Outlet();
  Outlet(const Outlet&) = delete;
  Outlet& operator=(const Outlet&) = delete;

  void push(const double* sample, double timestamp, bool pushthrough = true);
  // n samples, channel-interleaved, one timestamp each.
  void push_chunk(const double* samples, const double* timestamps, size_t n,
                  bool pushthrough = true);
  void push_strings(const std::vector<std::string>& sample, double timestamp);
  bool wait_for_consumers(double timeout_s);
  bool has_consumers();
  int channel_count() const { return channels_; }

 private:
  lsl_outlet_struct_* handle_ = nullptr;
  int channels_ = 0;
};

}  // namespace forearm::lsl

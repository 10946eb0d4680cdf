#pragma once
// A reader of XDF 1.0 files (the format LabRecorder writes the Lab Streaming Layer's streams to;
// spec: github.com/sccn/xdf/wiki/Specifications), so that a lab's recordings are analysable with
// forearm's offline tools. It lives in streams/ beside the record readers
// (records/imu_record_files.hpp) because it is a plain file reader: no bus, no LSL, no devices; the
// IMU mapping on top of it is xdf_record.hpp.
//
// Two passes, so that a 12-hour record is never held whole:
//  - probe_xdf walks the chunks once, reading headers, footers and clock offsets and counting
//    samples (a Samples chunk is skipped by its length, not decoded);
//  - XdfSampleReader then decodes one stream's Samples chunks in order, a few samples at a time.
// Timestamps are as pyxdf's load_xdf gives them with its default clock synchronisation and
// without jitter removal (dejitter_timestamps=False): a sample without a timestamp gets the
// previous one plus 1/nominal_srate; then, per stream, t += a + b·t with (a, b) the robust
// (Huber, ADMM) linear fit of the stream's clock offsets over their collection times, the same
// fit pyxdf makes (one offset: a constant; none: no correction). Clock resets are handled as
// pyxdf's handle_clock_resets=True does: the offsets are split where their collection times go
// back or jump together with their values (pyxdf's default thresholds), one fit per segment,
// and each sample takes the segment whose end it is nearer than the next one's start. pyxdf's
// repair of a last corrupt offset (pylsl#67, needs a footer sample count below the samples
// recorded) is not done.
// Damage (a truncated or corrupt file) is a std::runtime_error naming the file, the chunk and
// the byte offset; unknown chunk tags are skipped, as the spec asks.

#include "streams/xdf_clock.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace forearm {

enum class XdfFormat { kFloat32, kDouble64, kInt8, kInt16, kInt32, kInt64, kString };
const char* xdf_format_name(XdfFormat f);

struct XdfChannel {
  std::string label, unit, type;
};

struct XdfStream {
  uint32_t id = 0;
  std::string name, type, source_id;
  int channel_count = 0;
  double nominal_srate = 0.0;  // 0: irregular
  XdfFormat format = XdfFormat::kDouble64;
  std::vector<XdfChannel> channels;  // desc/channels/channel, empty when the header has none
  std::vector<XdfClockOffset> clock_offsets;
  int64_t samples = 0;  // counted over the Samples chunks
  int64_t chunks = 0;
  bool footer = false;
  // t_recorder = t + (a + b·t), with (a, b) of the sample's clock segment (none: no correction).
  struct ClockSegment {
    double a = 0.0, b = 0.0;
    double end_time_s = 0.0;    // collection time of the segment's last offset
    double next_start_s = 0.0;  // of the next segment's first offset (unused for the last)
  };
  std::vector<ClockSegment> clock_segments;
  std::string describe() const;  // "id 2 'ArmIMU' (type IMU, 6 x float32, 100 Hz, 1200 samples)"
};

struct XdfFile {
  std::string path;
  int64_t size = 0;
  int64_t chunks = 0;
  std::vector<XdfStream> streams;  // in the order of their headers
  const XdfStream* find(uint32_t id) const;
};

// Throws std::runtime_error "'<path>': chunk N (<tag>) at byte B: …" for anything that is not
// XDF or is damaged, including a Samples chunk of a stream whose header has not come yet.
XdfFile probe_xdf(const std::string& path);

// "t_s": decoded, clock-corrected times; "values": channel_count per sample, numbers as double
// (string streams leave it empty and fill "strings").
struct XdfSamples {
  std::vector<double> t_s;
  std::vector<double> values;
  std::vector<std::string> strings;
  void clear() {
    t_s.clear();
    values.clear();
    strings.clear();
  }
};

class XdfSampleReader {
 public:
  // `file` from probe_xdf of the same path; `stream_id` one of its streams.
  XdfSampleReader(const XdfFile& file, uint32_t stream_id);
  ~XdfSampleReader();
  XdfSampleReader(const XdfSampleReader&) = delete;
  XdfSampleReader& operator=(const XdfSampleReader&) = delete;

  // Appends up to max_samples samples to `out`; returns how many, 0 at the end. Throws naming
  // the file, chunk and byte offset of a damaged Samples chunk.
  int64_t read(XdfSamples& out, int64_t max_samples);
  // "'x.xdf': chunk 17 at byte 5120" of the chunk the last sample came from, for messages.
  std::string where() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace forearm

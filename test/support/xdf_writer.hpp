#pragma once
// Writes XDF 1.0 files for the tests, following the spec (github.com/sccn/xdf/wiki/Specifications)
// as LabRecorder does: "XDF:", a FileHeader, StreamHeader chunks with the LSL stream info XML,
// Samples chunks (each sample with or without its 8-byte timestamp), ClockOffset, Boundary and
// StreamFooter chunks. Independent of forearm's reader (nothing is shared with src/core/streams/xdf_*),
// so that reading back what it wrote, and pyxdf reading it too, checks the reader.

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace forearm::test {

struct XdfStreamSpec {
  uint32_t id = 1;
  std::string name, type, source_id;
  std::string format = "float32";  // float32 double64 int8 int16 int32 int64 string
  int channels = 6;
  double srate = 100.0;  // 0: irregular
  std::vector<std::pair<std::string, std::string>>
      labels_units;  // desc/channels/channel; empty: none
};

class XdfWriter {
 public:
  explicit XdfWriter(const std::string& path);
  ~XdfWriter();

  // Bytes of the next length fields (chunk length, sample count, string length): 1, 4 or 8,
  // or 0 for the smallest that fits (as LabRecorder does).
  void set_length_bytes(int n) { length_bytes_ = n; }

  void stream_header(const XdfStreamSpec& spec);
  // Numeric samples of `spec`'s format: values row by row (spec.channels each); a sample carries
  // its timestamp when stamped[k] (a sample without one is read as the previous + 1/srate).
  void samples(const XdfStreamSpec& spec, const std::vector<double>& t,
               const std::vector<bool>& stamped, const std::vector<double>& values);
  void string_samples(const XdfStreamSpec& spec, const std::vector<double>& t,
                      const std::vector<std::string>& values);
  void clock_offset(uint32_t id, double collection_time_s, double offset_s);
  void boundary();
  void footer(uint32_t id, double first_t, double last_t, int64_t count);
  void raw_chunk(uint16_t tag, const std::string& content);  // e.g. an unknown tag

  // Byte offsets at which a chunk ends: a file cut there is still a whole XDF file.
  const std::vector<int64_t>& chunk_ends() const { return ends_; }
  void close();

 private:
  void chunk(uint16_t tag, const std::string& content);
  std::string varlen(uint64_t v) const;

  std::FILE* f_ = nullptr;
  int length_bytes_ = 0;
  int64_t pos_ = 0;
  std::vector<int64_t> ends_;
};

}  // namespace forearm::test

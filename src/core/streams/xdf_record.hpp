#pragma once
// An XDF file's IMU stream as the canonical record rows every offline tool reads
// (records/imu_record.hpp), so that LabRecorder files go through the same code as CSVs and LCM
// logs: the container is read by xdf_file.hpp, the channels are mapped by stream_layout.hpp
// (labels gx…az with units in the stream's desc/channels metadata, or a device profile).
// t = the sample's XDF timestamp, clock-corrected as xdf_file.hpp says (the recorder's LSL
// clock, s). Like the other readers: streamed chunk by chunk, non-finite values and timestamps
// that go back are errors naming the file and the chunk, and gaps are errors unless allowed.
//
// The stream is picked by XdfStreamSettings::stream: "name=ArmIMU", "type=IMU", "source_id=…" or
// "id=N" (values compared case-insensitively); empty picks the one stream of type IMU. None or
// several matching is an error listing the file's streams.

#include "records/imu_record_files.hpp"
#include "streams/xdf_file.hpp"

#include <memory>
#include <string>

namespace forearm {

// Which stream of an XDF file is the IMU (see the top), and a device profile (a name or a file)
// for a stream without channel metadata; the rest of the reading is RecordReadSettings'.
struct XdfStreamSettings {
  std::string stream;
  std::string device_profile;
};

// A file starting with "XDF:" (the extension does not matter).
bool is_xdf_file(const std::string& path);

// The stream `selection` names in `file`; throws std::runtime_error listing the streams when
// none or more than one match, std::invalid_argument for a selection that does not parse.
const XdfStream& select_xdf_stream(const XdfFile& file, const std::string& selection);

// Header, rate (from the first timestamps, checked against settings.rate_hz when given), the
// exact row count and the device id (the stream's source_id, else "xdf:" + its name), from one pass
// over the chunk headers and the first samples.
RecordInfo probe_xdf_record(const std::string& path, const RecordReadSettings& settings,
                            const XdfStreamSettings& xdf);
int64_t stream_xdf_record(const RecordInfo& info, const RecordReadSettings& settings,
                          const XdfStreamSettings& xdf, const RecordSink& sink);

// The same reader, pulled a few rows at a time (replay).
class XdfRecordStream {
 public:
  XdfRecordStream(const RecordInfo& info, const RecordReadSettings& settings,
                  const XdfStreamSettings& xdf);
  ~XdfRecordStream();
  XdfRecordStream(const XdfRecordStream&) = delete;
  XdfRecordStream& operator=(const XdfRecordStream&) = delete;

  // Up to max_rows rows of kRecordCols doubles; 0 at the end. Throws naming file and chunk.
  int64_t read(double* rows, int64_t max_rows);
  const XdfStream& stream() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace forearm

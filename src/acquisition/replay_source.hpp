#pragma once
// Replay of a recording as a SampleSource, so that a recorded session goes back onto the bus
// exactly as the device (or the simulator) produced it, for offline work on new control laws.
//  - an lcm-logger log (or forearm-record's, the same format): the imu_sample_t events of one
//    channel, with the IMU_TRUTH and EMG events beside it (same prefix) attached to the sample
//    of the same device time when the log has them;
//  - a CSV of t,ax,ay,az,gx,gy,gz[,temp_c] (s, m/s², rad/s, °C; header required; '#' comments;
//    the reader of records/imu_record_files.hpp, with gaps allowed). t becomes device_time_us,
//    the counter is the row index;
//  - an XDF file's IMU stream (LabRecorder; streams/xdf_record.hpp, with gaps allowed): the same,
//    with t the clock-corrected XDF timestamp.
// Device timestamps, counters and flags are kept; the node stamps utime and seq anew. Pacing
// follows the original device timestamps on the monotonic clock, from absolute deadlines (no
// cumulative drift), scaled by `speed`; speed 0 replays as fast as possible.
// A truncated or corrupt log replays what is intact; message() then says where it stopped.

#include "acquisition/sample_source.hpp"
#include "streams/xdf_record.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace forearm {

enum class ReplayFormat { kLcmLog, kCsv, kXdf };

// .csv → CSV; .xdf or a file starting with "XDF:" → XDF; a file starting with the LCM log magic
// → log; anything else is an error naming the file and what was expected.
ReplayFormat detect_replay_format(const std::string& path);

// A recording read in order, one reading at a time; ReplaySource paces it.
class ReplayReader {
 public:
  virtual ~ReplayReader() = default;
  virtual bool next(SourceReading& out) = 0;  // false at the end (or at damage)
  virtual std::string device_id() const = 0;
  virtual double rate_hz() const = 0;                // nominal, from the first device timestamps
  virtual std::string motion() const { return {}; }  // the simulator's motion name, if any
  // Empty while all is well; at the end of a damaged log, one line saying where it stopped.
  virtual std::string damage() const { return {}; }
  virtual std::string description() const = 0;  // "'x.lcmlog' channel IMU", for messages
};

// Throws std::runtime_error naming the file: unreadable, no events on `imu_channel` (the
// message lists the IMU-like channels the log does have), a bad CSV line (file:line, field).
// The CSV is checked whole before the first sample is replayed, so a bad line never leaves a
// half-replayed session behind.
std::unique_ptr<ReplayReader> open_log_replay(const std::string& path,
                                              const std::string& imu_channel);
std::unique_ptr<ReplayReader> open_csv_replay(const std::string& path);
std::unique_ptr<ReplayReader> open_xdf_replay(const std::string& path,
                                              const XdfStreamSettings& xdf);
std::unique_ptr<ReplayReader> open_replay(const std::string& path, const std::string& imu_channel,
                                          const XdfStreamSettings& xdf = {});

class ReplaySource : public SampleSource {
 public:
  // speed: 1 real time, 2 twice as fast, 0 as fast as possible. The clock starts at the first
  // read().
  ReplaySource(std::unique_ptr<ReplayReader> reader, double speed);

  std::string kind() const override { return "replay"; }
  std::string device_id() const override { return reader_->device_id(); }
  double rate_hz() const override { return reader_->rate_hz(); }
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  std::string message() const override;
  int64_t device_gaps() const override { return gaps_; }
  int64_t late_wakeups() const override { return late_; }

  int64_t replayed() const { return replayed_; }
  // At the end: "replayed N IMU samples; the log ends in a damaged event after byte …", or
  // empty when the recording was whole.
  std::string warning() const;

 private:
  bool peek();

  std::unique_ptr<ReplayReader> reader_;
  double speed_;
  std::optional<SourceReading> next_;
  bool finished_ = false;
  int64_t start_ns_ = -1;
  int64_t t0_us_ = 0;  // device time that start_ns_ stands for
  int64_t last_t_us_ = 0;
  int64_t replayed_ = 0, gaps_ = 0, late_ = 0;
};

// Export of a log's IMU channel (or an XDF file's IMU stream, or a CSV, normalised) to the CSV that
// open_csv_replay reads: temp_c is written when every sample has a valid temperature. Returns the
// rows written and, in `damage`, where a damaged log stopped (empty when it was whole).
struct CsvExportReport {
  int64_t rows = 0;
  int64_t gaps = 0;
  std::string damage;
};
CsvExportReport export_replay_csv(const std::string& input, const std::string& imu_channel,
                                  const std::string& csv_path, const XdfStreamSettings& xdf = {});

}  // namespace forearm

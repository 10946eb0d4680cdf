#pragma once
// A board on a serial port (docs/serial_protocol.md) as a SampleSource, over any serial::Port.
//
// Two formats. Frames: the forearm board's binary link; at open the host asks for the device-info
// frame (the HID feature report's 64 bytes: ranges, rate, serial) and then turns every sample
// frame into SI samples by the HID rules (board_sample: counter, clock, gaps, restarts). CSV: a
// hobby board printing "t_us,gx,gy,gz,ax,ay,az" lines; the columns become samples through an
// ImuLayout (units and axes from the command line or a device profile), the counter follows the
// time stamps at the nominal rate, so lost lines are gaps too.
//
// Corrupt frames and unreadable lines are skipped, counted and named in message(). When the port
// goes away (end of file, read error, hang-up) the source reports kDeviceLost, reopens the same
// path with exponential back-off, and resumes, counter and clock going on monotonically; in frame
// mode only the board with the serial first seen is taken back.

#include "acquisition/board_sample.hpp"
#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"
#include "acquisition/board_link.hpp"
#include "acquisition/sample_source.hpp"
#include "acquisition/serial_frame.hpp"
#include "acquisition/serial_port.hpp"
#include "streams/stream_layout.hpp"

#include <memory>
#include <string>

namespace forearm {

enum class SerialFormat { kFrames, kCsv };

struct SerialSourceSettings {
  SerialFormat format = SerialFormat::kFrames;
  double info_timeout_s =
      2.0;  // for the device-info frame after opening (a board may reset on open)
  double backoff_initial_s = 0.1;
  double backoff_max_s = 2.0;
  ImuLayout csv_layout;      // CSV: which column is which axis, scales to SI; column 0 is t_us
  double csv_rate_hz = 0.0;  // CSV: nominal rate; 0: unknown, every line counts as the next sample
};

struct SerialSourceStats : BoardSampleStats {
  int64_t bad_samples = 0;  // sample frames with a good CRC but unusable content
  std::string last_bad_sample;
  int64_t unknown_frames = 0;  // good CRC, a type this host does not know
  int64_t lines = 0;           // CSV lines read
  int64_t bad_lines = 0;       // CSV lines skipped
  std::string last_bad_line;
};

class SerialSource : public SampleSource {
 public:
  SerialSource(std::unique_ptr<serial::Port> port, SerialSourceSettings settings);

  // Opens the port and, for frames, reads the device info; throws std::runtime_error saying why
  // not. Call once, before read().
  void start();

  std::string kind() const override { return "serial"; }
  std::string device_id() const override { return device_id_; }
  double rate_hz() const override;
  SourceState read(std::vector<SourceReading>& out, int64_t deadline_ns) override;
  std::string message() const override;
  int64_t device_gaps() const override { return stats_.gaps; }

  const SerialSourceStats& stats() const { return stats_; }
  const serial::FrameStats& frame_stats() const { return decoder_.stats(); }
  const hid::DeviceConfig& config() const { return config_; }

 private:
  bool try_open(std::string& error);
  bool read_info(std::string& error);
  void handle_bytes(std::vector<SourceReading>& out);
  void handle_payload(const std::vector<uint8_t>& payload, std::vector<SourceReading>& out);
  void handle_line(const std::string& line, std::vector<SourceReading>& out);
  void on_disconnect(int64_t now_ns);

  std::unique_ptr<serial::Port> port_;
  SerialSourceSettings settings_;
  hid::DeviceConfig config_;
  std::string serial_;  // the board's, from its first info frame
  std::string device_id_;
  hid::SampleClock clock_;
  SerialSourceStats stats_;
  serial::FrameDecoder decoder_;
  serial::LineSplitter lines_;
  bool skip_line_ = false;  // the first line after opening may be a tail
  uint16_t csv_counter_ = 0;
  bool csv_started_ = false;
  uint32_t csv_last_t_ = 0;
  std::vector<uint8_t> bytes_;
  std::vector<std::vector<uint8_t>> payloads_;
  std::vector<std::vector<uint8_t>> early_;  // frames that came with the device info
  std::vector<std::string> text_;
  std::vector<double> values_;

  BoardLink link_;
};

}  // namespace forearm

#pragma once
// forearm-acquire's serial options (--port, --baud, --serial-format, and for boards printing CSV
// lines --csv-units, --csv-profile, --csv-rate) and the source they build. Kept out of the app so
// the option handling and its error texts are tested directly. The reconnect back-off is the HID
// source's option pair (--reconnect-initial, --reconnect-max), passed in.

#include "acquisition/sample_source.hpp"
#include "streams/stream_layout.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace forearm {

struct SerialCliOptions {
  std::string port;               // --port /dev/ttyACM0
  int baud = 115200;              // --baud; ignored by USB CDC boards and pseudo-terminals
  std::string format = "frames";  // --serial-format frames | csv
  std::string csv_units;          // --csv-units GYRO,ACCEL, e.g. deg/s,g
  std::string csv_profile;        // --csv-profile FILE: a device profile's imu section
  double csv_rate_hz = 0.0;       // --csv-rate: the board's nominal rate, to spot lost lines
};

void add_serial_options(CLI::App& app, SerialCliOptions& options);

// Throws std::invalid_argument when the serial options do not fit the chosen --source, or each
// other (CSV options without --serial-format csv, CSV without units).
void check_serial_options(const SerialCliOptions& options, const std::string& source_kind);

// How the CSV columns t_us,gx,gy,gz,ax,ay,az become a sample: units from --csv-units, the profile
// (which wins, as for any stream) and its axes. Throws naming the option or the profile's field.
ImuLayout csv_layout(const SerialCliOptions& options);

// The serial source, opened (and in frame mode with the device info read); throws with a
// message a person can act on (the port, and what to check).
std::unique_ptr<SampleSource> make_serial_source(const SerialCliOptions& options,
                                                 double backoff_initial_s, double backoff_max_s);

}  // namespace forearm

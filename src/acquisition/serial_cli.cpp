#include "acquisition/serial_cli.hpp"

#include "acquisition/serial_source.hpp"
#include "streams/device_profiles.hpp"

#include <stdexcept>

namespace forearm {

void add_serial_options(CLI::App& app, SerialCliOptions& o) {
  app.add_option("--port", o.port,
                 "serial port of the board, e.g. /dev/ttyACM0 (with --source serial)");
  app.add_option("--baud", o.baud, "baud rate of a UART link (USB CDC ignores it)")
      ->capture_default_str();
  app.add_option("--serial-format", o.format,
                 "frames (docs/serial_protocol.md) | csv (lines t_us,gx,gy,gz,ax,ay,az)")
      ->capture_default_str()
      ->check(CLI::IsMember({"frames", "csv"}));
  app.add_option("--csv-units", o.csv_units,
                 "units of the CSV's rate and acceleration columns, e.g. deg/s,g");
  app.add_option("--csv-profile", o.csv_profile,
                 "device profile for the CSV columns (imu units and axes): a JSON file or a "
                 "shipped one (data/devices/)");
  app.add_option("--csv-rate", o.csv_rate_hz,
                 "the CSV board's nominal rate in Hz, to count lost lines as gaps")
      ->check(CLI::Range(0.0, 100000.0));
}

void check_serial_options(const SerialCliOptions& o, const std::string& source_kind) {
  if (source_kind != "serial") {
    if (!o.port.empty())
      throw std::invalid_argument("--port is for --source serial (this run is --source " +
                                  source_kind + ")");
    return;
  }
  if (o.port.empty())
    throw std::invalid_argument("--source serial needs --port, e.g. --port /dev/ttyACM0");
  const bool csv_options = !o.csv_units.empty() || !o.csv_profile.empty() || o.csv_rate_hz > 0;
  if (o.format != "csv" && csv_options) {
    throw std::invalid_argument(
        "--csv-units, --csv-profile and --csv-rate are for --serial-format csv");
  }
  if (o.format == "csv" && o.csv_units.empty() && o.csv_profile.empty()) {
    throw std::invalid_argument(
        "--serial-format csv needs the columns' units: --csv-units deg/s,g (or rad/s,m/s^2), "
        "or a --csv-profile with imu.gyro_unit and imu.accel_unit");
  }
}

ImuLayout csv_layout(const SerialCliOptions& o) {
  std::string gyro_unit, accel_unit;
  if (!o.csv_units.empty()) {
    const size_t comma = o.csv_units.find(',');
    if (comma == std::string::npos || o.csv_units.find(',', comma + 1) != std::string::npos) {
      throw std::invalid_argument("--csv-units '" + o.csv_units +
                                  "' is not GYRO,ACCEL (e.g. deg/s,g)");
    }
    gyro_unit = o.csv_units.substr(0, comma);
    accel_unit = o.csv_units.substr(comma + 1);
    try {
      unit_to_si(gyro_unit, Quantity::kAngularRate);
      unit_to_si(accel_unit, Quantity::kAcceleration);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--csv-units: " + std::string(e.what()));
    }
  }
  StreamShape shape;
  shape.name = "serial CSV";
  shape.channel_count = 7;
  const char* labels[7] = {"t_us", "gx", "gy", "gz", "ax", "ay", "az"};
  for (int i = 0; i < 7; ++i)
    shape.channels.push_back({labels[i], i == 0 ? "us" : i < 4 ? gyro_unit : accel_unit});
  if (o.csv_profile.empty()) return imu_layout(shape, nullptr);
  const DeviceProfile profile = find_device_profile(o.csv_profile);
  if (!profile.imu)
    throw std::runtime_error(o.csv_profile + ": imu: missing; the CSV columns need an imu section");
  return imu_layout(shape, &*profile.imu);
}

std::unique_ptr<SampleSource> make_serial_source(const SerialCliOptions& o,
                                                 double backoff_initial_s, double backoff_max_s) {
  if (backoff_max_s < backoff_initial_s) {
    throw std::invalid_argument("--reconnect-max " + std::to_string(backoff_max_s) +
                                " is below --reconnect-initial " +
                                std::to_string(backoff_initial_s));
  }
  SerialSourceSettings s;
  s.format = o.format == "csv" ? SerialFormat::kCsv : SerialFormat::kFrames;
  s.backoff_initial_s = backoff_initial_s;
  s.backoff_max_s = backoff_max_s;
  if (s.format == SerialFormat::kCsv) {
    s.csv_layout = csv_layout(o);
    s.csv_rate_hz = o.csv_rate_hz;
  }
  auto source = std::make_unique<SerialSource>(serial::make_termios_port(o.port, o.baud), s);
  source->start();
  return source;
}

}  // namespace forearm

#include "acquisition/hid_cli.hpp"

#include "acquisition/capturing_hid_transport.hpp"
#include "acquisition/hidapi_transport.hpp"
#include "acquisition/recorded_hid_transport.hpp"

#include <stdexcept>

namespace forearm {

void add_hid_options(CLI::App& app, HidCliOptions& o) {
  app.add_option("--device", o.device,
                 "HID board to open: VID:PID[:SERIAL], hex (with --source hid)")
      ->capture_default_str();
  app.add_option("--hid-capture", o.capture_path,
                 "also write every raw HID report to this capture file");
  app.add_option("--hid-replay", o.replay_path,
                 "play a HID capture file instead of a plugged-in board");
  app.add_option("--hid-replay-speed", o.replay_speed,
                 "replay speed factor (0: as fast as possible)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--reconnect-initial", o.backoff_initial_s,
                 "first retry after the board is unplugged, s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 60.0));
  app.add_option("--reconnect-max", o.backoff_max_s,
                 "longest retry interval (the back-off doubles), s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 600.0));
}

hid::DeviceSelector parse_device_selector(const std::string& text) {
  hid::DeviceSelector s;
  const size_t c1 = text.find(':');
  const size_t c2 = c1 == std::string::npos ? std::string::npos : text.find(':', c1 + 1);
  const std::string vid = text.substr(0, c1);
  const std::string pid =
      c1 == std::string::npos
          ? ""
          : text.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1);
  if (c2 != std::string::npos) s.serial = text.substr(c2 + 1);
  if (!hid::parse_hex16(vid, s.vendor_id) || !hid::parse_hex16(pid, s.product_id) ||
      (c2 != std::string::npos && s.serial.empty())) {
    throw std::invalid_argument(
        "--device: '" + text +
        "' is not VID:PID[:SERIAL] with hex ids (e.g. 1209:A055 or 1209:A055:FA055-0001)");
  }
  return s;
}

std::string no_device_message(const hid::DeviceSelector& selector) {
  return "no forearm IMU found (looked for " + to_string(selector) +
         "); is it plugged in? see docs/hid_protocol.md";
}

std::unique_ptr<hid::Transport> make_hid_transport(const HidCliOptions& o) {
  std::unique_ptr<hid::Transport> t =
      o.replay_path.empty() ? hid::make_hidapi_transport()
                            : hid::make_recorded_transport(o.replay_path, o.replay_speed);
  if (!o.capture_path.empty())
    t = std::make_unique<hid::CapturingTransport>(std::move(t), o.capture_path);
  return t;
}

std::unique_ptr<SampleSource> make_hid_source(const HidCliOptions& o) {
  if (o.backoff_max_s < o.backoff_initial_s) {
    throw std::invalid_argument("--reconnect-max " + std::to_string(o.backoff_max_s) +
                                " is below --reconnect-initial " +
                                std::to_string(o.backoff_initial_s));
  }
  HidSourceSettings s;
  s.device = parse_device_selector(o.device);
  s.backoff_initial_s = o.backoff_initial_s;
  s.backoff_max_s = o.backoff_max_s;
  auto transport = make_hid_transport(o);
  bool present = false;
  for (const auto& d : transport->enumerate(s.device.vendor_id, s.device.product_id))
    present |= s.device.matches(d);
  if (!present) throw std::runtime_error(no_device_message(s.device));
  auto source = std::make_unique<HidSource>(std::move(transport), s);
  source->start();
  return source;
}

int list_hid_devices(const HidCliOptions& o, std::FILE* out) {
  hid::DeviceSelector s = parse_device_selector(o.device);
  HidCliOptions plain = o;
  plain.capture_path.clear();  // listing reads no reports
  const auto devices = make_hid_transport(plain)->enumerate(s.vendor_id, s.product_id);
  std::vector<hid::DeviceInfo> matching;
  for (const auto& d : devices) {
    if (s.matches(d)) matching.push_back(d);
  }
  if (matching.empty()) {
    std::fprintf(out, "%s\n", no_device_message(s).c_str());
    return 0;
  }
  std::fprintf(out, "%-10s %-20s %-24s %s\n", "VID:PID", "serial", "product", "path");
  for (const auto& d : matching) {
    std::fprintf(out, "%-10s %-20s %-24s %s\n",
                 to_string(hid::DeviceSelector{d.vendor_id, d.product_id, ""}).c_str(),
                 d.serial.empty() ? "-" : d.serial.c_str(),
                 d.product.empty() ? "-" : d.product.c_str(), d.path.c_str());
  }
  return 0;
}

}  // namespace forearm

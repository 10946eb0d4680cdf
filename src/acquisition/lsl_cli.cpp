#include "acquisition/lsl_cli.hpp"

#include "streams/device_profiles.hpp"
#include "lsl/lsl.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

void add_lsl_options(CLI::App& app, LslCliOptions& o) {
  app.add_option(
      "--lsl-imu", o.imu_predicate,
      "LSL resolve predicate of the IMU stream (with --source lsl), e.g. \"name='ArmIMU'\"; "
      "default: the device profile's, else type='IMU'; none: no IMU stream");
  app.add_option("--lsl-emg", o.emg_predicate,
                 "LSL resolve predicate of an sEMG stream, e.g. \"type='EMG'\" (EMG only when "
                 "given, or when the "
                 "device profile has an emg part)");
  app.add_option("--device-profile", o.device_profile,
                 "how a stream's channels become IMU/EMG samples (an LSL stream, or --replay "
                 "FILE.xdf): a JSON "
                 "file, or a shipped profile (data/devices/: generic-imu, generic-emg, …)");
  app.add_option("--lsl-wait", o.wait_s, "at start, how long to wait for each LSL stream, s")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--lsl-list-wait", o.list_wait_s,
                 "with --list --source lsl, how long to listen for streams, s")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 60.0));
}

LslSourceSettings lsl_source_settings(const LslCliOptions& o) {
  LslSourceSettings s;
  std::optional<DeviceProfile> profile;
  if (!o.device_profile.empty()) profile = find_device_profile(o.device_profile);
  if (profile && profile->imu) s.imu_profile = profile->imu;
  if (profile && profile->emg) s.emg_profile = profile->emg;

  if (o.imu_predicate == "none") {
    s.imu_predicate.clear();
  } else if (!o.imu_predicate.empty()) {
    s.imu_predicate = o.imu_predicate;
  } else if (s.imu_profile && !s.imu_profile->predicate.empty()) {
    s.imu_predicate = s.imu_profile->predicate;
  } else if (profile && !profile->imu && profile->emg) {
    s.imu_predicate.clear();  // an EMG-only device
  }
  if (o.emg_predicate == "none") {
    s.emg_predicate.clear();
  } else if (!o.emg_predicate.empty()) {
    s.emg_predicate = o.emg_predicate;
  } else if (s.emg_profile) {
    s.emg_predicate = s.emg_profile->predicate.empty() ? "type='EMG'" : s.emg_profile->predicate;
  }
  if (s.imu_predicate.empty() && s.emg_predicate.empty()) {
    throw std::invalid_argument("--source lsl: no stream to read: --lsl-imu none and no --lsl-emg");
  }
  s.first_wait_s = o.wait_s;
  return s;
}

std::unique_ptr<SampleSource> make_lsl_source(const LslCliOptions& o) {
  auto source = std::make_unique<LslSource>(lsl_source_settings(o));
  source->start();
  return source;
}

int list_lsl_streams(const LslCliOptions& o, std::FILE* out) {
  const std::vector<lsl::StreamInfo> found = lsl::resolve_all(o.list_wait_s);
  if (found.empty()) {
    std::fprintf(
        out,
        "no LSL streams seen within %.1f s (is the device's LSL app streaming? is the LSL config's "
        "ResolveScope wide enough? see docs/lsl.md)\n",
        o.list_wait_s);
    return 0;
  }
  for (const lsl::StreamInfo& info : found) {
    lsl::StreamDescription d = info.describe();
    try {  // the channel metadata is only in the full info, which takes a connection
      lsl::Inlet inlet(info, 1.0, false);
      d = inlet.full_info(2.0).describe();
    } catch (const std::runtime_error&) {
      // listed without channels
    }
    char rate[32] = "irregular rate";
    if (d.nominal_rate_hz > 0) std::snprintf(rate, sizeof rate, "%g Hz", d.nominal_rate_hz);
    std::fprintf(out, "stream '%s'  type '%s'  %d channels  %s  %s  source_id '%s'  host '%s'\n",
                 d.name.c_str(), d.type.c_str(), d.channel_count, rate,
                 lsl::to_string(d.format).c_str(), d.source_id.c_str(), d.hostname.c_str());
    if (d.channels.empty()) {
      std::fprintf(out,
                   "  (no channel metadata: use it through a device profile, --device-profile)\n");
    }
    for (size_t i = 0; i < d.channels.size(); ++i) {
      const lsl::ChannelInfo& c = d.channels[i];
      std::fprintf(out, "  %2zu  %-12s %-8s %s\n", i, c.label.empty() ? "-" : c.label.c_str(),
                   c.unit.empty() ? "-" : c.unit.c_str(), c.type.c_str());
    }
  }
  return 0;
}

}  // namespace forearm

#include "streams/stream_layout.hpp"

#include "common/text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forearm {
namespace {

std::string stream_name(const StreamShape& s) { return "stream '" + s.name + "'"; }

int find_label(const StreamShape& s, const std::string& label) {
  const std::string want = to_lower(label);
  for (size_t i = 0; i < s.channels.size(); ++i) {
    if (to_lower(s.channels[i].label) == want) return int(i);
  }
  return -1;
}

std::string labels_of(const StreamShape& s) {
  std::string out;
  for (const auto& c : s.channels)
    out += (out.empty() ? "" : " ") + (c.label.empty() ? std::string("?") : c.label);
  return out.empty() ? std::string("none") : out;
}

// The channel a profile names, or the one labelled `label` in the metadata.
int resolve(const StreamShape& s, const std::optional<ChannelRef>& ref, const std::string& label,
            const std::string& profile_field) {
  int index = -1;
  if (ref && std::holds_alternative<int>(*ref)) {
    index = std::get<int>(*ref);
    if (index >= s.channel_count) {
      throw std::runtime_error(stream_name(s) + ": device profile's " + profile_field +
                               " is channel " + std::to_string(index) + ", but the stream has " +
                               std::to_string(s.channel_count) + " channels (0 to " +
                               std::to_string(s.channel_count - 1) + ")");
    }
    return index;
  }
  const std::string want = ref ? std::get<std::string>(*ref) : label;
  index = find_label(s, want);
  if (index < 0) {
    throw std::runtime_error(stream_name(s) + ": no channel labelled '" + want + "' (its labels: " +
                             labels_of(s) + "); name the channels in a device profile (" +
                             profile_field + ", by index or label), see data/devices/");
  }
  return index;
}

double scale_of(const StreamShape& s, int channel, const std::string& profile_unit, Quantity q,
                const std::string& profile_field) {
  const std::string& meta =
      size_t(channel) < s.channels.size() ? s.channels[size_t(channel)].unit : std::string();
  const std::string unit = profile_unit.empty() ? meta : profile_unit;
  const std::string label =
      size_t(channel) < s.channels.size() && !s.channels[size_t(channel)].label.empty()
          ? s.channels[size_t(channel)].label
          : "channel " + std::to_string(channel);
  if (unit.empty()) {
    throw std::runtime_error(stream_name(s) + ": " + label + " has no unit: give " + profile_field +
                             " in a device profile (see data/devices/)");
  }
  try {
    return unit_to_si(unit, q);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(
        stream_name(s) + ": " + label + ": " + e.what() +
        (profile_unit.empty() ? "" : " (from the device profile's " + profile_field + ")"));
  }
}

}  // namespace

double unit_to_si(const std::string& unit, Quantity q) {
  const std::string u = to_lower(unit);
  switch (q) {
    case Quantity::kAngularRate:
      if (u == "rad/s") return 1.0;
      if (u == "deg/s" || u == "dps" || u == "°/s") return kPi / 180.0;
      throw std::invalid_argument("unit '" + unit +
                                  "' is not an angular rate (expected rad/s or deg/s)");
    case Quantity::kAcceleration:
      if (u == "m/s^2" || u == "m/s2" || u == "m/s²") return 1.0;
      if (u == "g") return kStandardGravity;  // the "g" of datasheets is g_n, not local gravity
      throw std::invalid_argument("unit '" + unit +
                                  "' is not an acceleration (expected m/s^2 or g)");
    case Quantity::kVoltage:
      if (u == "v") return 1.0;
      if (u == "mv") return 1e-3;
      if (u == "uv" || u == "µv" || u == "microvolts") return 1e-6;
      throw std::invalid_argument("unit '" + unit + "' is not a voltage (expected V, mV or uV)");
  }
  throw std::invalid_argument("unknown quantity");
}

ImuLayout imu_layout(const StreamShape& s, const ImuProfile* profile) {
  const ImuProfile none;
  const ImuProfile& p = profile ? *profile : none;
  ImuLayout l;
  static const char* const kGyro[3] = {"gx", "gy", "gz"};
  static const char* const kAccel[3] = {"ax", "ay", "az"};
  std::ostringstream summary;
  for (int axis = 0; axis < 3; ++axis) {
    l.gyro[size_t(axis)] =
        resolve(s, p.gyro[size_t(axis)], kGyro[axis], std::string("imu.channels.") + kGyro[axis]);
    l.accel[size_t(axis)] = resolve(s, p.accel[size_t(axis)], kAccel[axis],
                                    std::string("imu.channels.") + kAccel[axis]);
    l.gyro_scale[size_t(axis)] =
        scale_of(s, l.gyro[size_t(axis)], p.gyro_unit, Quantity::kAngularRate, "imu.gyro_unit");
    l.accel_scale[size_t(axis)] =
        scale_of(s, l.accel[size_t(axis)], p.accel_unit, Quantity::kAcceleration, "imu.accel_unit");
  }
  if (p.temperature) {
    l.temperature = resolve(s, p.temperature, "temp_c", "imu.temperature");
  } else {
    l.temperature = find_label(s, "temp_c");
  }
  std::vector<int> used(l.gyro.begin(), l.gyro.end());
  used.insert(used.end(), l.accel.begin(), l.accel.end());
  std::sort(used.begin(), used.end());
  if (std::adjacent_find(used.begin(), used.end()) != used.end()) {
    throw std::runtime_error(stream_name(s) +
                             ": two IMU axes map to the same channel; check the labels or the "
                             "device profile's imu.channels");
  }
  l.s_from_device = p.s_from_device;
  for (int axis = 0; axis < 3; ++axis) {
    summary << (axis ? ", " : "") << kGyro[axis] << "=" << l.gyro[size_t(axis)];
  }
  for (int axis = 0; axis < 3; ++axis)
    summary << ", " << kAccel[axis] << "=" << l.accel[size_t(axis)];
  if (l.temperature >= 0) summary << ", temp_c=" << l.temperature;
  l.summary = summary.str();
  return l;
}

EmgLayout emg_layout(const StreamShape& s, const EmgProfile* profile) {
  const EmgProfile none;
  const EmgProfile& p = profile ? *profile : none;
  EmgLayout l;
  for (size_t i = 0; i < 2; ++i) {
    const std::string field = "emg.channels[" + std::to_string(i) + "]";
    if (p.channels[i]) {
      l.channels[i] = resolve(s, p.channels[i], "", field);
    } else {
      l.channels[i] = int(i);
      if (int(i) >= s.channel_count) {
        throw std::runtime_error(stream_name(s) +
                                 ": needs two channels (the envelopes u1, u2), has " +
                                 std::to_string(s.channel_count));
      }
    }
    l.scale[i] = scale_of(s, l.channels[i], p.unit, Quantity::kVoltage, "emg.unit");
  }
  if (l.channels[0] == l.channels[1])
    throw std::runtime_error(stream_name(s) + ": u1 and u2 are the same channel");
  l.raw = p.raw;
  l.envelope = p.envelope;
  l.summary = "u1=" + std::to_string(l.channels[0]) + ", u2=" + std::to_string(l.channels[1]) +
              (l.raw ? " (raw sEMG: envelope computed)" : "");
  return l;
}

ImuSample imu_sample(const ImuLayout& l, const double* v) {
  ImuSample s;
  Vec3 g, a;
  for (size_t axis = 0; axis < 3; ++axis) {
    g[long(axis)] = v[l.gyro[axis]] * l.gyro_scale[axis];
    a[long(axis)] = v[l.accel[axis]] * l.accel_scale[axis];
  }
  s.gyro_rad_s = l.s_from_device * g;
  s.accel_m_s2 = l.s_from_device * a;
  if (l.temperature >= 0) s.temperature_c = v[l.temperature];
  return s;
}

std::array<double, 2> emg_values(const EmgLayout& l, const double* v) {
  return {v[l.channels[0]] * l.scale[0], v[l.channels[1]] * l.scale[1]};
}

}  // namespace forearm

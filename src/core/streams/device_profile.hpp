#pragma once
// A device profile: a small versioned JSON file (data/devices/*.json) that says how one kind of
// device's stream becomes forearm's IMU or EMG samples, for streams whose channel metadata does
// not say it (or says it in the device's own words): the resolve predicate, which channel is
// which axis (by index or by the device's label), the units, the device's axes in the sensor
// frame S, and for EMG the two channels and, when the stream carries raw sEMG, the
// rectify-and-smooth envelope. Every field is optional except the header; a misspelt field is an
// error naming the file and the field.
//
//   {"format": "forearm-device-profile", "version": 1, "name": "generic-imu",
//    "description": "…", "documentation": "where the device's stream layout is documented",
//    "imu": {"predicate": "type='IMU'",
//            "channels": {"gx": 0, "gy": 1, "gz": 2, "ax": "AccX", "ay": "AccY", "az": "AccZ"},
//            "temperature": "temp_c",
//            "gyro_unit": "deg/s", "accel_unit": "g",
//            "axes": ["x", "-y", "-z"]},        // S's x, y, z as device axes
//    "emg": {"predicate": "type='EMG'", "channels": [0, 1], "unit": "mV",
//            "raw": true, "highpass_hz": 20, "lowpass_hz": 3}}

#include "common/quaternion.hpp"

#include <array>
#include <optional>
#include <string>
#include <variant>

namespace forearm {

// A channel named by index (0-based) or by the stream's label (case-insensitive).
using ChannelRef = std::variant<int, std::string>;

struct ImuProfile {
  std::string predicate;                                 // "" : the command line's default
  std::array<std::optional<ChannelRef>, 3> gyro, accel;  // x, y, z; unset: found by label gx…az
  std::optional<ChannelRef> temperature;
  std::string gyro_unit, accel_unit;      // "": from the stream's metadata
  Mat3 s_from_device = Mat3::Identity();  // from "axes"
};

// Raw sEMG to an envelope: high-pass (removes offset and motion artefact), full-wave rectify,
// low-pass (the envelope's smoothing), as surface-EMG amplifiers with an envelope output do.
struct EmgEnvelopeSettings {
  double highpass_hz = 20.0;
  double lowpass_hz = 3.0;
};

struct EmgProfile {
  std::string predicate;
  std::array<std::optional<ChannelRef>, 2> channels;  // u1, u2; unset: channels 0 and 1
  std::string unit;                                   // "": from the metadata
  bool raw = false;
  EmgEnvelopeSettings envelope;
};

struct DeviceProfile {
  std::string name, description, documentation;
  int version = 1;
  std::optional<ImuProfile> imu;
  std::optional<EmgProfile> emg;
};

// Parses a profile; `where` names the file in errors. Throws std::runtime_error
// "<where>: <field>: <what is wrong>".
DeviceProfile parse_device_profile(const std::string& text, const std::string& where);
DeviceProfile load_device_profile(const std::string& path);

// "x", "-y", … three of them, each device axis once: the rotation (a signed permutation, det +1)
// taking device coordinates to S. Throws std::invalid_argument.
Mat3 axes_from_names(const std::array<std::string, 3>& names);

}  // namespace forearm

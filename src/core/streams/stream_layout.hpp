#pragma once
// How the channels of a multi-channel stream (an LSL stream, an XDF file's stream) become
// forearm's samples: which channel is which axis, in which unit, and how the device's axes map
// to the sensor frame S. The answer comes from the stream's own channel metadata
// (desc/channels/channel/{label,unit}, the XDF meta-data convention) and, where that is missing
// or different, from a device profile (streams/device_profile.hpp). Resolved once per stream; the
// per-sample conversion is then a few multiplications.
//
// IMU channels are found by label, case-insensitive: gx gy gz (rate) ax ay az (specific force),
// and optionally temp_c (°C). Units: rad/s, deg/s (dps); m/s^2, g (standard gravity, 9.80665).
// EMG: the first two channels are the envelopes u1, u2, in V, mV or uV.

#include "streams/device_profile.hpp"
#include "common/imu_sample.hpp"

#include <array>
#include <string>
#include <vector>

namespace forearm {

struct StreamChannel {
  std::string label;
  std::string unit;
};

// What a stream says about itself, as far as the layout needs it.
struct StreamShape {
  std::string name;  // for error messages: "stream 'ArmIMU'"
  int channel_count = 0;
  std::vector<StreamChannel> channels;  // empty, or one per channel
};

struct ImuLayout {
  std::array<int, 3> gyro{};  // channel indices of the device's x, y, z rate
  std::array<int, 3> accel{};
  int temperature = -1;                        // -1: none
  std::array<double, 3> gyro_scale{1, 1, 1};   // to rad/s
  std::array<double, 3> accel_scale{1, 1, 1};  // to m/s²
  Mat3 s_from_device = Mat3::Identity();       // v_S = s_from_device · v_device
  std::string summary;                         // "gx=0 deg/s, …" for people
};

struct EmgLayout {
  std::array<int, 2> channels{0, 1};
  std::array<double, 2> scale{1, 1};  // to V
  bool raw = false;                   // raw sEMG: the envelope is computed (EmgEnvelopeSettings)
  EmgEnvelopeSettings envelope;
  std::string summary;
};

// Scale factor of a unit to SI for one kind of quantity, case-insensitive; throws
// std::invalid_argument listing the accepted units.
enum class Quantity { kAngularRate, kAcceleration, kVoltage };
double unit_to_si(const std::string& unit, Quantity quantity);

// Resolves the layout; the profile (may be null) wins over the metadata where it says something.
// Throws std::runtime_error naming the stream, the channel and what to do (e.g. "give
// imu.gyro_unit in a device profile").
ImuLayout imu_layout(const StreamShape& stream, const ImuProfile* profile);
EmgLayout emg_layout(const StreamShape& stream, const EmgProfile* profile);

// One stream sample (channel_count values) as an IMU sample; the caller sets time and counter.
ImuSample imu_sample(const ImuLayout& layout, const double* values);
// One stream sample as the two EMG values u1, u2 in V (raw sEMG when layout.raw: the caller
// computes the envelope, streams/emg_envelope.hpp).
std::array<double, 2> emg_values(const EmgLayout& layout, const double* values);

}  // namespace forearm

#pragma once
// The envelope of raw surface EMG, as an sEMG amplifier with an envelope output computes it
// (thesis §3.2: the four-channel control works on envelope amplitudes U1, U2): a 2nd-order
// Butterworth high-pass removes the electrode offset and motion artefact, full-wave
// rectification, then a 2nd-order Butterworth low-pass smooths to the envelope. For a sine of
// amplitude A well inside the pass band the settled envelope is the mean of |A sin|, 2A/π.
// Used when a device streams raw sEMG (a device profile's "emg": {"raw": true}); one step per
// sample, the state is plain.

#include "streams/device_profile.hpp"

namespace forearm {

// A biquad, direct form II transposed.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  double z1 = 0, z2 = 0;
  double step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
};

struct EmgEnvelopeState {
  Biquad highpass, lowpass;
};

// The filters for a sampling rate; throws std::invalid_argument naming the field when a corner
// is not between 0 and the Nyquist frequency, or the rate is not positive (irregular stream).
EmgEnvelopeState make_emg_envelope(const EmgEnvelopeSettings& settings, double rate_hz);

// One raw sample (V) in, the envelope (V) out.
double emg_envelope_step(EmgEnvelopeState& state, double raw_v);

}  // namespace forearm

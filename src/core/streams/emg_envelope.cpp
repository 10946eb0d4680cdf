#include "streams/emg_envelope.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bilinear-transform Butterworth sections (the RBJ cookbook forms with Q = 1/√2), pre-warped so
// the corner is exact.
Biquad butterworth(double corner_hz, double rate_hz, bool highpass) {
  const double w = 2.0 * kPi * corner_hz / rate_hz;
  const double cw = std::cos(w), alpha = std::sin(w) / std::sqrt(2.0);
  const double a0 = 1.0 + alpha;
  Biquad q;
  if (highpass) {
    q.b0 = (1.0 + cw) / 2.0 / a0;
    q.b1 = -(1.0 + cw) / a0;
  } else {
    q.b0 = (1.0 - cw) / 2.0 / a0;
    q.b1 = (1.0 - cw) / a0;
  }
  q.b2 = q.b0;
  q.a1 = -2.0 * cw / a0;
  q.a2 = (1.0 - alpha) / a0;
  return q;
}

}  // namespace

EmgEnvelopeState make_emg_envelope(const EmgEnvelopeSettings& s, double rate_hz) {
  const auto check = [&](double hz, const char* name) {
    if (!(hz > 0.0) || !(hz < 0.5 * rate_hz)) {
      throw std::invalid_argument(std::string(name) + " " + std::to_string(hz) +
                                  " Hz must lie between 0 and half the " + "sampling rate (" +
                                  std::to_string(0.5 * rate_hz) + " Hz)");
    }
  };
  if (!(rate_hz > 0.0))
    throw std::invalid_argument("raw sEMG needs a stream with a nominal sampling rate");
  check(s.highpass_hz, "highpass_hz");
  check(s.lowpass_hz, "lowpass_hz");
  EmgEnvelopeState st;
  st.highpass = butterworth(s.highpass_hz, rate_hz, true);
  st.lowpass = butterworth(s.lowpass_hz, rate_hz, false);
  return st;
}

double emg_envelope_step(EmgEnvelopeState& st, double raw_v) {
  return st.lowpass.step(std::fabs(st.highpass.step(raw_v)));
}

}  // namespace forearm

// The raw-sEMG envelope against closed forms: a settled sine of amplitude A gives 2A/π (the mean
// of |A sin|), an offset on the electrode is removed, and the corners are where they are said to
// be.
#include "streams/emg_envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

constexpr double kPi = 3.14159265358979323846;

double settled_envelope(double amplitude, double freq_hz, double offset, double rate_hz,
                        EmgEnvelopeSettings s = {}) {
  EmgEnvelopeState st = make_emg_envelope(s, rate_hz);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < int(6 * rate_hz); ++k) {  // 6 s: the 3 Hz low-pass has settled after ~1 s
    const double y =
        emg_envelope_step(st, offset + amplitude * std::sin(2 * kPi * freq_hz * k / rate_hz));
    if (k >= int(3 * rate_hz)) {
      sum += y;
      ++n;
    }
  }
  return sum / n;
}

TEST(EmgEnvelope, SineOfKnownAmplitudeGivesTwoAOverPi) {
  // 150 Hz is well above the 20 Hz high-pass (gain 1 − 4e-5) and its rectified ripple (300 Hz)
  // is far above the 3 Hz low-pass.
  const double a = 0.8e-3;
  EXPECT_NEAR(settled_envelope(a, 150.0, 0.0, 2000.0), 2 * a / kPi, 2e-3 * 2 * a / kPi);
  EXPECT_NEAR(settled_envelope(2.0, 90.0, 0.0, 1000.0), 2 * 2.0 / kPi, 5e-3 * 2 * 2.0 / kPi);
}

TEST(EmgEnvelope, ElectrodeOffsetIsRemoved) {
  const double a = 1e-3;
  EXPECT_NEAR(settled_envelope(a, 150.0, 0.05, 2000.0), 2 * a / kPi, 2e-3 * 2 * a / kPi);
}

TEST(EmgEnvelope, HighPassCornerIsMinusThreeDecibels) {
  // At the high-pass corner a Butterworth section passes 1/√2 of the amplitude, so the envelope
  // is 2A/(π√2); a 0.5 Hz low-pass keeps the rectified 40 Hz ripple out of the mean.
  EmgEnvelopeSettings s;
  s.highpass_hz = 20.0;
  s.lowpass_hz = 0.5;
  const double a = 1.0;
  EXPECT_NEAR(settled_envelope(a, 20.0, 0.0, 1000.0, s), 2 * a / (kPi * std::sqrt(2.0)), 0.01);
}

TEST(EmgEnvelope, CornersBeyondNyquistOrNoRateAreErrors) {
  EmgEnvelopeSettings s;
  s.highpass_hz = 600.0;
  EXPECT_THROW(make_emg_envelope(s, 1000.0), std::invalid_argument);
  EXPECT_THROW(make_emg_envelope(EmgEnvelopeSettings{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace forearm

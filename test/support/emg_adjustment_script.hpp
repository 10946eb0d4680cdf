#pragma once
// A participant going through the four-channel adjustment (orientation/four_channel_adjustment):
// an acquisition/simulated_emg keyframe script with known levels: rest, then per electrode three
// maximal and three moderate contractions. For the procedure's, the tracker's and the process
// tests alike.

#include "acquisition/simulated_emg.hpp"

namespace forearm::test {

constexpr double kAdjustBaseline = 0.02, kAdjustNoise = 0.02;
constexpr double kAdjustRamp = 0.4;  // rise of a maximal contraction from rest to its plateau
// Plateaus above the baseline: [electrode][0 maximal, 1 moderate].
constexpr double kAdjustLevel[2][2] = {{0.8, 0.3}, {0.6, 0.25}};

// One contraction of `channel` to `level`: ramp up, hold 1 s, ramp down, rest.
inline void adjustment_contraction(EmgScript& s, double& t, int channel, double level,
                                   double ramp) {
  auto key = [&](double at, double u) {
    EmgKeyframe k;
    k.t_s = at;
    (channel == 0 ? k.u1_v : k.u2_v) = u;
    s.keyframes.push_back(k);
  };
  key(t, 0.0);
  key(t + ramp, level);
  key(t + ramp + 1.0, level);
  key(t + ramp + 1.3, 0.0);
  t += ramp + 1.3 + 0.8;
}

// `channel_of[e]`: the channel that contracts when electrode e is asked for (swapped electrodes);
// `skip_electrode` contracts not at all.
inline EmgScript adjustment_script(const int channel_of[2] = nullptr, int skip_electrode = -1) {
  EmgScript s;
  s.baseline_v = kAdjustBaseline;
  s.noise_fraction = kAdjustNoise;
  s.keyframes.push_back({0.0, 0.0, 0.0});
  double t = 3.5;  // rest
  for (int e = 0; e < 2; ++e) {
    const int c = channel_of ? channel_of[e] : e;
    for (int kind = 0; kind < 2; ++kind) {
      for (int i = 0; i < 3; ++i) {
        if (e == skip_electrode) {
          t += 2.5;
          continue;
        }
        adjustment_contraction(s, t, c, kAdjustLevel[e][kind], kind == 0 ? kAdjustRamp : 0.6);
      }
    }
  }
  s.keyframes.push_back({t + 1.0, 0.0, 0.0});
  return s;
}

}  // namespace forearm::test

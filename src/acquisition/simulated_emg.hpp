#pragma once
// Simulated sEMG electrodes (thesis §3.2): two envelope amplitudes U1, U2 in volts, as the
// electrodes' own rectify-and-smooth output gives them, driven by a script of keyframes with
// linear ramps between them, plus a little multiplicative noise and a baseline. The four-channel
// control's rules (thresholds, fast rise within t_s) are exercised by such scripts.
//
// Script file (CSV, '#' comments): t_s,u1_v,u2_v — one keyframe per line, times increasing.

#include <random>
#include <string>
#include <vector>

namespace forearm {

struct EmgKeyframe {
  double t_s = 0.0;
  double u1_v = 0.0;
  double u2_v = 0.0;
};

struct EmgScript {
  std::vector<EmgKeyframe> keyframes;  // held before the first and after the last
  double baseline_v = 0.02;            // relaxed-muscle floor
  double noise_fraction = 0.05;        // σ of the multiplicative noise
};

// Reads a script file; throws std::runtime_error naming the file and line on a bad line.
EmgScript load_emg_script(const std::string& path);

// A script for the demo: rotation one way, the other way, a fast contraction to switch to
// flexion, relaxation.
EmgScript demo_emg_script();

// The envelope values of a script at time t, before noise.
std::vector<double> emg_envelope_at(const EmgScript& script, double t_s);

class SimulatedEmg {
 public:
  SimulatedEmg(EmgScript script, unsigned long long seed)
      : script_(std::move(script)), rng_(seed) {}
  std::vector<double> sample(double t_s);

 private:
  EmgScript script_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace forearm

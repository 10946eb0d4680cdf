#include "acquisition/simulated_emg.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace forearm {

EmgScript load_emg_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the EMG script '" + path + "'");
  EmgScript script;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.find_first_of("0123456789.-") != first) continue;  // a header line
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    EmgKeyframe k;
    std::string rest;
    if (!(fields >> k.t_s >> k.u1_v >> k.u2_v) || (fields >> rest) || !std::isfinite(k.t_s) ||
        !std::isfinite(k.u1_v) || !std::isfinite(k.u2_v) || k.u1_v < 0 || k.u2_v < 0) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected 't_s,u1_v,u2_v' with finite, non-negative voltages");
    }
    if (!script.keyframes.empty() && k.t_s <= script.keyframes.back().t_s) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": times must increase");
    }
    script.keyframes.push_back(k);
  }
  if (script.keyframes.empty())
    throw std::runtime_error("the EMG script '" + path + "' has no keyframes");
  return script;
}

EmgScript demo_emg_script() {
  EmgScript s;
  s.keyframes = {{0.0, 0.0, 0.0},
                 {1.0, 0.0, 0.0},
                 {1.6, 0.5, 0.0},
                 {2.6, 0.5, 0.0},
                 {3.0, 0.0, 0.0},
                 {3.6, 0.0, 0.4},
                 {4.4, 0.0, 0.4},
                 {4.8, 0.0, 0.0},
                 // a fast contraction (0.3 s from rest to high) switches to flexion
                 {5.5, 0.0, 0.0},
                 {5.8, 1.0, 0.0},
                 {6.8, 0.6, 0.0},
                 {7.2, 0.0, 0.0}};
  return s;
}

std::vector<double> emg_envelope_at(const EmgScript& script, double t) {
  const auto& k = script.keyframes;
  if (k.empty()) return {0.0, 0.0};
  if (t <= k.front().t_s) return {k.front().u1_v, k.front().u2_v};
  if (t >= k.back().t_s) return {k.back().u1_v, k.back().u2_v};
  const auto next = std::upper_bound(k.begin(), k.end(), t,
                                     [](double v, const EmgKeyframe& e) { return v < e.t_s; });
  const EmgKeyframe &b = *next, &a = *(next - 1);
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  return {a.u1_v + f * (b.u1_v - a.u1_v), a.u2_v + f * (b.u2_v - a.u2_v)};
}

std::vector<double> SimulatedEmg::sample(double t) {
  std::vector<double> u = emg_envelope_at(script_, t);
  for (double& v : u)
    v = std::max(0.0, (script_.baseline_v + v) * (1.0 + script_.noise_fraction * normal_(rng_)));
  return u;
}

}  // namespace forearm

#pragma once
// Random numbers of the simulated participant: std::mt19937_64 (its sequence is fixed by the
// standard) with our own mappings to U[0, 1) and N(0, 1), because std::uniform_real_distribution
// and std::normal_distribution differ between standard libraries (as in tac_schedule.cpp). A
// simulated study is then the same on every platform for the same seed. The generator lives in
// the caller's state; nothing here caches a value between calls (Box–Muller uses its cosine
// branch only, so there is no hidden second normal).

#include <cmath>
#include <cstdint>
#include <random>

namespace forearm {

// U[0, 1) from the top 53 bits.
inline double participant_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// N(0, 1) by Box–Muller (two uniforms per value).
inline double participant_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - participant_uniform(rng);  // (0, 1]: log is finite
  const double u2 = participant_uniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

// Seeds for independent streams derived from one seed (splitmix64), e.g. one per participant.
inline uint64_t participant_seed(uint64_t seed, uint64_t stream) {
  uint64_t x = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace forearm

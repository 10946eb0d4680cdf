#pragma once
// The averaging times τ = m·τ0 at which an Allan deviation is evaluated (thesis §3.6; NIST SP
// 1065 §5.2): octave (m = 1, 2, 4, …), decade (1, 2, 4 × 10^k, as allantools), log:N (N distinct
// integer m from 1 to the maximum, log-spaced; consecutive at the short end where log spacing
// would step by less than one sample), all (every m), or
// list:τ1,τ2,… in seconds. Every grid stops at the largest m the record allows, m ≤ N/2 (two
// clusters, one difference); a listed τ beyond that is an error naming the record length.

#include <cstdint>
#include <string>
#include <vector>

namespace forearm {

enum class TauGridKind { kOctave, kDecade, kLog, kAll, kList };

struct TauGridSpec {
  TauGridKind kind = TauGridKind::kOctave;
  int log_points = 100;        // for kLog
  std::vector<double> taus_s;  // for kList
};

// "octave" | "decade" | "log:N" | "all" | "list:0.01,1,100"; std::invalid_argument otherwise.
TauGridSpec parse_tau_grid(const std::string& text);
std::string tau_grid_name(const TauGridSpec& spec);

// Largest averaging factor for n samples: floor(n / 2).
int64_t max_averaging_factor(int64_t n_samples);

// Averaging factors m, ascending and unique, for a record of n samples at rate_hz. Throws
// std::invalid_argument when the record is too short (fewer than 2 samples, or a listed τ needs
// more), with the record length and the τ asked in the message.
std::vector<int64_t> tau_grid(const TauGridSpec& spec, int64_t n_samples, double rate_hz);

}  // namespace forearm

#pragma once
// Allan variance of rate data (gyro rad/s, accelerometer m/s²), non-overlapping (thesis eq.
// 3.17–3.18) and overlapping (NIST SP 1065 eq. 14 and §5.2.4), from the cumulative sum of the
// record. With S_0 = 0 and S_i = Σ_{j<i} y_j (the phase x_i = τ0·S_i of SP 1065), the mean of the
// cluster of m samples starting at i is (S_{i+m} − S_i)/m, so
//
//   overlapping:      σ²(mτ0) = Σ_{i=0}^{N−2m} (S_{i+2m} − 2S_{i+m} + S_i)² / (2 m² (N − 2m + 1))
//   non-overlapping:  the same sum over i = 0, m, 2m, … with n − 1 terms, n = ⌊N/m⌋ clusters,
//                     which is eq. 3.18 with (n − 1) in the denominator.
//
// Memory: one double per sample and axis (the cumulative sum), built while the file streams
// in; nothing is copied per τ. The overlapping sum is O(N) per τ; it is cache-blocked (all τ are
// accumulated for one block of i before the next block, so the small-m windows stay in cache),
// vectorised (AVX2 when the CPU has it, chosen at run time) and split over threads by block.
//
// Accuracy: a constant offset does not change the Allan variance, so the first sample is
// subtracted before summing and the sum is compensated (Kahan); a 10⁸-sample record with a
// large bias keeps the second differences to ~1e-15 relative.

#include <cstdint>
#include <vector>

namespace forearm {

// The cumulative sum of one axis, built sample by sample. s[0] = 0, s[i] = Σ_{j<i}(y_j − offset).
struct CumulativeSum {
  std::vector<double> s{0.0};
  double offset = 0.0;
  bool has_offset = false;
  double compensation = 0.0;  // Kahan
};

inline void cumsum_reserve(CumulativeSum& c, int64_t n_samples) { c.s.reserve(n_samples + 1); }

inline void cumsum_push(CumulativeSum& c, double y) {
  if (!c.has_offset) {
    c.offset = y;
    c.has_offset = true;
  }
  const double v = (y - c.offset) - c.compensation;
  const double prev = c.s.back();
  const double t = prev + v;
  c.compensation = (t - prev) - v;
  c.s.push_back(t);
}

// Appends n values read at data[0], data[stride], … (one column of row-major rows).
void cumsum_append(CumulativeSum& c, const double* data, int64_t n, int64_t stride);

inline int64_t cumsum_samples(const CumulativeSum& c) {
  return static_cast<int64_t>(c.s.size()) - 1;
}

enum class AllanMode { kOverlapping, kNonOverlapping };

struct AllanPoint {
  int64_t m = 0;           // averaging factor
  double tau_s = 0.0;      // m / rate
  double avar = 0.0;       // σ², (unit)²
  int64_t n_terms = 0;     // squared differences summed: N−2m+1 (overlapping) or n−1
  int64_t n_clusters = 0;  // ⌊N/m⌋, the n of eq. 3.18–3.19
};

struct AllanSettings {
  AllanMode mode = AllanMode::kOverlapping;
  int threads = 0;         // 0: std::thread::hardware_concurrency()
  int64_t block = 8192;    // i-block length of the cache-blocked overlapping sum
  bool allow_simd = true;  // false: the portable scalar kernel (tests compare both)
};

// Allan variance at each averaging factor in m (ascending, 1 ≤ m ≤ N/2) for the cumulative sum
// `s` of N = s.size() − 1 samples at rate_hz. Throws std::invalid_argument for an m out of range.
std::vector<AllanPoint> allan_variance(const std::vector<double>& s, double rate_hz,
                                       const std::vector<int64_t>& m,
                                       const AllanSettings& settings = {});

// Several axes at once, the threads shared over all of them (one result per axis).
std::vector<std::vector<AllanPoint>> allan_variance_axes(
    const std::vector<const std::vector<double>*>& axes, double rate_hz,
    const std::vector<int64_t>& m, const AllanSettings& settings = {});

// The reference: the plain single-threaded cumulative-sum loop, one τ after another, no
// blocking, no SIMD. The benchmark's in-process baseline; also a test oracle of the fast path.
std::vector<AllanPoint> allan_variance_reference(const std::vector<double>& s, double rate_hz,
                                                 const std::vector<int64_t>& m, AllanMode mode);

// Whether the AVX2 kernel is used on this CPU.
bool allan_simd_available();

}  // namespace forearm

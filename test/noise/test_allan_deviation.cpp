// Allan variance against its definition, computed here independently of the library: cluster
// means taken directly from the samples (O(N·m) per τ), thesis eq. 3.18 for non-overlapping
// clusters, NIST SP 1065 eq. 14 (every start index) for overlapping ones. The fast path (blocked,
// SIMD, threaded, from cumulative sums) must agree to 1e-9 relative at every τ.

#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/noise_processes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace forearm;

namespace {

std::vector<double> make_record(int64_t n, uint64_t seed, double bias) {
  NoiseSettings s;
  s.white_density = 1e-3;
  s.bias_instability = 2e-4;
  s.flicker_tau_min_s = 0.1;
  s.flicker_tau_max_s = 100;
  s.rate_random_walk = 1e-5;
  s.initial_bias = bias;
  const NoiseModel model = make_noise_model(s, 100.0);
  NoiseRng rng = make_noise_rng(seed);
  NoiseState st = make_noise_state(model, rng);
  std::vector<double> y(n);
  for (auto& v : y) v = noise_step(model, st, rng);
  return y;
}

// In long double, so that the oracle's own rounding stays well below the 1e-9 being tested
// (a few-cluster difference of means of a biased record can be small).
long double cluster_mean(const std::vector<double>& y, int64_t start, int64_t m) {
  long double sum = 0;
  for (int64_t j = 0; j < m; ++j) sum += y[start + j];
  return sum / m;
}

// Eq. 3.18: n = ⌊N/m⌋ clusters, (n−1) successive differences.
double direct_avar_non_overlapping(const std::vector<double>& y, int64_t m) {
  const int64_t n = static_cast<int64_t>(y.size()) / m;
  long double sum = 0;
  for (int64_t k = 0; k + 1 < n; ++k) {
    const long double d = cluster_mean(y, (k + 1) * m, m) - cluster_mean(y, k * m, m);
    sum += d * d;
  }
  return static_cast<double>(sum / (2.0L * (n - 1)));
}

// SP 1065 overlapping: every start i = 0 … N−2m.
double direct_avar_overlapping(const std::vector<double>& y, int64_t m) {
  const int64_t N = static_cast<int64_t>(y.size());
  long double sum = 0;
  int64_t terms = 0;
  for (int64_t i = 0; i + 2 * m <= N; ++i) {
    const long double d = cluster_mean(y, i + m, m) - cluster_mean(y, i, m);
    sum += d * d;
    ++terms;
  }
  return static_cast<double>(sum / (2.0L * terms));
}

CumulativeSum cumsum_of(const std::vector<double>& y) {
  CumulativeSum c;
  cumsum_reserve(c, y.size());
  // in two uneven chunks, as a stream would deliver them
  const int64_t split = static_cast<int64_t>(y.size()) / 3;
  cumsum_append(c, y.data(), split, 1);
  for (size_t i = split; i < y.size(); ++i) cumsum_push(c, y[i]);
  return c;
}

}  // namespace

TEST(AllanDeviation, OverlappingMatchesTheDefinitionAtEveryTau) {
  const auto y = make_record(1601, 7, 0.02);
  const CumulativeSum c = cumsum_of(y);
  const auto m = tau_grid(parse_tau_grid("all"), y.size(), 100.0);
  ASSERT_EQ(m.size(), 800u);
  AllanSettings s;
  s.block = 100;  // many blocks, so the blocking and the thread split are exercised
  s.threads = 2;
  const auto fast = allan_variance(c.s, 100.0, m, s);
  for (size_t t = 0; t < m.size(); ++t) {
    const double ref = direct_avar_overlapping(y, m[t]);
    ASSERT_NEAR(fast[t].avar / ref, 1.0, 1e-9) << "m = " << m[t];
    EXPECT_EQ(fast[t].n_terms, 1601 - 2 * m[t] + 1);
    EXPECT_DOUBLE_EQ(fast[t].tau_s, m[t] / 100.0);
  }
}

TEST(AllanDeviation, NonOverlappingMatchesEquation318) {
  const auto y = make_record(2000, 8, -0.5);
  const CumulativeSum c = cumsum_of(y);
  const auto m = tau_grid(parse_tau_grid("all"), y.size(), 100.0);
  AllanSettings s;
  s.mode = AllanMode::kNonOverlapping;
  const auto r = allan_variance(c.s, 100.0, m, s);
  for (size_t t = 0; t < m.size(); ++t) {
    ASSERT_NEAR(r[t].avar / direct_avar_non_overlapping(y, m[t]), 1.0, 1e-9) << "m = " << m[t];
    EXPECT_EQ(r[t].n_clusters, 2000 / m[t]);
    EXPECT_EQ(r[t].n_terms, 2000 / m[t] - 1);
  }
}

TEST(AllanDeviation, ScalarSimdThreadsAndReferenceAgree) {
  const auto y = make_record(50000, 9, 0.3);
  const CumulativeSum c = cumsum_of(y);
  const auto m = tau_grid(parse_tau_grid("log:40"), y.size(), 100.0);
  const auto ref = allan_variance_reference(c.s, 100.0, m, AllanMode::kOverlapping);
  for (bool simd : {false, true}) {
    for (int threads : {1, 2, 3}) {
      AllanSettings s;
      s.allow_simd = simd;
      s.threads = threads;
      s.block = 1000;
      const auto r = allan_variance(c.s, 100.0, m, s);
      for (size_t t = 0; t < m.size(); ++t) {
        ASSERT_NEAR(r[t].avar / ref[t].avar, 1.0, 1e-12)
            << "m=" << m[t] << " simd=" << simd << " threads=" << threads;
      }
    }
  }
}

TEST(AllanDeviation, SeveralAxesAtOnceEqualOneAtATime) {
  const auto y1 = make_record(20000, 1, 0.0), y2 = make_record(20000, 2, 1.0);
  const CumulativeSum c1 = cumsum_of(y1), c2 = cumsum_of(y2);
  const auto m = tau_grid(parse_tau_grid("octave"), 20000, 100.0);
  const auto both = allan_variance_axes({&c1.s, &c2.s}, 100.0, m);
  const auto one = allan_variance(c1.s, 100.0, m), two = allan_variance(c2.s, 100.0, m);
  for (size_t t = 0; t < m.size(); ++t) {
    EXPECT_NEAR(both[0][t].avar / one[t].avar, 1.0, 1e-12);
    EXPECT_NEAR(both[1][t].avar / two[t].avar, 1.0, 1e-12);
  }
}

TEST(AllanDeviation, LargeOffsetDoesNotCostPrecision) {
  // A bias 10⁴ times the noise: the offset is removed before summing, so the result equals that
  // of the offset-free record.
  auto y = make_record(100000, 3, 0.0);
  std::vector<double> shifted(y);
  for (auto& v : shifted) v += 10.0;
  const auto m = tau_grid(parse_tau_grid("octave"), y.size(), 100.0);
  const auto a = allan_variance(cumsum_of(y).s, 100.0, m),
             b = allan_variance(cumsum_of(shifted).s, 100.0, m);
  for (size_t t = 0; t < m.size(); ++t) EXPECT_NEAR(b[t].avar / a[t].avar, 1.0, 1e-9) << m[t];
}

TEST(AllanDeviation, RejectsAveragingFactorsOutOfRange) {
  CumulativeSum c = cumsum_of(make_record(100, 1, 0));
  EXPECT_THROW(allan_variance(c.s, 100.0, {51}), std::invalid_argument);
  EXPECT_THROW(allan_variance(c.s, 100.0, {0}), std::invalid_argument);
  EXPECT_THROW(allan_variance(c.s, 100.0, {4, 2}), std::invalid_argument);
}

TEST(AllanTauGrid, GridsAndLimits) {
  EXPECT_EQ(tau_grid(parse_tau_grid("octave"), 100, 10.0),
            (std::vector<int64_t>{1, 2, 4, 8, 16, 32}));
  EXPECT_EQ(tau_grid(parse_tau_grid("decade"), 1000, 10.0),
            (std::vector<int64_t>{1, 2, 4, 10, 20, 40, 100, 200, 400}));
  const auto log = tau_grid(parse_tau_grid("log:10"), 2000, 100.0);
  EXPECT_EQ(log.front(), 1);
  EXPECT_EQ(log.back(), 1000);
  EXPECT_EQ(log.size(), 10u);
  for (size_t i = 1; i < log.size(); ++i) EXPECT_GT(log[i], log[i - 1]);
  EXPECT_EQ(tau_grid(parse_tau_grid("log:92"), 4320000, 100.0).size(), 92u);
  EXPECT_EQ(tau_grid(parse_tau_grid("list:0.5,0.01,2"), 1000, 100.0),
            (std::vector<int64_t>{1, 50, 200}));
  try {
    tau_grid(parse_tau_grid("list:10"), 1000, 100.0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("record too short for tau 10 s"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(tau_grid(parse_tau_grid("octave"), 1, 100.0), std::invalid_argument);
  EXPECT_THROW(parse_tau_grid("log:x"), std::invalid_argument);
  EXPECT_THROW(parse_tau_grid("weekly"), std::invalid_argument);
  EXPECT_THROW(parse_tau_grid("list:1,-2"), std::invalid_argument);
}

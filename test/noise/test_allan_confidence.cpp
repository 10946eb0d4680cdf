// Allan-deviation intervals against allantools 2024.06 (the peer implementation of Stable32's
// Greenhall edf and Riley's lag-1 ACF noise identification), run once on the same records:
// test/noise/data/make_allan_reference.py made both CSV files (its docstring has the command).
// Records of each power-law noise, white PM to random-walk FM, octave τ, overlapping and
// non-overlapping: the edf for the record's true noise type, the noise type identified at each
// τ (lag-1 ACF from 30 decimated points, B1 ratio and R(n) below), and the 68.3 % interval, each
// within ±15 % of allantools' (the target; the edf within 1e-5, as the algorithm is the same).

#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace forearm;

namespace {

const std::string kDataDir = std::string(FOREARM_SOURCE_DIR) + "/test/noise/data/";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// One cumulative sum per column of the records file.
std::map<std::string, CumulativeSum> read_records() {
  std::ifstream f(kDataDir + "allan_power_law_records.csv");
  EXPECT_TRUE(f) << "missing allan_power_law_records.csv";
  std::string line;
  std::getline(f, line);
  const auto names = split(line);
  std::map<std::string, CumulativeSum> out;
  while (std::getline(f, line)) {
    const auto cells = split(line);
    for (size_t i = 0; i < names.size(); ++i) cumsum_push(out[names[i]], std::stod(cells[i]));
  }
  return out;
}

struct Ref {
  std::string noise;
  AllanMode mode;
  int64_t m;
  double adev;
  std::string alpha_id, edf_id, edf_true, lo, hi, alpha_b1;  // empty: allantools has none
};

std::vector<Ref> read_reference() {
  std::ifstream f(kDataDir + "allan_power_law_reference.csv");
  EXPECT_TRUE(f) << "missing allan_power_law_reference.csv";
  std::string line;
  std::vector<Ref> out;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("noise,", 0) == 0) continue;
    const auto c = split(line);
    EXPECT_EQ(c.size(), 10u) << line;
    if (c.size() != 10) continue;
    out.push_back({c[0],
                   c[1] == "overlapping" ? AllanMode::kOverlapping : AllanMode::kNonOverlapping,
                   std::stoll(c[2]), std::stod(c[3]), c[4], c[5], c[6], c[7], c[8], c[9]});
  }
  return out;
}

AllanNoiseType type_named(const std::string& name) {
  for (auto t : {AllanNoiseType::kWhitePm, AllanNoiseType::kFlickerPm, AllanNoiseType::kWhite,
                 AllanNoiseType::kFlicker, AllanNoiseType::kRandomWalk}) {
    if (noise_type_name(t) == name) return t;
  }
  ADD_FAILURE() << "unknown noise " << name;
  return AllanNoiseType::kWhite;
}

}  // namespace

TEST(AllanConfidence, GreenhallEdfMatchesAllantoolsForEveryNoiseAndMode) {
  const auto refs = read_reference();
  ASSERT_GT(refs.size(), 100u);
  int compared = 0;
  for (const Ref& r : refs) {
    if (r.edf_true.empty()) continue;
    const double edf = allan_edf(type_named(r.noise), 4096, r.m, r.mode);
    EXPECT_NEAR(edf / std::stod(r.edf_true), 1.0, 1e-5)
        << r.noise << " m=" << r.m << (r.mode == AllanMode::kOverlapping ? " overlapping" : "");
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

TEST(AllanConfidence, WhitePmEdfWhereAllantoolsHasNoFormulaIsTheExactSum) {
  // White PM: consecutive second differences z of the phase share points, correlation
  // ρ = −4/6 at lag m, none beyond 2m. Non-overlapping with M = 2 terms (m = 1200 of 4096):
  // var(z1² + z2²) = 2σ⁴(2 + 2ρ²), so edf = 2·mean²/var = 2/(1 + ρ²).
  const double rho2 = 16.0 / 36.0;
  EXPECT_NEAR(allan_edf(AllanNoiseType::kWhitePm, 4096, 1200, AllanMode::kNonOverlapping),
              2.0 / (1.0 + rho2), 1e-12);
  // Overlapping, M = 1697 terms at stride τ0, r = M/m = 1.41: pairs at lag m only, a share
  // 2(1 − 1/r) of the M² pairs, so edf = M/(1 + 2(1 − 1/r)ρ²).
  const int64_t m = 1200, M = 4096 - 2 * m + 1;
  const double r = double(M) / m;
  EXPECT_NEAR(allan_edf(AllanNoiseType::kWhitePm, 4096, m, AllanMode::kOverlapping),
              M / (1.0 + 2.0 * (1.0 - 1.0 / r) * rho2), 1e-9);
}

TEST(AllanConfidence, NoiseTypeAndIntervalsMatchAllantoolsPerTau) {
  auto records = read_records();
  const auto refs = read_reference();
  int ids = 0, id_agree = 0, intervals = 0, b1_agree = 0, b1 = 0;
  double worst = 0;
  for (const Ref& r : refs) {
    const auto& s = records.at(r.noise).s;
    const auto curve = allan_variance(s, 1.0, {r.m}, {r.mode});
    ASSERT_EQ(curve.size(), 1u);
    EXPECT_NEAR(std::sqrt(curve[0].avar) / r.adev, 1.0, 1e-8) << r.noise << " m=" << r.m;
    const auto iv = allan_intervals(curve, s, r.mode, 0.683)[0];
    if (r.alpha_id.empty()) {  // under 30 points: Stable32's B1 ratio, R(n) for PM
      EXPECT_EQ(iv.noise_id, NoiseIdMethod::kB1Ratio) << r.noise << " m=" << r.m;
      ++b1;
      b1_agree += power_law_alpha(iv.noise) == std::stoi(r.alpha_b1);
      EXPECT_EQ(power_law_alpha(iv.noise), std::stoi(r.alpha_b1)) << r.noise << " m=" << r.m;
    } else {
      EXPECT_EQ(iv.noise_id, NoiseIdMethod::kLag1Acf);
      ++ids;
      id_agree += power_law_alpha(iv.noise) == std::stoi(r.alpha_id);
      EXPECT_EQ(power_law_alpha(iv.noise), std::stoi(r.alpha_id)) << r.noise << " m=" << r.m;
    }
    if (r.lo.empty()) continue;
    for (auto [mine, theirs] : {std::pair{iv.lo, std::stod(r.lo)}, {iv.hi, std::stod(r.hi)}}) {
      worst = std::max(worst, std::fabs(mine / theirs - 1.0));
      EXPECT_NEAR(mine / theirs, 1.0, 0.15) << r.noise << " m=" << r.m;
    }
    // Interval widths too, relative to the ADEV: the ±15 % that matters for short intervals.
    EXPECT_NEAR((iv.hi - iv.lo) / (std::stod(r.hi) - std::stod(r.lo)), 1.0, 0.15)
        << r.noise << " m=" << r.m;
    ++intervals;
  }
  std::printf(
      "lag-1 ACF ids agreeing with allantools: %d/%d; intervals compared: %d, worst "
      "bound ratio |x−1| = %.2e; B1-ratio ids agreeing: %d/%d\n",
      id_agree, ids, intervals, worst, b1_agree, b1);
  EXPECT_GT(ids, 60);
  EXPECT_GT(intervals, 100);
  EXPECT_EQ(b1, 30);
}

TEST(AllanConfidence, FlickerFmNonOverlappingEdfFollowsTheClusters) {
  // SP 1065's Table 5 flicker formula, applied at m = 1 to the decimated series, gives edf ≈ 1 at
  // every τ; Greenhall's edf follows the number of terms summed, ⌊N/m⌋ − 1.
  const int64_t N = 100000;
  double prev = 1e300;
  for (int64_t m : {1, 10, 100, 1000, 10000}) {
    const double e = allan_edf(AllanNoiseType::kFlicker, N, m, AllanMode::kNonOverlapping);
    const double terms = double(N / m - 1);
    EXPECT_GT(e, 0.4 * terms) << m;
    EXPECT_LE(e, terms) << m;
    EXPECT_LT(e, prev);
    prev = e;
  }
}

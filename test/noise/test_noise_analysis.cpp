// The drift check's reasons for not running: a record shorter than three drift bins says so,
// a long record (20 000 s at 1 Hz) without a complete gyro or accelerometer triad says that and
// not that it is short, and 20 000 s at 1 Hz with both triads runs it.

#include "noise/noise_analysis.hpp"
#include "noise/noise_processes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace forearm;

namespace {

// White noise on the given columns, `rows` rows at 1 Hz, through the accumulator as the tool
// does; returns finish_drift's reason (empty when the check ran).
std::string drift_reason(const std::vector<int>& columns, int64_t rows, bool* ran = nullptr) {
  RecordInfo info;
  info.rows = rows;
  info.rate_hz = 1.0;
  for (int c : columns) info.present[c] = true;
  NoiseAnalysisSettings s;
  s.grid = parse_tau_grid("octave");
  NoiseAccumulator acc = make_noise_accumulator(info, analysable_columns(info), true, s);
  NoiseSettings ns;
  ns.white_density = 1e-3;
  const NoiseModel model = make_noise_model(ns, 1.0);
  NoiseRng rng = make_noise_rng(7);
  NoiseState st = make_noise_state(model, rng);
  std::vector<double> buf(rows * kRecordCols, NAN);
  for (int64_t r = 0; r < rows; ++r) {
    for (int c : columns) buf[r * kRecordCols + c] = noise_step(model, st, rng);
  }
  noise_accumulate(acc, buf.data(), rows);
  const auto axes = finish_axes(acc, s);
  std::string why;
  const auto drift = finish_drift(acc, axes, s, &why);
  if (ran) *ran = drift.has_value();
  return why;
}

}  // namespace

TEST(NoiseAnalysis, DriftCheckRunsOnTwentyThousandSecondsAtOneHertz) {
  bool ran = false;
  const std::string why =
      drift_reason({kColAx, kColAy, kColAz, kColGx, kColGy, kColGz}, 20000, &ran);
  EXPECT_TRUE(ran) << why;
  EXPECT_EQ(why, "");
}

TEST(NoiseAnalysis, ShortRecordIsCalledShortAndMissingAxesAreNamed) {
  bool ran = true;
  // 12 s at 1 Hz: two bins of 5 s, fewer than the bias bin and two streams need.
  const std::string short_why = drift_reason({kColGx, kColGy, kColGz}, 12, &ran);
  EXPECT_FALSE(ran);
  EXPECT_EQ(short_why, "record shorter than three drift bins of 5 s (12 samples)");
  const std::string axes_why = drift_reason({kColGx, kColGz}, 20000, &ran);
  EXPECT_FALSE(ran);
  EXPECT_EQ(axes_why, "needs all three gyro or all three accelerometer axes");
}

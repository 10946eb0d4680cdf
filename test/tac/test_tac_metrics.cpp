// TAC metrics (thesis eq. 5.22–5.23, Fig. 5.12; ISO 9241-9) on hand-built trajectories; every
// expected value is worked out by hand in the comment next to it.
#include "tac/tac_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

// Samples 0.1 s apart, from t = 0.
Trajectory path(std::initializer_list<Vec2> points) {
  Trajectory t;
  int64_t utime = 1'000'000;
  for (const Vec2& p : points) {
    t.push_back({utime, p});
    utime += 100'000;
  }
  return t;
}

const TargetCircle kRight{Vec2(0.5, 0.0), 0.1};  // circle at x = 0.5, edge at x = 0.4 and 0.6
const MetricsSettings kDefault{};                // first movement: 1° = 0.01745 rad from home

TEST(TacMetrics, InsideIncludesTheEdge) {
  EXPECT_TRUE(inside(kRight, Vec2(0.5, 0.0)));
  EXPECT_TRUE(inside({Vec2(0, 0), 1.0}, Vec2(0.6, 0.8)));  // |(0.6, 0.8)| = 1 exactly
  EXPECT_FALSE(inside(kRight, Vec2(0.39, 0.0)));
  EXPECT_FALSE(inside(kRight, Vec2(0.5, 0.11)));
}

TEST(TacMetrics, StraightLineHasPathEfficiencyOne) {
  // start at sample 1; s0 = sample 2 (0.05 rad ≥ 1°); s1 = sample 6 (0.45 is inside).
  const Trajectory t =
      path({{0, 0}, {0, 0}, {0.05, 0}, {0.15, 0}, {0.25, 0}, {0.35, 0}, {0.45, 0}, {0.5, 0}});
  EXPECT_EQ(first_movement_index(t, 1, kRight, kDefault), 2);
  EXPECT_EQ(final_entry_index(t, 1, kRight), 6);
  // shortest = |0.05 − 0.5| − 0.1 = 0.35; travelled = 0.05 → 0.4 (the edge) = 0.35.
  EXPECT_NEAR(shortest_path(t, 2, kRight), 0.35, 1e-15);
  EXPECT_NEAR(travelled_path(t, 2, 6, kRight), 0.35, 1e-15);
  EXPECT_NEAR(path_efficiency(t, 2, 6, kRight), 1.0, 1e-12);
  // CT = t(6) − t(2) = 0.4 s.
  EXPECT_DOUBLE_EQ(completion_time_s(t, 2, 6), 0.4);
}

TEST(TacMetrics, LShapedPath) {
  // Target at (0.3, 0.4), r 0.1. Path along x to 0.3, then up; entry at (0.3, 0.35).
  const TargetCircle target{Vec2(0.3, 0.4), 0.1};
  const Trajectory t =
      path({{0, 0}, {0.1, 0}, {0.2, 0}, {0.3, 0}, {0.3, 0.1}, {0.3, 0.2}, {0.3, 0.35}});
  const int64_t s0 = first_movement_index(t, 0, target, kDefault);
  const int64_t s1 = final_entry_index(t, 0, target);
  ASSERT_EQ(s0, 1);
  ASSERT_EQ(s1, 6);
  // shortest = |(0.1, 0) − (0.3, 0.4)| − 0.1 = √0.2 − 0.1 = 0.347214;
  // travelled = 0.2 (x: 0.1 → 0.3) + 0.3 (y: 0 → 0.3, the edge) = 0.5; PE = 0.694427.
  EXPECT_NEAR(shortest_path(t, s0, target), 0.34721359549995793, 1e-12);
  EXPECT_NEAR(travelled_path(t, s0, s1, target), 0.5, 1e-12);
  EXPECT_NEAR(path_efficiency(t, s0, s1, target), 0.6944271909999158, 1e-12);
}

TEST(TacMetrics, SquareLWithATinyTargetApproachesOneOverRootTwo) {
  // A corner path of legs a and a to a target of radius r ≪ a: PE = (a√2 − r)/(2a − r) → 1/√2.
  const TargetCircle target{Vec2(1.0, 1.0), 1e-3};
  const Trajectory t = path({{0, 0}, {0.5, 0}, {1.0, 0}, {1.0, 0.5}, {1.0, 1.0}});
  const double expected =
      (std::sqrt(0.5 * 0.5 + 1.0) - 1e-3) / (0.5 + 1.0 - 1e-3);  // s0 = (0.5, 0)
  EXPECT_NEAR(path_efficiency(t, 1, 4, target), expected, 1e-12);
  EXPECT_NEAR(path_efficiency(path({{0, 0}, {0, 0}, {1.0, 0}, {1.0, 1.0}}), 1, 3, target),
              (std::sqrt(2.0) - 1e-3) / (2.0 - 1e-3), 1e-12);
}

TEST(TacMetrics, OvershootIsAnExitAndTheFinalEntryCounts) {
  // 0 home/start, 1 s0, 2 enter (0.45), 3 exit (0.65), 4 final entry (0.55), 5 stays.
  const Trajectory t = path({{0, 0}, {0.2, 0}, {0.45, 0}, {0.65, 0}, {0.55, 0}, {0.5, 0}});
  EXPECT_EQ(overshoot_count(t, 0, kRight), 1);
  EXPECT_EQ(final_entry_index(t, 0, kRight), 4);
  const TrialMetrics m = trial_metrics(t, 0, kRight, true, kDefault);
  EXPECT_EQ(m.s0, 1);
  EXPECT_EQ(m.s1, 4);
  EXPECT_EQ(m.overshoots, 1);
  // CT = t(4) − t(1) = 0.3 s (not to the first entry, 0.1 s).
  EXPECT_NEAR(m.completion_time_s, 0.3, 1e-12);
  // shortest = 0.3 − 0.1 = 0.2; travelled = 0.25 + 0.2 + 0.05 (0.65 → edge at 0.6) = 0.5; PE 0.4.
  EXPECT_NEAR(m.travelled, 0.5, 1e-12);
  EXPECT_NEAR(m.path_efficiency, 0.4, 1e-12);
}

TEST(TacMetrics, ExitsBeforeTheAttemptStartDoNotCount) {
  const Trajectory t = path({{0.5, 0}, {0.9, 0}, {0.9, 0}, {0.5, 0}, {0.9, 0}});
  EXPECT_EQ(overshoot_count(t, 0, kRight), 2);
  EXPECT_EQ(overshoot_count(t, 2, kRight), 1);
}

TEST(TacMetrics, FirstMovementIsTheNamedDistanceFromHome) {
  // 1° = 0.0174533 rad: samples 0.010 and 0.017 are below it, 0.018 is the first beyond.
  const Trajectory t = path({{0, 0}, {0.010, 0}, {0.017, 0}, {0.018, 0}, {0.2, 0}});
  EXPECT_EQ(first_movement_index(t, 0, kRight, kDefault), 3);
  MetricsSettings coarse;
  coarse.first_movement_deg = 5.0;  // 0.0873 rad: only 0.2 is beyond
  EXPECT_EQ(first_movement_index(t, 0, kRight, coarse), 4);
  // From home (the first sample), not from the attempt-start sample: a mouse attempt starts at
  // sample 3 (its movement) and that sample is s0.
  EXPECT_EQ(first_movement_index(t, 3, kRight, kDefault), 3);
  // Never moved: no s0.
  EXPECT_EQ(first_movement_index(path({{0, 0}, {0.001, 0}}), 0, kRight, kDefault), -1);
}

TEST(TacMetrics, FirstEntryCountsAsFirstMovementWhenItComesFirst) {
  // Home already 0.01 rad from the edge of a big threshold: entering is the first movement.
  MetricsSettings coarse;
  coarse.first_movement_deg = 20.0;
  const Trajectory t = path({{0.38, 0}, {0.41, 0}, {0.5, 0}});
  EXPECT_EQ(first_movement_index(t, 0, kRight, coarse), 1);
}

TEST(TacMetrics, UndefinedValuesAreNan) {
  const Trajectory t = path({{0, 0}, {0.2, 0}});
  const TrialMetrics timeout = trial_metrics(t, 0, kRight, false, kDefault);
  EXPECT_TRUE(std::isnan(timeout.completion_time_s));
  EXPECT_TRUE(std::isnan(timeout.path_efficiency));
  EXPECT_EQ(timeout.s1, -1);
  EXPECT_TRUE(std::isnan(completion_time_s(t, -1, 1)));
  // Inside from the start: nothing travelled, PE undefined; CT 0.
  const Trajectory still = path({{0.5, 0}, {0.5, 0}});
  EXPECT_TRUE(std::isnan(path_efficiency(still, 0, 0, kRight)));
  EXPECT_DOUBLE_EQ(completion_time_s(still, 0, 0), 0.0);
}

TEST(TacMetrics, Rates) {
  EXPECT_DOUBLE_EQ(completion_rate(2, 3), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(overshoot_rate(3, 4), 0.75);
  EXPECT_TRUE(std::isnan(completion_rate(0, 0)));
  EXPECT_TRUE(std::isnan(overshoot_rate(0, 0)));
}

TEST(TacMetrics, IndexOfDifficulty) {
  EXPECT_DOUBLE_EQ(index_of_difficulty_bits(0.4, 0.1), std::log2(5.0));  // 0.4/0.1 + 1 = 5
  EXPECT_DOUBLE_EQ(index_of_difficulty_bits(3.0, 1.0), 2.0);
  EXPECT_TRUE(std::isnan(index_of_difficulty_bits(1.0, 0.0)));
}

TEST(TacMetrics, ThroughputAgainstAHandCalculation) {
  // A: D 0.4, W 0.1, ID log2 5 = 2.321928, end 0.02 beyond the centre along +x, MT 0.5 s.
  // B: D 0.3, W 0.2, ID log2 2.5 = 1.321928, end 0.02 short along +y (and 0.01 off-axis), MT 1.5 s.
  std::vector<ThroughputTrial> trials(2);
  trials[0] = {Vec2(0, 0), Vec2(0.42, 0), {Vec2(0.4, 0), 0.05}, 0.5};
  trials[1] = {Vec2(0, 0), Vec2(0.01, 0.28), {Vec2(0, 0.3), 0.1}, 1.5};
  const Throughput tp = throughput(trials);
  EXPECT_EQ(tp.trials, 2);
  // mean ID = (2.321928 + 1.321928)/2 = 1.821928; mean MT = 1 s → 1.821928 bit/s.
  EXPECT_NEAR(tp.id_nominal_bits, 1.8219280948873622, 1e-12);
  EXPECT_NEAR(tp.mean_movement_time_s, 1.0, 1e-15);
  EXPECT_NEAR(tp.throughput_nominal, 1.8219280948873622, 1e-12);
  // dx = {+0.02, −0.02}: SD (n − 1) = √0.0008 = 0.0282843, We = 4.133·SD = 0.1168989;
  // De = (0.42 + 0.28)/2 = 0.35; IDe = log2(0.35/0.1168989 + 1) = 1.9978489 bit; TPe = IDe/1 s.
  // Pooled over both (not ISO: two conditions, one trial each):
  EXPECT_NEAR(tp.throughput_effective_pooled, 1.9978488993856995, 1e-12);
  // Per condition (ISO 9241-9) there is no spread from one trial: no TPe.
  EXPECT_EQ(tp.conditions, 2);
  EXPECT_EQ(tp.conditions_effective, 0);
  EXPECT_TRUE(std::isnan(tp.throughput_effective));
  EXPECT_TRUE(std::isnan(tp.we));
}

TEST(TacMetrics, EffectiveThroughputIsComputedPerConditionAndAveraged) {
  // Condition A: D 0.4 along x, W 0.1; ends 0.42 and 0.38 (dx ±0.02), MT 0.5 and 0.7 s.
  // Condition B: D 0.3 along y, W 0.2; ends 0.31 and 0.27 (dx +0.01, −0.03), MT 1 and 2 s.
  const std::vector<ThroughputTrial> trials = {
      {Vec2(0, 0), Vec2(0.42, 0), {Vec2(0.4, 0), 0.05}, 0.5},
      {Vec2(0, 0), Vec2(0.38, 0), {Vec2(0.4, 0), 0.05}, 0.7},
      {Vec2(0, 0), Vec2(0, 0.31), {Vec2(0, 0.3), 0.1}, 1.0},
      {Vec2(0, 0), Vec2(0, 0.27), {Vec2(0, 0.3), 0.1}, 2.0},
  };
  const Throughput tp = throughput(trials);
  // Both conditions: SD(dx) (n − 1) = √(2 · 0.02²) = 0.0282843, We = 4.133 · SD = 0.1168989.
  const double we = 4.133 * std::sqrt(2 * 0.02 * 0.02);
  const double tpe_a = std::log2(0.40 / we + 1) / 0.6;  // De 0.40, mean MT 0.6 s
  const double tpe_b = std::log2(0.29 / we + 1) / 1.5;  // De 0.29, mean MT 1.5 s
  EXPECT_EQ(tp.conditions, 2);
  EXPECT_EQ(tp.conditions_effective, 2);
  EXPECT_NEAR(tp.we, we, 1e-12);
  EXPECT_NEAR(tp.de, (0.40 + 0.29) / 2, 1e-12);
  EXPECT_NEAR(tp.throughput_effective, (tpe_a + tpe_b) / 2, 1e-12);
  // Pooling instead mixes both spreads: dx = {+0.02, −0.02, +0.01, −0.03} and one We.
  const double mean_dx = -0.005;
  double ss = 0;
  for (double d : {0.02, -0.02, 0.01, -0.03}) ss += (d - mean_dx) * (d - mean_dx);
  const double we_pooled = 4.133 * std::sqrt(ss / 3);
  EXPECT_NEAR(tp.throughput_effective_pooled,
              std::log2((0.42 + 0.38 + 0.31 + 0.27) / 4 / we_pooled + 1) / 1.05, 1e-12);
  // The schedule's nominal distance names the condition, not the distance from home.
  std::vector<ThroughputTrial> shifted = trials;
  shifted[1].home = Vec2(0.01, 0);  // started a little off: D 0.39 from home
  shifted[0].nominal_distance = shifted[1].nominal_distance = 0.4;
  EXPECT_EQ(throughput(shifted).conditions_effective, 2);
  shifted[0].nominal_distance = shifted[1].nominal_distance = NAN;
  EXPECT_EQ(throughput(shifted).conditions_effective, 1);
}

TEST(TacMetrics, ThroughputNeedsTwoTrialsForTheEffectiveWidth) {
  const Throughput one = throughput({{Vec2(0, 0), Vec2(0.4, 0), {Vec2(0.4, 0), 0.05}, 0.5}});
  EXPECT_EQ(one.trials, 1);
  EXPECT_NEAR(one.throughput_nominal, std::log2(5.0) / 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(one.throughput_effective));
  EXPECT_TRUE(std::isnan(one.throughput_effective_pooled));
  EXPECT_EQ(throughput({}).trials, 0);
  // A trial with no time (a timeout) is left out.
  EXPECT_EQ(throughput({{Vec2(0, 0), Vec2(0.4, 0), {Vec2(0.4, 0), 0.05}, NAN}}).trials, 0);
}

TEST(TacMetrics, ThroughputTrialTakesHomeAndTheDwellEnd) {
  const Trajectory t = path({{0, 0}, {0.3, 0}, {0.45, 0}, {0.52, 0}});
  TrialMetrics m;
  m.completion_time_s = 0.2;
  const ThroughputTrial tt = throughput_trial(t, kRight, m);
  EXPECT_EQ(tt.home, Vec2(0, 0));
  EXPECT_EQ(tt.end, Vec2(0.52, 0));
  EXPECT_EQ(tt.movement_time_s, 0.2);
}

TEST(TacMetrics, DefinitionNamesVersionAndThreshold) {
  MetricsSettings s;
  s.first_movement_deg = 2.5;
  const nlohmann::json d = metrics_definition(s);
  EXPECT_EQ(d["version"], kTacMetricsVersion);
  EXPECT_EQ(d["first_movement"]["threshold_deg"], 2.5);
  for (const char* key : {"completion_time_s", "path_efficiency", "overshoots", "overshoot_rate",
                          "completion_rate", "throughput", "final_entry", "inside"})
    EXPECT_TRUE(d.contains(key)) << key;
  EXPECT_EQ(d["throughput"]["effective_width_factor"], 4.133);
}

}  // namespace
}  // namespace forearm

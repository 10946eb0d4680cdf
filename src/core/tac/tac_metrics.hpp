#pragma once
// TAC performance metrics, each one function on a recorded set-point trajectory (thesis §3.7,
// §5.5 "Metrics", eq. 5.22–5.23, Fig. 5.12), plus ISO 9241-9 throughput per run.
//
//  - inside:           |φ − centre| ≤ radius (circles for every task, see tac_schedule.hpp).
//  - home:             the first sample of the trajectory, i.e. the set-point when the target
//                      was shown (before the attempt starts the set-point does not move: control
//                      is off for IMU and EMG, and the mouse's attempt starts with its movement).
//  - first movement s0: the first sample from the attempt start on whose distance from home is
//                      ≥ the threshold (1° by default), or the first sample inside the target if
//                      that comes earlier. A distance, not a speed, so that it does not depend on
//                      the sample rate or on noise in differences; from home, not from the
//                      attempt-start sample, so that a mouse attempt (started by the movement)
//                      is timed like a click-started one.
//  - final entry s1:   the last sample that is inside while the sample before it was outside (or
//                      that is the attempt-start sample and inside).
//  - CT (eq. 5.23):    t(s1) − t(s0), sample times; the dwell is after s1, so it is excluded.
//  - PE (eq. 5.22):    shortest / travelled. shortest = max(0, |φ(s0) − c| − r), i.e. ending
//                      at the target's edge; travelled = the polyline from s0 to the point
//                      where the segment into s1 crosses the edge (so both paths end on the edge
//                      and a straight line gives exactly 1, whatever the sample rate).
//  - overshoots:       exits (inside → outside) after the attempt start; each is an exit before
//                      the dwell completed, since completing it ends the trial.
//  - overshoot rate:   total overshoots / trials counted, completion rate: successes / trials
//                      counted; aborted trials are not counted.
//  - throughput:       per run over its successful trials. Nominal: ID_i = log2(D_i/W_i + 1),
//                      D_i = |c − φ(home)|, W_i = 2 r_i, TP = mean(ID)/mean(MT). Effective:
//                      axis u_i = (c − φ(home))/D_i, end point φ(end) at dwell completion,
//                      dx_i = (φ(end) − c)·u_i; per condition (one nominal distance and width,
//                      as ISO 9241-9 and Soukoreff & MacKenzie 2004 compute it) with ≥ 2 trials:
//                      We = 4.133 · SD(dx) (n − 1), De = mean of (φ(end) − φ(home))·u_i,
//                      IDe = log2(De/We + 1), TPe_c = IDe / mean(MT); TPe = mean over the
//                      conditions ("mean of means"). A schedule that draws every target anew
//                      (the thesis' cursor task) has one trial per condition and so no ISO TPe;
//                      the spread pooled over all trials is kept beside it, labelled as such.
//                      MT = CT. Units: bit/s, with distances in whatever unit φ has.
// Undefined values are NaN. metrics_definition() states all of this, with a version, for
// every results file.

#include "common/quaternion.hpp"
#include "orientation/orientation_control.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace forearm {

inline constexpr const char* kTacMetricsVersion = "forearm-tac-metrics/2";
// ISO 9241-9: We = 4.133·SD, the width that holds 96 % of a normal end-point distribution.
inline constexpr double kEffectiveWidthFactor = 4.133;

struct TrajectorySample {
  int64_t utime = 0;            // host µs of the set-point
  Vec2 phi_rad = Vec2::Zero();  // (φ1, φ2)
};
using Trajectory = std::vector<TrajectorySample>;

struct TargetCircle {
  Vec2 centre = Vec2::Zero();
  double radius = 0;
};

struct MetricsSettings {
  double first_movement_deg = 1.0;  // distance from the attempt-start set-point
  // What the participant could do with the control mode during a trial: part of what CT and PE
  // mean, so metrics.json states it (orientation_control.hpp; the tracker enforces it).
  ClutchRule clutch = ClutchRule::kOneActivationPerTrial;
};

bool inside(const TargetCircle& target, const Vec2& phi);
// The one first-movement test, shared by the trial's event and by first_movement_index().
bool moved(const MetricsSettings& settings, const Vec2& home, const Vec2& phi);

// Indices into the trajectory, from start_index (the attempt-start sample) on; -1 when absent.
int64_t first_movement_index(const Trajectory& trajectory, int64_t start_index,
                             const TargetCircle& target, const MetricsSettings& settings);
int64_t final_entry_index(const Trajectory& trajectory, int64_t start_index,
                          const TargetCircle& target);
int overshoot_count(const Trajectory& trajectory, int64_t start_index, const TargetCircle& target);

// CT in s between samples s0 and s1 (eq. 5.23); NaN if either is −1.
double completion_time_s(const Trajectory& trajectory, int64_t s0, int64_t s1);
// max(0, |φ(s0) − c| − r).
double shortest_path(const Trajectory& trajectory, int64_t s0, const TargetCircle& target);
// Polyline s0 → edge crossing into s1 (see above); 0 when s0 == s1.
double travelled_path(const Trajectory& trajectory, int64_t s0, int64_t s1,
                      const TargetCircle& target);
// shortest / travelled (eq. 5.22); NaN when the travelled path is 0 or an index is −1.
double path_efficiency(const Trajectory& trajectory, int64_t s0, int64_t s1,
                       const TargetCircle& target);

// Everything one trial gives. CT, PE, s1 only for a successful trial (NaN / −1 otherwise).
struct TrialMetrics {
  int64_t s0 = -1;
  int64_t s1 = -1;
  double completion_time_s = NAN;
  double path_efficiency = NAN;
  double shortest = NAN;
  double travelled = NAN;
  int overshoots = 0;
};
TrialMetrics trial_metrics(const Trajectory& trajectory, int64_t start_index,
                           const TargetCircle& target, bool success,
                           const MetricsSettings& settings);

// One successful trial as throughput sees it.
struct ThroughputTrial {
  Vec2 home = Vec2::Zero();  // set-point when the target was shown
  Vec2 end = Vec2::Zero();   // set-point at dwell completion
  TargetCircle target;
  double movement_time_s = NAN;  // CT
  // The condition's nominal distance (the schedule's: from the previous target's centre or the
  // start configuration); NaN: |centre − home|. With the width it names the condition.
  double nominal_distance = NAN;
};
struct Throughput {
  int trials = 0;
  double id_nominal_bits = NAN;       // mean ID_i
  double throughput_nominal = NAN;    // bit/s
  int conditions = 0;                 // distinct (nominal distance, width)
  int conditions_effective = 0;       // of these, with ≥ 2 trials: the ones TPe averages
  double we = NAN;                    // effective width, mean over those conditions
  double de = NAN;                    // effective distance, mean over those conditions
  double id_effective_bits = NAN;     // mean IDe over those conditions
  double throughput_effective = NAN;  // bit/s, ISO 9241-9 per condition, mean of the conditions
  double throughput_effective_pooled = NAN;  // bit/s, one We over all trials (not ISO)
  double mean_movement_time_s = NAN;
};
// A successful trial's entry: home = first sample, end = last sample (the dwell-completing one).
ThroughputTrial throughput_trial(const Trajectory& trajectory, const TargetCircle& target,
                                 const TrialMetrics& metrics);
double index_of_difficulty_bits(double distance, double width);
Throughput throughput(const std::vector<ThroughputTrial>& trials);

// Rates over counted (not aborted) trials; NaN for no trials.
double completion_rate(int successes, int trials);
double overshoot_rate(int overshoots, int trials);

// How each metric is computed, with kTacMetricsVersion and the settings, for results files.
nlohmann::json metrics_definition(const MetricsSettings& settings);

}  // namespace forearm

#include "tac/tac_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace forearm {

using nlohmann::json;

bool inside(const TargetCircle& target, const Vec2& phi) {
  return (phi - target.centre).norm() <= target.radius;
}

bool moved(const MetricsSettings& settings, const Vec2& home, const Vec2& phi) {
  return (phi - home).norm() >= deg_to_rad(settings.first_movement_deg);
}

namespace {

bool valid(const Trajectory& t, int64_t i) { return i >= 0 && i < static_cast<int64_t>(t.size()); }

bool inside_at(const Trajectory& t, const TargetCircle& target, int64_t i) {
  return inside(target, t[i].phi_rad);
}

// The parameter u in [0, 1] where the segment a → b (a outside, b inside) first meets the edge.
double entry_crossing(const Vec2& a, const Vec2& b, const TargetCircle& target) {
  const Vec2 d = b - a;
  const Vec2 f = a - target.centre;
  const double dd = d.squaredNorm();
  if (dd == 0) return 0;
  const double fd = f.dot(d);
  const double disc =
      std::max(0.0, fd * fd - dd * (f.squaredNorm() - target.radius * target.radius));
  return std::clamp((-fd - std::sqrt(disc)) / dd, 0.0, 1.0);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

int64_t first_movement_index(const Trajectory& t, int64_t start_index, const TargetCircle& target,
                             const MetricsSettings& settings) {
  if (!valid(t, start_index)) return -1;
  const Vec2 home = t.front().phi_rad;
  for (int64_t i = start_index; i < static_cast<int64_t>(t.size()); ++i)
    if (moved(settings, home, t[i].phi_rad) || inside_at(t, target, i)) return i;
  return -1;
}

int64_t final_entry_index(const Trajectory& t, int64_t start_index, const TargetCircle& target) {
  if (!valid(t, start_index)) return -1;
  int64_t last = -1;
  for (int64_t i = start_index; i < static_cast<int64_t>(t.size()); ++i)
    if (inside_at(t, target, i) && (i == start_index || !inside_at(t, target, i - 1))) last = i;
  return last;
}

int overshoot_count(const Trajectory& t, int64_t start_index, const TargetCircle& target) {
  if (!valid(t, start_index)) return 0;
  int exits = 0;
  for (int64_t i = start_index + 1; i < static_cast<int64_t>(t.size()); ++i)
    if (inside_at(t, target, i - 1) && !inside_at(t, target, i)) ++exits;
  return exits;
}

double completion_time_s(const Trajectory& t, int64_t s0, int64_t s1) {
  if (!valid(t, s0) || !valid(t, s1)) return NAN;
  return static_cast<double>(t[s1].utime - t[s0].utime) * 1e-6;
}

double shortest_path(const Trajectory& t, int64_t s0, const TargetCircle& target) {
  if (!valid(t, s0)) return NAN;
  return std::max(0.0, (t[s0].phi_rad - target.centre).norm() - target.radius);
}

double travelled_path(const Trajectory& t, int64_t s0, int64_t s1, const TargetCircle& target) {
  if (!valid(t, s0) || !valid(t, s1) || s1 < s0) return NAN;
  if (s1 == s0) return 0;
  double length = 0;
  for (int64_t i = s0; i + 1 < s1; ++i) length += (t[i + 1].phi_rad - t[i].phi_rad).norm();
  const Vec2& a = t[s1 - 1].phi_rad;
  const Vec2& b = t[s1].phi_rad;
  return length + entry_crossing(a, b, target) * (b - a).norm();
}

double path_efficiency(const Trajectory& t, int64_t s0, int64_t s1, const TargetCircle& target) {
  const double travelled = travelled_path(t, s0, s1, target);
  if (!(travelled > 0)) return NAN;
  return shortest_path(t, s0, target) / travelled;
}

TrialMetrics trial_metrics(const Trajectory& t, int64_t start_index, const TargetCircle& target,
                           bool success, const MetricsSettings& settings) {
  TrialMetrics m;
  m.overshoots = overshoot_count(t, start_index, target);
  m.s0 = first_movement_index(t, start_index, target, settings);
  if (!success) return m;
  m.s1 = final_entry_index(t, start_index, target);
  m.completion_time_s = completion_time_s(t, m.s0, m.s1);
  m.shortest = shortest_path(t, m.s0, target);
  m.travelled = travelled_path(t, m.s0, m.s1, target);
  m.path_efficiency = path_efficiency(t, m.s0, m.s1, target);
  return m;
}

ThroughputTrial throughput_trial(const Trajectory& t, const TargetCircle& target,
                                 const TrialMetrics& m) {
  ThroughputTrial out;
  out.target = target;
  out.movement_time_s = m.completion_time_s;
  if (!t.empty()) {
    out.home = t.front().phi_rad;
    out.end = t.back().phi_rad;
  }
  return out;
}

double index_of_difficulty_bits(double distance, double width) {
  if (!(width > 0) || !(distance >= 0)) return NAN;
  return std::log2(distance / width + 1.0);
}

Throughput throughput(const std::vector<ThroughputTrial>& trials) {
  Throughput tp;
  struct Condition {
    std::vector<double> mts, dx, moved_along;
  };
  // Keyed by the nominal distance and width exactly: a schedule repeats a condition with the
  // same numbers, and two drawn anew are different conditions however close.
  std::map<std::pair<double, double>, Condition> conditions;
  std::vector<double> ids, mts, dx, moved_along;
  for (const ThroughputTrial& tr : trials) {
    const Vec2 to_target = tr.target.centre - tr.home;
    const double d = to_target.norm();
    // A trial without a direction (start at the centre) or a time has no place in Fitts' law.
    if (!(d > 0) || !std::isfinite(tr.movement_time_s)) continue;
    const Vec2 axis = to_target / d;
    const double w = 2.0 * tr.target.radius;
    ids.push_back(index_of_difficulty_bits(d, w));
    mts.push_back(tr.movement_time_s);
    dx.push_back((tr.end - tr.target.centre).dot(axis));
    moved_along.push_back((tr.end - tr.home).dot(axis));
    Condition& c = conditions[{std::isfinite(tr.nominal_distance) ? tr.nominal_distance : d, w}];
    c.mts.push_back(mts.back());
    c.dx.push_back(dx.back());
    c.moved_along.push_back(moved_along.back());
  }
  tp.trials = static_cast<int>(ids.size());
  if (ids.empty()) return tp;
  tp.mean_movement_time_s = mean(mts);
  tp.id_nominal_bits = mean(ids);
  tp.throughput_nominal = tp.id_nominal_bits / tp.mean_movement_time_s;
  tp.conditions = static_cast<int>(conditions.size());
  std::vector<double> we, de, ide, tpe;
  for (const auto& [key, c] : conditions) {
    if (c.mts.size() < 2) continue;  // no spread from one trial
    we.push_back(kEffectiveWidthFactor * sample_sd(c.dx));
    de.push_back(mean(c.moved_along));
    ide.push_back(index_of_difficulty_bits(de.back(), we.back()));
    tpe.push_back(ide.back() / mean(c.mts));
  }
  tp.conditions_effective = static_cast<int>(tpe.size());
  if (!tpe.empty()) {
    tp.we = mean(we);
    tp.de = mean(de);
    tp.id_effective_bits = mean(ide);
    tp.throughput_effective = mean(tpe);
  }
  tp.throughput_effective_pooled =
      index_of_difficulty_bits(mean(moved_along), kEffectiveWidthFactor * sample_sd(dx)) /
      tp.mean_movement_time_s;
  return tp;
}

double completion_rate(int successes, int trials) {
  return trials > 0 ? static_cast<double>(successes) / trials : NAN;
}

double overshoot_rate(int overshoots, int trials) {
  return trials > 0 ? static_cast<double>(overshoots) / trials : NAN;
}

json metrics_definition(const MetricsSettings& settings) {
  return {
      {"version", kTacMetricsVersion},
      {"units", "angles in rad in trajectories, deg where the name says _deg; times in s"},
      {"inside",
       "|phi - centre| <= radius (Euclidean in (phi1, phi2); the prosthesis tolerance is a "
       "radius)"},
      {"first_movement",
       {{"rule",
         "first sample from the attempt start whose distance from home (the first trajectory "
         "sample: the set-point when the target was shown) is >= threshold_deg, or the first "
         "sample inside the target if earlier"},
        {"threshold_deg", settings.first_movement_deg}}},
      {"final_entry",
       "last sample inside the target whose previous sample was outside (or the "
       "attempt-start sample if inside)"},
      {"completion_time_s",
       "eq. 5.23: t(final entry s1) - t(first movement s0), sample times; dwell excluded; "
       "successful trials only"},
      {"path_efficiency",
       "eq. 5.22: shortest / travelled; shortest = max(0, |phi(s0) - centre| - radius) "
       "(ends at the target edge); travelled = polyline from s0 to the edge crossing of "
       "the segment entering s1; successful trials only"},
      {"overshoots",
       "exits (inside -> outside) after the attempt start, i.e. exits before the dwell completed"},
      {"overshoot_rate", "total overshoots / trials (aborted trials not counted)"},
      {"completion_rate", "successful trials / trials (aborted trials not counted)"},
      {"throughput",
       {{"standard", "ISO 9241-9, per run, over its successful trials; MT = completion_time_s"},
        {"nominal",
         "ID_i = log2(D_i / W_i + 1), D_i = |centre - phi(home)|, W_i = 2 radius; "
         "TP = mean(ID) / mean(MT)"},
        {"effective",
         "per condition (nominal distance D: from the previous target's centre, or the start "
         "configuration; width W = 2 radius) with >= 2 trials: axis u_i = (centre - phi(home)) / "
         "|centre - phi(home)|; dx_i = (phi(dwell end) - centre) . u_i; We = 4.133 * SD(dx) "
         "(n - 1); De = mean((phi(dwell end) - phi(home)) . u_i); IDe = log2(De / We + 1); "
         "TPe_c = IDe / mean(MT); TPe = mean of TPe_c over the conditions (ISO 9241-9, "
         "Soukoreff & MacKenzie 2004); we, de, id_effective_bits: means over those conditions"},
        {"effective_pooled",
         "the same with one We and De over all trials of the run regardless of condition "
         "(not ISO: mixes the spreads of different widths; for schedules that never repeat a "
         "condition)"},
        {"effective_width_factor", kEffectiveWidthFactor}}},
      {"clutch",
       {{"rule", to_string(settings.clutch)},
        {"meaning",
         settings.clutch == ClutchRule::kFree
             ? "the participant could switch control off and on again during a trial"
             : "thesis 5.5: one activation per attempt; the participant's click or "
               "co-contraction during a trial could not switch control off or re-reference it"}}},
      {"undefined", "NaN in memory, null in JSON, empty in CSV"},
  };
}

}  // namespace forearm

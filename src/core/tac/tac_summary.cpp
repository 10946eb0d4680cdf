#include "tac/tac_summary.hpp"

#include <map>
#include <stdexcept>

namespace forearm {

TacTrialRecord make_trial_record(int run, int trial, const ScheduledTarget& target,
                                 const TrialState& state, const TrialConfig& config) {
  if (!trial_finished(state))
    throw std::invalid_argument("make_trial_record: run " + std::to_string(run) + " trial " +
                                std::to_string(trial) + " has not ended (" +
                                to_string(state.phase) + ")");
  TacTrialRecord r;
  r.run = run;
  r.trial = trial;
  r.target = target;
  r.outcome = state.phase;
  r.shown_utime = state.shown_utime;
  r.events = state.events;
  r.trajectory = state.trajectory;
  r.metrics = trial_metrics(state, trial_target(target), config);
  return r;
}

double event_time_s(const TacTrialRecord& r, TrialEventType type, bool last) {
  double t = NAN;
  for (const TrialEvent& e : r.events) {
    if (e.type != type) continue;
    t = static_cast<double>(e.utime - r.shown_utime) * 1e-6;
    if (!last) break;
  }
  return t;
}

double final_entry_time_s(const TacTrialRecord& r) {
  if (r.metrics.s1 < 0 || r.metrics.s1 >= static_cast<int64_t>(r.trajectory.size())) return NAN;
  return static_cast<double>(r.trajectory[r.metrics.s1].utime - r.shown_utime) * 1e-6;
}

double end_time_s(const TacTrialRecord& r) {
  return r.events.empty() ? NAN : static_cast<double>(r.events.back().utime - r.shown_utime) * 1e-6;
}

namespace {

RunSummary summarize(int run, const std::vector<const TacTrialRecord*>& records) {
  RunSummary s;
  s.run = run;
  double ct_sum = 0, pe_sum = 0;
  int pe_count = 0;
  std::vector<ThroughputTrial> tp;
  const TacTrialRecord* previous = nullptr;  // the scheduled target before this one in the run
  for (const TacTrialRecord* r : records) {
    const TacTrialRecord* before = previous;
    previous = r;
    if (r->outcome == TrialPhase::kAborted) {
      ++s.aborted;
      continue;
    }
    ++s.trials;
    s.overshoots += r->metrics.overshoots;
    if (r->outcome != TrialPhase::kSuccess) {
      ++s.timeouts;
      continue;
    }
    ++s.successes;
    ct_sum += r->metrics.completion_time_s;
    if (std::isfinite(r->metrics.path_efficiency)) {
      pe_sum += r->metrics.path_efficiency;
      ++pe_count;
    }
    const TrialTarget target = trial_target(r->target);
    tp.push_back(throughput_trial(r->trajectory, target.circle, r->metrics));
    // The condition's distance as scheduled: from the start configuration, or from the centre
    // of the target before (where the cursor was sent); the first of a run has none.
    if (target.has_start)
      tp.back().nominal_distance = (target.circle.centre - target.start_rad).norm();
    else if (before)
      tp.back().nominal_distance =
          (target.circle.centre - trial_target(before->target).circle.centre).norm();
  }
  s.completion_rate = completion_rate(s.successes, s.trials);
  s.overshoot_rate = overshoot_rate(s.overshoots, s.trials);
  if (s.successes > 0) s.mean_completion_time_s = ct_sum / s.successes;
  if (pe_count > 0) s.mean_path_efficiency = pe_sum / pe_count;
  s.throughput = throughput(tp);
  return s;
}

}  // namespace

std::vector<RunSummary> summarize_runs(const std::vector<TacTrialRecord>& records) {
  std::map<int, std::vector<const TacTrialRecord*>> by_run;
  std::vector<const TacTrialRecord*> all;
  for (const TacTrialRecord& r : records) {
    by_run[r.run].push_back(&r);
    all.push_back(&r);
  }
  std::vector<RunSummary> out;
  for (const auto& [run, list] : by_run) out.push_back(summarize(run, list));
  out.push_back(summarize(0, all));
  return out;
}

}  // namespace forearm

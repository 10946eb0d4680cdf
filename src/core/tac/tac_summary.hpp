#pragma once
// A finished TAC trial as it is kept and written (TacTrialRecord), and the per-run summary of
// a session: completion rate, overshoot rate, mean CT and PE, and ISO 9241-9 throughput (thesis
// §3.7's metrics, tac_metrics.hpp's definitions). Plain values; tac_results does the files.

#include "tac/tac_metrics.hpp"
#include "tac/tac_schedule.hpp"
#include "tac/tac_trial.hpp"

#include <vector>

namespace forearm {

struct TacTrialRecord {
  int run = 0;                                // from 1
  int trial = 0;                              // from 1, within the run
  ScheduledTarget target;                     // as in the schedule (deg)
  TrialPhase outcome = TrialPhase::kAborted;  // success, timeout or aborted
  int64_t shown_utime = 0;
  std::vector<TrialEvent> events;
  Trajectory trajectory;
  TrialMetrics metrics;
};

// What a training phase before the test did (tac_runner.hpp), for its folder and the session
// manifest; its trials are never part of a RunSummary.
struct TrainingTally {
  int placed = 0, reached = 0, timeouts = 0, aborted = 0;
  int64_t began_utime = 0, ended_utime = 0;  // ended_utime 0 while the training runs
  double duration_s() const {
    return ended_utime > began_utime ? double(ended_utime - began_utime) * 1e-6 : 0.0;
  }
};

// Throws std::invalid_argument if the trial has not ended.
TacTrialRecord make_trial_record(int run, int trial, const ScheduledTarget& target,
                                 const TrialState& state, const TrialConfig& config);

// Seconds from "shown" to the first event of a type (the last one for `last`); NaN if none.
double event_time_s(const TacTrialRecord& record, TrialEventType type, bool last = false);
// Seconds from "shown" to the final entry s1 (NaN unless successful) and to the trial's end.
double final_entry_time_s(const TacTrialRecord& record);
double end_time_s(const TacTrialRecord& record);

struct RunSummary {
  int run = 0;     // 0: all runs together
  int trials = 0;  // counted: success + timeout (aborted are not)
  int successes = 0;
  int timeouts = 0;
  int aborted = 0;
  int overshoots = 0;
  double completion_rate = NAN;
  double overshoot_rate = NAN;
  double mean_completion_time_s = NAN;  // over successful trials
  double mean_path_efficiency = NAN;    // over successful trials with a defined PE
  Throughput throughput;                // over successful trials
};

// One summary per run present (ascending), then the whole session (run = 0).
std::vector<RunSummary> summarize_runs(const std::vector<TacTrialRecord>& records);

}  // namespace forearm

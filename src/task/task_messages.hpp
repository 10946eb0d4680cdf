#pragma once
// The task runner's state and finished trials as LCM messages (TASK_STATE, TRIAL_RESULT): plain
// conversions, so that what the bus carries and what the results folder holds are one record.

#include "tac/tac_results.hpp"
#include "tac/tac_runner.hpp"

#include "forearm/task_state_t.hpp"
#include "forearm/trial_result_t.hpp"

#include <string>

namespace forearm::task {

// task_state_t.phase for the runner's view: idle, waiting (preparing, or shown and not started),
// running, in target, success / timeout (the interval after a trial; an aborted one shows as
// waiting), break (between runs, paused), done; the training between its targets is idle (with
// task_state_t.training set, and clutch free while it lasts).
int8_t task_phase(const RunnerView& view);

task_state_t task_state_message(const RunnerView& view, const TacRunner& runner,
                                const TacSessionInfo& info, const std::string& schedule_id);

// Times in s since the target was shown; NaN for events that did not happen (trial_result_t).
trial_result_t trial_result_message(const TacTrialRecord& record, const TacSessionInfo& info,
                                    TacTask task, const std::string& schedule_id);

}  // namespace forearm::task

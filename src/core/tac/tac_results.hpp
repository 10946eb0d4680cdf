#pragma once
// The TAC results of one session folder, written as the trials happen so that an aborted or crashed
// session keeps every finished trial, and read back to recompute every metric from the raw
// trajectories (which must give the same numbers).
//
// <dir>/schedule.json            the target list used (tac_schedule.hpp format)
// <dir>/metrics.json             metrics_definition(): how each metric is computed, version
// <dir>/trials.jsonl             line 1 {"type":"session", ids, schedule id, "metrics": {…}};
//                                then one {"type":"trial", …} line per finished trial
// <dir>/trials.csv               line 1 "# forearm-tac-results 1; metrics: {…}" (skip it, e.g.
//                                pandas skiprows=1), a header, one line per finished trial
// <dir>/trajectories/runR_trialNN.csv   utime,phi1_rad,phi2_rad: every set-point the trial saw
// <dir>/summary.json             per-run summaries, replaced (write + rename) after each trial
//
// Per trial the trajectory file is written first and the two lines after it, each file flushed:
// a trial line never names a missing trajectory, and a process killed at any point leaves every
// earlier trial complete (a torn last line is skipped on reading, with a warning). Doubles are
// written with 17 significant digits (JSON: shortest round-trip form), so reading gives the
// exact values back. Only std::ofstream here: the algorithms live in tac_metrics / tac_trial.

#include "tac/tac_summary.hpp"

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace forearm {

inline constexpr int kTacResultsVersion = 1;

struct TacSessionInfo {
  std::string session_id;
  std::string participant_id;
  std::string group;   // e.g. "able-bodied", "prosthesis user"
  std::string device;  // "imu", "emg4", "mouse"
};

// "trajectories/run1_trial03.csv"
std::string trajectory_file_name(int run, int trial);

class TacResultsWriter {
 public:
  // Creates the folder (and trajectories/) and writes schedule.json, metrics.json and the first
  // lines of trials.jsonl and trials.csv. Throws std::runtime_error naming the file if it cannot
  // write, and if the folder already holds a trials.jsonl (results are never overwritten).
  TacResultsWriter(const std::string& dir, const TacSessionInfo& info, const TacSchedule& schedule,
                   const MetricsSettings& metrics);
  ~TacResultsWriter();
  TacResultsWriter(const TacResultsWriter&) = delete;
  TacResultsWriter& operator=(const TacResultsWriter&) = delete;

  // Writes the trial (see above) and flushes. Throws std::runtime_error naming the file on failure.
  void append(const TacTrialRecord& record);

  const std::string& dir() const { return dir_; }
  const std::vector<TacTrialRecord>& records() const { return records_; }

 private:
  void write_summary();

  std::string dir_;
  TacSessionInfo info_;
  std::string schedule_id_;
  TacTask task_;
  MetricsSettings metrics_;
  std::ofstream jsonl_;
  std::ofstream csv_;
  std::vector<TacTrialRecord> records_;
};

// A training phase's records (tac_runner.hpp: nothing of it counts), beside the results and
// named so that nothing that reads results (trials.jsonl, summary.json, forearm-report) takes
// them for results:
// <dir>/training/targets.jsonl   line 1 {"type":"training", "training":true, session, task};
//                                then per target {"type":"training_target","training":true, …}
//                                with the trial line's fields (run 0, trial = the target's number)
// <dir>/training/trajectories/run0_trialNN.csv
// <dir>/training/training.json   the TrainingTally ("forearm-tac-training"), written by finish()
class TacTrainingWriter {
 public:
  // Creates <dir>/training and the first line. Throws std::runtime_error naming the file.
  TacTrainingWriter(const std::string& dir, const TacSessionInfo& info, TacTask task);
  void append(const TacTrialRecord& record);
  void finish(const TrainingTally& tally);
  std::string dir() const { return dir_; }

 private:
  std::string dir_;
  TacSessionInfo info_;
  TacTask task_;
  std::ofstream jsonl_;
};

struct TacSessionData {
  TacSessionInfo info;
  TacSchedule schedule;
  MetricsSettings metrics;
  std::string metrics_version;
  std::vector<TacTrialRecord> trials;  // as written (metrics as stored, not recomputed)
  std::vector<std::string> warnings;   // e.g. a torn last line
};

// Reads a session folder. Throws std::runtime_error "<file>:<line>: <field>: <what>" for
// anything malformed except a torn last line of trials.jsonl.
TacSessionData read_tac_session(const std::string& dir);

// Replays each trial's raw trajectory through the state machine (the attempt start at its
// recorded sample, an abort at its recorded time) and recomputes every metric with the
// session's settings. Throws std::runtime_error if a trial's target is not the schedule's.
std::vector<TacTrialRecord> recompute_tac_session(const TacSessionData& session);

// Human-readable differences ("run 1 trial 3: completion_time_s 1.2 != 1.3"); empty if the two
// are identical (bitwise; NaN equals NaN).
std::vector<std::string> compare_trial_records(const TacTrialRecord& a, const TacTrialRecord& b);

}  // namespace forearm

#pragma once
// Target schedules of the TAC tests (thesis §5.5, Table 5.1, Fig. 5.13): generated from a seed
// and the distributions of §5.5, saved to a versioned JSON file and loaded back exactly, so that
// every input device and every participant gets the same list (§5.5.1 "Experimental Design").
//
// Tasks and their targets (angles are set-point coordinates: x = φ1 rotation, y = φ2 flexion):
//  - cursor: circles of radius U(1.8°, 9°) at distance U(22.5°, 72°) from the origin and angle
//    U(0, 2π); each one followed by an origin target (same radius distribution, drawn anew).
//  - single_dof: as cursor, but on the horizontal axis, left or right with equal probability
//    (§5.5.2); the φ2 set-point is held at zero by the tracker, not by the schedule.
//  - prosthesis: the hand starts at a configuration at distance U(22.5°, 72°) and angle U(0, 2π)
//    from neutral and must be brought to neutral within the tolerance (9°).
//  - long-term: per day an independent training and test list of prosthesis targets, 3 × 15.
//
// Decisions where the thesis is silent or ambiguous:
//  - Counts are trials: "one run contained 30 trials" (§6.3.1) with every target followed by an
//    origin target, so a cursor run of 30 is 15 peripheral + 15 origin targets, alternating.
//  - The prosthesis tolerance ±9° is a radius about neutral (Fig. 5.13 draws a circle), not a
//    per-joint box: a box would accept 12.7° on the diagonal, and one "inside" rule (distance ≤
//    radius) serves all tasks and the path-efficiency definition.
//  - Random numbers: std::mt19937_64 (its sequence is fixed by the standard) with our own
//    53-bit uniform mapping, because std::uniform_real_distribution differs between standard
//    libraries; the saved file stays the authority anyway.
//
// Angles in schedules are degrees with `_deg` names: the file is written for and by people
// (docs/design.md), and keeping the struct in the file's units makes save/load exact. Conversion to
// rad happens once, in tac_trial (trial_target()).

#include "common/quaternion.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace forearm {

enum class TacTask { kCursor, kProsthesis, kSingleDof };
enum class TargetKind {
  kPeripheral,          // cursor / single-DoF target away from the origin
  kOrigin,              // the target at the origin after each peripheral one
  kStartConfiguration,  // prosthesis: start at start_deg, reach neutral (centre_deg = 0)
};

const char* to_string(TacTask task);
const char* to_string(TargetKind kind);
// Throw std::invalid_argument listing the accepted names.
TacTask parse_tac_task(const std::string& name);
TargetKind parse_target_kind(const std::string& name);

struct ScheduledTarget {
  TargetKind kind = TargetKind::kPeripheral;
  Vec2 centre_deg = Vec2::Zero();  // circle centre (cursor) or neutral (prosthesis)
  double radius_deg = 0;           // circle radius (cursor) or tolerance radius (prosthesis)
  Vec2 start_deg = Vec2::Zero();   // prosthesis start configuration; unused (0) otherwise
};

struct TacRun {
  std::vector<ScheduledTarget> targets;
};

// How a schedule is generated. The presets below reproduce Table 5.1.
struct ScheduleSettings {
  TacTask task = TacTask::kCursor;
  std::string name;  // free text for people, e.g. "cursor-table5.1"
  uint64_t seed = 1;
  int runs = 3;
  int trials_per_run = 30;        // trials, including the origin targets
  bool origin_after_each = true;  // cursor, single-DoF: interleave origin targets
  double radius_min_deg = 1.8, radius_max_deg = 9.0;
  double distance_min_deg = 22.5, distance_max_deg = 72.0;
  double tolerance_deg = 9.0;  // prosthesis: radius about neutral
  double dwell_s = 1.0;
  double timeout_s = 15.0;
};

struct TacSchedule {
  static constexpr int kFormatVersion = 1;
  TacTask task = TacTask::kCursor;
  std::string name;
  double dwell_s = 1.0;
  double timeout_s = 15.0;
  std::vector<TacRun> runs;
  // Provenance only (not part of the id): what generated the list; `has_generator` is false
  // for lists written by hand.
  bool has_generator = false;
  ScheduleSettings generator;
};

// Table 5.1: cursor 3 × 30, prosthesis 3 × 20, single-DoF 3 × 30 (§5.5.2), dwell 1 s, timeout 15 s.
ScheduleSettings cursor_preset(uint64_t seed);
ScheduleSettings prosthesis_preset(uint64_t seed);
ScheduleSettings single_dof_preset(uint64_t seed);

// Throws std::invalid_argument naming the bad field (bounds out of order, odd trials_per_run
// with origin interleaving, non-positive dwell, timeout ≤ dwell, …).
void validate(const ScheduleSettings& settings);
TacSchedule generate_schedule(const ScheduleSettings& settings);

// Long-term protocol (§5.5.3): for each day a training and a test list of 45 prosthesis
// configurations in 3 runs of 15, independent of each other and of the other days; the seeds
// are derived from (seed, day, list) so that any day can be regenerated alone. day from 1.
struct LongTermDay {
  int day = 1;
  TacSchedule training;
  TacSchedule test;
};
LongTermDay long_term_day(uint64_t seed, int day);
std::vector<LongTermDay> long_term_protocol(uint64_t seed, int days);

// Content hash of what a participant is given (task, dwell, timeout, every target in order),
// not of the name or the generator: "fnv1a64:" + 16 hex digits of the canonical JSON. Two
// files with the same id give the same trials.
std::string schedule_id(const TacSchedule& schedule);

// Versioned JSON ("format": "forearm-tac-schedule", "version": 1, "id", …, "runs").
// save throws std::runtime_error naming the file when it cannot be written. load throws
// std::runtime_error "<file>: <field path>: <what is wrong>" for a missing file, bad JSON, an
// unknown format or newer version, a missing or mistyped field, and a stored id that does not
// match the content (an edited list; remove "id" to accept the edit).
void save_schedule(const TacSchedule& schedule, const std::string& path);
TacSchedule load_schedule(const std::string& path);

// The same as text, for embedding (results) and for tests of the error paths.
std::string schedule_to_json_text(const TacSchedule& schedule);
TacSchedule schedule_from_json_text(const std::string& text, const std::string& source_name);

}  // namespace forearm

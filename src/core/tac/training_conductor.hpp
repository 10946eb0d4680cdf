#pragma once
// A simulated test conductor for the training phase before a block's test (thesis §6.3.1: the
// conductor points at spots on the participant's screen, about ten, then the test starts), so
// that simulated sessions run unattended: it places `targets` training targets one at a time,
// each once the previous one has ended and settle_s has passed, then asks for the test (Start
// test), after the training's own list if it has one (the runner places that). Its spots come
// from the block's own distributions (tac_schedule.hpp) with a seed of
// their own, so training and test never share a target. Plain decisions on what TASK_STATE
// says; forearm-lab sends them (training:target, task:start) as the operator panel would.

#include "common/quaternion.hpp"
#include "tac/tac_schedule.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace forearm {

struct TrainingConductorSettings {
  TacTask task = TacTask::kCursor;
  int targets = 10;  // §6.3.1: "after ten of those tasks"
  uint64_t seed = 1;
  double settle_s = 0.5;  // after a target ended, before the next (the conductor's pace)
  double retry_s = 1.0;   // a command not seen to take effect is sent again this late
};

// The last TASK_STATE as the conductor reads it.
struct TrainingConductorView {
  bool training = false;         // task_state_t.training
  bool between_targets = false;  // training and no target shown (phase idle)
  int placed = 0;                // task_state_t.training_targets
  int scheduled = 0;  // the training's own list, placed by the runner first (trials_in_run)
};

struct TrainingConductorStep {
  std::optional<Vec2> place_rad;  // send training:target at this φ
  bool start_test = false;        // send task:start
};

// The spots: cursor and single-DoF the peripheral targets' centres, prosthesis the start
// configurations, of a schedule generated from `seed` (rad).
std::vector<Vec2> training_spots(TacTask task, int count, uint64_t seed);

class TrainingConductor {
 public:
  // Throws std::invalid_argument for targets < 0 or non-positive times.
  explicit TrainingConductor(TrainingConductorSettings settings);
  TrainingConductorStep step(const TrainingConductorView& view, double now_s);
  int sent() const { return sent_; }
  bool finished() const { return finished_; }  // the test has started

 private:
  TrainingConductorSettings settings_;
  std::vector<Vec2> spots_;
  int sent_ = 0;                 // targets sent (the last maybe not yet seen)
  double between_since_s_ = -1;  // when the training was last seen between targets
  double last_sent_s_ = -1e9;
  bool start_sent_ = false, finished_ = false;
};

}  // namespace forearm

// When the participant's pointer is held in its window (viz/input/pointer_hold.hpp): during the run's
// trials, unless the conductor's F12 freed it; a second F12 holds it again, and the release ends
// with the run (break, idle, done), so the next run holds the pointer again.

#include "viz/input/pointer_hold.hpp"

#include "forearm/task_state_t.hpp"

#include <gtest/gtest.h>

namespace forearm::viz {
namespace {

// As VizNode::trial_running: a trial shown (waiting) up to its end (success, timeout).
bool in_trial(int8_t phase) {
  return phase >= task_state_t::PHASE_WAITING && phase <= task_state_t::PHASE_TIMEOUT;
}

TEST(PointerHold, F12FreesThePointerForTheRestOfTheRunAndASecondF12HoldsItAgain) {
  PointerHold hold;
  EXPECT_FALSE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_IDLE), 0));
  EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_WAITING), 0));
  EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_RUNNING), 0));
  EXPECT_FALSE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_RUNNING), 1)) << "F12";
  EXPECT_TRUE(hold.released);
  // The next trials of the run: still free.
  for (int8_t phase :
       {task_state_t::PHASE_IN_TARGET, task_state_t::PHASE_SUCCESS, task_state_t::PHASE_WAITING,
        task_state_t::PHASE_RUNNING, task_state_t::PHASE_TIMEOUT})
    EXPECT_FALSE(hold_pointer(hold, true, in_trial(phase), 0)) << int(phase);
  EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_RUNNING), 1)) << "F12 again";
  EXPECT_FALSE(hold.released);
  // Two presses within one frame cancel out.
  EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_RUNNING), 2));
}

TEST(PointerHold, TheReleaseEndsWithTheRunSoTheNextRunHoldsThePointer) {
  for (int8_t between :
       {task_state_t::PHASE_BREAK, task_state_t::PHASE_IDLE, task_state_t::PHASE_DONE}) {
    PointerHold hold;
    EXPECT_FALSE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_RUNNING), 1));
    EXPECT_FALSE(hold_pointer(hold, true, in_trial(between), 0)) << "free between runs";
    EXPECT_FALSE(hold.released) << int(between);
    EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_WAITING), 0))
        << "the next run holds it again after " << int(between);
  }
  // F12 between runs does nothing: there is nothing to free, and the next run holds it.
  PointerHold hold;
  EXPECT_FALSE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_BREAK), 1));
  EXPECT_TRUE(hold_pointer(hold, true, in_trial(task_state_t::PHASE_WAITING), 0));
}

TEST(PointerHold, WithoutConfinementThePointerIsNeverHeld) {
  PointerHold hold;
  EXPECT_FALSE(hold_pointer(hold, false, true, 0));
  EXPECT_FALSE(hold_pointer(hold, false, true, 1));
}

}  // namespace
}  // namespace forearm::viz

// The simulated conductor of a training phase: N spots of the block's own distributions, one
// at a time after the previous one ended, resent when not taken, then Start test once.
#include "tac/training_conductor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forearm {
namespace {

TEST(TrainingConductor, SpotsFollowTheTasksDistributionsAndDifferFromTheTest) {
  const std::vector<Vec2> cursor = training_spots(TacTask::kCursor, 10, 7);
  ASSERT_EQ(cursor.size(), 10u);
  for (const Vec2& p : cursor) {
    const double d = rad_to_deg(p.norm());
    EXPECT_GE(d, 22.5 - 1e-9);  // §5.5: distance U(22.5°, 72°), no origin targets
    EXPECT_LE(d, 72.0 + 1e-9);
  }
  for (const Vec2& p : training_spots(TacTask::kSingleDof, 6, 7)) EXPECT_EQ(p.y(), 0.0);
  const std::vector<Vec2> prosthesis = training_spots(TacTask::kProsthesis, 4, 7);
  ASSERT_EQ(prosthesis.size(), 4u);
  EXPECT_NE(prosthesis[0], cursor[0]);
  EXPECT_NE(training_spots(TacTask::kCursor, 10, 8)[0], cursor[0]) << "the seed decides";
  EXPECT_TRUE(training_spots(TacTask::kCursor, 0, 7).empty());
}

TEST(TrainingConductor, PlacesOneAtATimeThenStartsTheTestOnce) {
  TrainingConductorSettings s;
  s.targets = 2;
  s.seed = 3;
  s.settle_s = 0.5;
  s.retry_s = 1.0;
  TrainingConductor c(s);
  const std::vector<Vec2> spots = training_spots(TacTask::kCursor, 2, 3);
  TrainingConductorView idle{true, true, 0};
  // Nothing before the task says it trains.
  EXPECT_FALSE(c.step({false, false, 0}, 0.0).place_rad);
  // Between targets: the first spot once the settle time has passed.
  EXPECT_FALSE(c.step(idle, 1.0).place_rad);
  TrainingConductorStep st = c.step(idle, 1.5);
  ASSERT_TRUE(st.place_rad);
  EXPECT_EQ(*st.place_rad, spots[0]);
  // Not yet taken (TASK_STATE still says 0 placed): resent after retry_s, not before.
  EXPECT_FALSE(c.step(idle, 2.0).place_rad);
  st = c.step(idle, 2.6);
  ASSERT_TRUE(st.place_rad);
  EXPECT_EQ(*st.place_rad, spots[0]);
  // Taken and running, then over: the second spot after the settle time.
  EXPECT_FALSE(c.step({true, false, 1}, 3.0).place_rad);
  EXPECT_FALSE(c.step({true, true, 1}, 6.0).place_rad);
  st = c.step({true, true, 1}, 6.6);
  ASSERT_TRUE(st.place_rad);
  EXPECT_EQ(*st.place_rad, spots[1]);
  EXPECT_EQ(c.sent(), 2);
  EXPECT_FALSE(c.step({true, false, 2}, 7.0).start_test);
  EXPECT_FALSE(c.step({true, true, 2}, 9.0).start_test);
  st = c.step({true, true, 2}, 9.6);
  EXPECT_TRUE(st.start_test);
  EXPECT_FALSE(st.place_rad);
  EXPECT_FALSE(c.step({true, true, 2}, 10.0).start_test) << "once, unless not taken";
  EXPECT_TRUE(c.step({true, true, 2}, 10.7).start_test);
  EXPECT_FALSE(c.finished());
  EXPECT_FALSE(c.step({false, false, 2}, 11.0).start_test);
  EXPECT_TRUE(c.finished());
}

// A training with a list of its own: nothing until the runner has placed all of it.
TEST(TrainingConductor, WaitsForTheTrainingsOwnListThenPlacesItsOwn) {
  TrainingConductorSettings s;
  s.targets = 1;
  s.settle_s = 0;
  TrainingConductor c(s);
  EXPECT_FALSE(c.step({true, true, 1, 3}, 0.0).place_rad) << "list target 1 of 3";
  EXPECT_FALSE(c.step({true, true, 2, 3}, 1.0).place_rad);
  const TrainingConductorStep st = c.step({true, true, 3, 3}, 2.0);
  ASSERT_TRUE(st.place_rad);
  EXPECT_EQ(*st.place_rad, training_spots(TacTask::kCursor, 1, 1)[0]);
  EXPECT_FALSE(c.step({true, true, 3, 3}, 2.5).place_rad) << "not yet taken, retry later";
  EXPECT_TRUE(c.step({true, true, 4, 3}, 4.0).start_test);
}

TEST(TrainingConductor, NoTargetsStartsTheTestAtOnceAndBadSettingsAreRefused) {
  TrainingConductorSettings s;
  s.targets = 0;
  s.settle_s = 0;
  TrainingConductor c(s);
  EXPECT_TRUE(c.step({true, true, 0}, 0.0).start_test);
  s.targets = -1;
  EXPECT_THROW(TrainingConductor{s}, std::invalid_argument);
  s.targets = 1;
  s.retry_s = 0;
  EXPECT_THROW(TrainingConductor{s}, std::invalid_argument);
}

}  // namespace
}  // namespace forearm

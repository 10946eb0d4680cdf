#include "tac/training_conductor.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

std::vector<Vec2> training_spots(TacTask task, int count, uint64_t seed) {
  std::vector<Vec2> spots;
  if (count <= 0) return spots;
  ScheduleSettings g = task == TacTask::kCursor       ? cursor_preset(seed)
                       : task == TacTask::kProsthesis ? prosthesis_preset(seed)
                                                      : single_dof_preset(seed);
  g.name = "training";
  g.runs = 1;
  g.trials_per_run = count;
  g.origin_after_each = false;  // every spot away from the origin: the conductor's pencil
  const TacSchedule schedule = generate_schedule(g);
  for (const ScheduledTarget& t : schedule.runs[0].targets)
    spots.push_back((task == TacTask::kProsthesis ? t.start_deg : t.centre_deg) * kRadPerDeg);
  return spots;
}

TrainingConductor::TrainingConductor(TrainingConductorSettings s) : settings_(s) {
  if (s.targets < 0) throw std::invalid_argument("training targets must be ≥ 0");
  if (!(s.settle_s >= 0) || !(s.retry_s > 0))
    throw std::invalid_argument("settle_s must be ≥ 0 and retry_s > 0");
  spots_ = training_spots(s.task, s.targets, s.seed);
}

TrainingConductorStep TrainingConductor::step(const TrainingConductorView& v, double now_s) {
  TrainingConductorStep out;
  if (!v.training) {
    finished_ = start_sent_;  // until Start test was sent, this is the time before the training
    return out;
  }
  if (!v.between_targets) {
    between_since_s_ = -1;
    return out;
  }
  if (v.placed < v.scheduled) return out;  // the runner is still placing its own list
  if (between_since_s_ < 0) between_since_s_ = now_s;
  const bool waiting_for_ack = v.placed - v.scheduled < sent_;
  if (waiting_for_ack) {
    if (now_s - last_sent_s_ >= settings_.retry_s) {
      out.place_rad = spots_[size_t(sent_ - 1)];
      last_sent_s_ = now_s;
    }
    return out;
  }
  if (now_s - between_since_s_ < settings_.settle_s || now_s - last_sent_s_ < settings_.settle_s)
    return out;
  if (sent_ < int(spots_.size())) {
    out.place_rad = spots_[size_t(sent_++)];
    last_sent_s_ = now_s;
    return out;
  }
  if (!start_sent_ || now_s - last_sent_s_ >= settings_.retry_s) {
    out.start_test = true;
    start_sent_ = true;
    last_sent_s_ = now_s;
  }
  return out;
}

}  // namespace forearm

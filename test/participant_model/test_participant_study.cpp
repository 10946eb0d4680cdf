// The in-silico user study (thesis §6.3.4): the simulated participant through the real trial state
// machine and metrics, with a simple plant per device, on the Table 5.1 presets, per participant
// group (§5.5.1). It checks the thesis' orderings and prints the simulated means next to the
// thesis' ones, each thesis figure against the group it belongs to.
#include "participant_model/participant_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace forearm;

namespace {

struct Figures {
  double ct = 0, pe = 0, completion = 0;
};

// Mean over participants of each participant's mean (the thesis' "mean of means").
Figures study(const TacSchedule& schedule, TacDevice device, double day, int participants = 4) {
  const ParticipantSettings person;
  const StudyPlantSettings plant;
  Figures f;
  for (int p = 0; p < participants; ++p) {
    const SimulatedBlock b = simulate_block(person, plant, schedule, device, day, 1000 + p);
    f.ct += b.summary.mean_completion_time_s / participants;
    f.pe += b.summary.mean_path_efficiency / participants;
    f.completion += b.summary.completion_rate / participants;
  }
  return f;
}

}  // namespace

// The thesis' design per group (§5.5.1, §5.5.2): 12 able-bodied participants and 5 prosthesis
// users, each one an individual of the population (participant_population.hpp); the single-DoF
// test with 4 per group on their second day (the thesis had 4 able-bodied only). Printed as a
// table: `build-participant/test/test_participant_study --gtest_filter='*PerGroup*'`.
//
// Tolerance for the thesis' means: 25 %. Each thesis figure is a mean of 5 (or 4) participants'
// means; with the between-person spread the model assumes (movement-time CV 15 %, end-point CV
// 20 %) such a mean has a standard error of about 7 %, so the thesis' own figure is uncertain by
// ±14 % (2 SE), and the simulated mean over as few people by as much again; the model's
// parameters, set by hand to the thesis' means, leave residuals of their own. 25 % covers that and
// still fails for any change that moves a cell by a quarter (e.g. the able-bodied novices' sEMG
// parameters in place of the prosthesis users').
constexpr double kThesisTolerance = 0.25;

TEST(ParticipantStudy, ReproducesTheThesisPerGroup) {
  const std::vector<GroupStudyCell> cells =
      simulate_group_study(ParticipantSettings{}, StudyPlantSettings{}, GroupStudyDesign{});
  const ParticipantGroup ab = ParticipantGroup::kAbleBodied, pu = ParticipantGroup::kProsthesisUser;
  auto ct = [&](TacTask t, TacDevice d, ParticipantGroup g) {
    const GroupStudyCell* c = find_cell(cells, t, d, g);
    EXPECT_NE(c, nullptr) << to_string(t) << " " << to_string(d) << " " << to_string(g);
    return c ? c->ct_mean_s : NAN;
  };
  auto pe = [&](TacTask t, TacDevice d, ParticipantGroup g) {
    const GroupStudyCell* c = find_cell(cells, t, d, g);
    return c ? c->pe_mean : NAN;
  };
  // The thesis' figure for a cell, where it has one (§6.3.4): the two-DoF means are the
  // prosthesis users', the single-DoF ones the able-bodied participants' (day 2).
  auto thesis = [&](const GroupStudyCell& c) -> double {
    if (c.group == pu && c.task == TacTask::kCursor && c.device == TacDevice::kImu) return 1.6;
    if (c.group == pu && c.task == TacTask::kCursor && c.device == TacDevice::kEmg4) return 4.5;
    if (c.group == pu && c.task == TacTask::kProsthesis && c.device == TacDevice::kImu) return 2.3;
    if (c.group == pu && c.task == TacTask::kProsthesis && c.device == TacDevice::kEmg4) return 3.8;
    if (c.group == ab && c.task == TacTask::kSingleDof && c.device == TacDevice::kImu) return 0.7;
    if (c.group == ab && c.task == TacTask::kSingleDof && c.device == TacDevice::kEmg4) return 1.16;
    return NAN;
  };

  std::printf("in-process study, default participant file, thesis design (GroupStudyDesign{})\n");
  std::printf(
      "task        device  group            day   n  CT mean of means (SD)  CT thesis   PE   "
      "completion\n");
  for (const GroupStudyCell& c : cells) {
    const double t = thesis(c);
    char ref[16];
    if (std::isnan(t))
      std::snprintf(
          ref, sizeof ref, "%s",
          c.task == TacTask::kCursor && c.device == TacDevice::kMouse ? "< IMU" : "model");
    else
      std::snprintf(ref, sizeof ref, "%.2f", t);
    std::printf("%-11s %-7s %-15s %4.0f %3d  %8.2f s (%4.2f)       %9s  %4.2f  %10.2f\n",
                to_string(c.task), to_string(c.device), to_string(c.group), c.day, c.participants,
                c.ct_mean_s, c.ct_sd_s, ref, c.pe_mean, c.completion);
  }

  ASSERT_EQ(cells.size(), 14u);
  for (ParticipantGroup g : {ab, pu}) {
    SCOPED_TRACE(to_string(g));
    // §6.3.4: IMU faster than sEMG in every task, the mouse faster than the IMU.
    for (TacTask t : {TacTask::kCursor, TacTask::kProsthesis, TacTask::kSingleDof})
      EXPECT_LT(ct(t, TacDevice::kImu, g), ct(t, TacDevice::kEmg4, g)) << to_string(t);
    EXPECT_LT(ct(TacTask::kCursor, TacDevice::kMouse, g), ct(TacTask::kCursor, TacDevice::kImu, g));
    // Path efficiency: mouse and IMU "very similar" in the cursor task (Fig. 6.13b), lower in
    // the prosthesis task (joints moved sequentially).
    EXPECT_NEAR(pe(TacTask::kCursor, TacDevice::kMouse, g),
                pe(TacTask::kCursor, TacDevice::kImu, g), 0.1);
    EXPECT_LT(pe(TacTask::kProsthesis, TacDevice::kImu, g),
              pe(TacTask::kCursor, TacDevice::kImu, g));
  }
  // §6.3.1: prosthesis users are more confident with the four-channel control (experience).
  for (TacTask t : {TacTask::kCursor, TacTask::kProsthesis, TacTask::kSingleDof})
    EXPECT_LT(ct(t, TacDevice::kEmg4, pu), ct(t, TacDevice::kEmg4, ab)) << to_string(t);
  // The thesis' means, each for the group it belongs to.
  int compared = 0;
  for (const GroupStudyCell& c : cells) {
    const double t = thesis(c);
    EXPECT_GT(c.completion, 0.9) << to_string(c.task) << " " << to_string(c.device) << " "
                                 << to_string(c.group);
    if (std::isnan(t)) continue;
    ++compared;
    EXPECT_NEAR(c.ct_mean_s, t, kThesisTolerance * t)
        << to_string(c.task) << " " << to_string(c.device) << " " << to_string(c.group);
  }
  EXPECT_EQ(compared, 6);
}

TEST(ParticipantStudy, GroupsDifferOnlyWhereTheFileSays) {
  ParticipantSettings ab;
  ParticipantSettings pu;
  pu.group = ParticipantGroup::kProsthesisUser;
  for (TacTask t : {TacTask::kCursor, TacTask::kProsthesis, TacTask::kSingleDof}) {
    // IMU control: both groups are novices (§5.5.1).
    const EffectiveMotor ia = effective_motor(ab, TacDevice::kImu, t, 1),
                         ip = effective_motor(pu, TacDevice::kImu, t, 1);
    EXPECT_EQ(ia.fitts.a_s, ip.fitts.a_s);
    EXPECT_EQ(ia.endpoint_sd_along, ip.endpoint_sd_along);
    EXPECT_EQ(ia.sequential_probability, ip.sequential_probability);
    // sEMG: the prosthesis users' day 1 is the novices' day 1 + E.
    const double e = pu.prosthesis_user.emg4_prior_sessions;
    ASSERT_GT(e, 0.0);
    const EffectiveMotor ea = effective_motor(ab, TacDevice::kEmg4, t, 1 + e);
    const EffectiveMotor ep = effective_motor(pu, TacDevice::kEmg4, t, 1);
    EXPECT_NEAR(ep.fitts.a_s, ea.fitts.a_s, 1e-12);
    EXPECT_NEAR(ep.fitts.b_s_per_bit, ea.fitts.b_s_per_bit, 1e-12);
    EXPECT_NEAR(ep.endpoint_sd_along, ea.endpoint_sd_along, 1e-12);
    EXPECT_NEAR(ep.relax_s, ea.relax_s, 1e-12);
    EXPECT_LT(ep.relax_s, effective_motor(ab, TacDevice::kEmg4, t, 1).relax_s);
  }
  // The mouse in the other hand.
  const EffectiveMotor ma = effective_motor(ab, TacDevice::kMouse, TacTask::kCursor, 1);
  const EffectiveMotor mp = effective_motor(pu, TacDevice::kMouse, TacTask::kCursor, 1);
  EXPECT_NEAR(mp.fitts.b_s_per_bit, ma.fitts.b_s_per_bit * pu.prosthesis_user.mouse_time_factor,
              1e-12);
  EXPECT_EQ(mp.endpoint_sd_along, ma.endpoint_sd_along);

  // The names forearm-lab and forearm-task record, and a clear error for any other.
  EXPECT_STREQ(to_string(ParticipantGroup::kAbleBodied), "able-bodied");
  EXPECT_STREQ(to_string(ParticipantGroup::kProsthesisUser), "prosthesis-user");
  EXPECT_EQ(parse_participant_group("prosthesis-user"), ParticipantGroup::kProsthesisUser);
  try {
    parse_participant_group("amputee");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("able-bodied, prosthesis-user"), std::string::npos)
        << e.what();
  }
  // The individual draw keeps the group and is the same person (same factors) in either group.
  const ParticipantSettings a7 = individual_participant(ab, PopulationSpread{}, 7);
  const ParticipantSettings p7 = individual_participant(pu, PopulationSpread{}, 7);
  EXPECT_EQ(p7.group, ParticipantGroup::kProsthesisUser);
  EXPECT_EQ(a7.imu.fitts.a_s, p7.imu.fitts.a_s);
  GroupStudyDesign negative;
  negative.prosthesis_users = -1;
  EXPECT_THROW(simulate_group_study(ab, StudyPlantSettings{}, negative), std::invalid_argument);
}

TEST(ParticipantStudy, PathEfficiencyRisesOverTheLongTermDays) {
  std::vector<double> pe;
  std::printf("long-term day  CT sim  PE sim\n");
  for (int day : {1, 2, 4, 8}) {
    const Figures f =
        study(long_term_day(7, day).test, TacDevice::kImu, day, 2);  // two participants (§5.5.3)
    std::printf("%13d  %6.2f  %6.2f\n", day, f.ct, f.pe);
    pe.push_back(f.pe);
  }
  EXPECT_LT(pe[0], pe[1]);
  EXPECT_LT(pe[1], pe[3]);
  EXPECT_GT(pe[3] - pe[0], 0.1);
}

TEST(ParticipantStudy, SameSeedSameStudy) {
  const TacSchedule cursor = generate_schedule(cursor_preset(1));
  const ParticipantSettings person;
  const StudyPlantSettings plant;
  const SimulatedBlock a = simulate_block(person, plant, cursor, TacDevice::kImu, 1, 5);
  const SimulatedBlock b = simulate_block(person, plant, cursor, TacDevice::kImu, 1, 5);
  ASSERT_EQ(a.records.size(), b.records.size());
  EXPECT_EQ(a.summary.mean_completion_time_s, b.summary.mean_completion_time_s);
  EXPECT_EQ(a.records.back().trajectory.size(), b.records.back().trajectory.size());
  EXPECT_THROW(simulate_block(person, plant, generate_schedule(prosthesis_preset(2)),
                              TacDevice::kMouse, 1, 5),
               std::invalid_argument);
}

TEST(ParticipantStudy, ImuSetpointComesFromTheRealControlLaw) {
  // The person's linear internal model inverts k·sin(): small changes land where intended.
  const OrientationControlSettings control;
  const Vec2 delta(deg_to_rad(10), deg_to_rad(-15));
  const Quat q = forearm_rotation(forearm_angles_for_intent(delta, control.gain));
  const Vec2 phi = orientation_setpoint(control, Quat::Identity(), Activation{}, q);
  EXPECT_NEAR(phi.x(), delta.x(), deg_to_rad(0.1));
  EXPECT_NEAR(phi.y(), delta.y(), deg_to_rad(0.1));
}

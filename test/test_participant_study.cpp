// The in-silico user study (issue #8, thesis §6.3.4): the simulated participant through the real
// trial state machine and metrics, with a simple plant per device, on the Table 5.1 presets.
// It checks the thesis' orderings and prints the simulated means next to the thesis' ones.
#include "core/participant_study.hpp"

#include <gtest/gtest.h>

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

TEST(ParticipantStudy, ReproducesTheThesisOrderings) {
  const TacSchedule cursor = generate_schedule(cursor_preset(1));
  const TacSchedule prosthesis = generate_schedule(prosthesis_preset(2));
  const TacSchedule single = generate_schedule(single_dof_preset(3));
  const Figures c_mouse = study(cursor, TacDevice::mouse, 1);
  const Figures c_imu = study(cursor, TacDevice::imu, 1);
  const Figures c_emg = study(cursor, TacDevice::emg4, 1);
  const Figures p_imu = study(prosthesis, TacDevice::imu, 1);
  const Figures p_emg = study(prosthesis, TacDevice::emg4, 1);
  // The single-DoF participants had all done the two-DoF test (§5.5.2): their second day.
  const Figures s_imu = study(single, TacDevice::imu, 2);
  const Figures s_emg = study(single, TacDevice::emg4, 2);

  std::printf("task        device  CT sim  CT thesis  PE sim  completion\n");
  auto row = [](const char* task, const char* dev, const Figures& f, const char* thesis) {
    std::printf("%-11s %-7s %6.2f  %9s  %6.2f  %10.2f\n", task, dev, f.ct, thesis, f.pe, f.completion);
  };
  row("cursor", "mouse", c_mouse, "< IMU");
  row("cursor", "imu", c_imu, "1.6");
  row("cursor", "emg4", c_emg, "4.5");
  row("prosthesis", "imu", p_imu, "2.3");
  row("prosthesis", "emg4", p_emg, "3.8");
  row("single_dof", "imu", s_imu, "0.7");
  row("single_dof", "emg4", s_emg, "1.16");

  // §6.3.4 orderings.
  EXPECT_LT(c_imu.ct, c_emg.ct);
  EXPECT_LT(p_imu.ct, p_emg.ct);
  EXPECT_LT(s_imu.ct, s_emg.ct);
  EXPECT_LT(c_mouse.ct, c_imu.ct);
  EXPECT_NEAR(c_mouse.pe, c_imu.pe, 0.1);  // "very similar" path efficiency (Fig. 6.13b)
  EXPECT_LT(p_imu.pe, c_imu.pe);           // the prosthesis task: joints moved sequentially
  // And roughly the thesis' means (a calibration: within 30 %).
  EXPECT_NEAR(c_imu.ct, 1.6, 0.3 * 1.6);
  EXPECT_NEAR(c_emg.ct, 4.5, 0.3 * 4.5);
  EXPECT_NEAR(p_imu.ct, 2.3, 0.3 * 2.3);
  EXPECT_NEAR(p_emg.ct, 3.8, 0.3 * 3.8);
  EXPECT_NEAR(s_imu.ct, 0.7, 0.3 * 0.7);
  EXPECT_NEAR(s_emg.ct, 1.16, 0.3 * 1.16);
  for (const Figures* f : {&c_mouse, &c_imu, &c_emg, &p_imu, &p_emg, &s_imu, &s_emg}) EXPECT_GT(f->completion, 0.9);
}

TEST(ParticipantStudy, PathEfficiencyRisesOverTheLongTermDays) {
  std::vector<double> pe;
  std::printf("long-term day  CT sim  PE sim\n");
  for (int day : {1, 2, 4, 8}) {
    const Figures f = study(long_term_day(7, day).test, TacDevice::imu, day, 2);  // two participants (§5.5.3)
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
  const SimulatedBlock a = simulate_block(person, plant, cursor, TacDevice::imu, 1, 5);
  const SimulatedBlock b = simulate_block(person, plant, cursor, TacDevice::imu, 1, 5);
  ASSERT_EQ(a.records.size(), b.records.size());
  EXPECT_EQ(a.summary.mean_completion_time_s, b.summary.mean_completion_time_s);
  EXPECT_EQ(a.records.back().trajectory.size(), b.records.back().trajectory.size());
  EXPECT_THROW(simulate_block(person, plant, generate_schedule(prosthesis_preset(2)), TacDevice::mouse, 1, 5),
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

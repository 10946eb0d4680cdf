// Between-participant variability (participant_model/participant_population.hpp): the population mean is
// kept, the spread is the configured coefficient of variation, a seed is always the same person.
#include "participant_model/participant_population.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace forearm {
namespace {

struct Stats {
  double mean = 0, cv = 0;
};
Stats stats(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double m = s / double(v.size());
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / double(v.size() - 1)) / m};
}

TEST(ParticipantPopulation, KeepsThePopulationMeanWithTheConfiguredSpread) {
  const ParticipantSettings base;
  const PopulationSpread spread;
  std::vector<double> b_imu, sd_mouse, rt;
  for (uint64_t seed = 1; seed <= 2000; ++seed) {
    const ParticipantSettings p = individual_participant(base, spread, seed);
    b_imu.push_back(p.imu.fitts.b_s_per_bit / base.imu.fitts.b_s_per_bit);
    sd_mouse.push_back(p.mouse.endpoint_sd_along / base.mouse.endpoint_sd_along);
    rt.push_back(p.reaction_time_mean_s / base.reaction_time_mean_s);
  }
  // Standard error of the mean of 2000 factors with CV 0.2 is 0.0045: 3 % is > 6 SE.
  EXPECT_NEAR(stats(b_imu).mean, 1.0, 0.03);
  EXPECT_NEAR(stats(sd_mouse).mean, 1.0, 0.03);
  EXPECT_NEAR(stats(rt).mean, 1.0, 0.03);
  EXPECT_NEAR(stats(b_imu).cv, spread.movement_time_cv, 0.15 * spread.movement_time_cv);
  EXPECT_NEAR(stats(sd_mouse).cv, spread.endpoint_cv, 0.15 * spread.endpoint_cv);
  EXPECT_NEAR(stats(rt).cv, spread.reaction_time_cv, 0.15 * spread.reaction_time_cv);
}

TEST(ParticipantPopulation, OneFactorPerPersonAcrossDevicesAndTheSameSeedIsTheSamePerson) {
  const ParticipantSettings base;
  const ParticipantSettings a = individual_participant(base, {}, 42);
  const ParticipantSettings again = individual_participant(base, {}, 42);
  const ParticipantSettings other = individual_participant(base, {}, 43);
  EXPECT_EQ(a.imu.fitts.a_s, again.imu.fitts.a_s);
  EXPECT_EQ(a.mouse.endpoint_sd_across, again.mouse.endpoint_sd_across);
  EXPECT_NE(a.imu.fitts.a_s, other.imu.fitts.a_s);
  // A quick mover is quick with every device: the same factor on the mouse, the IMU and EMG.
  const double f = a.imu.fitts.b_s_per_bit / base.imu.fitts.b_s_per_bit;
  EXPECT_NEAR(a.mouse.fitts.b_s_per_bit / base.mouse.fitts.b_s_per_bit, f, 1e-12);
  EXPECT_NEAR(a.emg4.fitts.a_s / base.emg4.fitts.a_s, f, 1e-12);
}

TEST(ParticipantPopulation, NoSpreadIsThePopulationItselfAndBadSpreadIsRefused) {
  const ParticipantSettings base;
  const ParticipantSettings p = individual_participant(base, PopulationSpread{0, 0, 0}, 5);
  EXPECT_EQ(p.imu.fitts.b_s_per_bit, base.imu.fitts.b_s_per_bit);
  EXPECT_EQ(p.reaction_time_mean_s, base.reaction_time_mean_s);
  try {
    individual_participant(base, PopulationSpread{0.1, -0.2, 0.1}, 5);
    FAIL() << "a negative CV was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("movement_time_cv"), std::string::npos);
  }
}

}  // namespace
}  // namespace forearm

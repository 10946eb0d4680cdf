// The simulated electrodes follow their script; a bad script line is named with its number.
#include "acquisition/simulated_emg.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace forearm;

namespace {

TEST(SimulatedEmg, EnvelopeInterpolatesTheKeyframes) {
  EmgScript s;
  s.keyframes = {{0.0, 0.0, 0.0}, {1.0, 0.4, 0.0}, {2.0, 0.4, 0.8}};
  EXPECT_DOUBLE_EQ(emg_envelope_at(s, -1.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(emg_envelope_at(s, 0.5)[0], 0.2);
  EXPECT_DOUBLE_EQ(emg_envelope_at(s, 1.5)[1], 0.4);
  EXPECT_DOUBLE_EQ(emg_envelope_at(s, 9.0)[1], 0.8);
  // With noise and the baseline the sample mean is baseline + envelope.
  SimulatedEmg emg(s, 3);
  double sum = 0;
  for (int i = 0; i < 20000; ++i) sum += emg.sample(1.5)[0];
  EXPECT_NEAR(sum / 20000, 0.4 + s.baseline_v, 0.002);
}

TEST(SimulatedEmg, ScriptFilesAreReadAndBadLinesNamed) {
  test::TempDir dir("emg");
  const std::string good = dir.path() + "/good.csv", bad = dir.path() + "/bad.csv";
  std::ofstream(good) << "# demo\nt_s,u1_v,u2_v\n0,0,0\n1.5,0.6,0\n2,0,0.3\n";
  std::ofstream(bad) << "t_s,u1_v,u2_v\n0,0,0\n1,nan,0\n";
  const EmgScript s = load_emg_script(good);
  ASSERT_EQ(s.keyframes.size(), 3u);
  EXPECT_DOUBLE_EQ(s.keyframes[1].u1_v, 0.6);
  try {
    load_emg_script(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_emg_script(dir.path() + "/missing.csv"), std::runtime_error);
}

}  // namespace

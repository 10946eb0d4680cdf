// The four-channel adjustment procedure on simulated envelopes (support/emg_adjustment_script: a
// simulated_emg keyframe script plus baseline and multiplicative noise) whose rest, moderate and
// maximal levels are known: the proposal is checked against the rules of
// four_channel_adjustment.hpp computed here from those levels, and bad recordings are refused
// with their reason.
#include "orientation/four_channel_adjustment.hpp"

#include "support/emg_adjustment_script.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace forearm;
using namespace forearm::test;

namespace {

constexpr double kRateHz = 500.0;
constexpr double kBaseline = kAdjustBaseline, kNoise = kAdjustNoise, kRamp = kAdjustRamp;
constexpr auto& kLevel = kAdjustLevel;

struct Session {
  FourChannelAdjustmentState state;
  AdjustmentEvent last = AdjustmentEvent::kNone;
  std::vector<int> steps_seen;
};

Session run(const FourChannelAdjustmentSettings& settings, EmgScript script,
            double clip_v = INFINITY, double duration_s = 120.0) {
  Session r;
  SimulatedEmg emg(std::move(script), 7);
  four_channel_adjustment_start(r.state);
  for (int i = 0; i < int(duration_s * kRateHz); ++i) {
    const double t = i / kRateHz;
    std::vector<double> u = emg.sample(t);
    for (double& v : u) v = std::min(v, clip_v);
    r.last = four_channel_adjustment_step(settings, r.state, t, u[0], u[1]);
    if (r.last == AdjustmentEvent::kStepDone)
      r.steps_seen.push_back(four_channel_adjustment_steps_done(r.state));
    if (r.last == AdjustmentEvent::kProposed || r.last == AdjustmentEvent::kRefused) break;
  }
  return r;
}

FourChannelAdjustmentSettings settings() {
  FourChannelAdjustmentSettings s;
  s.step_timeout_s = 15.0;
  return s;
}

}  // namespace

TEST(FourChannelAdjustment, ProposesTheRulesValuesFromKnownLevels) {
  const FourChannelAdjustmentSettings s = settings();
  const Session r = run(s, adjustment_script());
  ASSERT_EQ(r.last, AdjustmentEvent::kProposed) << r.state.result.reason;
  EXPECT_EQ(r.steps_seen, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(four_channel_adjustment_steps_done(r.state), kFourChannelAdjustmentSteps);

  // The rules, from the script's levels: rest = baseline, SD = baseline · noise fraction.
  const double rest = kBaseline, sd = kBaseline * kNoise;
  double u_on = 0, u_high = INFINITY;
  for (int c = 0; c < 2; ++c) {
    const double x = rest + kLevel[c][0], m = rest + kLevel[c][1];
    const double on = std::max(rest + s.on_k * sd, rest + s.on_fraction * (m - rest));
    const double high = m + s.high_fraction * (x - m);
    const ChannelAdjustment& ch = r.state.result.channel[c];
    EXPECT_NEAR(ch.rest_mean_v, rest, 0.05 * rest) << c;
    EXPECT_NEAR(ch.maximal_v, x, 0.05 * x) << c;
    EXPECT_NEAR(ch.moderate_v, m, 0.05 * m) << c;
    EXPECT_NEAR(ch.u_on_v, on, 0.05 * on) << c;
    EXPECT_NEAR(ch.u_high_v, high, 0.05 * high) << c;
    EXPECT_EQ(ch.maximal_levels_v.size(), 3u);
    EXPECT_EQ(ch.moderate_levels_v.size(), 3u);
    u_on = std::max(u_on, on);
    u_high = std::min(u_high, high);
  }
  const FourChannelSettings& p = r.state.result.proposal;
  EXPECT_NEAR(p.u_on_v, u_on, 0.05 * u_on);
  EXPECT_NEAR(p.u_high_v, u_high, 0.05 * u_high);
  // The linear ramp crosses U_on and U_high (kRamp / level) s per volt apart; the median of the
  // three rises per electrode is the mean of the two electrodes' rises.
  double rise[2];
  for (int c = 0; c < 2; ++c) rise[c] = (u_high - u_on) * kRamp / kLevel[c][0];
  const double t_s = std::clamp(s.rise_factor * 0.5 * (rise[0] + rise[1]), s.t_s_min, s.t_s_max);
  EXPECT_GT(t_s, s.t_s_min);  // the clamp does not decide this case
  EXPECT_NEAR(p.t_s, t_s, 0.05 * t_s);
  EXPECT_EQ(p.v_max_rad_s, s.base.v_max_rad_s);
  EXPECT_NO_THROW(validate(p));
  EXPECT_NE(four_channel_adjustment_guidance(s, r.state).find("accept"), std::string::npos);
}

TEST(FourChannelAdjustment, GuidanceFollowsTheSteps) {
  const FourChannelAdjustmentSettings s = settings();
  FourChannelAdjustmentState st;
  four_channel_adjustment_start(st);
  EXPECT_NE(four_channel_adjustment_guidance(s, st).find("relax both"), std::string::npos);
  for (int i = 0; i <= int(s.rest_s * kRateHz) + 1; ++i)
    four_channel_adjustment_step(s, st, i / kRateHz, kBaseline, kBaseline);
  EXPECT_EQ(st.step, AdjustmentStep::kMaximal);
  EXPECT_EQ(st.electrode, 0);
  EXPECT_NE(four_channel_adjustment_guidance(s, st).find("electrode 1: contract fast"),
            std::string::npos);
  EXPECT_NE(four_channel_adjustment_guidance(s, st).find("(1 of 3)"), std::string::npos);
}

TEST(FourChannelAdjustment, NoContractionIsRefused) {
  const Session r = run(settings(), adjustment_script(nullptr, 1));
  ASSERT_EQ(r.last, AdjustmentEvent::kRefused);
  EXPECT_EQ(r.state.result.reason, "no maximal contraction of electrode 2 within 15 s (0 of 3)");
  EXPECT_FALSE(r.state.result.accepted);
}

TEST(FourChannelAdjustment, SwappedElectrodesAreRefused) {
  const int swapped[2] = {1, 0};
  const Session r = run(settings(), adjustment_script(swapped));
  ASSERT_EQ(r.last, AdjustmentEvent::kRefused);
  EXPECT_EQ(r.state.result.reason,
            "electrode 2 contracted where electrode 1 was asked for: are the electrodes swapped?");
}

TEST(FourChannelAdjustment, ASaturatingAmplifierIsRefused) {
  const Session r =
      run(settings(), adjustment_script(), 0.5);  // clips electrode 1's maximal 0.82 V
  ASSERT_EQ(r.last, AdjustmentEvent::kRefused);
  EXPECT_NE(r.state.result.reason.find("electrode 1 clips at 0.500 V"), std::string::npos)
      << r.state.result.reason;
}

TEST(FourChannelAdjustment, SaturationFlagsAreRefused) {
  // Flagged by the source, with no flat top: the flag alone refuses.
  FourChannelAdjustmentSettings s = settings();
  s.repeats = 1;
  std::vector<AdjustmentSample> rec[5];
  for (int step = 0; step < 5; ++step) {
    const int c = (step - 1) / 2;
    const double level = step == 0 ? 0.0 : (step % 2 ? 0.8 : 0.3);
    for (int i = 0; i < 1000; ++i) {
      AdjustmentSample x;
      x.t_s = i / kRateHz;
      const double shape = i > 100 && i < 900 ? 1.0 + 0.01 * std::sin(i * 0.7) : 0.0;
      x.u_v[0] = x.u_v[1] = kBaseline * (1.0 + 0.02 * std::sin(i * 1.3));
      if (step > 0) x.u_v[c] += level * shape;
      x.saturated = step == 1 && shape > 0;
      rec[step].push_back(x);
    }
  }
  const FourChannelAdjustmentResult r = four_channel_adjustment_propose(s, rec);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("electrode 1 clips"), std::string::npos) << r.reason;
  for (auto& x : rec[1]) x.saturated = false;
  EXPECT_TRUE(four_channel_adjustment_propose(s, rec).accepted);
}

TEST(FourChannelAdjustment, ModerateLikeMaximalIsRefused) {
  EmgScript script = adjustment_script();
  // Electrode 2's moderate contractions at its maximal level.
  for (auto& k : script.keyframes)
    if (k.u2_v == kLevel[1][1]) k.u2_v = kLevel[1][0];
  const Session r = run(settings(), script);
  ASSERT_EQ(r.last, AdjustmentEvent::kRefused);
  EXPECT_NE(r.state.result.reason.find("electrode 2: moderate"), std::string::npos)
      << r.state.result.reason;
}

TEST(FourChannelAdjustment, BadSettingsNameTheField) {
  FourChannelAdjustmentSettings s;
  s.high_fraction = 1.5;
  try {
    validate(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("high_fraction"), std::string::npos);
  }
}

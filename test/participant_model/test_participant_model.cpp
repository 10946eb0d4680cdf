// The simulated participant's parts against closed forms and their configured parameters:
// minimum jerk (Flash & Hogan 1985), Fitts' law, signal-dependent end-point noise, the reaction
// time, the IMU click, corrective submovements, learning, determinism, and the parameter file.
#include "participant_model/participant_file.hpp"
#include "participant_model/participant_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <vector>

using namespace forearm;

namespace {

// Least-squares line y = a + b x.
std::pair<double, double> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  const double b = sxy / sxx;
  return {my - b * mx, b};
}

double sd(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

ParticipantView view_of(const Vec2& centre, double radius, const Vec2& setpoint, int64_t key = 1) {
  ParticipantView v;
  v.target_shown = true;
  v.target_key = key;
  v.target.centre = centre;
  v.target.radius = radius;
  v.setpoint_rad = setpoint;
  return v;
}

// A noise-free person with a fixed reaction time, for timing tests.
ParticipantSettings exact_person() {
  ParticipantSettings s;
  s.reaction_time_mean_s = 0.3;
  s.reaction_time_sd_s = 0.0;
  s.reaction_time_min_s = 0.1;
  for (DeviceMotorSettings* m : {&s.mouse, &s.imu, &s.emg4}) {
    m->endpoint_sd_along = 0.0;
    m->endpoint_sd_across = 0.0;
    m->duration_sd = 0.0;
  }
  s.cursor.sequential_probability = 0.0;
  return s;
}

// The primary submovement the person plans for a target at distance d, width 2r, from 0.
Submovement primary(const ParticipantSettings& s, ParticipantState& st, double d, double r,
                    int64_t key) {
  const ParticipantView v = view_of(Vec2(d, 0), r, Vec2::Zero(), key);
  st.intent = Vec2::Zero();
  participant_step(s, st, v, 0.0);
  participant_step(s, st, v, 10.0);  // well past any reaction time: the plan is made
  return st.movement;
}

}  // namespace

TEST(MinimumJerk, MidpointAndPeakSpeedAreTheClosedForms) {
  EXPECT_DOUBLE_EQ(minimum_jerk(0.0).s, 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(1.0).s, 1.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(0.5).s, 0.5);
  EXPECT_DOUBLE_EQ(minimum_jerk(0.5).ds_dtau, kMinimumJerkPeakSpeedFactor);
  EXPECT_DOUBLE_EQ(minimum_jerk(0.0).ds_dtau, 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(1.0).ds_dtau, 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk(-1.0).s, 0.0);  // clamped
  EXPECT_DOUBLE_EQ(minimum_jerk(2.0).s, 1.0);

  const Submovement m{1.0, 0.8, Vec2(0.1, -0.2), Vec2(0.7, 0.6)};  // D = 1.0
  const double d = (m.to - m.from).norm();
  EXPECT_TRUE(submovement_position(m, 1.4).isApprox(0.5 * (m.from + m.to), 1e-12));
  double peak = 0;
  for (double t = 1.0; t <= 1.8; t += 1e-4)
    peak = std::max(peak, submovement_velocity(m, t).norm());
  EXPECT_NEAR(peak, 1.875 * d / 0.8, 1e-6);
  // The velocity is the derivative of the position.
  const double h = 1e-6;
  for (double t : {1.1, 1.3, 1.65}) {
    const Vec2 numeric =
        (submovement_position(m, t + h) - submovement_position(m, t - h)) / (2 * h);
    EXPECT_TRUE(numeric.isApprox(submovement_velocity(m, t), 1e-6)) << t;
  }
  EXPECT_FALSE(submovement_done(m, 1.79));
  EXPECT_TRUE(submovement_done(m, 1.8));
}

TEST(FittsLaw, ShannonFormulation) {
  EXPECT_DOUBLE_EQ(fitts_movement_time_s({0.2, 0.3}, 7.0, 1.0), 0.2 + 0.3 * 3.0);
  EXPECT_DOUBLE_EQ(fitts_movement_time_s({0.2, 0.3}, 0.0, 1.0), 0.2);
}

TEST(EndPointNoise, AlongAndAcrossScaleWithAmplitude) {
  const Vec2 planned(0.3, 0.4);  // |planned| = 0.5, along (0.6, 0.8), across (−0.8, 0.6)
  EXPECT_TRUE(noisy_displacement(planned, 0.1, 0.05, 0.0, 0.0).isApprox(planned));
  EXPECT_TRUE(noisy_displacement(planned, 0.1, 0.05, 1.0, 0.0).isApprox(planned * 1.1));
  EXPECT_TRUE(noisy_displacement(planned, 0.1, 0.05, 0.0, 2.0)
                  .isApprox(planned + 0.5 * 0.1 * Vec2(-0.8, 0.6)));
  EXPECT_TRUE(noisy_displacement(Vec2::Zero(), 0.1, 0.1, 1.0, 1.0).isZero());
}

TEST(ParticipantModel, NoMovementBeforeTheReactionTime) {
  const ParticipantSettings s = exact_person();
  ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, 1);
  double first_motion = -1;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 100.0;
    const ParticipantOutput out =
        participant_step(s, st, view_of(Vec2(0.6, 0.2), 0.05, st.intent), t);
    EXPECT_FALSE(out.click);  // the mouse needs no activation
    if (first_motion < 0 && (out.intent_rad.norm() > 0 || out.phase == ParticipantPhase::kMoving))
      first_motion = t;
  }
  // Shown at 0, reaction 0.3 s: the plan (and the movement) starts at the first sample at 0.3 s.
  EXPECT_NEAR(first_motion, 0.3, 1e-9);
}

TEST(ParticipantModel, ImuClicksOnceAfterTheReactionTimeThenMoves) {
  ParticipantSettings s = exact_person();
  s.click_to_move_s = 0.1;
  ParticipantState st = participant_begin(s, {TacDevice::kImu, TacTask::kCursor}, 1);
  std::vector<double> clicks;
  double first_motion = -1;
  bool active = false;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 100.0;
    ParticipantView v = view_of(Vec2(0.6, 0.2), 0.05, Vec2::Zero());
    v.control_active = active;
    const ParticipantOutput out = participant_step(s, st, v, t);
    if (out.click) clicks.push_back(t), active = true;
    if (first_motion < 0 && out.phase == ParticipantPhase::kMoving) first_motion = t;
  }
  ASSERT_EQ(clicks.size(), 1u);
  EXPECT_NEAR(clicks[0], 0.3, 1e-9);
  EXPECT_NEAR(first_motion, 0.4, 0.011);  // the first sample at or after 0.3 + 0.1
}

// A watchdog switching IMU control off mid-attempt (not the person): the person clicks again
// kNoticeControlLostS later, and again while it stays off; with control on, no second click.
TEST(ParticipantModel, ImuClicksAgainWhenControlIsSwitchedOffDuringTheAttempt) {
  ParticipantSettings s = exact_person();
  s.click_to_move_s = 0.1;
  for (const bool watchdog : {false, true}) {
    ParticipantState st = participant_begin(s, {TacDevice::kImu, TacTask::kCursor}, 1);
    std::vector<double> clicks;
    bool active = false;
    for (int k = 0; k <= 300; ++k) {
      const double t = k / 100.0;
      if (watchdog && k == 60) active = false;  // off at 0.6 s, while moving
      // The second click is refused (input still stale), the third accepted.
      ParticipantView v = view_of(Vec2(2.0, 0.2), 0.05, Vec2::Zero());
      v.control_active = active;
      const ParticipantOutput out = participant_step(s, st, v, t);
      if (out.click) {
        clicks.push_back(t);
        active = clicks.size() != 2;
      }
    }
    if (!watchdog) {
      EXPECT_EQ(clicks.size(), 1u);
      continue;
    }
    ASSERT_EQ(clicks.size(), 3u);
    EXPECT_NEAR(clicks[0], 0.3, 1e-9);
    EXPECT_NEAR(clicks[1], 0.6 + kNoticeControlLostS, 0.011);
    EXPECT_NEAR(clicks[2], 0.6 + 2 * kNoticeControlLostS, 0.011);
  }
}

TEST(ParticipantModel, PrimaryMovementTimesFollowTheConfiguredFittsLaw) {
  ParticipantSettings s;
  s.mouse.fitts = {0.2, 0.3};
  s.mouse.duration_sd = 0.1;
  s.mouse.min_duration_s = 0.01;
  s.cursor.sequential_probability = 0.0;
  ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, 7);
  std::vector<double> id, mt;
  int64_t key = 0;
  for (double d : {0.2, 0.4, 0.8, 1.2})
    for (double r : {0.01, 0.03, 0.1})
      for (int rep = 0; rep < 40; ++rep) {
        const Submovement m = primary(s, st, d, r, ++key);
        id.push_back(std::log2(d / (2 * r) + 1));
        mt.push_back(m.duration_s);
      }
  const auto [a, b] = fit_line(id, mt);
  EXPECT_NEAR(b, 0.3, 0.015);
  EXPECT_NEAR(a, 0.2, 0.04);
}

TEST(ParticipantModel, EndPointSdIsProportionalToAmplitude) {
  ParticipantSettings s;
  s.mouse.endpoint_sd_along = 0.1;
  s.mouse.endpoint_sd_across = 0.05;
  s.cursor.sequential_probability = 0.0;
  s.cursor.noise_factor = 1.0;
  ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, 11);
  int64_t key = 0;
  for (double d : {0.2, 0.8}) {
    std::vector<double> along, across;
    for (int rep = 0; rep < 2000; ++rep) {
      const Submovement m = primary(s, st, d, 0.01, ++key);
      along.push_back(m.to.x() - d);
      across.push_back(m.to.y());
    }
    // SD of an SD estimate from n = 2000 is ~1.6 %; 6 % is about 4 of those.
    EXPECT_NEAR(sd(along) / d, 0.1, 0.006) << d;
    EXPECT_NEAR(sd(across) / d, 0.05, 0.003) << d;
  }
}

TEST(ParticipantModel, AMissTriggersACorrectionAndAHitDoesNot) {
  ParticipantSettings s = exact_person();
  s.verification_s = 0.2;
  const Vec2 centre(0.5, 0.0);
  const double r = 0.02;
  for (bool miss : {true, false}) {
    ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, 3);
    double primary_end = -1, second_start = -1;
    for (int k = 0; k <= 400; ++k) {
      const double t = k * 0.01;
      // A plant that falls short by 3 radii of the first movement (a miss), or none (a hit).
      const Vec2 seen = st.submovements <= 1 && miss ? st.intent * (1.0 - 3 * r / 0.5) : st.intent;
      participant_step(s, st, view_of(centre, r, seen), t);
      if (st.submovements == 1 && primary_end < 0)
        primary_end = st.movement.t_start_s + st.movement.duration_s;
      if (st.submovements == 2 && second_start < 0) second_start = t;
    }
    if (miss) {
      EXPECT_GE(st.plans, 2);
      ASSERT_GE(second_start, 0);
      // The correction waits for the verification after the primary movement.
      EXPECT_GE(second_start, primary_end + 0.2 - 1e-9);
      EXPECT_LT(second_start, primary_end + 0.2 + 0.021);  // two sample steps of quantisation
      EXPECT_LT(st.movement_amplitudes[1], st.movement_amplitudes[0]);
    } else {
      EXPECT_EQ(st.plans, 1);
      EXPECT_EQ(st.submovements, 1);
      EXPECT_EQ(st.phase, ParticipantPhase::kHolding);
    }
  }
}

TEST(ParticipantModel, TrialEndReturnsToIdleAndTheNextTargetStartsAnew) {
  const ParticipantSettings s = exact_person();
  ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, 1);
  participant_step(s, st, view_of(Vec2(0.5, 0), 0.05, Vec2::Zero(), 1), 0.0);
  ParticipantView none;
  EXPECT_EQ(participant_step(s, st, none, 0.5).phase, ParticipantPhase::kIdle);
  EXPECT_EQ(participant_step(s, st, view_of(Vec2(0, 0), 0.05, st.intent, 2), 1.0).phase,
            ParticipantPhase::kReacting);
}

TEST(ParticipantModel, SameSeedSamePersonOtherSeedOtherPerson) {
  const ParticipantSettings s;
  auto trace = [&](uint64_t seed) {
    ParticipantState st = participant_begin(s, {TacDevice::kMouse, TacTask::kCursor}, seed);
    std::vector<double> xs;
    for (int k = 0; k < 200; ++k)
      xs.push_back(participant_step(s, st, view_of(Vec2(0.6, 0.3), 0.05, st.intent), k * 0.01)
                       .intent_rad.x());
    return xs;
  };
  EXPECT_EQ(trace(5), trace(5));
  EXPECT_NE(trace(5), trace(6));
}

TEST(Learning, PowerLawOfPractice) {
  ParticipantSettings s;
  s.learning = {0.2, 0.5, 1.0};
  const EffectiveMotor day1 = effective_motor(s, TacDevice::kImu, TacTask::kProsthesis, 1);
  const EffectiveMotor day4 = effective_motor(s, TacDevice::kImu, TacTask::kProsthesis, 4);
  EXPECT_DOUBLE_EQ(day1.fitts.a_s, s.prosthesis.time_factor * s.imu.fitts.a_s);
  EXPECT_NEAR(day4.fitts.b_s_per_bit, day1.fitts.b_s_per_bit * std::pow(4.0, -0.2), 1e-12);
  EXPECT_NEAR(day4.endpoint_sd_along, day1.endpoint_sd_along * 0.5, 1e-12);
  EXPECT_NEAR(day4.sequential_probability, s.prosthesis.sequential_probability / 4.0, 1e-12);
  // Four-channel control stays sequential: the control allows nothing else (§3.2).
  EXPECT_EQ(effective_motor(s, TacDevice::kEmg4, TacTask::kProsthesis, 9).sequential_probability,
            1.0);
  EXPECT_THROW(effective_motor(s, TacDevice::kImu, TacTask::kCursor, 0.5), std::invalid_argument);
}

TEST(ParticipantSettingsValidation, NamesTheBadField) {
  ParticipantSettings s;
  s.imu.fitts.b_s_per_bit = 0;
  try {
    validate(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("imu.fitts_b_s_per_bit"), std::string::npos) << e.what();
  }
  ParticipantSettings t;
  t.emg.burst_peak_factor = 0.9;
  EXPECT_THROW(validate(t), std::invalid_argument);
  EXPECT_THROW(participant_begin(t, {}, 1), std::invalid_argument);
}

namespace {
std::string default_file() {
  return std::string(FOREARM_SOURCE_DIR) + "/data/participant/default.json";
}
std::string read(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
std::string error_of(const std::string& text) {
  try {
    participant_settings_from_json_text(text, "p.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ParticipantFile, DefaultFileIsTheCompiledDefaults) {
  const ParticipantSettings loaded = load_participant_settings(default_file());
  EXPECT_EQ(participant_settings_values(loaded).dump(),
            participant_settings_values(ParticipantSettings{}).dump());
  EXPECT_NEAR(loaded.tremor.rms_rad, deg_to_rad(0.02), 1e-15);  // degrees in the file
  // The file describes both groups; the person's group is not a file field (default able-bodied).
  EXPECT_EQ(loaded.group, ParticipantGroup::kAbleBodied);
  ParticipantSettings pu = loaded;
  pu.group = ParticipantGroup::kProsthesisUser;
  EXPECT_EQ(participant_settings_values(pu)["group"], "prosthesis-user");
  EXPECT_EQ(participant_settings_values(pu)["groups"]["prosthesis-user"]["emg4_prior_sessions"],
            loaded.prosthesis_user.emg4_prior_sessions);
}

TEST(ParticipantFile, ErrorsNameTheField) {
  const std::string text = read(default_file());
  nlohmann::json doc = nlohmann::json::parse(text);

  nlohmann::json bad = doc;
  bad["imu"]["fitts_b_s_per_bit"]["value"] = -1.0;
  EXPECT_NE(error_of(bad.dump()).find("p.json: imu.fitts_b_s_per_bit:"), std::string::npos)
      << error_of(bad.dump());

  bad = doc;
  bad["emg4"].erase("endpoint_sd_along");
  EXPECT_NE(error_of(bad.dump()).find("emg4.endpoint_sd_along: missing"), std::string::npos);

  bad = doc;
  bad["mouse"]["fitts_a_s"].erase("source");
  EXPECT_NE(error_of(bad.dump()).find("mouse.fitts_a_s.source: missing"), std::string::npos);

  bad = doc;
  bad["learning"]["time_exponet"] = doc["learning"]["time_exponent"];
  EXPECT_NE(error_of(bad.dump()).find("learning.time_exponet: unknown field"), std::string::npos);

  bad = doc;
  bad["tremor"]["freq_max_hz"]["value"] = 1.0;
  EXPECT_NE(error_of(bad.dump()).find("tremor.freq_max_hz:"), std::string::npos)
      << error_of(bad.dump());

  // The groups (§5.5.1): nested one level deeper, the same rules.
  bad = doc;
  bad["groups"]["prosthesis-user"]["mouse_time_factor"]["value"] = 0.0;
  EXPECT_NE(error_of(bad.dump()).find("p.json: groups.prosthesis-user.mouse_time_factor:"),
            std::string::npos)
      << error_of(bad.dump());
  bad = doc;
  bad["groups"]["able-bodied"].erase("emg4_prior_sessions");
  EXPECT_NE(error_of(bad.dump()).find("groups.able-bodied.emg4_prior_sessions: missing"),
            std::string::npos);
  bad = doc;
  bad["groups"]["amputee"] = doc["groups"]["prosthesis-user"];
  EXPECT_NE(error_of(bad.dump()).find("groups.amputee: unknown field"), std::string::npos)
      << error_of(bad.dump());
  bad = doc;
  bad["groups"]["able-bodied"]["handedness"] = doc["groups"]["able-bodied"]["mouse_time_factor"];
  EXPECT_NE(error_of(bad.dump()).find("groups.able-bodied.handedness: unknown field"),
            std::string::npos);
  bad = doc;
  bad.erase("groups");
  EXPECT_NE(error_of(bad.dump()).find("groups: missing"), std::string::npos)
      << error_of(bad.dump());

  bad = doc;
  bad["version"] = 1;  // before the groups: refused, saying why
  EXPECT_NE(error_of(bad.dump()).find("version 1 has no \"groups\""), std::string::npos)
      << error_of(bad.dump());
  bad["version"] = 3;
  EXPECT_NE(error_of(bad.dump()).find("version"), std::string::npos);
  EXPECT_NE(error_of("{").find("not valid JSON"), std::string::npos);
  EXPECT_THROW(load_participant_settings("/nonexistent/p.json"), std::runtime_error);
}

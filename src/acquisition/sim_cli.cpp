#include "acquisition/sim_cli.hpp"

#include "acquisition/simulated_source.hpp"
#include "bus/parse.hpp"

namespace forearm {

void add_sim_options(CLI::App& app, SimCliOptions& o) {
  const char* group = "Simulated source";
  app.add_option("--rate", o.rate_hz, "output rate in Hz (100 to 1000)")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1000.0))
      ->group(group);
  app.add_option("--preset", o.preset,
                 "sensor: ideal | bmx055 (datasheet) | thesis (Tables 6.1, 6.3)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "bmx055", "thesis"}))
      ->group(group);
  app.add_option("--seed", o.seed, "seed of the sensor's parameters and noise")
      ->capture_default_str()
      ->group(group);
  app.add_option("--g", o.g, "local gravity, m/s^2")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group(group);
  app.add_option("--q-sb", o.q_sb,
                 "sensor mounting: quaternion w,x,y,z mapping forearm B to sensor S")
      ->capture_default_str()
      ->group(group);
  app.add_option("--lever-arm", o.lever_arm_m,
                 "sensor's distance from the elbow along the forearm axis, m (0: rotation centre)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->group(group);
  app.add_option("--translation", o.translation_m,
                 "forearm motion: elbow displacement per submovement, up to this per axis, m")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.2))
      ->group(group);
  app.add_option("--motion", o.motion, "demo | static | calibration | forearm")
      ->capture_default_str()
      ->check(CLI::IsMember({"demo", "static", "calibration", "forearm"}))
      ->group(group);
  app.add_option("--motion-duration", o.motion_duration_s, "length of the demo / forearm motion, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group(group);
  app.add_option("--rest", o.rest_s, "rest at the start of the demo motion, s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  app.add_option("--static-q-nb", o.static_q_nb, "static motion: forearm orientation w,x,y,z")
      ->capture_default_str()
      ->group(group);
  app.add_option("--poses", o.poses, "calibration motion: number of static poses")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000))
      ->group(group);
  app.add_option("--hold", o.hold_s, "calibration motion: seconds per pose")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group(group);
  app.add_option("--tremor-deg-s", o.tremor_rate_deg_s, "hand tremor, peak angular rate (3-12 Hz)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  app.add_option("--tremor-m-s2", o.tremor_accel_m_s2, "hand tremor, peak linear acceleration")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(group);
  app.add_option("--temperature", o.temperature, "constant | chamber (thesis Fig. 6.5, 13 h)")
      ->capture_default_str()
      ->check(CLI::IsMember({"constant", "chamber"}))
      ->group(group);
  app.add_option("--temperature-c", o.temperature_c, "constant temperature, degrees C")
      ->capture_default_str()
      ->check(CLI::Range(-40.0, 85.0))
      ->group(group);
  app.add_option("--drop-probability", o.drop_probability, "probability that a sample is lost")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5))
      ->group(group);
  app.add_option("--timestamp-jitter-us", o.timestamp_jitter_us, "device timestamp jitter, 1 sigma")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0))
      ->group(group);
  app.add_option("--emg", o.emg, "simulated sEMG envelopes: 'demo' or a CSV script t_s,u1_v,u2_v")
      ->group(group);
}

std::unique_ptr<SampleSource> make_sim_source(const SimCliOptions& o, std::string* motion_name) {
  SimulatedImuSettings sim;
  sim.rate_hz = o.rate_hz;
  sim.seed = o.seed;
  sim.g = o.g;
  sim.q_sb = bus::parse_quaternion(o.q_sb, "--q-sb");
  sim.lever_arm_b_m = Vec3(o.lever_arm_m, 0.0, 0.0);
  apply_imu_preset(sim, o.preset);
  auto& temp = sim.errors.temperature;
  temp.constant_c = o.temperature_c;
  temp.profile = o.temperature == "chamber" ? TemperatureSettings::Profile::kChamber
                                            : TemperatureSettings::Profile::kConstant;
  sim.tremor.rate_amplitude_rad_s = deg_to_rad(o.tremor_rate_deg_s);
  sim.tremor.accel_amplitude_m_s2 = o.tremor_accel_m_s2;
  sim.timestamp_jitter_us = o.timestamp_jitter_us;
  if (o.motion == "demo") {
    if (o.motion_duration_s <= o.rest_s)
      throw std::invalid_argument("--motion-duration must exceed --rest");
    sim.motion = demo_motion_script(o.motion_duration_s, o.rest_s);
  } else if (o.motion == "static") {
    sim.motion = static_motion(bus::parse_quaternion(o.static_q_nb, "--static-q-nb"), 0.0);
  } else if (o.motion == "calibration") {
    CalibrationSequenceSettings c;
    c.poses = o.poses;
    c.hold_s = o.hold_s;
    c.seed = o.seed;
    sim.motion = calibration_sequence(c);
  } else {
    ForearmLikeSettings f;
    f.duration_s = o.motion_duration_s;
    f.seed = o.seed;
    f.translation_range_m = o.translation_m;
    sim.motion = forearm_like_motion(f);
  }
  if (motion_name) *motion_name = sim.motion.name;
  SimulatedSourceSettings source;
  source.duration_s = o.duration_s;
  source.drop_probability = o.drop_probability;
  if (o.emg == "demo")
    source.emg = demo_emg_script();
  else if (!o.emg.empty())
    source.emg = load_emg_script(o.emg);
  return std::make_unique<SimulatedSource>(sim, source);
}

}  // namespace forearm

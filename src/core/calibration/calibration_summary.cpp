#include "calibration/calibration_summary.hpp"

#include "calibration/calibration_file.hpp"
#include "common/atomic_file.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace forearm {
using json = nlohmann::json;

namespace {

json num(double v) { return json_number(v); }
json vec(const Vec3& v) { return json_vec3(v); }
json rows(const Mat3& m) { return json_rows(m); }

}  // namespace

json calibration_summary_json(const CalibrationResult& r, const ImuCalibration& cal,
                              const CalibrationSettings& settings, const std::string& input,
                              bool has_temperature) {
  json j;
  j["input"] = input;
  j["device_serial"] = cal.device_serial;
  j["g_m_s2"] = settings.g;
  j["g_note"] =
      "local gravity used for the fit; a wrong g is absorbed into the accelerometer scale factors";
  j["samples"] = r.samples;
  j["rate_hz"] = r.rate_hz;
  json ivs = json::array();
  for (const auto& iv : r.detection.intervals) {
    ivs.push_back({{"start_s", iv.start_s},
                   {"end_s", iv.end_s},
                   {"samples", iv.samples},
                   {"mean_accel_m_s2", vec(iv.mean_accel_m_s2)},
                   {"mean_gyro_rad_s", vec(iv.mean_gyro_rad_s)},
                   {"stillness", iv.stillness}});
  }
  json trials = json::array();
  for (const auto& t : r.trials) {
    trials.push_back({{"rate_fraction", t.rate_fraction},
                      {"rate_threshold_deg_s", rad_to_deg(t.rate_threshold_rad_s)},
                      {"intervals", t.intervals},
                      {"accel_residual_var_per_dof_m2_s4",
                       num(t.residual_var_per_dof < 1e299 ? t.residual_var_per_dof : NAN)},
                      {"why_not", t.why_not}});
  }
  j["static_detection"] = {{"window_s", settings.detector.window_s},
                           {"min_interval_s", settings.detector.min_interval_s},
                           {"gyro_bias_rad_s", vec(r.detection.reference.gyro_bias_rad_s)},
                           {"move_rate_deg_s", rad_to_deg(r.detection.reference.move_rate_rad_s)},
                           {"rate_fraction", r.detection.rate_fraction},
                           {"rate_threshold_deg_s", rad_to_deg(r.detection.rate_threshold_rad_s)},
                           {"thresholds_tried", trials},
                           {"intervals_found", r.detection.intervals.size()},
                           {"intervals", ivs}};
  const auto& a = r.accel;
  const auto& h = r.held_out;
  j["accel"] = {{"T", rows(a.model.misalignment)},
                {"K", vec(a.model.scale)},
                {"b", vec(a.model.bias)},
                {"b_unit", "m/s^2"},
                {"misalignment_deg",
                 {{"alpha_yz", rad_to_deg(a.misalignment_rad[0])},
                  {"alpha_zy", rad_to_deg(a.misalignment_rad[1])},
                  {"alpha_zx", rad_to_deg(a.misalignment_rad[2])}}},
                {"uncertainty_1sigma",
                 {{"misalignment_deg", vec(a.misalignment_sigma_rad * kDegPerRad)},
                  {"K", vec(a.scale_sigma)},
                  {"b_m_s2", vec(a.bias_sigma_m_s2)}}},
                {"poses", a.poses},
                {"cost_J_m2_s4", a.cost},
                {"residual_rms_m_s2", a.residual_rms_m_s2},
                {"residuals_m_s2", a.residuals_m_s2},
                {"conditioning", a.conditioning},
                {"iterations", a.iterations},
                {"converged", a.converged},
                {"held_out",
                 {{"folds", h.folds},
                  {"test_poses", h.test_poses},
                  {"mae_before_m_s2", num(h.accel_mae_before_m_s2)},
                  {"mae_after_m_s2", num(h.accel_mae_after_m_s2)},
                  {"mae_before_g", num(h.accel_mae_before_m_s2 / settings.g)},
                  {"mae_after_g", num(h.accel_mae_after_m_s2 / settings.g)},
                  {"definition",
                   "mean over held-out poses of | |a0| - g | of the pose mean (thesis eq. 6.1), "
                   "each fold predicted by a fit to the other poses"},
                  {"note", h.note}}}};
  const auto& g = r.gyro;
  json gm = json::array(), gs = json::array();
  for (int i = 0; i < 6; ++i) {
    gm.push_back(rad_to_deg(g.misalignment_rad[i]));
    gs.push_back(num(rad_to_deg(g.misalignment_sigma_rad[i])));
  }
  j["gyro"] = {{"T", rows(g.model.misalignment)},
               {"K", vec(g.model.scale)},
               {"b", vec(g.model.bias)},
               {"b_unit", "rad/s"},
               {"fitted", r.gyro_fitted},
               {"misalignment_deg", gm},
               {"misalignment_order", "beta_yz, beta_zy, beta_xz, beta_zx, beta_xy, beta_yx"},
               {"uncertainty_1sigma",
                {{"misalignment_deg", gs},
                 {"K", vec(g.scale_sigma)},
                 {"b_rad_s", vec(r.gyro_bias_sigma_rad_s)}}},
               {"bias_intervals", g.bias_intervals},
               {"transitions", g.transitions},
               {"skipped_transitions", r.gyro_skipped_transitions},
               {"cost", g.cost},
               {"residual_rms_deg", rad_to_deg(g.residual_rms_rad)},
               {"conditioning", g.conditioning},
               {"iterations", g.iterations},
               {"converged", g.converged},
               {"held_out",
                {{"test_transitions", h.test_transitions},
                 {"direction_rms_raw_deg", num(rad_to_deg(h.gyro_rms_raw_rad))},
                 {"direction_rms_bias_only_deg", num(rad_to_deg(h.gyro_rms_bias_only_rad))},
                 {"direction_rms_after_deg", num(rad_to_deg(h.gyro_rms_after_rad))},
                 {"definition",
                  "RMS angle between the gravity direction predicted by integrating the rates "
                  "across a rotation and the one measured after it"}}}};
  j["solve_time_s"] = r.solve_time_s;
  j["temperature"] =
      cal.temperature.present ? calibration_to_json(cal)["temperature"] : json(nullptr);
  j["has_temperature"] = has_temperature;
  return j;
}

void write_calibration_summary(const std::string& path, const json& summary) {
  write_file_atomically(path, summary.dump(2) + "\n");
}

}  // namespace forearm

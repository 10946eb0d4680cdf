#include "noise/noise_report.hpp"

#include "common/quaternion.hpp"
#include "noise/drift_prediction.hpp"

#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace forearm {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

void check_written(const std::ofstream& f, const fs::path& path) {
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

json fit_json(const SlopeFit& f, const std::string& key, double to_people,
              const std::string& people_key) {
  json j;
  if (f.found) {
    j[key] = f.value;
    j[people_key] = f.value * to_people;
    j["fit_tau_lo_s"] = f.range.lo_s;
    j["fit_tau_hi_s"] = f.range.hi_s;
    j["fit_points"] = f.points;
  } else {
    j[key] = nullptr;
  }
  j["fit_note"] = f.note;
  return j;
}

json axis_json(const AxisNoise& a) {
  const bool gyro = is_gyro_column(a.column);
  const NoiseTerms& t = a.terms;
  const double deg = kDegPerRad;
  json j;
  j["axis"] = noise_axis_label(a.column);
  j["sensor"] = gyro ? "gyro" : "accelerometer";
  if (gyro) {
    j["angular_random_walk"] =
        fit_json(t.random_walk, "arw_rad_per_sqrt_s", deg * 60.0, "arw_deg_per_sqrt_h");
    j["angular_random_walk"]["arw_deg_per_sqrt_s"] =
        t.random_walk.found ? json(t.random_walk.value * deg) : json(nullptr);
    j["angular_random_walk"]["read_at_tau_s"] = 1.0;
    j["bias_instability"] = {{"adev_min_rad_s", t.adev_min},
                             {"adev_min_deg_s", t.adev_min * deg},
                             {"adev_min_ci_lo_rad_s", t.adev_min_ci_lo},
                             {"adev_min_ci_hi_rad_s", t.adev_min_ci_hi},
                             {"b_ieee952_rad_s", t.bias_instability},
                             {"b_ieee952_deg_h", t.bias_instability * deg * 3600.0},
                             {"tau_at_min_s", t.tau_at_min_s},
                             {"minimum_inside_curve", t.minimum_found},
                             {"note",
                              "adev_min is the curve minimum (thesis Table 6.1); b_ieee952 = "
                              "adev_min / 0.664 (IEEE 952 B)"}};
    j["rate_random_walk"] = fit_json(t.rate_random_walk, "rrw_rad_s_per_sqrt_s",
                                     deg * 3600.0 * 60.0, "rrw_deg_h_per_sqrt_h");
    j["rate_random_walk"]["read_at_tau_s"] = 3.0;
  } else {
    j["velocity_random_walk"] =
        fit_json(t.random_walk, "vrw_m_s_per_sqrt_s", 60.0, "vrw_m_s_per_sqrt_h");
    j["velocity_random_walk"]["read_at_tau_s"] = 1.0;
    j["bias_instability"] = {{"adev_min_m_s2", t.adev_min},
                             {"adev_min_ci_lo_m_s2", t.adev_min_ci_lo},
                             {"adev_min_ci_hi_m_s2", t.adev_min_ci_hi},
                             {"b_ieee952_m_s2", t.bias_instability},
                             {"tau_at_min_s", t.tau_at_min_s},
                             {"minimum_inside_curve", t.minimum_found},
                             {"note",
                              "adev_min is the curve minimum (thesis Table 6.3); b_ieee952 = "
                              "adev_min / 0.664 (IEEE 952 B)"}};
    j["rate_random_walk"] =
        fit_json(t.rate_random_walk, "rrw_m_s2_per_sqrt_s", 1.0, "rrw_m_s2_per_sqrt_s_copy");
    j["rate_random_walk"].erase("rrw_m_s2_per_sqrt_s_copy");
    j["rate_random_walk"]["read_at_tau_s"] = 3.0;
  }
  return j;
}

json drift_json(const DriftReport& drift, const std::string& note, const NoiseAnalysisSettings& s) {
  json d = {
      {"bin_s", s.drift.bin_s},
      {"streams", drift.streams},
      {"bias_bin", bias_bin_name(s.drift.bias)},
      {"integration",
       "gyro: integrate_euler (thesis eq. 5.6-5.7); accel: eq. 5.10-5.11 in the sensor frame"}};
  if (!note.empty()) d["note"] = note;
  const char* xyz[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (drift.angle_rad) {
      d["angle"][xyz[i]] = {
          {"observed_std_at_end_rad", drift.angle_rad->std[i].back()},
          {"predicted_std_at_end_rad", predicted_angle_std(drift.arw[i], s.drift.bin_s)},
          {"ratio_observed_over_predicted", drift.angle_ratio_at_end[i]}};
    }
    if (drift.accel) {
      d["velocity"][xyz[i]] = {
          {"observed_std_at_end_m_s", drift.accel->velocity_m_s.std[i].back()},
          {"predicted_std_at_end_m_s", predicted_velocity_std(drift.vrw[i], s.drift.bin_s)},
          {"ratio_observed_over_predicted", drift.velocity_ratio_at_end[i]}};
      d["position"][xyz[i]] = {
          {"observed_std_at_end_m", drift.accel->position_m.std[i].back()},
          {"predicted_std_at_end_m", predicted_position_std(drift.vrw[i], s.drift.bin_s)},
          {"ratio_observed_over_predicted", drift.position_ratio_at_end[i]}};
    }
  }
  return d;
}

void write_adev_csv(const fs::path& path, const std::vector<AxisNoise>& axes) {
  std::ofstream f(path);
  f << "axis,tau_s,m,adev,ci_lo,ci_hi,n,edf,noise_type,noise_id,error_eq319\n";
  f.precision(10);
  for (const auto& a : axes) {
    for (size_t t = 0; t < a.curve.size(); ++t) {
      const auto& p = a.curve[t];
      const auto& iv = a.intervals[t];
      f << noise_axis_label(a.column) << ',' << p.tau_s << ',' << p.m << ',' << iv.adev << ','
        << iv.lo << ',' << iv.hi << ',' << p.n_terms << ',' << iv.edf << ','
        << noise_type_name(iv.noise) << ',' << noise_id_method_name(iv.noise_id) << ','
        << iv.percentage_error << '\n';
    }
  }
  check_written(f, path);
}

// drift.csv: the observed spread against the predictions; drift_end.csv: each stream's end.
void write_drift_csv(const fs::path& dir, const DriftReport& d, const NoiseAnalysisSettings& s) {
  std::ofstream f(dir / "drift.csv");
  f.precision(10);
  f << "quantity,axis,t_s,observed_std,observed_rms,predicted_std,predicted_std_with_bias_bin\n";
  const double bias_bin_s = s.drift.bin_s;
  const char* xyz[] = {"x", "y", "z"};
  auto rows = [&](const char* q, const DriftSpread& sp, const std::array<double, 3>& rw, int kind) {
    for (int a = 0; a < 3; ++a) {
      for (size_t k = 0; k < sp.t_s.size(); ++k) {
        const double t = sp.t_s[k];
        double pred, pred_b;
        if (kind == 2) {
          pred = predicted_position_std(rw[a], t);
          pred_b = predicted_position_std_with_bias_bin(rw[a], t, bias_bin_s);
        } else {
          pred = predicted_angle_std(rw[a], t);
          pred_b = predicted_rw_std_with_bias_bin(rw[a], t, bias_bin_s);
        }
        if (s.drift.bias == BiasBin::kFirst)
          pred_b = pred;  // a shared bias error is common to all streams
        f << q << ',' << xyz[a] << ',' << t << ',' << sp.std[a][k] << ',' << sp.rms[a][k] << ','
          << pred << ',' << pred_b << '\n';
      }
    }
  };
  std::ofstream e(dir / "drift_end.csv");
  e.precision(10);
  e << "quantity,stream,x,y,z\n";
  auto ends = [&](const char* q, const DriftSpread& sp) {
    for (size_t i = 0; i < sp.end.size(); ++i)
      e << q << ',' << i << ',' << sp.end[i][0] << ',' << sp.end[i][1] << ',' << sp.end[i][2]
        << '\n';
  };
  if (d.angle_rad) {
    rows("angle_rad", *d.angle_rad, d.arw, 0);
    ends("angle_rad", *d.angle_rad);
  }
  if (d.accel) {
    rows("velocity_m_s", d.accel->velocity_m_s, d.vrw, 1);
    rows("position_m", d.accel->position_m, d.vrw, 2);
    ends("velocity_m_s", d.accel->velocity_m_s);
    ends("position_m", d.accel->position_m);
  }
  check_written(f, dir / "drift.csv");
  check_written(e, dir / "drift_end.csv");
}

void write_position_paths_csv(const fs::path& path, const PositionErrorResult& r) {
  std::ofstream f(path);
  f.precision(10);
  f << "path,t_s,x_m,y_m,z_m\n";
  for (size_t p = 0; p < r.example_paths_m.size(); ++p) {
    for (size_t k = 0; k < r.t_s.size(); ++k) {
      const Vec3& s = r.example_paths_m[p][k];
      f << p << ',' << r.t_s[k] << ',' << s.x() << ',' << s.y() << ',' << s.z() << '\n';
    }
  }
  check_written(f, path);
}

void write_temperature_csv(const fs::path& path, const TemperatureBiasCurve& c,
                           const std::array<bool, kRecordCols>& present) {
  std::ofstream f(path);
  f.precision(10);
  f << "temp_c,n";
  for (int i = 0; i < 6; ++i) {
    if (present[kColAx + i]) f << ',' << record_column_name(kColAx + i);
  }
  f << '\n';
  for (size_t r = 0; r < c.temp_c.size(); ++r) {
    f << c.temp_c[r] << ',' << c.n[r];
    for (int i = 0; i < 6; ++i) {
      if (present[kColAx + i]) f << ',' << c.mean[i][r];
    }
    f << '\n';
  }
  check_written(f, path);
}

std::string fmt_g(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

void appendf(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    const size_t at = out.size();
    out.resize(at + size_t(n) + 1);
    std::vsnprintf(&out[at], size_t(n) + 1, format, again);
    out.resize(at + size_t(n));
  }
  va_end(again);
}

}  // namespace

const char* noise_axis_label(int column) {
  static const char* l[] = {"t", "ax", "ay", "az", "gx", "gy", "gz", "temp"};
  return l[column];
}

const char* record_format_label(RecordFormat format) {
  switch (format) {
    case RecordFormat::kCsv:
      return "csv";
    case RecordFormat::kRawF64:
      return "f64";
    case RecordFormat::kXdf:
      return "xdf";
    case RecordFormat::kLcmLog:
      return "lcmlog";
  }
  return "lcmlog";
}

json noise_report_json(const NoiseReport& r) {
  const NoiseAnalysisSettings& s = r.settings;
  const bool non_overlapping = s.allan.mode == AllanMode::kNonOverlapping;
  json j;
  j["input"] = {{"path", r.input},
                {"format", record_format_label(r.format)},
                {"samples", r.samples},
                {"rate_hz", r.rate_hz},
                {"duration_s", r.samples / r.rate_hz}};
  j["allan"] = {
      {"mode",
       non_overlapping ? "non-overlapping (thesis eq. 3.18)" : "overlapping (NIST SP 1065)"},
      {"tau_grid", tau_grid_name(s.grid)},
      {"tau_points", r.axes.empty() ? 0 : r.axes.front().curve.size()},
      {"confidence", s.confidence},
      {"edf_model",
       "NIST SP 1065 Table 5 (Howe, Allan, Barnes) for white/flicker/random-walk FM, noise type "
       "from the local ADEV slope; chi-squared interval"}};
  j["axes"] = json::array();
  for (const auto& a : r.axes) j["axes"].push_back(axis_json(a));
  if (r.drift) {
    j["drift_verification"] = drift_json(*r.drift, r.drift_note, s);
  } else {
    j["drift_verification"] = {{"skipped", r.drift_note}};
  }
  if (r.position) {
    const PositionErrorResult& p = *r.position;
    j["position_error_propagation"] = {
        {"duration_s", s.position.duration_s},
        {"runs", s.position.runs},
        {"two_sigma_at_end_m",
         {p.two_sigma_end_m.x(), p.two_sigma_end_m.y(), p.two_sigma_end_m.z()}},
        {"predicted_std_at_end_m",
         {p.predicted_std_end_m.x(), p.predicted_std_end_m.y(), p.predicted_std_end_m.z()}},
        {"model",
         "white gyro and accelerometer noise from the identified ARW/VRW (thesis eq. 6.3-6.4), "
         "integrate_euler orientation, gravity removed, eq. 5.9-5.11; initial orientation exact"}};
  } else {
    j["position_error_propagation"] = {{"skipped", r.position_note}};
  }
  if (r.temperature) {
    j["temperature_bias"] = {{"bins", r.temperature->temp_c.size()},
                             {"span_c", r.temperature->span_c},
                             {"bin_c", s.temperature_bin_c},
                             {"poly_order", r.temperature->poly_order}};
  }
  return j;
}

void write_noise_csv_files(const fs::path& dir, const NoiseReport& r) {
  write_adev_csv(dir / "adev.csv", r.axes);
  if (r.drift) write_drift_csv(dir, *r.drift, r.settings);
  if (r.position) write_position_paths_csv(dir / "position_paths.csv", *r.position);
  if (r.temperature) write_temperature_csv(dir / "temperature.csv", *r.temperature, r.present);
}

std::string noise_report_summary(const NoiseReport& r, double analysis_s, const std::string& plots,
                                 const std::string& out_dir) {
  const NoiseAnalysisSettings& s = r.settings;
  std::string out;
  appendf(out,
          "forearm-allan: %s: %lld samples at %.6g Hz (%.1f s), %zu axes, %s ADEV on %zu tau "
          "(%s), %.2f s\n",
          r.input.c_str(), (long long)r.samples, r.rate_hz, r.samples / r.rate_hz, r.axes.size(),
          s.allan.mode == AllanMode::kNonOverlapping ? "non-overlapping" : "overlapping",
          r.axes.empty() ? 0 : r.axes.front().curve.size(), tau_grid_name(s.grid).c_str(),
          analysis_s);
  for (const auto& a : r.axes) {
    const NoiseTerms& t = a.terms;
    const bool g = is_gyro_column(a.column);
    std::string rw = t.random_walk.found
                         ? fmt_g(t.random_walk.value) + (g ? " rad/sqrt(s)" : " m/s/sqrt(s)")
                         : "not found";
    std::string rrw = t.rate_random_walk.found ? fmt_g(t.rate_random_walk.value) +
                                                     (g ? " rad/s/sqrt(s)" : " m/s^2/sqrt(s)")
                                               : "not found";
    appendf(out, "  %s  %s %s   min ADEV %s %s at %s s (/0.664: %s)%s   RRW %s\n",
            noise_axis_label(a.column), g ? "ARW" : "VRW", rw.c_str(), fmt_g(t.adev_min).c_str(),
            g ? "rad/s" : "m/s^2", fmt_g(t.tau_at_min_s).c_str(), fmt_g(t.bias_instability).c_str(),
            t.minimum_found ? "" : " [at the curve end]", rrw.c_str());
  }
  if (r.drift) {
    const DriftReport& d = *r.drift;
    appendf(out,
            "  drift after %.3g s, %d streams (%s bias bin), observed/predicted:", s.drift.bin_s,
            d.streams, bias_bin_name(s.drift.bias).c_str());
    if (d.angle_rad) {
      appendf(out, " angle %.2f %.2f %.2f", d.angle_ratio_at_end[0], d.angle_ratio_at_end[1],
              d.angle_ratio_at_end[2]);
    }
    if (d.accel) {
      appendf(out, "  velocity %.2f %.2f %.2f  position %.2f %.2f %.2f", d.velocity_ratio_at_end[0],
              d.velocity_ratio_at_end[1], d.velocity_ratio_at_end[2], d.position_ratio_at_end[0],
              d.position_ratio_at_end[1], d.position_ratio_at_end[2]);
    }
    out += "\n";
  } else {
    appendf(out, "  drift verification skipped: %s\n", r.drift_note.c_str());
  }
  if (r.position) {
    const PositionErrorResult& p = *r.position;
    appendf(out,
            "  position error (2 sigma) after %.3g s: x %.3g m, y %.3g m, z %.3g m (%d runs)\n",
            s.position.duration_s, p.two_sigma_end_m.x(), p.two_sigma_end_m.y(),
            p.two_sigma_end_m.z(), s.position.runs);
  } else {
    appendf(out, "  position error propagation skipped: %s\n", r.position_note.c_str());
  }
  out += "  plots: " + plots + "\n  output: " + out_dir + "\n";
  return out;
}

}  // namespace forearm

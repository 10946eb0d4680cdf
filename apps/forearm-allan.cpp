// forearm-allan: offline noise analysis of a static IMU record (thesis §3.6, §6.1.1–6.1.2,
// §6.2.2–6.2.3; IEEE Std 952; NIST SP 1065). Reads an lcm-logger log, a CSV, raw float64
// rows or an XDF file's IMU stream; writes adev.csv, noise.json, drift.csv, drift_end.csv, position_paths.csv,
// temperature.csv (when the record has temperature) and PNG plots into --out; prints a summary.

#include "bus/cli.hpp"
#include "bus/imu_log_import.hpp"
#include "noise/drift_prediction.hpp"
#include "noise/noise_analysis.hpp"
#include "noise/noise_record_files.hpp"
#include "streams/xdf_record.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace forearm;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct Options {
  std::string input, out_dir;
  double rate_hz = 0.0;
  int columns = 0;
  std::string taus = "log:100";
  bool non_overlapping = false;
  double confidence = 0.683;
  std::string names, channel = "IMU", bias_bin = "preceding", plots = "auto", plot_script;
  std::string arw_range, rrw_range, python;
  std::string xdf_stream, device_profile;
  double max_memory_mb = 8192;
  bool quiet = false;
};

// Progress on stderr: a bar redrawn in place on a terminal; otherwise a line every 25 %, and
// only for inputs of a million rows or more.
class Progress {
 public:
  Progress(std::string what, int64_t total, bool quiet)
      : what_(std::move(what)),
        total_(total),
        tty_(isatty(2)),
        quiet_(quiet || (!tty_ && total < 1000000)) {}
  void update(int64_t done) {
    if (quiet_ || total_ <= 0) return;
    const int pct = static_cast<int>(std::min<int64_t>(100, done * 100 / total_));
    if (tty_) {
      if (pct == last_) return;
      std::fprintf(stderr, "\r%s [%-40s] %3d%%", what_.c_str(),
                   std::string(pct * 40 / 100, '#').c_str(), pct);
      if (pct == 100) std::fprintf(stderr, "\n");
    } else if (pct / 25 != last_ / 25 || last_ < 0) {
      std::fprintf(stderr, "forearm-allan: %s %d%%\n", what_.c_str(), pct);
    }
    last_ = pct;
  }

 private:
  std::string what_;
  int64_t total_;
  bool tty_, quiet_;
  int last_ = -1;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

std::optional<TauRange> parse_range(const std::string& text, const std::string& what) {
  if (text.empty()) return std::nullopt;
  const auto parts = split(text, ':');
  try {
    if (parts.size() == 2) {
      TauRange r{std::stod(parts[0]), std::stod(parts[1])};
      if (r.lo_s > 0 && r.hi_s >= r.lo_s) return r;
    }
  } catch (...) {}
  throw std::invalid_argument(what + " '" + text + "': expected LO:HI in seconds, 0 < LO <= HI");
}

bool is_gyro(int column) { return is_gyro_column(column); }
const char* axis_label(int column) {
  static const char* l[] = {"t", "ax", "ay", "az", "gx", "gy", "gz", "temp"};
  return l[column];
}

// --- output files --------------------------------------------------------------------------

void write_adev_csv(const fs::path& path, const std::vector<AxisNoise>& axes) {
  std::ofstream f(path);
  f << "axis,tau_s,m,adev,ci_lo,ci_hi,n,edf,noise_type,error_eq319\n";
  f.precision(10);
  for (const auto& a : axes) {
    for (size_t t = 0; t < a.curve.size(); ++t) {
      const auto& p = a.curve[t];
      const auto& iv = a.intervals[t];
      f << axis_label(a.column) << ',' << p.tau_s << ',' << p.m << ',' << iv.adev << ',' << iv.lo
        << ',' << iv.hi << ',' << p.n_terms << ',' << iv.edf << ',' << noise_type_name(iv.noise)
        << ',' << iv.percentage_error << '\n';
    }
  }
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
  const bool gyro = is_gyro(a.column);
  const NoiseTerms& t = a.terms;
  const double deg = 180.0 / 3.14159265358979323846;
  json j;
  j["axis"] = axis_label(a.column);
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

void write_drift(const fs::path& dir, const DriftReport& d, const NoiseAnalysisSettings& s) {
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
}

void write_position_paths(const fs::path& path, const PositionErrorResult& r) {
  std::ofstream f(path);
  f.precision(10);
  f << "path,t_s,x_m,y_m,z_m\n";
  for (size_t p = 0; p < r.example_paths_m.size(); ++p) {
    for (size_t k = 0; k < r.t_s.size(); ++k) {
      const Vec3& s = r.example_paths_m[p][k];
      f << p << ',' << r.t_s[k] << ',' << s.x() << ',' << s.y() << ',' << s.z() << '\n';
    }
  }
}

void write_temperature(const fs::path& path, const TemperatureBiasCurve& c,
                       const bool present[kRecordCols]) {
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
}

// The plotting script: --plot-script, else next to the sources (bin/../../scripts when the build
// folder is inside the source tree), else share/forearm next to bin.
std::string find_plot_script(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  for (const fs::path& p : {exe.parent_path() / "../../scripts/allan_plots.py",
                            exe.parent_path() / "../share/forearm/allan_plots.py"}) {
    if (fs::exists(p)) return fs::canonical(p).string();
  }
  return "";
}

// Runs python3 SCRIPT DIR; returns "" on success, else why not.
// The interpreter: --python, else Debian's /usr/bin/python3 (where python3-matplotlib is
// installed, even when another python3 comes first on PATH), else python3 on PATH.
std::string make_plots(const std::string& script, const fs::path& dir, std::string python) {
  if (script.empty()) return "plot script scripts/allan_plots.py not found (give --plot-script)";
  if (python.empty()) python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    execlp(python.c_str(), python.c_str(), script.c_str(), dir.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return python + " not found";
  return python + " " + script + " failed (exit " +
         std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         "; needs numpy and matplotlib: scripts/setup.sh installs them)";
}

std::string fmt_g(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

int run(const Options& o) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  NoiseAnalysisSettings s;
  s.grid = parse_tau_grid(o.taus);
  s.allan.mode = o.non_overlapping ? AllanMode::kNonOverlapping : AllanMode::kOverlapping;
  s.confidence = o.confidence;
  s.drift.bias = parse_bias_bin(o.bias_bin);
  s.identification.white_range = parse_range(o.arw_range, "--rw-range");
  s.identification.rrw_range = parse_range(o.rrw_range, "--rrw-range");

  RecordReadSettings rs;
  rs.rate_hz = o.rate_hz;
  rs.raw_columns = o.columns;
  if (!o.names.empty()) rs.raw_names = split(o.names, ',');
  rs.xdf_stream = o.xdf_stream;
  rs.device_profile = o.device_profile;
  bus::ImuLogReadSettings ls;
  ls.channel = o.channel;
  ls.rate_hz = o.rate_hz;

  const RecordFormat format = detect_record_format(o.input);
  RecordInfo info = format == RecordFormat::kCsv      ? probe_csv(o.input, rs)
                    : format == RecordFormat::kRawF64 ? probe_raw(o.input, rs)
                    : format == RecordFormat::kXdf    ? probe_xdf_record(o.input, rs)
                                                      : bus::probe_imu_log(o.input, ls);
  const std::vector<int> columns = analysable_columns(info);
  if (columns.empty())
    throw std::runtime_error("'" + o.input + "' has no accelerometer or gyro column");
  // Fail early, before reading, when the record is too short for the τ asked.
  tau_grid(s.grid, info.rows, info.rate_hz);

  // Axes per pass so that the cumulative sums fit the memory budget.
  const double per_axis_mb = (info.rows + 1) * 8.0 / 1e6;
  const int per_pass = std::max(
      1, static_cast<int>(std::min<double>(columns.size(), o.max_memory_mb / per_axis_mb)));
  std::vector<AxisNoise> axes;
  NoiseAccumulator first;
  for (size_t begin = 0; begin < columns.size(); begin += per_pass) {
    const std::vector<int> group(columns.begin() + begin,
                                 columns.begin() + std::min(columns.size(), begin + per_pass));
    const bool first_pass = begin == 0;
    NoiseAccumulator acc = make_noise_accumulator(info, group, first_pass, s);
    std::string label = "reading";
    if (per_pass < static_cast<int>(columns.size())) {
      label += " (pass " + std::to_string(begin / per_pass + 1) + " of " +
               std::to_string((columns.size() + per_pass - 1) / per_pass) + ")";
    }
    Progress progress(label, info.rows, o.quiet);
    const RecordSink sink = [&](const double* rows, int64_t n, int64_t first_row) {
      noise_accumulate(acc, rows, n);
      progress.update(first_row + n);
    };
    const int64_t rows = format == RecordFormat::kCsv      ? stream_csv(info, rs, sink)
                         : format == RecordFormat::kRawF64 ? stream_raw(info, rs, sink)
                         : format == RecordFormat::kXdf    ? stream_xdf_record(info, rs, sink)
                                                           : bus::stream_imu_log(info, ls, sink);
    progress.update(info.rows);
    info.rows = rows;  // exact now (the CSV probe counts lines)
    auto done = finish_axes(acc, s);
    axes.insert(axes.end(), std::make_move_iterator(done.begin()),
                std::make_move_iterator(done.end()));
    if (first_pass) first = std::move(acc);
  }
  const double t_adev = std::chrono::duration<double>(Clock::now() - t_start).count();

  fs::create_directories(o.out_dir);
  const fs::path dir(o.out_dir);
  write_adev_csv(dir / "adev.csv", axes);

  std::string drift_note, position_note;
  const auto drift = finish_drift(first, axes, s, &drift_note);
  if (drift) write_drift(dir, *drift, s);
  const auto position = finish_position_error(axes, info.rate_hz, s, &position_note);
  if (position) write_position_paths(dir / "position_paths.csv", *position);
  std::optional<TemperatureBiasCurve> temperature;
  if (info.present[kColTemp]) {
    temperature = temperature_bias_finish(first.temperature);
    write_temperature(dir / "temperature.csv", *temperature, info.present);
  }

  json j;
  j["input"] = {{"path", o.input},
                {"format", format == RecordFormat::kCsv      ? "csv"
                           : format == RecordFormat::kRawF64 ? "f64"
                           : format == RecordFormat::kXdf    ? "xdf"
                                                             : "lcmlog"},
                {"samples", info.rows},
                {"rate_hz", info.rate_hz},
                {"duration_s", info.rows / info.rate_hz}};
  j["allan"] = {
      {"mode",
       o.non_overlapping ? "non-overlapping (thesis eq. 3.18)" : "overlapping (NIST SP 1065)"},
      {"tau_grid", tau_grid_name(s.grid)},
      {"tau_points", axes.empty() ? 0 : axes.front().curve.size()},
      {"confidence", s.confidence},
      {"edf_model",
       "NIST SP 1065 Table 5 (Howe, Allan, Barnes) for white/flicker/random-walk FM, noise type "
       "from the local ADEV slope; chi-squared interval"}};
  j["axes"] = json::array();
  for (const auto& a : axes) j["axes"].push_back(axis_json(a));
  if (drift) {
    json d = {
        {"bin_s", s.drift.bin_s},
        {"streams", drift->streams},
        {"bias_bin", bias_bin_name(s.drift.bias)},
        {"integration",
         "gyro: integrate_euler (thesis eq. 5.6-5.7); accel: eq. 5.10-5.11 in the sensor frame"}};
    if (!drift_note.empty()) d["note"] = drift_note;
    const char* xyz[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      if (drift->angle_rad) {
        d["angle"][xyz[i]] = {
            {"observed_std_at_end_rad", drift->angle_rad->std[i].back()},
            {"predicted_std_at_end_rad", predicted_angle_std(drift->arw[i], s.drift.bin_s)},
            {"ratio_observed_over_predicted", drift->angle_ratio_at_end[i]}};
      }
      if (drift->accel) {
        d["velocity"][xyz[i]] = {
            {"observed_std_at_end_m_s", drift->accel->velocity_m_s.std[i].back()},
            {"predicted_std_at_end_m_s", predicted_velocity_std(drift->vrw[i], s.drift.bin_s)},
            {"ratio_observed_over_predicted", drift->velocity_ratio_at_end[i]}};
        d["position"][xyz[i]] = {
            {"observed_std_at_end_m", drift->accel->position_m.std[i].back()},
            {"predicted_std_at_end_m", predicted_position_std(drift->vrw[i], s.drift.bin_s)},
            {"ratio_observed_over_predicted", drift->position_ratio_at_end[i]}};
      }
    }
    j["drift_verification"] = d;
  } else {
    j["drift_verification"] = {{"skipped", drift_note}};
  }
  if (position) {
    j["position_error_propagation"] = {
        {"duration_s", s.position.duration_s},
        {"runs", s.position.runs},
        {"two_sigma_at_end_m",
         {position->two_sigma_end_m.x(), position->two_sigma_end_m.y(),
          position->two_sigma_end_m.z()}},
        {"predicted_std_at_end_m",
         {position->predicted_std_end_m.x(), position->predicted_std_end_m.y(),
          position->predicted_std_end_m.z()}},
        {"model",
         "white gyro and accelerometer noise from the identified ARW/VRW (thesis eq. 6.3-6.4), "
         "integrate_euler orientation, gravity removed, eq. 5.9-5.11; initial orientation exact"}};
  } else {
    j["position_error_propagation"] = {{"skipped", position_note}};
  }
  if (temperature) {
    j["temperature_bias"] = {{"bins", temperature->temp_c.size()},
                             {"span_c", temperature->span_c},
                             {"bin_c", s.temperature_bin_c},
                             {"poly_order", temperature->poly_order}};
  }

  // Plots
  std::string plot_note = "off";
  if (o.plots != "off") {
    std::ofstream(dir / "noise.json") << j.dump(2) << "\n";  // the script reads it
    const std::string why = make_plots(find_plot_script(o.plot_script), dir, o.python);
    if (!why.empty() && o.plots == "on") throw std::runtime_error("plots: " + why);
    plot_note = why.empty() ? "adev.png, drift.png, position.png" +
                                  std::string(temperature ? ", temperature.png" : "")
                            : "skipped: " + why;
  }
  j["plots"] = plot_note;
  std::ofstream(dir / "noise.json") << j.dump(2) << "\n";

  // Summary
  std::printf(
      "forearm-allan: %s: %lld samples at %.6g Hz (%.1f s), %zu axes, %s ADEV on %zu tau (%s), "
      "%.2f s\n",
      o.input.c_str(), (long long)info.rows, info.rate_hz, info.rows / info.rate_hz, axes.size(),
      o.non_overlapping ? "non-overlapping" : "overlapping",
      axes.empty() ? 0 : axes.front().curve.size(), tau_grid_name(s.grid).c_str(), t_adev);
  for (const auto& a : axes) {
    const NoiseTerms& t = a.terms;
    const bool g = is_gyro(a.column);
    std::string rw = t.random_walk.found
                         ? fmt_g(t.random_walk.value) + (g ? " rad/sqrt(s)" : " m/s/sqrt(s)")
                         : "not found";
    std::string rrw = t.rate_random_walk.found ? fmt_g(t.rate_random_walk.value) +
                                                     (g ? " rad/s/sqrt(s)" : " m/s^2/sqrt(s)")
                                               : "not found";
    std::printf("  %s  %s %s   min ADEV %s %s at %s s (/0.664: %s)%s   RRW %s\n",
                axis_label(a.column), g ? "ARW" : "VRW", rw.c_str(), fmt_g(t.adev_min).c_str(),
                g ? "rad/s" : "m/s^2", fmt_g(t.tau_at_min_s).c_str(),
                fmt_g(t.bias_instability).c_str(), t.minimum_found ? "" : " [at the curve end]",
                rrw.c_str());
  }
  if (drift) {
    std::printf("  drift after %.3g s, %d streams (%s bias bin), observed/predicted:",
                s.drift.bin_s, drift->streams, bias_bin_name(s.drift.bias).c_str());
    if (drift->angle_rad) {
      std::printf(" angle %.2f %.2f %.2f", drift->angle_ratio_at_end[0],
                  drift->angle_ratio_at_end[1], drift->angle_ratio_at_end[2]);
    }
    if (drift->accel) {
      std::printf("  velocity %.2f %.2f %.2f  position %.2f %.2f %.2f",
                  drift->velocity_ratio_at_end[0], drift->velocity_ratio_at_end[1],
                  drift->velocity_ratio_at_end[2], drift->position_ratio_at_end[0],
                  drift->position_ratio_at_end[1], drift->position_ratio_at_end[2]);
    }
    std::printf("\n");
  } else {
    std::printf("  drift verification skipped: %s\n", drift_note.c_str());
  }
  if (position) {
    std::printf("  position error (2 sigma) after %.3g s: x %.3g m, y %.3g m, z %.3g m (%d runs)\n",
                s.position.duration_s, position->two_sigma_end_m.x(), position->two_sigma_end_m.y(),
                position->two_sigma_end_m.z(), s.position.runs);
  } else {
    std::printf("  position error propagation skipped: %s\n", position_note.c_str());
  }
  std::printf("  plots: %s\n  output: %s\n", plot_note.c_str(), o.out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-allan: Allan deviation, noise terms and drift prediction of a static IMU record",
      "forearm-allan"};
  app.footer(
      "INPUT: an lcm-logger log (imu_sample_t on --channel), a CSV with a header\n"
      "(t,ax,ay,az,gx,gy,gz[,temp_c]; SI units), raw little-endian float64 rows (.f64/.bin,\n"
      "with --columns and, without a t column, --rate) or an XDF file (LabRecorder; its IMU\n"
      "stream's channels by label gx..az with units, or --device-profile; t = the clock-corrected\n"
      "XDF timestamps).\n"
      "Examples:\n"
      "  forearm-allan static-12h.lcmlog --out results/allan\n"
      "  forearm-allan lab.xdf --xdf-stream name=ArmIMU --out results/allan\n"
      "  forearm-allan record.csv --taus octave --out /tmp/allan\n"
      "  forearm-allan imu.f64 --columns 6 --rate 100 --taus log:92 --out /tmp/allan\n");
  Options o;
  app.add_option("INPUT", o.input,
                 "record: .lcmlog (or any lcm-logger file), .csv, .f64/.bin, .xdf")
      ->required();
  app.add_option("--out", o.out_dir, "output folder (created)")->required();
  app.add_option("--rate", o.rate_hz,
                 "sample rate in Hz (raw files without t; checked against timestamps otherwise)")
      ->check(CLI::PositiveNumber);
  app.add_option("--columns", o.columns, "raw float64: values per row")->check(CLI::PositiveNumber);
  app.add_option("--names", o.names,
                 "raw float64: column names, e.g. t,ax,ay,az,gx,gy,gz ('-' skips)");
  app.add_option("--taus", o.taus, "tau grid: octave | decade | log:N | all | list:TAU,TAU,... (s)")
      ->capture_default_str();
  app.add_flag("--non-overlapping", o.non_overlapping,
               "non-overlapping clusters (thesis eq. 3.18) instead of overlapping");
  app.add_option("--confidence", o.confidence,
                 "confidence of the intervals (0.683 = 1 sigma, as the thesis)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.9999));
  app.add_option("--channel", o.channel, "LCM log: IMU channel")->capture_default_str();
  app.add_option(
         "--bias-bin", o.bias_bin,
         "drift check: bias from the bin preceding each stream, or one bin before the first")
      ->capture_default_str()
      ->check(CLI::IsMember({"preceding", "first"}));
  app.add_option("--rw-range", o.arw_range,
                 "fit the -1/2 line (ARW/VRW) on tau LO:HI s instead of searching");
  app.add_option("--rrw-range", o.rrw_range,
                 "fit the +1/2 line (RRW) on tau LO:HI s instead of searching");
  app.add_option("--max-memory-mb", o.max_memory_mb,
                 "budget for the cumulative sums; more axes take more passes")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--plots", o.plots,
                 "PNG plots via python3 scripts/allan_plots.py: auto (skip with a note) | on | off")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--plot-script", o.plot_script, "path of allan_plots.py");
  app.add_option("--python", o.python,
                 "Python interpreter for the plots (default /usr/bin/python3, else python3)");
  app.add_flag("--quiet", o.quiet, "no progress output");
  bus::add_xdf_options(app, o.xdf_stream, &o.device_profile);
  return bus::run_main(app, argc, argv, [&] { return run(o); });
}

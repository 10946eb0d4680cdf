// Calibration accuracy and speed against its targets (printed at the end: for 50 poses,
// misalignment ≤ 0.006°, scale ≤ 60 ppm accelerometer / 80 ppm gyro, held-out MAE ≤ 1e-4 g,
// solve ≤ 0.1 s, …), on synthetic recordings with known truth: 100 Hz, bmx055 preset (datasheet
// noise, misalignment 0.5–2°, scale 0.97–1.03, accelerometer bias ~0.03 g, gyro bias ~0.5 °/s), 50
// static poses of 3–4 s joined by rotations of 30–180°. For each seed: errors of the estimated
// misalignment (RMS over the angles), scale (RMS, ppm) and bias (RMS) against the simulator's
// parameters, the held-out per-pose MAE of ‖a0‖ − g (and what the true parameters give on the same
// poses), and the solve time of the final accelerometer + gyro fits. Then the robustness cases (10
// poses, 1.5-s poses, tremor all through at 1.7 °/s / 0.05 m/s² and 2 °/s / 0.1 m/s² peak, and
// hand-held: 20 s on the table, then tremor of 30–100 % of those peaks, drawn per pose, also with
// the thesis' noise).
// Prints a table and writes JSON (--out).

#include "calibration/calibrate_imu.hpp"
#include "support/calibration_data.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

using namespace forearm;
using json = nlohmann::json;

namespace {

struct Figures {
  double accel_mis_deg = 0, accel_scale_ppm = 0, accel_bias_mg = 0;
  double gyro_mis_deg = 0, gyro_scale_ppm = 0, gyro_bias_deg_s = 0;
  double mae_before_g = 0, mae_after_g = 0, mae_truth_g = 0;
  double gyro_dir_before_deg = 0, gyro_dir_after_deg = 0;
  double solve_s = 0, total_s = 0;
  int poses = 0, intervals_true = 0;
};

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

Figures run(const test::CalibrationRecordSettings& rs) {
  const test::CalibrationRecord rec = test::simulate_calibration(rs);
  CalibrationSettings cs;
  cs.g = rs.g;
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult r = calibrate_imu(rec.samples, cs);
  Figures f;
  f.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.solve_s = r.solve_time_s;
  f.poses = r.accel.poses;
  // A lead-in on the table is part of the first pose: rests that touch count once.
  double previous_end = -1.0;
  for (const auto& [start, end] : static_intervals(rec.motion)) {
    f.intervals_true += start != previous_end;
    previous_end = end;
  }
  const TriadErrorModel& ta = rec.truth.accel;
  const TriadErrorModel& tg = rec.truth.gyro;
  const Mat3& ea = r.accel.model.misalignment;
  const Mat3& eg = r.gyro.model.misalignment;
  std::vector<double> am, as, ab, gm, gs, gb;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i < j) am.push_back(rad_to_deg(ea(i, j) - ta.misalignment(i, j)));
      if (i != j) gm.push_back(rad_to_deg(eg(i, j) - tg.misalignment(i, j)));
    }
    as.push_back(1e6 * (r.accel.model.scale[i] / ta.scale[i] - 1));
    gs.push_back(1e6 * (r.gyro.model.scale[i] / tg.scale[i] - 1));
    // Against the bias in effect during the record (turn-on bias + the bias-instability mean).
    ab.push_back(1e3 * (r.accel.model.bias[i] - rec.mean_accel_bias_m_s2[i]) / kStandardGravity);
    gb.push_back(rad_to_deg(r.gyro.model.bias[i] - rec.mean_gyro_bias_rad_s[i]));
  }
  f.accel_mis_deg = rms(am);
  f.accel_scale_ppm = rms(as);
  f.accel_bias_mg = rms(ab);
  f.gyro_mis_deg = rms(gm);
  f.gyro_scale_ppm = rms(gs);
  f.gyro_bias_deg_s = rms(gb);
  f.mae_before_g = r.held_out.accel_mae_before_m_s2 / rs.g;
  f.mae_after_g = r.held_out.accel_mae_after_m_s2 / rs.g;
  f.mae_truth_g = accel_magnitude_mae(
                      ta,
                      [&] {
                        std::vector<Vec3> m;
                        for (const auto& iv : r.detection.intervals)
                          m.push_back(iv.mean_accel_m_s2);
                        return m;
                      }(),
                      rs.g) /
                  rs.g;
  f.gyro_dir_before_deg = rad_to_deg(r.held_out.gyro_rms_bias_only_rad);
  f.gyro_dir_after_deg = rad_to_deg(r.held_out.gyro_rms_after_rad);
  return f;
}

json to_json(const Figures& f) {
  return {{"accel_misalignment_err_rms_deg", f.accel_mis_deg},
          {"accel_scale_err_rms_ppm", f.accel_scale_ppm},
          {"accel_bias_err_rms_mg", f.accel_bias_mg},
          {"gyro_misalignment_err_rms_deg", f.gyro_mis_deg},
          {"gyro_scale_err_rms_ppm", f.gyro_scale_ppm},
          {"gyro_bias_err_rms_deg_s", f.gyro_bias_deg_s},
          {"held_out_mae_before_g", f.mae_before_g},
          {"held_out_mae_after_g", f.mae_after_g},
          {"mae_true_parameters_g", f.mae_truth_g},
          {"gyro_direction_rms_bias_only_deg", f.gyro_dir_before_deg},
          {"gyro_direction_rms_after_deg", f.gyro_dir_after_deg},
          {"solve_time_s", f.solve_s},
          {"total_time_s", f.total_s},
          {"poses_found", f.poses},
          {"poses_true", f.intervals_true}};
}

void print_row(const char* name, const Figures& f) {
  std::printf(
      "%-14s %4d/%-3d %8.4f %7.1f %7.4f | %8.4f %7.1f %8.5f | %8.2e %8.2e %8.2e | %6.3f %6.3f | "
      "%6.3f %6.2f\n",
      name, f.poses, f.intervals_true, f.accel_mis_deg, f.accel_scale_ppm, f.accel_bias_mg,
      f.gyro_mis_deg, f.gyro_scale_ppm, f.gyro_bias_deg_s, f.mae_before_g, f.mae_after_g,
      f.mae_truth_g, f.gyro_dir_before_deg, f.gyro_dir_after_deg, f.solve_s, f.total_s);
}

void header() {
  std::printf("%-14s %8s %8s %7s %7s | %8s %7s %8s | %8s %8s %8s | %6s %6s | %6s %6s\n", "case",
              "poses", "a_mis°", "a_ppm", "a_b_mg", "g_mis°", "g_ppm", "g_b°/s", "MAE0 g", "MAE g",
              "MAEtrue", "dir0°", "dir°", "solve", "total");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibration accuracy and speed on synthetic data with known truth, against its targets "
      "(printed at the end)\n"
      "Example: bench_calibration --seeds 5 --out calibration.json"};
  int seeds = 5;
  std::string out;
  app.add_option("--seeds", seeds, "recordings per case (seeds 1..N)")->check(CLI::Range(1, 100));
  app.add_option("--out", out, "JSON file for the figures");
  CLI11_PARSE(app, argc, argv);

  struct Case {
    const char* name;
    test::CalibrationRecordSettings s;
  };
  std::vector<Case> cases;
  {
    test::CalibrationRecordSettings base;
    base.poses = 50;
    cases.push_back({"50x3-4s", base});
    auto ten = base;
    ten.poses = 10;
    cases.push_back({"10 poses", ten});
    auto short_poses = base;
    short_poses.hold_s = 1.5;
    cases.push_back({"1.5-s poses", short_poses});
    auto tremor = base;
    tremor.tremor_rate_rad_s = deg_to_rad(1.7);
    tremor.tremor_accel_m_s2 = 0.05;
    cases.push_back({"tremor", tremor});
    auto tremor2 = base;
    tremor2.tremor_rate_rad_s = deg_to_rad(2.0);
    tremor2.tremor_accel_m_s2 = 0.1;
    cases.push_back({"tremor 2/0.1", tremor2});
    // Hand-held: 20 s on the table, then tremor of a different strength in each pose.
    auto hand = base;
    hand.lead_in_s = 20.0;
    hand.hand_tremor_rate_rad_s = deg_to_rad(1.7);
    hand.hand_tremor_accel_m_s2 = 0.05;
    cases.push_back({"hand 1.7/0.05", hand});
    auto hand2 = hand;
    hand2.hand_tremor_rate_rad_s = deg_to_rad(2.0);
    hand2.hand_tremor_accel_m_s2 = 0.1;
    cases.push_back({"hand 2/0.1", hand2});
    auto thesis = hand2;
    thesis.preset = "thesis";
    cases.push_back({"hand thesis", thesis});
  }
  json results = json::object();
  header();
  for (const Case& c : cases) {
    std::vector<Figures> all;
    for (int seed = 1; seed <= seeds; ++seed) {
      test::CalibrationRecordSettings s = c.s;
      s.seed = static_cast<uint64_t>(seed);
      // Holds of 3–4 s: a different hold per seed within the range.
      if (s.hold_s == 3.5) s.hold_s = 3.0 + (seed - 1) % 5 * 0.25;
      try {
        all.push_back(run(s));
      } catch (const std::exception& e) {
        std::printf("%-14s failed: %s\n",
                    (std::string(c.name) + " #" + std::to_string(seed)).c_str(), e.what());
        Figures failed;
        failed.intervals_true = s.poses;
        failed.mae_after_g = NAN;
        all.push_back(failed);
        continue;
      }
      print_row((std::string(c.name) + " #" + std::to_string(seed)).c_str(), all.back());
    }
    // The figure of a case is the RMS over its seeds (times: the maximum).
    Figures agg;
    auto agg_rms = [&](double Figures::*m) {
      std::vector<double> v;
      for (const auto& f : all) v.push_back(f.*m);
      agg.*m = rms(v);
    };
    for (auto m : {&Figures::accel_mis_deg, &Figures::accel_scale_ppm, &Figures::accel_bias_mg,
                   &Figures::gyro_mis_deg, &Figures::gyro_scale_ppm, &Figures::gyro_bias_deg_s,
                   &Figures::mae_before_g, &Figures::mae_after_g, &Figures::mae_truth_g,
                   &Figures::gyro_dir_before_deg, &Figures::gyro_dir_after_deg}) {
      agg_rms(m);
    }
    for (const auto& f : all) {
      agg.solve_s = std::max(agg.solve_s, f.solve_s);
      agg.total_s = std::max(agg.total_s, f.total_s);
      agg.poses += f.poses;
      agg.intervals_true += f.intervals_true;
    }
    print_row((std::string(c.name) + " all").c_str(), agg);
    json j = to_json(agg);
    j["seeds"] = seeds;
    results[c.name] = j;
  }
  std::printf(
      "\ntargets (50 poses): accel misalignment <= 0.006 deg, scale <= 60 ppm, bias <= 0.04 mg; "
      "gyro "
      "misalignment <= 0.006 deg, scale <= 80 ppm, bias <= 0.003 deg/s; held-out MAE <= 1.0e-4 g "
      "(tremor: <= 2e-4 g, >= 90 %% of the poses found); solve <= 0.1 s\n");
  results["targets"] = {{"accel_misalignment_deg", 0.006},
                        {"accel_scale_ppm", 60},
                        {"accel_bias_mg", 0.04},
                        {"gyro_misalignment_deg", 0.006},
                        {"gyro_scale_ppm", 80},
                        {"gyro_bias_deg_s", 0.003},
                        {"held_out_mae_g", 1.0e-4},
                        {"held_out_mae_tremor_g", 2e-4},
                        {"poses_found_tremor_share", 0.9},
                        {"solve_time_s", 0.1}};
  if (!out.empty()) {
    std::ofstream f(out);
    f << results.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "bench_calibration: cannot write %s\n", out.c_str());
      return 1;
    }
  }
  return 0;
}

// Speed of the overlapping Allan deviation on the benchmark record: 12 h at 100 Hz,
// 6 axes (4.32 M samples each), 92 log-spaced τ, confidence intervals at every τ.
//  - in-process: the library path (blocked, SIMD, both cores) against the plain single-threaded
//    cumulative-sum loop (allan_variance_reference) on the same cumulative sums; the ratio.
//  - the record is also written as raw float64 (207 MB) for the whole-process figure, which
//    bench/run.sh takes with /usr/bin/time on forearm-allan (wall time and peak RSS).
// Target: ≤ 1.0 s of computation, ≤ 1.5 s whole process, peak memory ≤ 1.5 × input.

#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/noise_processes.hpp"
#include "common/quaternion.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

using namespace forearm;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Thesis-like parameters: gyro ARW 0.005 °/√s, BI floor ~0.001 °/s; accel VRW 1e-4 m/s/√s.
std::vector<double> make_rows(int64_t n, double rate_hz) {
  std::vector<NoiseModel> models;
  for (int a = 0; a < 6; ++a) {
    NoiseSettings s;
    const bool gyro = a >= 3;
    s.white_density = gyro ? 8.7e-5 : 1.0e-4;
    s.bias_instability = gyro ? 2.9e-5 : 2.0e-4;
    s.flicker_tau_min_s = 10;
    s.flicker_tau_max_s = 2000;
    s.rate_random_walk = gyro ? 2e-7 : 2e-6;
    s.initial_bias = gyro ? 0.01 : (a == 2 ? kStandardGravity : 0.05);
    models.push_back(make_noise_model(s, rate_hz));
  }
  std::vector<double> rows(n * 6);
  NoiseRng rng = make_noise_rng(2017);
  std::vector<NoiseState> st;
  for (auto& m : models) st.push_back(make_noise_state(m, rng));
  for (int64_t i = 0; i < n; ++i) {
    for (int a = 0; a < 6; ++a) rows[i * 6 + a] = noise_step(models[a], st[a], rng);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_allan: overlapping ADEV throughput on a 12-hour 100 Hz six-axis record"};
  double hours = 12.0, rate = 100.0;
  int points = 92, repeats = 3;
  std::string raw_out, json_out;
  app.add_option("--hours", hours, "record length")->capture_default_str();
  app.add_option("--points", points, "log-spaced tau points")->capture_default_str();
  app.add_option("--repeats", repeats, "best of this many runs")->capture_default_str();
  app.add_option("--write-raw", raw_out, "also write the record as raw float64 rows (ax..gz) here");
  app.add_option("--out", json_out, "results as JSON");
  CLI11_PARSE(app, argc, argv);

  const int64_t n = static_cast<int64_t>(hours * 3600 * rate);
  auto t0 = Clock::now();
  const std::vector<double> rows = make_rows(n, rate);
  std::printf("generated %lld samples x 6 axes (%.0f MB) in %.2f s\n", (long long)n, n * 48.0 / 1e6,
              seconds_since(t0));
  if (!raw_out.empty()) {
    std::ofstream f(raw_out, std::ios::binary);
    f.write(reinterpret_cast<const char*>(rows.data()), rows.size() * sizeof(double));
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", raw_out.c_str());
      return 1;
    }
    std::printf("wrote %s\n", raw_out.c_str());
  }

  TauGridSpec grid;
  grid.kind = TauGridKind::kLog;
  grid.log_points = points;
  const auto m = tau_grid(grid, n, rate);

  double best_cumsum = 1e9, best_fast = 1e9, best_ci = 1e9, best_ref = 1e9;
  std::vector<std::vector<AllanPoint>> fast;
  for (int r = 0; r < repeats; ++r) {
    t0 = Clock::now();
    std::vector<CumulativeSum> cs(6);
    for (int a = 0; a < 6; ++a) {
      cumsum_reserve(cs[a], n);
      cumsum_append(cs[a], rows.data() + a, n, 6);
    }
    best_cumsum = std::min(best_cumsum, seconds_since(t0));
    std::vector<const std::vector<double>*> axes;
    for (auto& c : cs) axes.push_back(&c.s);
    t0 = Clock::now();
    fast = allan_variance_axes(axes, rate, m);
    best_fast = std::min(best_fast, seconds_since(t0));
    t0 = Clock::now();
    for (int a = 0; a < 6; ++a) allan_intervals(fast[a], cs[a].s, AllanMode::kOverlapping, 0.683);
    best_ci = std::min(best_ci, seconds_since(t0));
    if (r == 0) {  // the reference once: it is slow
      t0 = Clock::now();
      double worst = 0;
      for (int a = 0; a < 6; ++a) {
        const auto ref = allan_variance_reference(cs[a].s, rate, m, AllanMode::kOverlapping);
        for (size_t t = 0; t < m.size(); ++t)
          worst = std::max(worst, std::abs(ref[t].avar / fast[a][t].avar - 1));
      }
      best_ref = seconds_since(t0);
      std::printf("reference vs fast: max relative difference %.2e\n", worst);
    }
  }
  const double compute = best_cumsum + best_fast + best_ci;
  std::printf("tau points: %zu (log:%d after rounding to integer m), threads %u, AVX2 %s\n",
              m.size(), points, std::thread::hardware_concurrency(),
              allan_simd_available() ? "yes" : "no");
  std::printf("cumulative sums      %.3f s\n", best_cumsum);
  std::printf(
      "overlapping ADEV     %.3f s   (reference single-threaded loop %.3f s, ratio %.2fx)\n",
      best_fast, best_ref, best_ref / best_fast);
  std::printf("confidence intervals %.3f s\n", best_ci);
  std::printf("computation total    %.3f s   (target <= 1.0 s)\n", compute);
  if (!json_out.empty()) {
    std::ofstream f(json_out);
    f << "{\"samples\": " << n << ", \"axes\": 6, \"tau_points\": " << m.size()
      << ", \"cumsum_s\": " << best_cumsum << ", \"adev_s\": " << best_fast
      << ", \"ci_s\": " << best_ci << ", \"compute_s\": " << compute
      << ", \"reference_adev_s\": " << best_ref << ", \"ratio\": " << best_ref / best_fast << "}\n";
  }
  return 0;
}

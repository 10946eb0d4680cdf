// Throughput of one orientation-filter step on one core (target: every filter and the whole
// estimator step ≥ 1 M samples/s, i.e. at most a thousandth of a core at the tracker's 1 kHz;
// Euler / exact are in bench_orientation_update). As in the tracker, each step depends on the
// last, so this is the latency-bound chain. The accelerometer input is near g so that every step
// does its full correction; "estimator" is the tracker's whole per-sample path (orientation_step:
// bias estimator + filter + hold at rest).
//
// The machine is shared, so absolute figures move with its load; a reference in the same process
// makes them comparable: the float Euler step of bench_orientation_update (the way a small C AHRS
// library does it). Read the ratios.

#include "reference_float_euler.hpp"
#include "orientation/orientation_estimator.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace forearm;

namespace {

struct Inputs {
  std::vector<Vec3> gyro, accel;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    Inputs r;
    for (int i = 0; i < 1024; ++i) {
      r.gyro.emplace_back(1.5 * n(rng), 1.5 * n(rng), 1.5 * n(rng));
      r.accel.push_back(Vec3(0.3 * n(rng), 0.3 * n(rng), 1.0).normalized() *
                        (kStandardGravity + 0.05 * n(rng)));
    }
    return r;
  }();
  return in;
}

// The motion gate (accel_aiding.hpp) held open, so that the moving inputs above still take the
// full correction (the gate's own work is still done).
void open_gate(AccelWeightSettings& a) {
  a.still_rate_rad_s = a.still_accel_m_s2 = std::numeric_limits<double>::infinity();
  a.still_hold_s = 0.0;
}

// One filter's step, chained: Settings and State are the filter's, kStep its step function.
template <typename Settings, typename State, auto kStep>
void BM_FilterStep(benchmark::State& state) {
  const Inputs& in = inputs();
  Settings s;
  open_gate(s.accel);
  State st;
  size_t i = 0;
  for (auto _ : state) {
    kStep(s, st, in.gyro[i], in.accel[i], 0.001);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(st.q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(BM_FilterStep, MadgwickSettings, MadgwickState, madgwick_step)
    ->Name("filter_step/madgwick");
BENCHMARK_TEMPLATE(BM_FilterStep, MahonySettings, MahonyState, mahony_step)
    ->Name("filter_step/mahony");

void BM_Ekf(benchmark::State& state) {
  const Inputs& in = inputs();
  EkfSettings s;
  open_gate(s.accel);
  EkfState st;
  ekf_reset(s, st);
  size_t i = 0;
  for (auto _ : state) {
    ekf_step(s, st, in.gyro[i], in.accel[i], 0.001);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(st.q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Ekf)->Name("filter_step/ekf_with_bias");

void BM_Estimator(benchmark::State& state, Filter kind, bool hold = true) {
  const Inputs& in = inputs();
  OrientationEstimatorSettings s;
  s.hold_at_rest = hold;
  OrientationEstimatorState st;
  ImuSample sample;
  sample.accel_m_s2 = in.accel[0];
  orientation_restart(kind, s, st, sample);
  size_t i = 0;
  for (auto _ : state) {
    sample.gyro_rad_s = in.gyro[i];
    sample.accel_m_s2 = in.accel[i];
    benchmark::DoNotOptimize(orientation_step(kind, s, st, sample, 0.001));
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_Estimator, exact, Filter::kExact)->Name("estimator_step/exact+bias");
BENCHMARK_CAPTURE(BM_Estimator, madgwick, Filter::kMadgwick)->Name("estimator_step/madgwick+bias");
BENCHMARK_CAPTURE(BM_Estimator, mahony, Filter::kMahony)->Name("estimator_step/mahony+bias");
BENCHMARK_CAPTURE(BM_Estimator, ekf, Filter::kEkf)->Name("estimator_step/ekf+bias");
// Without the hold at rest: what its test costs per sample.
BENCHMARK_CAPTURE(BM_Estimator, exact_no_hold, Filter::kExact, false)
    ->Name("estimator_step/exact+bias,no_hold");
BENCHMARK_CAPTURE(BM_Estimator, ekf_no_hold, Filter::kEkf, false)
    ->Name("estimator_step/ekf+bias,no_hold");

// The float Euler step of bench_orientation_update's reference, for the ratio in this process.
void BM_ReferenceFloatEuler(benchmark::State& state) {
  const Inputs& in = inputs();
  std::vector<std::array<float, 3>> omega(in.gyro.size());
  for (size_t k = 0; k < omega.size(); ++k)
    omega[k] = {float(in.gyro[k].x()), float(in.gyro[k].y()), float(in.gyro[k].z())};
  bench::QuatF q{1, 0, 0, 0};
  size_t i = 0;
  for (auto _ : state) {
    q = bench::float_euler_step(q, omega[i], 0.5f * 0.001f);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReferenceFloatEuler)->Name("reference/float_euler_fusion_style");

}  // namespace

BENCHMARK_MAIN();

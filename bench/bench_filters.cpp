// Throughput of one orientation-filter step on one core (issue 6 targets: Madgwick / Mahony
// ≥ 30 M samples/s, EKF with bias ≥ 2 M samples/s; Euler / exact are in bench_orientation_update).
// As in the tracker, each step depends on the last, so this is the latency-bound chain. The
// accelerometer input is near g so that every step does its full correction; "estimator" is the
// tracker's whole per-sample path (orientation_step: bias estimator + filter).

#include "core/orientation_estimator.hpp"

#include <benchmark/benchmark.h>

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
      r.accel.push_back(Vec3(0.3 * n(rng), 0.3 * n(rng), 1.0).normalized() * (kStandardGravity + 0.05 * n(rng)));
    }
    return r;
  }();
  return in;
}

void BM_Madgwick(benchmark::State& state) {
  const Inputs& in = inputs();
  MadgwickSettings s;
  MadgwickState st;
  size_t i = 0;
  for (auto _ : state) {
    madgwick_step(s, st, in.gyro[i], in.accel[i], 0.001);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(st.q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Madgwick)->Name("filter_step/madgwick");

void BM_Mahony(benchmark::State& state) {
  const Inputs& in = inputs();
  MahonySettings s;
  MahonyState st;
  size_t i = 0;
  for (auto _ : state) {
    mahony_step(s, st, in.gyro[i], in.accel[i], 0.001);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(st.q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Mahony)->Name("filter_step/mahony");

void BM_Ekf(benchmark::State& state) {
  const Inputs& in = inputs();
  EkfSettings s;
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

void BM_Estimator(benchmark::State& state, Integrator kind) {
  const Inputs& in = inputs();
  OrientationEstimatorSettings s;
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
BENCHMARK_CAPTURE(BM_Estimator, exact, Integrator::kExact)->Name("estimator_step/exact+bias");
BENCHMARK_CAPTURE(BM_Estimator, madgwick, Integrator::kMadgwick)->Name("estimator_step/madgwick+bias");
BENCHMARK_CAPTURE(BM_Estimator, mahony, Integrator::kMahony)->Name("estimator_step/mahony+bias");
BENCHMARK_CAPTURE(BM_Estimator, ekf, Integrator::kEkf)->Name("estimator_step/ekf+bias");

}  // namespace

BENCHMARK_MAIN();

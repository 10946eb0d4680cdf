// Orientation update throughput on one core (target: ≥ 40 M samples/s for both
// integrators). Each update depends on the last, as in the tracker, so this measures the
// latency-bound chain, not independent streams. The reference is the same Euler step in float,
// the way a small C AHRS library (x-io Fusion's gyro-only path) does it; read the ratios.

#include "reference_float_euler.hpp"
#include "orientation/orientation_integration.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

using namespace forearm;

namespace {

std::vector<Vec3> rates() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.5);
  std::vector<Vec3> v(1024);
  for (auto& w : v) w = Vec3(n(rng), n(rng), n(rng));
  return v;
}

template <Filter kIntegrator>
void BM_OrientationUpdate(benchmark::State& state) {
  const std::vector<Vec3> omega = rates();
  Quat q = Quat::Identity();
  size_t i = 0;
  for (auto _ : state) {
    q = integrate(kIntegrator, q, omega[i], 0.001);
    i = (i + 1) & 1023;
    benchmark::DoNotOptimize(q);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(BM_OrientationUpdate, Filter::kEuler)->Name("orientation_update/euler");
BENCHMARK_TEMPLATE(BM_OrientationUpdate, Filter::kExact)->Name("orientation_update/exact");

void BM_ReferenceFloatEuler(benchmark::State& state) {
  const std::vector<Vec3> omega64 = rates();
  std::vector<std::array<float, 3>> omega(omega64.size());
  for (size_t k = 0; k < omega.size(); ++k)
    omega[k] = {float(omega64[k].x()), float(omega64[k].y()), float(omega64[k].z())};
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

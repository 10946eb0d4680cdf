// forearm-lsl-out's added latency: SETPOINT published on LCM (loopback) → the same set-point
// in an LSL inlet of this process, at 1 kHz. This process publishes the set-points (utime =
// publication), forearm-lsl-out stamps each with that utime on LSL's clock, and a reader thread
// polls the inlet every 0.1 ms, so latency = arrival − stamp, to within that poll. Also counted:
// set-points lost, and whether every value and stamp arrived exactly. LSL stays on the machine
// (test/support/lsl_scope: ResolveScope = machine, a SessionID of its own).

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "lab/child_process.hpp"
#include "lsl/lsl.hpp"
#include "lsl_out/lsl_out_streams.hpp"
#include "support/lsl_scope.hpp"

#include "forearm/setpoint_t.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace forearm;

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p / 100.0 * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_lsl_out: SETPOINT on LCM -> LSL inlet latency through forearm-lsl-out",
               "bench_lsl_out"};
  app.footer("Example:\n  bench_lsl_out --duration 60 --rate 1000 --out lsl_out.json\n");
  double duration = 60, rate = 1000;
  std::string out_path, bin_dir = FOREARM_BIN_DIR;
  app.add_option("--duration", duration, "seconds of set-points")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--rate", rate, "set-points per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 5000.0));
  app.add_option("--out", out_path, "write the figures as JSON here");
  app.add_option("--bin-dir", bin_dir, "where forearm-lsl-out is")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  test::use_machine_scope_lsl("bench_lsl_out");
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(9500 + getpid() % 400) + "?ttl=0";
  const std::string prefix = "BENCHLSL" + std::to_string(getpid()) + "_";
  auto lcm = bus::open_lcm(url);
  std::mutex out_mutex;
  lab::ChildProcess node("lsl-out",
                         {bin_dir + "/forearm-lsl-out", "--lcm-url=" + url,
                          "--channel-prefix=" + prefix, "--no-orientation"},
                         out_mutex);
  const auto found = lsl::resolve("name='" + prefix + "forearm-setpoints'", 10.0);
  if (found.size() != 1) {
    std::fprintf(stderr,
                 "bench_lsl_out: error: forearm-lsl-out's set-point outlet did not appear\n");
    return 1;
  }
  lsl::Inlet inlet(found[0]);
  inlet.open(10.0);

  std::mutex mutex;
  std::vector<double> values, stamps, arrivals;
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    std::vector<double> v, t;
    while (!stop) {
      v.clear();
      t.clear();
      if (inlet.pull_chunk(v, t, 0.0) == lsl::PullStatus::kLost) return;
      const double now = lsl::local_clock();
      if (t.empty()) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      std::lock_guard<std::mutex> l(mutex);
      values.insert(values.end(), v.begin(), v.end());
      stamps.insert(stamps.end(), t.begin(), t.end());
      arrivals.insert(arrivals.end(), t.size(), now);
    }
  });

  std::vector<setpoint_t> sent;
  const int64_t n = int64_t(duration * rate), period_ns = int64_t(1e9 / rate),
                start = bus::monotonic_ns();
  sent.reserve(size_t(n));
  for (int64_t k = 0; k < n; ++k) {
    bus::sleep_until_monotonic_ns(start + k * period_ns);
    setpoint_t m{};
    m.utime = bus::host_utime();
    m.seq = k;
    m.sample_utime = m.utime;
    m.sample_seq = k;
    m.phi_rad[0] = std::sin(1e-3 * double(k));
    m.phi_rad[1] = 0.5 * std::cos(1e-3 * double(k));
    m.active = true;
    m.mode = setpoint_t::MODE_IMU_ORIENTATION;
    m.source = "bench_lsl_out";
    lcm->publish(prefix + "SETPOINT", &m);
    sent.push_back(m);
  }
  const int64_t drain_until = bus::monotonic_ns() + 1000000000;
  while (bus::monotonic_ns() < drain_until) {
    {
      std::lock_guard<std::mutex> l(mutex);
      if (stamps.size() >= sent.size()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double offset = lsl::epoch_minus_local_clock_s();
  stop = true;
  reader.join();
  node.stop(SIGTERM, 3.0);

  // Exact: the k-th sample in the inlet is the k-th set-point, with its values and utime.
  std::vector<double> latency_ms;
  int64_t exact = 0;
  const size_t m = std::min(stamps.size(), sent.size());
  for (size_t k = 0; k < m; ++k) {
    latency_ms.push_back((arrivals[k] - stamps[k]) * 1e3);
    const double* x = &values[k * lsl_out::kSetpointChannels];
    exact += x[0] == sent[k].phi_rad[0] && x[1] == sent[k].phi_rad[1] &&
             std::fabs(stamps[k] + offset - double(sent[k].utime) * 1e-6) < 1e-5;
  }
  const int64_t lost = int64_t(sent.size()) - int64_t(stamps.size());
  const double p50 = percentile(latency_ms, 50), p99 = percentile(latency_ms, 99);
  const double mx =
      latency_ms.empty() ? NAN : *std::max_element(latency_ms.begin(), latency_ms.end());
  std::printf(
      "SETPOINT (LCM) -> LSL inlet through forearm-lsl-out, %.0f Hz for %.0f s: %zu set-points, "
      "%lld lost, "
      "%lld exact (values, stamp within 10 us); latency p50 %.2f ms, p99 %.2f ms, max %.2f ms (0.1 "
      "ms polls)\n",
      rate, duration, sent.size(), (long long)lost, (long long)exact, p50, p99, mx);
  if (!out_path.empty()) {
    std::ofstream(out_path) << fmt::format(
        "{{\"rate_hz\": {}, \"duration_s\": {}, \"setpoints\": {}, \"lost\": {}, \"exact\": {}, "
        "\"latency_p50_ms\": {}, "
        "\"latency_p99_ms\": {}, \"latency_max_ms\": {}}}\n",
        rate, duration, sent.size(), lost, exact, p50, p99, mx);
  }
  return lost == 0 && exact == int64_t(sent.size()) ? 0 : 1;
}

// The LSL source at 1 kHz: LSL sample → IMU message latency and losses, next to the simulator
// path, and the CPU the source takes. forearm-lsl-device (a real liblsl outlet in another process)
// streams for --duration s, one sample per push; forearm-acquire --source lsl publishes them;
// here each IMU message's arrival is compared with its utime, which for the LSL source is the
// sample's LSL timestamp on the epoch clock (so the figure is LSL transport + source + one LCM
// hop) and for the simulator the publish time (one LCM hop). CPU: utime + stime of the
// forearm-acquire process from /proc over the run, as a share of one core.
// LSL runs with a machine-scope config of its own (nothing leaves the machine).

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "lab/child_process.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/imu_sample_t.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <unordered_set>
#include <vector>

using namespace forearm;

namespace {

struct Collector {
  std::vector<int64_t> latency_us;
  std::unordered_set<int64_t> counters;
  int64_t published = -1;
  bool finished = false;
  void on_imu(const lcm::ReceiveBuffer*, const std::string&, const imu_sample_t* m) {
    latency_us.push_back(bus::host_utime() - m->utime);
    counters.insert(m->device_counter);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const acquire_status_t* m) {
    published = m->imu_published;
    if (m->state == acquire_status_t::STATE_FINISHED) finished = true;
  }
};

double percentile(std::vector<int64_t> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return double(v[std::min(v.size() - 1, size_t(p / 100.0 * double(v.size() - 1) + 0.5))]);
}

// utime + stime of a process, s.
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t close = s.rfind(')');
  if (close == std::string::npos) return NAN;
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);
  }
  return ticks / double(sysconf(_SC_CLK_TCK));
}

struct Figures {
  double p50 = NAN, p99 = NAN, max = NAN, cpu_share = NAN;
  int64_t received = 0, lost = 0;
};

Figures run(const std::string& kind, double duration, double rate, const std::string& bin_dir,
            int nice) {
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(9500 + getpid() % 400 + (kind == "lsl" ? 0 : 1)) +
      "?ttl=0";
  const std::string prefix = "BENCHLSL" + std::to_string(getpid()) + "_" + kind + "_";
  auto lcm = bus::open_lcm(url);
  Collector c;
  bus::subscribe(*lcm, prefix + "IMU", &Collector::on_imu, &c);
  bus::subscribe(*lcm, prefix + "ACQUIRE_STATUS", &Collector::on_status, &c);
  std::mutex out_mutex;
  std::unique_ptr<lab::ChildProcess> device;
  std::vector<std::string> acquire_argv = {bin_dir + "/forearm-acquire", "--lcm-url=" + url,
                                           "--channel-prefix=" + prefix};
  const int64_t count = int64_t(std::llround(duration * rate));
  if (kind == "lsl") {
    device = std::make_unique<lab::ChildProcess>(
        "device",
        std::vector<std::string>{bin_dir + "/forearm-lsl-device", "--name", "BenchIMU", "--rate",
                                 fmt::format("{}", rate), "--count", std::to_string(count),
                                 "--wait-consumer", "20"},
        out_mutex, nice);
    for (const char* a : {"--source", "lsl", "--lsl-imu", "name='BenchIMU'"})
      acquire_argv.push_back(a);
    acquire_argv.push_back("--duration");
    acquire_argv.push_back(fmt::format("{}", duration + 4));
  } else {
    for (const std::string& a : {std::string("--rate"), fmt::format("{}", rate),
                                 std::string("--duration"), fmt::format("{}", duration),
                                 std::string("--motion-duration"), fmt::format("{}", duration)})
      acquire_argv.push_back(a);
  }
  lab::ChildProcess acquire("acquire", acquire_argv, out_mutex, nice);
  double cpu0 = NAN;
  int64_t t0 = bus::monotonic_ns();
  const int64_t deadline = bus::monotonic_ns() + int64_t((duration + 15) * 1e9);
  double cpu1 = NAN;
  int64_t t1 = t0;
  while (!c.finished && !bus::shutdown_requested() && bus::monotonic_ns() < deadline) {
    const size_t before = c.latency_us.size();
    lcm->handleTimeout(50);
    if (before == 0 && c.latency_us.size() > 0) {  // from the first sample on
      cpu0 = cpu_seconds(acquire.pid());
      t0 = bus::monotonic_ns();
    }
    if (c.latency_us.size() > before && !c.finished) {  // CPU while streaming, not the idle tail
      cpu1 = cpu_seconds(acquire.pid());
      t1 = bus::monotonic_ns();
    }
  }
  const int64_t drain_until = bus::monotonic_ns() + 300000000;
  while (bus::monotonic_ns() < drain_until) lcm->handleTimeout(10);
  acquire.stop(SIGTERM, 3);
  if (device) device->stop(SIGTERM, 3);
  Figures f;
  f.p50 = percentile(c.latency_us, 50);
  f.p99 = percentile(c.latency_us, 99);
  f.max = c.latency_us.empty()
              ? NAN
              : double(*std::max_element(c.latency_us.begin(), c.latency_us.end()));
  f.received = int64_t(c.counters.size());
  const int64_t expected = kind == "lsl" ? count : c.published;
  f.lost = expected - f.received;
  f.cpu_share = (cpu1 - cpu0) / (double(t1 - t0) * 1e-9);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bench_lsl_source: LSL sample -> IMU message latency and CPU of forearm-acquire --source lsl",
      "bench_lsl_source"};
  app.footer("Example:\n  bench_lsl_source --duration 60 --rate 1000 --out lsl_source.json\n");
  double duration = 60, rate = 1000;
  std::string out_path, bin_dir = FOREARM_BIN_DIR;
  int nice = -5;
  app.add_option("--duration", duration, "seconds of streaming")->capture_default_str();
  app.add_option("--rate", rate, "IMU rate, Hz")->capture_default_str();
  app.add_option("--out", out_path, "write the figures as JSON here");
  app.add_option("--bin-dir", bin_dir, "where forearm-acquire and forearm-lsl-device are")
      ->capture_default_str();
  app.add_option("--nice", nice, "priority of the nodes (forearm-lab uses -5)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  // LSL on this machine only, in a session of this run's own.
  const std::string cfg = "/tmp/forearm-bench-lsl-" + std::to_string(getpid()) + ".cfg";
  std::ofstream(cfg) << "[ports]\nIPv6 = disable\n[multicast]\nResolveScope = "
                        "machine\n[tuning]\nMulticastMinRTT = 0.05\n"
                        "[lab]\nKnownPeers = {127.0.0.1}\nSessionID = bench-lsl-"
                     << getpid() << "\n[log]\nlevel = -2\n";
  setenv("LSLAPICFG", cfg.c_str(), 1);
  bus::install_shutdown_handler();

  std::printf("bench_lsl_source: %.0f s at %.0f Hz, LSL source then simulator ...\n", duration,
              rate);
  std::fflush(stdout);
  const Figures lsl = run("lsl", duration, rate, bin_dir, nice);
  const Figures sim = run("sim", duration, rate, bin_dir, nice);
  std::remove(cfg.c_str());
  std::printf(
      "LSL sample -> IMU message received: p50 %.0f us, p99 %.0f us, max %.0f us; %lld samples, "
      "%lld lost; "
      "forearm-acquire CPU %.1f %% of a core\n",
      lsl.p50, lsl.p99, lsl.max, (long long)lsl.received, (long long)lsl.lost, 100 * lsl.cpu_share);
  std::printf(
      "simulator: IMU publish -> received: p50 %.0f us, p99 %.0f us, max %.0f us; %lld samples, "
      "%lld lost; "
      "forearm-acquire CPU %.1f %% of a core\n",
      sim.p50, sim.p99, sim.max, (long long)sim.received, (long long)sim.lost, 100 * sim.cpu_share);
  if (!out_path.empty()) {
    std::ofstream(out_path) << fmt::format(
        "{{\"rate_hz\": {}, \"duration_s\": {}, \"lsl\": {{\"p50_us\": {}, \"p99_us\": {}, "
        "\"max_us\": {}, \"samples\": {}, "
        "\"lost\": {}, \"cpu_share\": {}}}, \"sim\": {{\"p50_us\": {}, \"p99_us\": {}, \"max_us\": "
        "{}, \"samples\": {}, "
        "\"lost\": {}, \"cpu_share\": {}}}}}\n",
        rate, duration, lsl.p50, lsl.p99, lsl.max, lsl.received, lsl.lost, lsl.cpu_share, sim.p50,
        sim.p99, sim.max, sim.received, sim.lost, sim.cpu_share);
  }
  return lsl.lost == 0 && sim.lost == 0 ? 0 : 1;
}

// End-to-end latency of the live loop over LCM on loopback: IMU sample published by
// forearm-acquire → SETPOINT received here from forearm-track, at 1 kHz. The one-hop latency of
// the IMU message itself (acquire → here) is measured in the same run as the reference.
// Target: p99 ≤ 1 ms and 0 drops on an idle machine. Also the source's soak figures (run with
// --duration 600): IMU gaps seen by a subscriber, and the publish-time jitter, the deviation of
// each sample's publication from its schedule start + k / rate.
//
// --full-stack runs the tracker as in a study instead of with its defaults (Euler, no control):
// an accelerometer-aided filter (--filter, EKF by default) after the gyro bias estimator, the
// second-order joint-dynamics prosthesis with a speed limit, and control active from the start
// of the motion (CONTROL_CMD ACTIVATE, sent until a set-point says active); the share of
// set-points that were active is reported, so the figure is known to be of the active loop.

#include "bus/clock.hpp"
#include "bus/lcm_connection.hpp"
#include "bus/shutdown.hpp"
#include "lab/child_process.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/control_cmd_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/setpoint_t.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <unistd.h>
#include <unordered_set>
#include <vector>

using namespace forearm;

namespace {

struct Collector {
  std::vector<int64_t> loop_us, hop_us;
  std::vector<int64_t> publish_utime;  // by IMU seq order of arrival
  int64_t imu_gaps = 0, last_imu_seq = -1;
  std::unordered_set<int64_t> seen;
  int64_t published = -1;
  int64_t active = 0;
  bool finished = false;

  void on_setpoint(const lcm::ReceiveBuffer*, const std::string&, const setpoint_t* m) {
    if (m->sample_seq < 0 || !seen.insert(m->sample_seq).second) return;  // freeze announcements
    loop_us.push_back(bus::host_utime() - m->sample_utime);
    if (m->active) ++active;
  }
  void on_imu(const lcm::ReceiveBuffer*, const std::string&, const imu_sample_t* m) {
    hop_us.push_back(bus::host_utime() - m->utime);
    if (last_imu_seq >= 0 && m->seq != last_imu_seq + 1) ++imu_gaps;
    last_imu_seq = m->seq;
    if (m->seq == int64_t(publish_utime.size())) publish_utime.push_back(m->utime);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const acquire_status_t* m) {
    published = m->imu_published;
    if (m->state == acquire_status_t::STATE_FINISHED) finished = true;
  }
};

double percentile(std::vector<int64_t> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, size_t(p / 100.0 * double(v.size() - 1) + 0.5));
  return double(v[i]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_latency: IMU sample → SETPOINT latency of forearm-acquire + forearm-track",
               "bench_latency"};
  app.footer("Example:\n  bench_latency --duration 60 --rate 1000 --out latency.json\n");
  double duration = 60, rate = 1000;
  std::string out_path, bin_dir = FOREARM_BIN_DIR;
  app.add_option("--duration", duration, "seconds of streaming")->capture_default_str();
  app.add_option("--rate", rate, "IMU rate, Hz")->capture_default_str();
  app.add_option("--out", out_path, "write the figures as JSON here");
  app.add_option("--bin-dir", bin_dir, "where forearm-acquire and forearm-track are")
      ->capture_default_str();
  int nice = -5;
  app.add_option("--nice", nice, "priority of the two nodes (forearm-lab uses -5)")
      ->capture_default_str();
  bool full_stack = false;
  std::string filter = "ekf";
  app.add_flag("--full-stack", full_stack,
               "the tracker as in a study: aided filter + bias estimation, second-order "
               "prosthesis, control active");
  app.add_option("--filter", filter, "with --full-stack: madgwick | mahony | ekf")
      ->capture_default_str()
      ->check(CLI::IsMember({"madgwick", "mahony", "ekf"}));
  CLI11_PARSE(app, argc, argv);

  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(9000 + getpid() % 500) + "?ttl=0";
  const std::string prefix = "BENCH" + std::to_string(getpid()) + "_";
  auto lcm = bus::open_lcm(url);
  Collector c;
  bus::subscribe(*lcm, prefix + "SETPOINT", &Collector::on_setpoint, &c);
  bus::subscribe(*lcm, prefix + "IMU", &Collector::on_imu, &c);
  bus::subscribe(*lcm, prefix + "ACQUIRE_STATUS", &Collector::on_status, &c);

  std::mutex out_mutex;
  bus::install_shutdown_handler();
  // The nodes run at the priority forearm-lab gives them (nice −5 where permitted), so the figures
  // describe a lab session; --nice 0 measures them as plain processes.
  std::vector<std::string> track_argv = {bin_dir + "/forearm-track", "--lcm-url=" + url,
                                         "--channel-prefix=" + prefix};
  if (full_stack) {
    // Bias estimation is on unless --no-bias-estimation; the joint model is the physical wrist's
    // of §7: a 3-Hz second-order lag with a 300 °/s speed limit.
    for (const char* a : {"--filter", filter.c_str(), "--prosthesis", "second-order",
                          "--prosthesis-hz", "3", "--prosthesis-max-speed-deg-s", "300"})
      track_argv.push_back(a);
  }
  lab::ChildProcess track("track", track_argv, out_mutex, nice);
  usleep(500000);  // the tracker subscribes before the first sample
  std::printf("bench_latency: %.0f s at %.0f Hz, tracker %s ...\n", duration, rate,
              full_stack ? ("full stack (" + filter +
                            " + bias estimation, second-order prosthesis, control active)")
                               .c_str()
                         : "defaults (euler, control off)");
  std::fflush(stdout);
  lab::ChildProcess acquire(
      "acquire",
      {bin_dir + "/forearm-acquire", "--lcm-url=" + url, "--channel-prefix=" + prefix, "--rate",
       fmt::format("{}", rate), "--duration", fmt::format("{}", duration), "--motion-duration",
       fmt::format("{}", duration), "--rest", "0.5"},
      out_mutex, nice);
  const int64_t deadline = bus::monotonic_ns() + int64_t((duration + 10) * 1e9);
  int64_t next_activate = bus::monotonic_ns();
  while (!c.finished && !bus::shutdown_requested() && bus::monotonic_ns() < deadline) {
    lcm->handleTimeout(full_stack ? 10 : 50);
    if (full_stack && c.active == 0 && bus::monotonic_ns() >= next_activate) {
      control_cmd_t cmd{};
      cmd.command = control_cmd_t::ACTIVATE;
      cmd.source = "bench_latency";
      lcm->publish(prefix + "CONTROL_CMD", &cmd);
      next_activate = bus::monotonic_ns() + 100000000;
    }
  }
  const int64_t drain_until = bus::monotonic_ns() + 300000000;
  while (bus::monotonic_ns() < drain_until) lcm->handleTimeout(10);
  acquire.stop(SIGTERM, 3);
  track.stop(SIGTERM, 3);

  const int64_t drops = c.published >= 0 ? c.published - int64_t(c.seen.size()) : -1;
  const double p50 = percentile(c.loop_us, 50), p99 = percentile(c.loop_us, 99);
  const double mx =
      c.loop_us.empty() ? NAN : double(*std::max_element(c.loop_us.begin(), c.loop_us.end()));
  const double hop50 = percentile(c.hop_us, 50), hop99 = percentile(c.hop_us, 99);
  std::printf(
      "IMU publish -> SETPOINT received: p50 %.0f us, p99 %.0f us, max %.0f us; %lld samples, %lld "
      "dropped\n",
      p50, p99, mx, (long long)c.seen.size(), (long long)drops);
  std::printf("reference, one LCM hop (IMU publish -> received): p50 %.0f us, p99 %.0f us\n", hop50,
              hop99);
  const double active_share = c.seen.empty() ? 0.0 : double(c.active) / double(c.seen.size());
  if (full_stack)
    std::printf("control active in %.1f %% of the set-points\n", 100.0 * active_share);
  // Publish-time jitter against the schedule, anchored at the earliest-published sample so that
  // only lateness counts (the pacing never publishes early).
  std::vector<int64_t> jitter_us;
  const double period_us = 1e6 / rate;
  double offset = INFINITY;
  for (size_t k = 0; k < c.publish_utime.size(); ++k)
    offset = std::min(offset, c.publish_utime[k] - k * period_us);
  for (size_t k = 0; k < c.publish_utime.size(); ++k)
    jitter_us.push_back(int64_t(c.publish_utime[k] - k * period_us - offset));
  const double j50 = percentile(jitter_us, 50), j99 = percentile(jitter_us, 99);
  const double jmax =
      jitter_us.empty() ? NAN : double(*std::max_element(jitter_us.begin(), jitter_us.end()));
  std::printf(
      "source soak: %lld IMU samples, %lld gaps seen by a subscriber; publish-time jitter p50 %.0f "
      "us, p99 %.0f us, max %.0f us\n",
      (long long)c.publish_utime.size(), (long long)c.imu_gaps, j50, j99, jmax);
  if (!out_path.empty()) {
    std::ofstream(out_path) << fmt::format(
        "{{\"full_stack\": {}, \"filter\": \"{}\", \"active_share\": {}, \"rate_hz\": {}, "
        "\"duration_s\": {}, \"samples\": {}, \"dropped\": {}, \"loop_p50_us\": {}, "
        "\"loop_p99_us\": {}, \"loop_max_us\": {}, \"hop_p50_us\": {}, \"hop_p99_us\": {}, "
        "\"imu_gaps\": {}, \"publish_jitter_p50_us\": {}, \"publish_jitter_p99_us\": {}, "
        "\"publish_jitter_max_us\": {}}}\n",
        full_stack, full_stack ? filter : "euler", active_share, rate, duration, c.seen.size(),
        drops, p50, p99, mx, hop50, hop99, c.imu_gaps, j50, j99, jmax);
  }
  return drops == 0 && c.imu_gaps == 0 ? 0 : 1;
}

// Throughput of the serial link (docs/serial_protocol.md) through a pseudo-terminal: this program
// plays the board, answering the device-info request and writing sample frames at --rate for
// --duration, while forearm-acquire --source serial reads the pty and publishes on LCM, where
// this program counts the IMU samples that arrive. Prints samples/s sent and received, bytes/s on
// the wire, and forearm-acquire's CPU use (utime + stime from /proc/<pid>/stat over the run).

#include "acquisition/serial_frame.hpp"
#include "bus/lcm_connection.hpp"
#include "lab/child_process.hpp"

#include "forearm/imu_sample_t.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <poll.h>
#include <pty.h>
#include <sstream>
#include <termios.h>
#include <thread>
#include <unistd.h>

using namespace forearm;
using Clock = std::chrono::steady_clock;

namespace {

// utime + stime of a process, in seconds.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (comm) "
  std::string f;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoll(f);
    if (i == 15) stime = std::stoll(f);
  }
  return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

bool wait_for_request(int master, double timeout_s) {
  serial::FrameDecoder d;
  std::vector<std::vector<uint8_t>> frames;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
    uint8_t buf[256];
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) d.feed(buf, size_t(n), frames);
    for (const auto& f : frames) {
      if (f == serial::info_request_payload()) return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_serial: serial link throughput through a pty into forearm-acquire",
               "bench_serial"};
  app.footer("Example:\n  build/bench/bench_serial --rate 1000 --duration 10\n");
  double rate = 1000, duration = 10;
  app.add_option("--rate", rate, "sample frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  app.add_option("--duration", duration, "seconds of streaming")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  CLI11_PARSE(app, argc, argv);

  int master = -1, slave = -1;
  char name[256];
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    std::fprintf(stderr, "bench_serial: error: openpty failed\n");
    return 1;
  }
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  termios t{};
  tcgetattr(slave, &t);
  cfmakeraw(&t);
  tcsetattr(slave, TCSANOW, &t);

  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(9500 + getpid() % 400) + "?ttl=0";
  const std::string prefix = "BENCHSER_";
  auto lcm = bus::open_lcm(url);
  std::atomic<long long> received{0};
  struct Counter {
    std::atomic<long long>* n;
    void on(const lcm::ReceiveBuffer*, const std::string&, const imu_sample_t*) { ++*n; }
  } counter{&received};
  bus::subscribe(*lcm, prefix + "IMU", &Counter::on, &counter);
  std::atomic<bool> stop{false};
  std::thread listener([&] {
    while (!stop) lcm->handleTimeout(20);
  });

  std::mutex output;
  lab::ChildProcess acquire(
      "acquire",
      {std::string(FOREARM_BIN_DIR) + "/forearm-acquire", "--source", "serial", "--port", name,
       "--lcm-url", url, "--channel-prefix", prefix},
      output);
  if (!wait_for_request(master, 10.0)) {
    std::fprintf(stderr, "bench_serial: error: forearm-acquire did not ask for the device info\n");
    return 1;
  }
  hid::DeviceConfig config;
  config.odr_hz =
      uint16_t(std::min(rate, 2000.0));  // the protocol's largest; frames may come faster
  config.serial = "BENCH-SERIAL";
  const std::vector<uint8_t> info = serial::encode_frame(serial::info_payload(config));
  if (::write(master, info.data(), info.size()) != ssize_t(info.size())) return 1;

  const long long n = (long long)(rate * duration);
  long long bytes = 0;
  std::thread drain([&] {  // the host's requests, if any, must not fill the pty
    uint8_t buf[256];
    while (!stop) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0 && (p.revents & POLLIN)) (void)::read(master, buf, sizeof buf);
    }
  });
  const double cpu0 = cpu_seconds(acquire.pid());
  const auto start = Clock::now();
  for (long long k = 0; k < n; ++k) {
    std::this_thread::sleep_until(start +
                                  std::chrono::nanoseconds((long long)(1e9 * double(k) / rate)));
    hid::RawSample s;
    s.counter = uint16_t(k);
    s.timestamp_us = uint32_t(double(k) * 1e6 / rate);
    s.gyro = {int16_t(k % 1000), int16_t(-7), int16_t(300)};
    s.accel = {int16_t(k % 2000), int16_t(0), int16_t(1024)};
    s.flags = hid::kTemperatureValid;
    const std::vector<uint8_t> f = serial::encode_frame(serial::sample_payload(s));
    if (::write(master, f.data(), f.size()) != ssize_t(f.size())) {
      std::fprintf(stderr, "bench_serial: error: pty write failed\n");
      return 1;
    }
    bytes += (long long)f.size();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double cpu = cpu_seconds(acquire.pid()) - cpu0;
  acquire.stop(SIGINT, 5.0);
  stop = true;
  listener.join();
  drain.join();
  std::printf("serial link through a pty, %.0f Hz for %.1f s:\n", rate, wall);
  std::printf(
      "  sent      %lld samples (%.0f samples/s), %lld bytes (%.0f bytes/s, %.1f bytes/frame)\n", n,
      double(n) / wall, bytes, double(bytes) / wall, double(bytes) / double(n));
  std::printf("  received  %lld IMU messages on LCM (%.0f samples/s, %lld lost)\n",
              (long long)received, double(received) / wall, n - (long long)received);
  std::printf("  forearm-acquire CPU %.2f s user+system = %.1f %% of one core\n", cpu,
              100.0 * cpu / wall);
  return received == n ? 0 : 1;
}

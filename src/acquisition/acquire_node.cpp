#include "acquisition/acquire_node.hpp"

#include "bus/clock.hpp"
#include "bus/convert.hpp"
#include "bus/shutdown.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/imu_truth_t.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace forearm {
namespace {

void publish_status(lcm::LCM& lcm, const bus::Channels& ch, int64_t seq, int8_t state,
                    const AcquireNodeSettings& s, const std::string& device_id,
                    const AcquireNodeReport& r, const std::string& message) {
  acquire_status_t m{};
  m.utime = bus::host_utime();
  m.seq = seq;
  m.source = "sim";
  m.device_id = device_id;
  m.state = state;
  m.rate_hz = s.sim.rate_hz;
  m.imu_published = r.published;
  m.emg_published = 0;
  m.device_gaps = 0;
  m.late_wakeups = r.late_wakeups;
  m.message = message;
  lcm.publish(ch.acquire_status(), &m);
}

}  // namespace

AcquireNodeReport run_acquire_node(const AcquireNodeSettings& settings) {
  auto lcm = bus::open_lcm(settings.bus.lcm_url);
  const bus::Channels ch = settings.bus.channels();
  SimulatedImu imu(settings.sim);
  const std::string device_id = "sim:" + std::to_string(settings.sim.seed);

  AcquireNodeReport report;
  int64_t status_seq = 0;
  publish_status(*lcm, ch, status_seq++, acquire_status_t::STATE_STARTING, settings, device_id,
                 report, "starting");

  const double period_ns = 1e9 / settings.sim.rate_hz;
  const int64_t total = settings.duration_s > 0
                            ? int64_t(std::floor(settings.duration_s * settings.sim.rate_hz)) + 1
                            : INT64_MAX;
  const int64_t status_every = std::max<int64_t>(1, int64_t(settings.status_period_s * settings.sim.rate_hz));
  const int64_t start_ns = bus::monotonic_ns();

  imu_sample_t msg{};
  msg.device_id = device_id;
  msg.flags = imu_sample_t::FLAG_SIMULATED;
  imu_truth_t truth_msg{};
  truth_msg.motion = settings.sim.motion.name;
  to_wxyz(settings.sim.q_sb, truth_msg.q_sb);
  for (auto& m : msg.mag_ut) m = std::nan("");
  msg.temperature_c = std::nan("");

  for (int64_t k = 0; k < total && !bus::shutdown_requested(); ++k) {
    // Absolute deadlines: sample k is due at start + k·period, whatever earlier ones cost.
    const int64_t deadline = start_ns + int64_t(std::llround(double(k) * period_ns));
    bus::sleep_until_monotonic_ns(deadline);
    if (bus::monotonic_ns() - deadline > int64_t(period_ns)) ++report.late_wakeups;

    ImuTruth truth;
    const ImuSample s = imu.sample(k, &truth);
    msg.utime = bus::host_utime();
    msg.seq = k;
    msg.device_time_us = s.device_time_us;
    msg.device_counter = s.counter;
    bus::to_array(s.gyro_rad_s, msg.gyro_rad_s);
    bus::to_array(s.accel_m_s2, msg.accel_m_s2);
    lcm->publish(ch.imu(), &msg);
    ++report.published;

    if (settings.publish_truth) {
      truth_msg.utime = msg.utime;
      truth_msg.seq = k;
      truth_msg.device_time_us = s.device_time_us;
      to_wxyz(truth.q_ns, truth_msg.q_ns);
      bus::to_array(truth.omega_s_rad_s, truth_msg.omega_s_rad_s);
      bus::to_array(truth.specific_force_s_m_s2, truth_msg.specific_force_s_m_s2);
      truth_msg.temperature_c = std::nan("");
      lcm->publish(ch.imu_truth(), &truth_msg);
    }
    if (k % status_every == 0) {
      publish_status(*lcm, ch, status_seq++, acquire_status_t::STATE_STREAMING, settings,
                     device_id, report, "streaming");
    }
  }
  report.elapsed_s = double(bus::monotonic_ns() - start_ns) * 1e-9;
  publish_status(*lcm, ch, status_seq++, acquire_status_t::STATE_FINISHED, settings, device_id,
                 report, bus::shutdown_requested() ? "stopped by signal" : "script finished");
  return report;
}

}  // namespace forearm

#include "acquisition/hid_sample_clock.hpp"

#include <algorithm>
#include <cmath>

namespace forearm::hid {

void mark_interruption(SampleClock& clock, int64_t outage_us) {
  clock.interrupted = true;
  clock.outage_us = std::max<int64_t>(0, outage_us);
}

Step step(SampleClock& clock, uint16_t counter_raw, uint32_t time_raw, double odr_hz) {
  Step s;
  if (!clock.started) {
    clock.started = true;
    clock.interrupted = false;
    clock.last_counter_raw = counter_raw;
    clock.last_time_raw = time_raw;
    clock.counter = counter_raw;
    clock.time_us = time_raw;
    s.kind = StepKind::kFirst;
    s.counter = clock.counter;
    s.time_us = clock.time_us;
    return s;
  }
  // Forward distances modulo the field widths: a wrap (65535 -> 0) is a step of 1.
  const uint16_t dc = uint16_t(counter_raw - clock.last_counter_raw);
  const uint32_t dt = uint32_t(time_raw - clock.last_time_raw);
  bool forward = dc != 0 && dc < 0x8000u && dt < 0x80000000u;
  if (forward && clock.interrupted) {
    // After an outage the board may have kept running (a host-side glitch) or rebooted (USB power
    // went). Only a clock that advanced about as long as the outage is the same run.
    const int64_t lo = clock.outage_us / 2, hi = 2 * clock.outage_us + 1000000;
    forward = int64_t(dt) >= lo && int64_t(dt) <= hi;
  }
  if (!forward && !clock.interrupted && dc == 0) {
    s.kind = StepKind::kDuplicate;
    s.counter = clock.counter;
    s.time_us = clock.time_us;
    return s;  // state untouched: the next sample is judged against the original
  }
  if (forward) {
    clock.counter += dc;
    clock.time_us += dt;
    s.missing = int64_t(dc) - 1;
    s.kind = s.missing > 0 ? StepKind::kGap : StepKind::kNext;
  } else {
    // Restarted: the raw values say nothing about the time between. Re-base so counter and clock
    // keep increasing, and estimate the loss from the outage (one period without one).
    const double period_us = odr_hz > 0 ? 1e6 / odr_hz : 1000.0;
    const int64_t periods =
        clock.interrupted ? std::max<int64_t>(1, std::llround(double(clock.outage_us) / period_us))
                          : 1;
    clock.counter += periods;
    clock.time_us +=
        std::max<int64_t>(std::llround(period_us), clock.interrupted ? clock.outage_us : 0);
    s.missing = periods - 1;
    s.kind = StepKind::kGap;
    s.restarted = true;
  }
  clock.last_counter_raw = counter_raw;
  clock.last_time_raw = time_raw;
  clock.interrupted = false;
  s.counter = clock.counter;
  s.time_us = clock.time_us;
  return s;
}

}  // namespace forearm::hid

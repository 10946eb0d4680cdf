#pragma once
// Unwrapping the HID board's 16-bit sample counter and 32-bit µs clock into the monotonic int64
// counter and device time that go out on the bus, and spotting what happened between two
// samples: nothing, a gap (samples lost), a duplicate, or a device restart
// (docs/hid_protocol.md, host rule 3 and 4).
//
// A plain state and one function, so the rules are tested without a device. Sample periods come
// from the device clock, never from arrival time; after a reconnect the counter and clock go on
// from where they were, so downstream never sees time run backwards.

#include <cstdint>

namespace forearm::hid {

struct SampleClock {
  bool started = false;
  uint16_t last_counter_raw = 0;
  uint32_t last_time_raw = 0;
  int64_t counter = 0;  // unwrapped value of the last accepted sample
  int64_t time_us = 0;
  // Set by mark_interruption(): the next sample follows an outage of this many host µs.
  bool interrupted = false;
  int64_t outage_us = 0;
};

enum class StepKind {
  kFirst,      // the first sample: taken as is
  kNext,       // contiguous
  kGap,        // samples missing before this one (count known, or estimated after a restart)
  kDuplicate,  // same counter as the last one: drop it
};

struct Step {
  StepKind kind = StepKind::kFirst;
  int64_t counter = 0;     // unwrapped
  int64_t time_us = 0;     // unwrapped device time
  int64_t missing = 0;     // samples lost before this one (an estimate when restarted)
  bool restarted = false;  // the device's counter or clock went back: it rebooted
};

// Accounts for one sample with its raw counter and timestamp; `odr_hz` estimates how many samples
// an outage cost when the device restarted meanwhile.
Step step(SampleClock& clock, uint16_t counter_raw, uint32_t time_raw, double odr_hz);

// The device was away for `outage_us` (host time) and is back.
void mark_interruption(SampleClock& clock, int64_t outage_us);

}  // namespace forearm::hid

#pragma once
// forearm-lsl-device as a library function: an LSL device without the instrument. Streams IMU or
// sEMG samples as an LSL outlet, synthetic or from a recording, announced with the channel
// metadata, units, format, rate and chunking a real device's LSL app would use; it can go away
// and come back as a new outlet. For testing a rig (and forearm's LSL source) before the hardware
// is there.
// It lives in tools/, not acquisition/: acquisition reads devices into forearm, this plays the
// device on the other side of LSL and never joins the bus; keeping the two apart keeps the
// stand-in an independent party in the tests of the LSL source (it only borrows acquisition's
// recording reader for --replay).

#include "lsl/lsl.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace forearm {

enum class LslDeviceSignal {
  kImu,          // gx gy gz ax ay az
  kEmgEnvelope,  // u1 u2: smoothed amplitudes
  kEmgRaw,       // u1 u2: a carrier times the envelope
};

struct LslDeviceSettings {
  LslDeviceSignal signal = LslDeviceSignal::kImu;
  lsl::OutletSpec stream;  // as announced (nominal rate 0 when irregular)
  double rate_hz = 100.0;  // the pace of synthetic samples (around it, when irregular)
  bool irregular = false;  // space synthetic samples unevenly
  int chunk = 1;           // samples per push
  // Per channel, the SI value (rad/s, m/s², V) of one unit sent: values go out as si / scale.
  std::vector<double> si_per_unit;
  std::string replay;       // a recording to stream at its own pace instead ("": synthetic)
  int64_t count = 0;        // stop after this many samples (0: no limit)
  double duration_s = 0.0;  // stop after this long (0: no limit)
  double stop_after_s = 0.0, pause_s = 2.0;  // go away once after stop_after_s, for pause_s
  std::string restart_source_id;  // of the outlet that comes back ("": <source_id>-restarted)
  double wait_consumer_s = 10.0;  // wait this long for an inlet before streaming (0: don't)
  std::string truth;              // CSV of every sample pushed ("": none)
  uint64_t seed = 1;              // of the irregular spacing
  bool until_unconsumed = false;  // stop when the last inlet that was reading goes away
};

// Streams until a stop condition or SIGINT/SIGTERM (the caller installs the handler); prints
// each outlet and the total on stdout. Returns the exit code; throws naming the file or stream.
int run_lsl_device(const LslDeviceSettings& settings);

}  // namespace forearm

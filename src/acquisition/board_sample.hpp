#pragma once
// What a forearm board's sample becomes, whichever link it came over (USB HID,
// docs/hid_protocol.md, or serial, docs/serial_protocol.md): the counter and clock rules of
// hid_sample_clock (gap, duplicate, restart), the SI conversion of hid_report, and the counts a
// source reports in its status message. One home, so both links follow the same rules.

#include "acquisition/hid_report.hpp"
#include "acquisition/hid_sample_clock.hpp"
#include "acquisition/sample_source.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace forearm {

struct BoardSampleStats {
  int64_t samples = 0;      // samples yielded
  int64_t duplicates = 0;   // samples dropped for repeating the last counter
  int64_t gaps = 0;         // places where samples were missing
  int64_t missing = 0;      // samples missing in all (estimated across device restarts)
  int64_t restarts = 0;     // device counter/clock restarts seen
  int64_t disconnects = 0;  // board lost (unplugged, port gone)
  int64_t reconnects = 0;   // board found again
};

// Accounts for one sample and appends its reading to `out`, unless it is a duplicate.
void append_board_sample(const hid::RawSample& raw, const hid::DeviceConfig& config,
                         hid::SampleClock& clock, BoardSampleStats& stats,
                         std::vector<SourceReading>& out);

// The parts of a status message these counts call for ("12 samples missing in 2 gaps"), in order;
// empty when nothing is worth saying.
std::vector<std::string> describe(const BoardSampleStats& stats);

}  // namespace forearm

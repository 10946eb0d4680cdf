#pragma once
// The event marker of LCM's log format (lcm-logger, lcm::LogFile): every event, so every log,
// starts with the four bytes ED A1 DA 01 (0xEDA1DA01 big-endian). The one check of it, for the
// log reader (bus/log_reader.hpp) and for the readers that tell a log from other recordings
// (acquisition/replay_source, records/imu_record_files). Here rather than in bus/ because
// noise/, a pure library, may not depend on bus/; it is the file format only, no LCM code.

#include <cstddef>
#include <cstdint>

namespace forearm {

constexpr uint32_t kLcmLogMagic = 0xEDA1DA01u;

// True when the first `n` bytes at `bytes` begin with the marker (false when n < 4).
inline bool starts_with_lcm_log_magic(const void* bytes, size_t n) {
  if (n < 4) return false;
  const auto* b = static_cast<const unsigned char*>(bytes);
  const uint32_t word =
      (uint32_t(b[0]) << 24) | (uint32_t(b[1]) << 16) | (uint32_t(b[2]) << 8) | uint32_t(b[3]);
  return word == kLcmLogMagic;
}

}  // namespace forearm

#pragma once
// Counts what happened to a numbered stream: every publisher stamps seq +1 per message, so a
// receiver sees jumps (lost messages) and steps back (reordering or a restarted publisher).

#include <cstdint>

namespace forearm {

struct SequenceStats {
  int64_t received = 0;
  int64_t gaps = 0;          // number of forward jumps
  int64_t missing = 0;       // messages skipped by those jumps
  int64_t out_of_order = 0;  // seq not greater than the last one
  int64_t last_seq = -1;
};

// Records `seq`; returns the number of messages missing right before it (0 when contiguous).
inline int64_t record_sequence(SequenceStats& stats, int64_t seq) {
  ++stats.received;
  if (stats.last_seq < 0) {
    stats.last_seq = seq;
    return 0;
  }
  if (seq <= stats.last_seq) {
    ++stats.out_of_order;
    return 0;
  }
  const int64_t skipped = seq - stats.last_seq - 1;
  if (skipped > 0) {
    ++stats.gaps;
    stats.missing += skipped;
  }
  stats.last_seq = seq;
  return skipped;
}

}  // namespace forearm

#pragma once
// The board's side of a pseudo-terminal, for serial tests: the host opens `link`, a symlink to
// the pty's other side that each new PtyBoard re-points (pty names change, as a replugged
// board's /dev/ttyACMn may). Raw mode, not inherited by child processes (so closing it hangs up
// the host's side), and a reader for the host's device-info requests.

#include "acquisition/serial_frame.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace forearm::test {

class PtyBoard {
 public:
  explicit PtyBoard(const std::string& link);
  ~PtyBoard();
  PtyBoard(const PtyBoard&) = delete;
  PtyBoard& operator=(const PtyBoard&) = delete;

  // Both sides closed: the host's reads fail, as when a USB serial board is unplugged.
  void close();
  void write(const std::vector<uint8_t>& bytes);
  void write(const std::string& text);
  // True when the host asked for the device info within the time.
  bool wait_for_info_request(double timeout_s);

 private:
  int master_ = -1, slave_ = -1;
  serial::FrameDecoder decoder_;
};

}  // namespace forearm::test

#pragma once
// A serial port (USB CDC ACM, a USB-UART bridge, a UART, or a pseudo-terminal) as the serial
// source sees it: open, read with a timeout, write, close. The seam between the source's logic
// and the operating system; the termios implementation configures raw 8N1 at the given baud rate
// (ignored by USB CDC and pseudo-terminals, which run at bus speed).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace forearm::serial {

enum class ReadStatus {
  kData,     // bytes appended
  kTimeout,  // nothing within the timeout
  kClosed,   // end of file, a read error or a hang-up: the device went away
};

class Port {
 public:
  virtual ~Port() = default;
  // False with a reason a person can act on (names the port; says what to check).
  virtual bool open(std::string& error) = 0;
  virtual void close() = 0;
  // Appends what is there, waiting at most timeout_ms for the first byte.
  virtual ReadStatus read(std::vector<uint8_t>& out, int timeout_ms) = 0;
  // Writes all bytes; false when the port is gone.
  virtual bool write(const uint8_t* data, size_t size) = 0;
  virtual std::string name() const = 0;
};

// Baud rates termios knows (50 … 4000000); std::invalid_argument for others.
void check_baud(int baud);

std::unique_ptr<Port> make_termios_port(const std::string& path, int baud);

}  // namespace forearm::serial

#include "acquisition/serial_port.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <termios.h>
#include <unistd.h>

namespace forearm::serial {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 50:
      return B50;
    case 75:
      return B75;
    case 110:
      return B110;
    case 134:
      return B134;
    case 150:
      return B150;
    case 200:
      return B200;
    case 300:
      return B300;
    case 600:
      return B600;
    case 1200:
      return B1200;
    case 1800:
      return B1800;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1152000:
      return B1152000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 2500000:
      return B2500000;
    case 3000000:
      return B3000000;
    case 3500000:
      return B3500000;
    case 4000000:
      return B4000000;
    default:
      return B0;
  }
}

class TermiosPort : public Port {
 public:
  TermiosPort(std::string path, int baud) : path_(std::move(path)), baud_(baud) {}
  ~TermiosPort() override { close(); }

  bool open(std::string& error) override {
    close();
    const auto fail = [&](const std::string& what, int err) {
      error = "cannot open serial port " + path_ + ": " + what + std::strerror(err) +
              "; check that the board is plugged in and the path is right (ls /dev/ttyACM* "
              "/dev/ttyUSB*), and that "
              "you may use it (group dialout: sudo usermod -aG dialout $USER, then log in again)";
      if (fd_ >= 0) ::close(fd_);
      fd_ = -1;
      return false;
    };
    fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) return fail("", errno);
    termios t{};
    if (tcgetattr(fd_, &t) != 0) return fail("not a serial port: ", errno);
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~(CSTOPB | CRTSCTS);
    t.c_iflag &= ~(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    cfsetispeed(&t, speed_of(baud_));
    cfsetospeed(&t, speed_of(baud_));
    if (tcsetattr(fd_, TCSANOW, &t) != 0) return fail("cannot configure it: ", errno);
    tcflush(fd_,
            TCIFLUSH);  // whatever waited in the buffer is from before; frames resynchronise anyway
    return true;
  }

  void close() override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  ReadStatus read(std::vector<uint8_t>& out, int timeout_ms) override {
    if (fd_ < 0) return ReadStatus::kClosed;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
    if (r < 0) return errno == EINTR ? ReadStatus::kTimeout : ReadStatus::kClosed;
    if (r == 0) return ReadStatus::kTimeout;
    uint8_t buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      out.insert(out.end(), buf, buf + n);
      return ReadStatus::kData;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return ReadStatus::kTimeout;
    // 0 after poll said readable is end of file (the other side hung up); EIO is a pty whose
    // master closed or a USB device that went.
    return ReadStatus::kClosed;
  }

  bool write(const uint8_t* data, size_t size) override {
    size_t done = 0;
    while (fd_ >= 0 && done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n > 0) {
        done += size_t(n);
      } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 100) <= 0) return false;
      } else {
        return false;
      }
    }
    return done == size;
  }

  std::string name() const override { return path_; }

 private:
  std::string path_;
  int baud_;
  int fd_ = -1;
};

}  // namespace

void check_baud(int baud) {
  if (speed_of(baud) == B0) {
    throw std::invalid_argument(
        "--baud " + std::to_string(baud) +
        " is not a standard rate (e.g. 115200, 230400, 460800, 921600, 1000000, 2000000)");
  }
}

std::unique_ptr<Port> make_termios_port(const std::string& path, int baud) {
  check_baud(baud);
  return std::make_unique<TermiosPort>(path, baud);
}

}  // namespace forearm::serial

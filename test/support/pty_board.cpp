#include "support/pty_board.hpp"

#include <chrono>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <stdexcept>
#include <termios.h>
#include <unistd.h>

namespace forearm::test {

PtyBoard::PtyBoard(const std::string& link) {
  char name[256];
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0)
    throw std::runtime_error("openpty failed");
  // Not inherited by forearm-acquire: a master held open there would never hang up.
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
  termios t{};
  tcgetattr(slave_, &t);
  cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation: bytes as they are
  tcsetattr(slave_, TCSANOW, &t);
  const std::string tmp = link + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), link.c_str()) != 0) {
    throw std::runtime_error("cannot point " + link + " at " + name);
  }
}

PtyBoard::~PtyBoard() { close(); }

void PtyBoard::close() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
}

void PtyBoard::write(const std::vector<uint8_t>& b) {
  size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::write(master_, b.data() + done, b.size() - done);
    if (n <= 0) throw std::runtime_error("pty write failed");
    done += size_t(n);
  }
}

void PtyBoard::write(const std::string& s) { write(std::vector<uint8_t>(s.begin(), s.end())); }

bool PtyBoard::wait_for_info_request(double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::vector<std::vector<uint8_t>> frames;
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
    uint8_t buf[256];
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) continue;
    decoder_.feed(buf, size_t(n), frames);
    for (const auto& f : frames) {
      if (f == serial::info_request_payload()) return true;
    }
  }
  return false;
}

}  // namespace forearm::test

#include "common/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace forearm {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& why) {
    std::remove(tmp.c_str());
    throw AtomicFileError("cannot write '" + path + "': " + why);
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail("cannot create its temporary '" + tmp + "': " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  // fclose flushes: a full disk may only show here.
  if (std::fclose(f) != 0 || !written)
    fail("writing its temporary '" + tmp + "': " + std::strerror(written ? errno : write_errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail("cannot replace it with '" + tmp + "': " + std::strerror(errno));
}

}  // namespace forearm

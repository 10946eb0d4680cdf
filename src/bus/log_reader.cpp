#include "bus/log_reader.hpp"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>

namespace forearm::bus {

namespace {

// magic, event number, timestamp, channel length, data length
constexpr int64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

uint64_t be(const unsigned char* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

LogReader::LogReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_)
    throw std::runtime_error("cannot open LCM log '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fileno(file_), &st) == 0) end_.file_bytes = int64_t(st.st_size);
}

LogReader::~LogReader() {
  if (file_) std::fclose(file_);
}

const LogEvent* LogReader::next() {
  if (done_) return nullptr;
  const int64_t start = end_.intact_bytes;
  const int64_t left = end_.file_bytes - start;
  const std::string where =
      "after byte " + std::to_string(start) + " (event " + std::to_string(end_.events + 1);
  auto damaged = [&](const std::string& what) {
    done_ = true;
    end_.damage = "the log ends in a damaged event " + where + ": " + what + "; " +
                  std::to_string(left) + " bytes to the end of the file unread)";
    return nullptr;
  };
  if (left <= 0) {
    done_ = true;
    return nullptr;
  }
  unsigned char h[kHeaderBytes];
  if (left < kHeaderBytes || std::fread(h, 1, kHeaderBytes, file_) != size_t(kHeaderBytes)) {
    return damaged("cut off in its header");
  }
  if (!starts_with_lcm_log_magic(h, sizeof h)) return damaged("no event marker");
  const int64_t timestamp = int64_t(be(h + 12, 8));
  const int32_t channel_len = int32_t(uint32_t(be(h + 20, 4)));
  const int32_t data_len = int32_t(uint32_t(be(h + 24, 4)));
  // LCM's own limits on the channel name; a length past the end of the file is a cut-off event
  // (checked before allocating, so a corrupt length cannot ask for gigabytes).
  if (channel_len <= 0 || channel_len >= 1000)
    return damaged("channel length " + std::to_string(channel_len));
  if (data_len < 0) return damaged("data length " + std::to_string(data_len));
  if (kHeaderBytes + int64_t(channel_len) + int64_t(data_len) > left) return damaged("cut off");
  channel_.resize(size_t(channel_len));
  data_.resize(size_t(data_len));
  if (std::fread(channel_.data(), 1, channel_.size(), file_) != channel_.size() ||
      std::fread(data_.data(), 1, data_.size(), file_) != data_.size()) {
    return damaged("read failed: " + std::string(std::strerror(errno)));
  }
  last_start_ = start;
  ++end_.events;
  end_.intact_bytes = start + kHeaderBytes + channel_len + data_len;
  current_ = LogEvent{timestamp, &channel_, data_.data(), data_len};
  return &current_;
}

void LogReader::stop_at_bad_event(const std::string& why) {
  if (done_ && end_.damaged()) return;
  done_ = true;
  --end_.events;
  end_.intact_bytes = last_start_;
  end_.damage = "the log ends in a damaged event after byte " + std::to_string(last_start_) +
                " (event " + std::to_string(end_.events + 1) + ": " + why + "; " +
                std::to_string(end_.file_bytes - last_start_) +
                " bytes to the end of the file unread)";
}

}  // namespace forearm::bus

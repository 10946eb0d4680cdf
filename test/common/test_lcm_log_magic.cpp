// The LCM log marker against a log written by LCM itself (lcm::LogFile, as lcm-logger writes
// them): its first four bytes are the marker; other files' starts and short reads are not.
#include "common/lcm_log_magic.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <cstring>

using namespace forearm;

TEST(LcmLogMagic, ALogWrittenByLcmStartsWithIt) {
  test::TempDir dir("lcm-log-magic");
  const std::string path = dir.path() + "/x.lcmlog";
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    char data[3] = {1, 2, 3};
    lcm::LogEvent e;
    e.timestamp = 1;
    e.channel = "X";
    e.datalen = 3;
    e.data = data;
    ASSERT_EQ(log.writeEvent(&e), 0);
  }
  unsigned char head[8] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  const size_t got = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  EXPECT_TRUE(starts_with_lcm_log_magic(head, got));
}

TEST(LcmLogMagic, OtherStartsAndShortReadsAreNot) {
  const unsigned char marker[4] = {0xED, 0xA1, 0xDA, 0x01};
  EXPECT_TRUE(starts_with_lcm_log_magic(marker, 4));
  EXPECT_FALSE(starts_with_lcm_log_magic(marker, 3));  // a file of three bytes
  EXPECT_FALSE(starts_with_lcm_log_magic(marker, 0));
  const unsigned char reversed[4] = {0x01, 0xDA, 0xA1, 0xED};  // little-endian: not the format
  EXPECT_FALSE(starts_with_lcm_log_magic(reversed, 4));
  EXPECT_FALSE(starts_with_lcm_log_magic("XDF:", 4));
  EXPECT_FALSE(starts_with_lcm_log_magic("t,ax", 4));
}

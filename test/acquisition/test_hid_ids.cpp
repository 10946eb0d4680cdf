// The text form of HID ids (hid_transport.hpp's parse_hex16), which both --device VID:PID and the
// capture files' "device" line read: 1–4 hex digits of either case, nothing else.

#include "acquisition/hid_transport.hpp"

#include <gtest/gtest.h>

using forearm::hid::parse_hex16;

TEST(HidIds, HexDigitsOfEitherCaseGiveTheirValue) {
  uint16_t v = 0;
  ASSERT_TRUE(parse_hex16("1209", v));
  EXPECT_EQ(v, 0x1209);
  ASSERT_TRUE(parse_hex16("a055", v));
  EXPECT_EQ(v, 0xA055);
  ASSERT_TRUE(parse_hex16("A055", v));
  EXPECT_EQ(v, 0xA055);
  ASSERT_TRUE(parse_hex16("f", v));
  EXPECT_EQ(v, 0xF);
  ASSERT_TRUE(parse_hex16("FFFF", v));
  EXPECT_EQ(v, 0xFFFF);
}

TEST(HidIds, AnythingElseIsRefusedAndLeavesTheValue) {
  for (const char* bad : {"", "12345", "12g4", "0x12", " 12", "-1", "1:2"}) {
    uint16_t v = 0x4242;
    EXPECT_FALSE(parse_hex16(bad, v)) << bad;
    EXPECT_EQ(v, 0x4242) << bad;
  }
}

// The receive buffer is added to udpm URLs that set none, and left alone otherwise.
#include "bus/lcm_connection.hpp"

#include <gtest/gtest.h>

using forearm::bus::with_receive_buffer;

TEST(LcmConnection, AddsTheReceiveBufferToUdpmUrls) {
  EXPECT_EQ(with_receive_buffer("udpm://239.255.76.67:7667?ttl=0"),
            "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152");
  EXPECT_EQ(with_receive_buffer("udpm://239.255.76.67:7700"),
            "udpm://239.255.76.67:7700?recv_buf_size=2097152");
  EXPECT_EQ(with_receive_buffer(""), "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152");
}

TEST(LcmConnection, LeavesOtherUrlsAlone) {
  EXPECT_EQ(with_receive_buffer("udpm://239.255.76.67:7667?recv_buf_size=100000"),
            "udpm://239.255.76.67:7667?recv_buf_size=100000");
  EXPECT_EQ(with_receive_buffer("memq://"), "memq://");
}

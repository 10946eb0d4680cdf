// FNV-1a 64 against the test vectors of its published specification (the FNV reference code's
// test suite): the empty string gives the offset basis itself, and "a", "foobar" and a string
// with a zero byte inside give their listed hashes.
#include "common/fnv1a.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace forearm;

TEST(Fnv1a, PublishedTestVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(fnv1a64(std::string("a\0b", 3)), 0xe5d29919042666b2ull);  // bytes, not a C string
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cull, "usable at compile time");
}

// Bytes above 0x7f are hashed as unsigned bytes: "\xff" is 0xcbf29ce484222325 ^ 0xff times the
// prime, mod 2^64.
TEST(Fnv1a, HighBytesAreUnsigned) {
  EXPECT_EQ(fnv1a64("\xff"), (0xcbf29ce484222325ull ^ 0xffull) * 0x100000001b3ull);
}

// Another basis starts the chain elsewhere: hashing "bar" from the hash of "foo" continues it.
TEST(Fnv1a, TheBasisContinuesAChain) {
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));
  EXPECT_EQ(fnv1a64("", 12345), 12345u);
}

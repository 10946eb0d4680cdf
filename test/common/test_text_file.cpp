// read_text_file: a file's bytes exactly as written (CR, NUL and a missing final newline kept),
// and nothing for a file that cannot be opened.
#include "common/text_file.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace forearm;

TEST(TextFile, ReturnsTheBytesAsWritten) {
  test::TempDir dir("text_file");
  const std::string path = dir.path() + "/a.json";
  const std::string bytes = std::string("{\"a\": 1}\r\n\0x\xff", 13) + "end";
  std::ofstream(path, std::ios::binary) << bytes;
  const std::optional<std::string> text = read_text_file(path);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, bytes);
}

TEST(TextFile, AMissingFileOrAFolderIsNothing) {
  test::TempDir dir("text_file");
  EXPECT_FALSE(read_text_file(dir.path() + "/missing.json"));
  EXPECT_FALSE(read_text_file(dir.path()));
}

// write_file_atomically: the file holds exactly the text, no temporary is left, and a failure is
// one error naming the path that leaves no temporary and the old file (if any) as it was.
#include "common/atomic_file.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace forearm;
namespace fs = std::filesystem;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The names in a folder, for "nothing else was left there".
std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string error_of(const std::string& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const AtomicFileError& e) {
    return e.what();
  }
  return "(written)";
}

}  // namespace

TEST(AtomicFile, WritesTheTextAndLeavesNoTemporary) {
  test::TempDir dir("atomic-file");
  const std::string path = dir.path() + "/a.json";
  const std::string text = std::string("{\"x\": 1}\n") + std::string(1, '\0') + "\xff end";
  write_file_atomically(path, text);
  EXPECT_EQ(read_all(path), text);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.json"});
  // Replacing: the new text only, nothing of the longer old one.
  write_file_atomically(path, "2\n");
  EXPECT_EQ(read_all(path), "2\n");
  write_file_atomically(path, "");
  EXPECT_EQ(read_all(path), "");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.json"});
}

// Writing into a folder that does not exist: nothing to create the temporary in.
TEST(AtomicFile, AMissingFolderIsAnErrorNamingThePath) {
  test::TempDir dir("atomic-file-missing");
  const std::string path = dir.path() + "/no/such/folder/a.json";
  const std::string e = error_of(path, "x");
  EXPECT_EQ(e, "cannot write '" + path + "': cannot create its temporary '" + path +
                   ".tmp': No such file or directory");
  EXPECT_TRUE(names_in(dir.path()).empty());
}

// A folder where the file should be: the temporary is written but cannot replace it. The
// temporary is removed again and the folder stays what it was.
TEST(AtomicFile, WhatCannotBeReplacedIsLeftAsItWasWithoutATemporary) {
  test::TempDir dir("atomic-file-replace");
  const std::string path = dir.path() + "/a.json";
  fs::create_directories(path + "/inside");
  const std::string e = error_of(path, "x");
  EXPECT_EQ(e.rfind("cannot write '" + path + "': cannot replace it with '" + path + ".tmp': ", 0),
            0u)
      << e;
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.json"});
  EXPECT_TRUE(fs::is_directory(path + "/inside"));
}

// The error is a std::runtime_error too, for the callers that catch those.
TEST(AtomicFile, TheErrorIsARuntimeError) {
  EXPECT_THROW(write_file_atomically("/nonexistent-forearm-dir/a.json", "x"), std::runtime_error);
}

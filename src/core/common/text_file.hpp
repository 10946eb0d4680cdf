#pragma once
// Reading a whole text file (JSON, JSONL, TOML) into memory, for the loaders that parse it. The
// caller says what failed in its own terms (which file, what it should have been), so this only
// says whether the file could be read.

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace forearm {

// The file's bytes, or nullopt when it cannot be opened or read (errno says why). A folder is
// not a file: opening one succeeds and reads as empty, which would reach the parser as an empty
// document instead of the name of a folder.
inline std::optional<std::string> read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    errno = EISDIR;
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(text).str();
}

}  // namespace forearm

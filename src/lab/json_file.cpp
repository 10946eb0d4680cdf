#include "lab/json_file.hpp"

#include "common/atomic_file.hpp"

#include <fstream>

namespace fs = std::filesystem;

namespace forearm::lab {

void write_json_file(const fs::path& path, const nlohmann::json& j) {
  write_file_atomically(path.string(), j.dump(2) + "\n");
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace forearm::lab

#include "lab/json_file.hpp"

#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace forearm::lab {

// Writes `j` to `path` by way of a temporary file, so a crash never leaves half a file.
void write_json_file(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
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

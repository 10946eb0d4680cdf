#pragma once
// The session folder's JSON files: written whole or not at all (write, then rename), so a crash
// never leaves half a manifest; and read back tolerantly, since the nodes write theirs (latency,
// results summary) while the session runs.

#include <nlohmann/json.hpp>

#include <filesystem>

namespace forearm::lab {

// Writes `j` to `path` by way of a temporary file (common/atomic_file.hpp); throws
// AtomicFileError (a std::runtime_error) naming the file.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& j);

// A JSON file written by a node (latency, results summary), or null when there is none yet.
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace forearm::lab

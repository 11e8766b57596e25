#pragma once
// Reading the JSON files boomsph writes (summary.json, run.json, exit_status.json,
// pictures/index.json); writing goes through write_file_atomic.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace boomsph {

/// The JSON in a file, or nullopt when the file is missing, unreadable or not JSON.
std::optional<nlohmann::json> read_json_file(const std::string& path);

}  // namespace boomsph

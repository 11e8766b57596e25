#include "io/json_file.hpp"

#include "io/files.hpp"

namespace boomsph {

std::optional<nlohmann::json> read_json_file(const std::string& path) {
  const std::string text = read_file_or_empty(path);
  if (text.empty()) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

}  // namespace boomsph

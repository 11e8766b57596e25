#pragma once
// Small helpers shared by the test files: paths in the source tree, scratch folders, whole-file
// reads and writes.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tu {

/// A path in the source tree.
inline std::string source(const std::string& rel) { return std::string(BOOMSPH_SOURCE_DIR) + "/" + rel; }

/// A fresh (removed) scratch path under the temporary folder, unique to this process.
inline std::string scratch(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

/// The whole file (empty if it cannot be read).
inline std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Write a whole file, creating its folder.
inline void put(const std::string& p, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(p).parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace tu

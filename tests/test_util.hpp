#pragma once
// Small helpers shared by the test files: paths in the source tree, scratch folders, whole-file
// reads and writes, and the pieces of case text that several tests build their cases from.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tu {

/// A path in the source tree.
inline std::string source(const std::string& rel) { return std::string(BOOMSPH_SOURCE_DIR) + "/" + rel; }

/// A fresh (removed) scratch path under the temporary folder, unique to this process.
inline std::string scratch(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

/// A fresh folder (mkdtemp) under the temporary folder, removed with everything in it at the end
/// of the scope.
struct TempDir {
  std::string path;
  explicit TempDir(const std::string& tag) {
    std::string t = (std::filesystem::temp_directory_path() / ("boomsph-" + tag + "-XXXXXX")).string();
    if (!::mkdtemp(t.data())) ADD_FAILURE() << "mkdtemp failed";
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// The [[phases]] of most test cases: water (the carrier) and the paper's light oil.
inline const std::string kWaterAndLightOil = R"toml(
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[phases]]
name = "oil"
rho0 = 850.0
nu = 3.32e-6
)toml";

/// A 6-m periodic current flume 0.6 m deep at dx = 0.1 (3 s, outputs every 0.1 s, no pictures):
/// a 0.3 m/s current reached over 0.5 s, the sink at x = 4.5 m, a short boom held at x = 2 m and
/// a slick against it.
inline const std::string kTinyCurrentFlume = R"toml(
[resolution]
dx = 0.1
)toml" + kWaterAndLightOil + R"toml(
[time]
end = 3.0
output_interval = 0.1
[output]
pictures = []
[flume]
length = 6.0
depth = 0.6
wall_height = 1.0
[current]
speed = 0.3
ramp = 0.5
sink_x = 4.5
[[slick]]
phase = "oil"
min = [1.0, 0.5]
max = [1.85, 0.62]
[boom]
x0 = 2.0
speed = 0.0
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
)toml";

/// A second slick for kTinyCurrentFlume, behind the boom, that the current carries to the sink.
inline const std::string kSlickBehindTheBoom = R"toml(
[[slick]]
phase = "oil"
min = [3.6, 0.5]
max = [4.2, 0.62]
)toml";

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

/// The fields of one CSV line: commas split them, a quoted field may hold commas and "" quotes.
inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (ch == '"') quoted = false;
      else out.back() += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.emplace_back();
    } else {
      out.back() += ch;
    }
  }
  return out;
}

/// The cells of a Markdown table row "| a | b |", trimmed.
inline std::vector<std::string> md_cells(std::string row) {
  while (!row.empty() && (row.back() == '\n' || row.back() == '\r' || row.back() == ' ')) row.pop_back();
  std::vector<std::string> out;
  std::stringstream ss(row);
  std::string cell;
  std::getline(ss, cell, '|');  // before the first '|'
  while (std::getline(ss, cell, '|')) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
  }
  return out;
}

/// The line of `text` whose Markdown cells include `cell` exactly (empty if none).
inline std::string md_row_with(const std::string& text, const std::string& cell) {
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line))
    for (const auto& c : md_cells(line))
      if (c == cell) return line;
  return {};
}

/// HTML text with &lt; &gt; &quot; &#39; &amp; turned back into characters.
inline std::string html_unescape(std::string s) {
  const std::pair<const char*, const char*> ents[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"},
                                                      {"&amp;", "&"}};
  for (const auto& [e, c] : ents)
    for (auto p = s.find(e); p != std::string::npos; p = s.find(e, p + 1)) s.replace(p, std::string(e).size(), c);
  return s;
}

/// The value of attribute `name` in the HTML tag that starts at `from`; "(none)" without it.
inline std::string attribute(const std::string& html, std::size_t from, const std::string& name) {
  const auto end = html.find('>', from);
  const auto p = html.find(" " + name + "=\"", from);
  if (p == std::string::npos || p > end) return "(none)";
  const auto b = p + name.size() + 3;
  return html.substr(b, html.find('"', b) - b);
}

/// The text of the first <tag …> element at or after `from` (and before `until`) whose opening
/// tag starts with `open`, unescaped; "(none)" if there is none.
inline std::string element_text(const std::string& html, std::size_t from, const std::string& open,
                                const std::string& tag, std::size_t until = std::string::npos) {
  const auto p = html.find(open, from);
  if (p == std::string::npos || p >= until) return "(none)";
  const auto b = html.find('>', p) + 1;
  return html_unescape(html.substr(b, html.find("</" + tag + ">", b) - b));
}

}  // namespace tu

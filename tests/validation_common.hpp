#pragma once
// Helpers for the validation tests: run the boomsph command on a case, read its outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/output.hpp"

#include "test_util.hpp"

namespace vt {

inline std::string source(const std::string& rel) { return tu::source(rel); }
inline std::string temp_dir(const std::string& name) { return tu::scratch("boomsph-test-", name); }

/// The extra `--set` overrides for every `run` and `critical` the validation tests start, from the
/// environment variable BOOMSPH_TEST_SET (space-separated `section.key=value`; unset: none), to
/// measure the suite under another setting, e.g. `BOOMSPH_TEST_SET="time.cfl=0.3" ctest -L slow`
/// (docs/performance.md, "The largest CFL"). They come after the test's own options, so they win.
inline std::string extra_sets(const std::string& args) {
  const char* env = std::getenv("BOOMSPH_TEST_SET");
  if (env == nullptr) return "";
  std::istringstream in(args);
  std::string word;
  bool runs = false;
  while (in >> word)
    if (word == "run" || word == "critical") runs = true;
  if (!runs) return "";  // resume keeps its checkpoint's case
  std::string out;
  std::istringstream sets(env);
  while (sets >> word) out += " --set " + word;
  return out;
}

/// Run `boomsph <args>` (with extra_sets); returns the exit status.
inline int boomsph(const std::string& args) {
  const std::string cmd = std::string(BOOMSPH_EXE) + " " + args + extra_sets(args) + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

/// A JSON output file (summary.json, critical.json), parsed.
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

inline Csv read_csv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream hs(line);
  std::string f;
  while (std::getline(hs, f, ',')) c.header.push_back(f);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    while (std::getline(ss, f, ',')) r.push_back(f == "nan" ? std::nan("") : std::stod(f));
    c.rows.push_back(r);
  }
  return c;
}

/// The snapshots of a run folder, in time order.
inline std::vector<boomsph::Snapshot> snapshots(const std::string& dir) {
  std::vector<boomsph::Snapshot> out;
  for (const auto& [t, f] : boomsph::read_pvd(dir + "/snapshots.pvd")) out.push_back(boomsph::read_vtu(dir + "/" + f));
  return out;
}

}  // namespace vt

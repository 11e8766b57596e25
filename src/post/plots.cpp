// A run's plots: scripts/plot_timeseries.py (matplotlib) run on its time series into DIR/plots/.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "flume/simulation.hpp"
#include "io/case_file.hpp"
#include "post/process.hpp"
#include "post/run_pictures.hpp"

namespace fs = std::filesystem;

namespace boomsph {

namespace {

std::string plot_script() {
  if (const char* e = std::getenv("BOOMSPH_PLOT_SCRIPT"); e && *e) return e;
  std::vector<std::string> cands;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    cands.push_back((exe.parent_path() / "../share/boomsph/plot_timeseries.py").string());
    cands.push_back((exe.parent_path() / "scripts/plot_timeseries.py").string());
  }
  cands.push_back(std::string(BOOMSPH_SOURCE_DIR) + "/scripts/plot_timeseries.py");
  for (const auto& f : cands)
    if (fs::exists(f, ec)) return f;
  return "";
}

std::string last_line(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

}  // namespace

namespace detail {

void make_plots(const std::string& dir, const Simulation& sim, std::vector<std::string>& notes) {
  const std::string py = "/usr/bin/python3";
  const std::string script = plot_script();
  std::error_code ec;
  fs::remove_all(dir + "/plots", ec);
  if (script.empty()) {
    notes.push_back("Plots skipped: scripts/plot_timeseries.py was not found.");
    return;
  }
  if (::access(py.c_str(), X_OK) != 0) {
    notes.push_back("Plots skipped: /usr/bin/python3 is not installed.");
    return;
  }
  fs::create_directories(dir + "/plots");
  const std::string log = dir + "/plots/plot.log";
  const int rc = run_program({py, script, dir, "--threshold", fmt::format("{}", sim.config().failure.threshold)}, log, 300);
  if (rc == 0) {
    fs::remove(log, ec);
    return;
  }
  const std::string why = last_line(log);
  if (rc == 3) {
    notes.push_back("Plots skipped: " + (why.empty() ? std::string("numpy or matplotlib cannot be imported by /usr/bin/python3") : why));
    fs::remove(log, ec);
  } else {
    fmt::print(stderr, "boomsph: warning: could not write the plots ({} exit {}, see {})\n", script, rc, log);
    notes.push_back(fmt::format("Plots failed (exit {}): {}", rc, why));
  }
}

}  // namespace detail
}  // namespace boomsph

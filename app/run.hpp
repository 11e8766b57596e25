#pragma once
// A whole run: outputs every output interval, checkpoints, signals, resume, summary.
#include <string>
#include <vector>

namespace boomsph {

struct RunOptions {
  std::string case_path;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool force = false;
  int threads = 0;          // 0: OpenMP default
  bool progress = true;     // progress line when stdout is a terminal
  long stop_after_steps = 0;  // testing: behave as if SIGTERM arrived after this many steps
};

/// Run a case into out_dir. Returns the exit status (0 ok, 2 bad input, 3 unstable,
/// 4 file error, 130/143 interrupted) and prints what went wrong to stderr.
int run_case(const RunOptions& opt);

/// Continue a stopped run from the checkpoint in dir. end > 0: continue it (stopped or finished)
/// to that simulated time instead of its case's time.end, which run.json's overrides then record
/// as time.end=END; exit 2 when end is not after the run's time or its boom ended the run.
int resume_run(const std::string& dir, int threads, bool progress, long stop_after_steps = 0, double end = 0);

/// The version string.
std::string version();

}  // namespace boomsph

#pragma once
// Runs of case files as child processes of this program, N at a time: a run that finished with the
// same settings is kept, a stopped one resumes from its checkpoint, the others start afresh.
// Shared by `boomsph paper`, `boomsph sweep` and `boomsph critical`.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace boomsph {

/// This program's path (for child processes).
std::string self_exe();

struct PoolJob {
  std::string name;                // for messages
  std::string case_path;
  std::vector<std::string> sets;   // --set overrides
  std::string dir;                 // run folder
  std::string log;                 // child's standard error
};

/// What a run folder holds for a job with these settings.
enum class JobState {
  Finished,  // summary.json says finished, same settings: keep
  Unstable,  // a recorded exit 3 with the same settings: keep (a rerun goes unstable again)
  Stopped,   // a checkpoint with the same settings: resume
  Fresh,     // nothing usable: run afresh
};
JobState job_state(const PoolJob& job, bool force);

/// The exit status a kept job had (0 finished, 3 unstable).
int kept_exit_status(JobState s);

struct PoolHooks {
  /// Next job index to run; negative: no more. Called only when a slot is free.
  std::function<long()> next;
  /// After each job (for kept jobs at once, with the exit status they had; 0 or 3).
  std::function<void(std::size_t, int)> done;
  /// Called about every 20 ms while jobs run; empty: wait blocking.
  std::function<void()> idle;
  /// When a job's process has started (not for kept jobs).
  std::function<void(std::size_t)> started;
  /// Put before each message (e.g. "[rank 1] ").
  std::string tag;
};

/// Run jobs[next()] `slots` at a time, each child with `threads` OpenMP threads.
/// SIGINT or SIGTERM stops it: the running children get SIGTERM (they checkpoint), the jobs not
/// started yet are done() with 128 + the signal, and pool_stop_signal() says which signal came.
void run_pool(const std::vector<PoolJob>& jobs, int slots, int threads, bool force, const PoolHooks& hooks);

/// The signal that stopped a pool (0: none).
int pool_stop_signal();

class Progress;
/// run_pool over every job in order; returns the exit statuses. With `progress`, its line is kept
/// up to date while they run.
std::vector<int> run_all(const std::vector<PoolJob>& jobs, int slots, int threads, bool force,
                         Progress* progress = nullptr);

/// Child processes when `jobs` run at once on this machine: all cores shared among them.
int threads_per_job(int jobs, int ranks_here = 1);

}  // namespace boomsph

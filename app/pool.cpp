// Child-process pool for paper, sweep and critical (see pool.hpp).
#include "pool.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "io/exit_status.hpp"
#include "io/files.hpp"
#include "io/json_file.hpp"
#include "io/output.hpp"
#include "post/process.hpp"
#include "progress.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

namespace {

// The exit status of a run that ended without summary (an unstable run), with its settings.
const char* kExitRecord = "exit_status.json";

bool read_json(const std::string& path, json& j) {
  auto r = read_json_file(path);
  if (!r) return false;
  j = std::move(*r);
  return true;
}

// The same overrides of the same case file: run.json's overrides, and the copy of the case the run
// keeps (case.toml) as the job's case file is now (another case set, or an edited case, runs afresh).
bool same_settings(const PoolJob& job) {
  json j;
  if (!read_json(job.dir + "/run.json", j) || j.value("overrides", std::vector<std::string>{}) != job.sets) return false;
  const std::string kept = read_file_or_empty(job.dir + "/case.toml");
  return !kept.empty() && kept == read_file_or_empty(job.case_path);
}

std::atomic<int> g_stop{0};
extern "C" void on_stop_signal(int sig) { g_stop.store(sig); }

}  // namespace

int pool_stop_signal() { return g_stop.load(); }

std::string self_exe() {
  std::error_code ec;
  std::string p = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) return "boomsph";
  const std::string deleted = " (deleted)";  // the binary was rebuilt while we run
  if (p.size() > deleted.size() && p.compare(p.size() - deleted.size(), deleted.size(), deleted) == 0)
    p.resize(p.size() - deleted.size());
  return p;
}

JobState job_state(const PoolJob& job, bool force) {
  if (force || !same_settings(job)) return JobState::Fresh;
  json s, e;
  if (read_json(job.dir + "/" + kExitRecord, e) && e.value("exit_status", 0) == kExitUnstable &&
      e.value("overrides", std::vector<std::string>{}) == job.sets)
    return JobState::Unstable;
  if (read_json(job.dir + "/summary.json", s) && s.value("status", "") == "finished") return JobState::Finished;
  if (fs::exists(job.dir + "/checkpoint.bin")) return JobState::Stopped;
  return JobState::Fresh;
}

int kept_exit_status(JobState s) { return s == JobState::Unstable ? kExitUnstable : kExitOk; }

int threads_per_job(int jobs, int ranks_here) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, jobs * std::max(1, ranks_here)));
}

void run_pool(const std::vector<PoolJob>& jobs, int slots, int threads, bool force, const PoolHooks& hooks) {
  slots = std::max(1, slots);
  std::map<pid_t, std::size_t> running;
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  bool more = true, forwarded = false;
  // no SA_RESTART: a signal interrupts waitpid
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  auto launch = [&](std::size_t i) {
    const PoolJob& job = jobs[i];
    const JobState st = job_state(job, force);
    Progress::clear_line();
    if (st == JobState::Finished || st == JobState::Unstable) {
      fmt::print("  {}{}: already {} with these settings: kept\n", hooks.tag, job.name,
                 st == JobState::Finished ? "finished" : "unstable");
      hooks.done(i, kept_exit_status(st));
      return;
    }
    std::vector<std::string> args;
    if (st == JobState::Stopped) {
      // a stopped run with the same settings: continue it from its checkpoint
      args = {self_exe(), "resume", job.dir, "--threads", std::to_string(threads), "--no-progress"};
      fmt::print("  {}{}: resuming from its checkpoint\n", hooks.tag, job.name);
    } else {
      args = {self_exe(), "run", job.case_path, "--out", job.dir, "--threads", std::to_string(threads), "--no-progress"};
      if (force) args.push_back("--force");  // without it a folder holding a run with other settings is an error
      for (const auto& s : job.sets) args.insert(args.end(), {"--set", s});
    }
    fs::create_directories(job.dir);
    fs::remove(job.dir + "/" + kExitRecord);
    const std::string log = job.log.empty() ? job.dir + ".log" : job.log;
    const int pid = spawn_logged(args, log, st == JobState::Stopped);
    if (pid < 0) {
      fmt::print(stderr, "boomsph: cannot start a process for {}\n", job.name);
      hooks.done(i, 127);
      return;
    }
    running[pid] = i;
    started[pid] = std::chrono::steady_clock::now();
    if (hooks.started) hooks.started(i);
  };
  auto reaped = [&](pid_t pid, int st) {
    auto it = running.find(pid);
    if (it == running.end()) return;
    const std::size_t i = it->second;
    running.erase(it);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started[pid]).count();
    started.erase(pid);
    const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (rc == kExitUnstable)  // no summary.json: the exit status and the time it took are kept here
      write_file_atomic(jobs[i].dir + "/" + kExitRecord,
                        json{{"exit_status", rc}, {"overrides", jobs[i].sets}, {"wall_seconds", wall}}.dump(2) + "\n");
    const std::string how = rc == 0                ? std::string("finished")
                            : rc == kExitUnstable  ? std::string("went unstable (exit 3)")
                            : rc == kExitSigint || rc == kExitSigterm ? fmt::format("stopped (exit {}; it resumes from its checkpoint)", rc)
                                                   : fmt::format("failed (exit {}; see {})", rc, jobs[i].log.empty() ? jobs[i].dir + ".log" : jobs[i].log);
    Progress::clear_line();
    fmt::print("  {}{} {}\n", hooks.tag, jobs[i].name, how);
    hooks.done(i, rc);
  };
  while (true) {
    if (const int sig = g_stop.load(); sig != 0) {
      if (!forwarded) {
        for (const auto& [pid, i] : running) ::kill(pid, SIGTERM);  // they write a checkpoint and stop
        forwarded = true;
        Progress::clear_line();
        fmt::print(stderr, "boomsph: signal {}: stopping the runs (each writes a checkpoint); run the same command "
                           "again to resume\n", sig);
      }
      while (more) {  // what has not started is reported as stopped
        const long i = hooks.next();
        if (i < 0 || static_cast<std::size_t>(i) >= jobs.size()) more = false;
        else hooks.done(static_cast<std::size_t>(i), 128 + sig);
      }
    }
    while (more && static_cast<int>(running.size()) < slots) {
      const long i = hooks.next();
      if (i < 0 || static_cast<std::size_t>(i) >= jobs.size()) {
        more = false;
        break;
      }
      launch(static_cast<std::size_t>(i));
    }
    if (running.empty()) {
      if (!more) break;
      continue;
    }
    int st = 0;
    if (!hooks.idle) {
      const pid_t pid = ::waitpid(-1, &st, 0);
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) break;
      reaped(pid, st);
      continue;
    }
    const pid_t pid = ::waitpid(-1, &st, WNOHANG);
    if (pid < 0) break;
    if (pid > 0) {
      reaped(pid, st);
      continue;
    }
    hooks.idle();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

std::vector<int> run_all(const std::vector<PoolJob>& jobs, int slots, int threads, bool force, Progress* progress) {
  std::vector<int> rc(jobs.size(), -1);
  std::size_t next = 0;
  PoolHooks h;
  h.next = [&]() -> long { return next < jobs.size() ? static_cast<long>(next++) : -1L; };
  h.done = [&](std::size_t i, int r) {
    rc[i] = r;
    if (progress) progress->done(i);
  };
  if (progress) {
    h.started = [&](std::size_t i) { progress->started(i); };
    h.idle = [&] { progress->tick(); };
  }
  run_pool(jobs, slots, threads, force, h);
  Progress::clear_line();
  return rc;
}

}  // namespace boomsph

// `boomsph sweep` (a grid of runs, N at a time or under MPI) and `boomsph critical` (bisection on
// the verdict for the value of one key at which the boom starts to fail).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/json_file.hpp"
#include "io/output.hpp"
#include "flume/oil.hpp"
#include "flume/speed_ramp.hpp"
#include "io/files.hpp"
#include "post/bisect.hpp"
#include "post/stepped.hpp"
#include "post/sweep.hpp"
#include "tools.hpp"
#include "pool.hpp"
#include "progress.hpp"

#ifdef BOOMSPH_MPI
#include <mpi.h>
#endif

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

namespace {

// ---------- MPI: rank 0 hands out run indices and gathers the exit statuses ----------

int env_int(const char* name, int def) {
  const char* v = std::getenv(name);
  if (!v || !*v) return def;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return end && *end == 0 ? static_cast<int>(x) : def;
}

/// Started by mpirun (Open MPI, or a PMI launcher)?
bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

struct Ranks {
  int rank = 0, size = 1;
  int local_size = 1;  // ranks on this machine
  bool mpi = false;
};

constexpr int kTagRequest = 1, kTagAssign = 2, kTagResult = 3;

/// Run the jobs over all ranks; on rank 0 returns every job's exit status (elsewhere: empty).
std::vector<int> distribute(const std::vector<PoolJob>& jobs, int slots, int threads, bool force, const Ranks& R) {
  if (!R.mpi || R.size == 1) return run_all(jobs, slots, threads, force);
#ifdef BOOMSPH_MPI
  if (R.rank != 0) {
    PoolHooks h;
    h.next = [&]() -> long {
      int ask = 0;
      long idx = -1;
      MPI_Send(&ask, 1, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD);
      MPI_Recv(&idx, 1, MPI_LONG, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return idx;
    };
    h.done = [&](std::size_t i, int rc) {
      int msg[2] = {static_cast<int>(i), rc};
      MPI_Send(msg, 2, MPI_INT, 0, kTagResult, MPI_COMM_WORLD);
    };
    h.tag = fmt::format("[rank {}] ", R.rank);
    run_pool(jobs, slots, threads, force, h);
    return {};
  }
  std::vector<int> rc(jobs.size(), -1);
  std::size_t next = 0;
  int workers_done = 0;
  long outstanding = 0;  // handed to other ranks, no result yet
  auto take = [&]() -> long { return next < jobs.size() && !pool_stop_signal() ? static_cast<long>(next++) : -1L; };
  auto serve = [&] {
    int flag = 0;
    MPI_Status st;
    while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS && flag) {
      if (st.MPI_TAG == kTagRequest) {
        int ask = 0;
        MPI_Recv(&ask, 1, MPI_INT, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        const long idx = take();
        if (idx >= 0) ++outstanding;
        else ++workers_done;
        MPI_Send(&idx, 1, MPI_LONG, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
      } else {
        int msg[2] = {0, 0};
        MPI_Recv(msg, 2, MPI_INT, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg[0] >= 0 && static_cast<std::size_t>(msg[0]) < rc.size()) rc[static_cast<std::size_t>(msg[0])] = msg[1];
        --outstanding;
      }
    }
  };
  PoolHooks h;
  h.next = take;
  h.done = [&](std::size_t i, int r) { rc[i] = r; };
  h.idle = serve;
  h.tag = "[rank 0] ";
  run_pool(jobs, slots, threads, force, h);
  while (workers_done < R.size - 1 || outstanding > 0) {
    serve();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return rc;
#else
  return run_all(jobs, slots, threads, force);
#endif
}

// ---------- sweep ----------

struct SweepOpts {
  std::string case_path, out;
  std::vector<std::string> vary, sets;
  int jobs = 0;
  bool force = false;
};

struct CriticalOpts {
  std::string case_path, out, param;
  std::vector<std::string> sets;
  std::string method = "bisection";
  double lo = 0, hi = 0, tol = 0.02;
  bool lo_given = false, hi_given = false, settle_given = false;
  double ramp = 0.01;  // m/s^2, --method ramp
  double step = kDefaultSpeedStep;  // m/s, --method stepped
  double hold = kDefaultStepHold;  // s, --method stepped
  double settle = -1;  // s, --method stepped; < 0: one hold
  int jobs = 1;
  bool force = false;
};

SweepOpts g_sweep;
CriticalOpts g_crit;
CLI::App* g_sweep_cmd = nullptr;
CLI::App* g_crit_cmd = nullptr;

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += sep;
    s += x;
  }
  return s;
}

int cmd_sweep(const SweepOpts& o, int threads_opt) {
  std::vector<VaryKey> keys;
  std::vector<std::vector<std::string>> grid;
  std::vector<PoolJob> jobs;
  std::vector<double> thresholds;
  try {
    for (const auto& v : o.vary) keys.push_back(parse_vary(v));
    {
      std::set<std::string> seen;
      for (const auto& k : keys)
        if (!seen.insert(k.key).second) throw CaseError(fmt::format("--vary: key '{}' given twice", k.key));
    }
    grid = sweep_grid(keys);
    if (grid.size() > 100000) throw CaseError(fmt::format("--vary: {} runs is too many", grid.size()));
    std::vector<std::string> names;
    for (const auto& k : keys) names.push_back(k.key);
    // every run's case is loaded first: a bad key or value fails before anything runs
    for (const auto& values : grid) {
      PoolJob j;
      j.name = sweep_run_name(names, values);
      j.case_path = o.case_path;
      j.sets = o.sets;
      for (std::size_t i = 0; i < keys.size(); ++i) j.sets.push_back(keys[i].key + "=" + values[i]);
      j.dir = o.out + "/runs/" + j.name;
      j.log = j.dir + ".log";
      thresholds.push_back(load_case(o.case_path, j.sets).failure.threshold);
      jobs.push_back(std::move(j));
    }
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 2;
  }
  Ranks R;
  const bool by_mpi = launched_by_mpi();
#ifdef BOOMSPH_MPI
  if (by_mpi) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &R.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &R.size);
    R.mpi = true;
    R.local_size = std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE", 1));
  }
#else
  if (by_mpi && env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1)) > 1) {
    // this boomsph has no MPI: rank 0 runs the whole sweep, the others leave
    const int rank = env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0));
    if (rank != 0) return 0;
    fmt::print("boomsph sweep: built without MPI; rank 0 runs the whole sweep\n");
  }
#endif
  const int slots = o.jobs > 0 ? o.jobs : (R.mpi && R.size > 1 ? 1 : threads_per_job(1));
  const int threads = threads_opt > 0 ? threads_opt : threads_per_job(slots, R.mpi ? R.local_size : 1);
  if (R.rank == 0) {
    fs::create_directories(o.out + "/runs");
    fmt::print("boomsph sweep: {} runs of {}, {} at a time{}, {} thread(s) each, into {}\n", jobs.size(), o.case_path,
               slots, R.mpi && R.size > 1 ? fmt::format(" on each of {} ranks", R.size) : std::string(), threads, o.out);
  }
#ifdef BOOMSPH_MPI
  if (R.mpi) MPI_Barrier(MPI_COMM_WORLD);  // the runs folder exists before any rank writes into it
#endif
  const std::vector<int> rcs = distribute(jobs, slots, threads, o.force, R);
  int ret = 0;
  if (R.rank == 0) {
    std::vector<RunOutcome> rows;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      RunOutcome r = read_run_outcome(jobs[i].dir, rcs[i], thresholds[i]);
      r.values = grid[i];
      rows.push_back(r);
      if (r.status != "finished" && r.status != "unstable") ret = 1;
    }
    try {
      write_file_atomic(o.out + "/sweep.csv", sweep_csv(keys, rows));
      json sj;
      sj["case"] = fs::absolute(o.case_path).string();
      sj["overrides"] = o.sets;
      json kv = json::array();
      for (const auto& k : keys) kv.push_back({{"key", k.key}, {"values", k.values}});
      sj["vary"] = kv;
      sj["ranks"] = R.size;
      write_file_atomic(o.out + "/sweep.json", sj.dump(2) + "\n");
      if (keys.size() <= 2) {
        std::string title = fs::path(o.case_path).stem().string() + ": failure envelope";
        if (!o.sets.empty()) {
          title += "\n--set ";
          title += joined(o.sets, " --set ");
        }
        write_envelope_png(keys, rows, thresholds.empty() ? 0.05 : thresholds.front(), title, o.out + "/envelope.png");
      }
    } catch (const std::exception& e) {
      fmt::print(stderr, "boomsph: file error: {}\n", e.what());
      ret = 4;
    }
    int failed = 0, unstable = 0, other = 0;
    for (const auto& r : rows) {
      failed += r.failed();
      unstable += r.status == "unstable";
      other += r.status != "finished" && r.status != "unstable";
    }
    fmt::print("boomsph sweep: {} runs: {} failed, {} unstable, {} without a result -> {}/sweep.csv{}\n", rows.size(),
               failed, unstable, other, o.out, keys.size() <= 2 ? fmt::format(", {}/envelope.png", o.out) : std::string());
  }
  if (pool_stop_signal()) ret = 128 + pool_stop_signal();
#ifdef BOOMSPH_MPI
  if (R.mpi) {
    // wait for the others without spinning (a blocking collective would busy-poll a core)
    MPI_Request req;
    MPI_Ibarrier(MPI_COMM_WORLD, &req);
    int flag = 0;
    while (MPI_Test(&req, &flag, MPI_STATUS_IGNORE) == MPI_SUCCESS && !flag)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    MPI_Finalize();
  }
#endif
  return ret;
}

// ---------- critical ----------

/// The speed of the water past the boom when `param` has the value v: the tow speed plus the
/// current's speed, one of them v when it is the param.
double speed_past_boom(const Case& c, const std::string& param, double v) {
  const double tow = param == "boom.speed" ? v : c.boom.enabled ? c.boom.speed : 0.0;
  const double current = param == "current.speed" ? v : c.current.enabled ? c.current.speed : 0.0;
  return tow + current;
}

/// What critical.json says of the case whatever the method: the draft and the densities.
void case_keys(json& j, const Case& base) {
  j["boom_draft"] = boom_draft(base);
  const int w = base.phase_index("water"), oi = base.phase_index("oil");
  j["rho_water"] = w >= 0 ? json(base.phases[static_cast<std::size_t>(w)].rho0) : json(nullptr);
  j["rho_oil"] = oi >= 0 ? json(base.phases[static_cast<std::size_t>(oi)].rho0) : json(nullptr);
}

/// A one-run critical method under mpirun: rank 0 makes the run, and true on the other ranks,
/// which leave (rank 0 says so).
bool other_mpi_rank_leaves() {
  if (!(launched_by_mpi() && env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1)) > 1)) return false;
  if (env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0)) != 0) return true;
  fmt::print("boomsph critical: under mpirun rank 0 makes the run; the other ranks leave\n");
  return false;
}

/// `boomsph critical --method ramp`: one run whose speed rises at o.ramp once the boom has met the
/// oil, from o.lo up to o.hi; the critical value is the speed at which it fails.
int cmd_critical_ramp(const CriticalOpts& o, int threads_opt) {
  const bool tow = o.param == "boom.speed";
  const std::string section = tow ? "boom" : "current";
  Case base;
  PoolJob job;
  double t_end = 0;
  try {
    if (o.param != "boom.speed" && o.param != "current.speed")
      throw CaseError(fmt::format("--method ramp raises a speed: --param boom.speed (a tow) or current.speed (a current "
                                  "flume), not {}", o.param));
    if (!(o.ramp > 0)) throw CaseError("--ramp must be positive (m/s per second)");
    if (!(o.lo >= 0) || !(o.lo < o.hi)) throw CaseError("--lo must be at least 0 and below --hi");
    base = load_case(o.case_path, o.sets);
    if (tow && !base.boom.enabled) throw CaseError(fmt::format("{}: --param boom.speed needs a [boom]", o.case_path));
    if (!tow && !base.current.enabled)
      throw CaseError(fmt::format("{}: --param current.speed needs a [current] (a current flume)", o.case_path));
    // the run: the speed starts at --lo and ends the run at --hi or when the boom fails; time.end
    // is raised, if need be, to leave room for the whole rise (it is only a cap)
    const double rise = (o.hi - o.lo) / o.ramp;
    const double before = tow && o.lo > 0 ? base.boom.ramp + (base.boom.x0 - base.boom.x_end) / o.lo : 0.0;
    t_end = std::max(base.t_end, before) + rise;
    job.sets = o.sets;
    for (const std::string& kv : {fmt::format("{}.speed={}", section, sweep_value_text(o.lo)),
                                  fmt::format("{}.speed_ramp={}", section, sweep_value_text(o.ramp)),
                                  fmt::format("{}.speed_max={}", section, sweep_value_text(o.hi)),
                                  std::string("failure.end_run=true"), fmt::format("time.end={}", sweep_value_text(t_end))})
      job.sets.push_back(kv);
    base = load_case(o.case_path, job.sets);
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 2;
  }
  if (other_mpi_rank_leaves()) return 0;
  const int threads = threads_opt > 0 ? threads_opt : threads_per_job(1);
  job.name = sweep_run_name({o.param + "_ramp"}, {fmt::format("{}_from_{}_to_{}", sweep_value_text(o.ramp),
                                                              sweep_value_text(o.lo), sweep_value_text(o.hi))});
  job.case_path = o.case_path;
  job.dir = o.out + "/runs/" + job.name;
  job.log = job.dir + ".log";
  fs::create_directories(o.out + "/runs");
  fmt::print("boomsph critical: {} of {} rising at {} m/s per second once the boom has met the oil, from {} up to {} m/s "
             "(time.end {} s at most), {} thread(s), into {}\n",
             o.param, o.case_path, sweep_value_text(o.ramp), sweep_value_text(o.lo), sweep_value_text(o.hi),
             sweep_value_text(t_end), threads, o.out);
  if (tow) {
    // where the tow's course ends the rise: the boom meets the oil about contact_distance before
    // the far edge of where the oil was put, and covers the rest of the course while it speeds up
    double x_oil = -1e300;
    if (base.inlet.enabled) x_oil = base.inlet.x_center + 0.5 * base.inlet.width;
    for (const auto& r : base.slicks) {
      if (r.is_box) x_oil = std::max(x_oil, r.max[0]);
      for (const auto& q : r.polygon) x_oil = std::max(x_oil, q[0]);
    }
    const double x_contact = x_oil + 0.5 * base.boom.float_width + base.failure.contact_distance;
    const double left = std::min(base.boom.x0, x_contact) - base.boom.x_end;
    if (x_oil > -1e300 && left >= 0) {
      const double v_end = std::sqrt(o.lo * o.lo + 2.0 * o.ramp * left);
      if (v_end < o.hi)
        fmt::print("boomsph critical: note: the boom meets the oil near x = {:.3g} m and the course ends at boom.x_end = {} m, "
                   "{:.3g} m later, at about {:.3g} m/s: above that the tow cannot test the boom (lengthen the course, "
                   "raise --lo or the ramp)\n",
                   std::min(base.boom.x0, x_contact), sweep_value_text(base.boom.x_end), left, v_end);
    }
  }
  RunEstimate est;
  try {
    est = estimate_run(base);
  } catch (const std::exception&) {
  }
  const JobState js = job_state(job, o.force);
  const bool kept = js == JobState::Finished || js == JobState::Unstable;
  const double speed = kept ? 0.0 : measure_speed(base, threads);
  const PoolEstimate pe = estimate_pool({est}, {kept}, {js == JobState::Stopped ? run_simulated_time(job.dir) : 0.0}, 1,
                                        threads, speed);
  fmt::print("boomsph critical: it will take {}{}\n", pe.words,
             est.at_most && !kept ? "; it ends sooner if the boom fails sooner" : "");
  Progress progress("boomsph critical", {{job.name, job.dir, est.simulated, pe.walls[0]}}, 1);
  const std::vector<int> rcs = run_all({job}, 1, threads, o.force, &progress);
  RunOutcome r = read_run_outcome(job.dir, rcs[0], base.failure.threshold, tow ? base.boom.x_end : Verdict::kUnknown);
  r.values = {sweep_value_text(o.lo)};
  fmt::print("    {}: {}\n", job.name, r.verdict_words());
  json summary = json::object();
  if (const auto sj = read_json_file(job.dir + "/summary.json"); sj && sj->is_object()) summary = *sj;
  auto number = [&](const char* key) {
    return summary.contains(key) && summary[key].is_number() ? summary[key].get<double>()
                                                             : std::numeric_limits<double>::quiet_NaN();
  };
  const double failure_speed = number("failure_speed"), at_end = number("speed_at_end");
  // the param's own part of the speed past the boom (the other part is the case's fixed speed)
  const double fixed = speed_past_boom(base, o.param, 0.0);
  const bool converged = r.status == "finished" && r.failed() && std::isfinite(failure_speed);
  std::string note;
  if (!converged) {
    if (r.status == "finished" && r.sign() == 0)
      note = fmt::format("held up to {} = {:.4g} m/s, where the run ended ({}): no failure below it", o.param,
                         at_end - fixed, r.verdict.tow_complete == 1 ? "the boom reached boom.x_end" : "the speed reached --hi or time.end");
    else
      note = fmt::format("{}: {} (status {}, exit {})", job.name, r.verdict_words(), r.status, r.exit_status);
  }
  const double crit = failure_speed - fixed;
  json j;
  j["param"] = o.param;
  j["method"] = "ramp";
  j["ramp"] = o.ramp;
  j["lo"] = o.lo;
  j["hi"] = o.hi;
  j["case"] = fs::absolute(o.case_path).string();
  j["overrides"] = o.sets;
  j["converged"] = converged;
  j["critical_value"] = converged ? json(crit) : json(nullptr);
  j["failure_time"] = converged ? json(number("failure_time")) : json(nullptr);
  // the speeds at first and gross loss (the loss-rate rule's, whatever the case's rule)
  j["failure_rule"] = r.verdict.rule;
  const double fl = number("first_loss_speed"), gl = number("gross_loss_speed");
  j["first_loss_speed"] = std::isfinite(fl) ? json(fl - fixed) : json(nullptr);
  j["gross_loss_speed"] = std::isfinite(gl) ? json(gl - fixed) : json(nullptr);
  j["speed_rise_start"] = summary.contains("speed_rise_start") ? summary["speed_rise_start"] : json(nullptr);
  j["speed_at_end"] = std::isfinite(at_end) ? json(at_end - fixed) : json(nullptr);
  const double fr = densimetric_froude(base, crit + fixed);
  j["froude"] = converged && std::isfinite(fr) ? json(fr) : json(nullptr);
  j["froude_speed"] = converged ? json(crit + fixed) : json(nullptr);
  case_keys(j, base);
  if (!note.empty()) j["note"] = note;
  j["runs"] = json::array({critical_run_json(r, o.lo)});
  try {
    write_file_atomic(o.out + "/critical.json", j.dump(2) + "\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: file error: {}\n", e.what());
    return 4;
  }
  if (converged)
    fmt::print("boomsph critical: {} = {:.4g} (the speed when the boom failed, at t = {:.4g} s, rising at {} m/s per "
               "second), densimetric Froude number {:.3g} -> {}/critical.json\n",
               o.param, crit, number("failure_time"), sweep_value_text(o.ramp), fr, o.out);
  else
    fmt::print("boomsph critical: not found: {} -> {}/critical.json\n", note, o.out);
  if (pool_stop_signal()) return 128 + pool_stop_signal();
  return converged ? 0 : 1;
}

/// `boomsph critical --method stepped` (ASTM F2084's stepped-speed test): one current-flume run
/// whose target is a staircase (current.speed_step, flume/speed_ramp.hpp) from o.lo to o.hi by
/// o.step, each speed held o.hold s once the boom has met the oil and o.settle s have passed; per
/// step, over the last kStepReducedPart of its hold, the tow force, the net loss rate and the
/// headwave; the first-loss and gross-loss speeds from failure.first_loss_rate and
/// failure.gross_loss_rate. The run goes on to o.hi; the test stops at gross loss after it (the
/// steps above it are not reported).
int cmd_critical_stepped(const CriticalOpts& o, int threads_opt) {
  Case base;
  PoolJob job;
  double t_end = 0, settle = 0;
  SpeedRamp stairs;
  try {
    if (o.param == "boom.speed")
      throw CaseError("--method stepped holds each speed for --hold seconds, which a towed boom's course is too short "
                      "for: it steps a current flume's speed, --param current.speed (for a tow use --method ramp or "
                      "bisection)");
    if (o.param != "current.speed")
      throw CaseError(fmt::format("--method stepped steps the current flume's speed: --param current.speed, not {}", o.param));
    if (!(o.step > 0)) throw CaseError(fmt::format("--step must be positive (m/s; got {})", o.step));
    if (!(o.hold > 0)) throw CaseError(fmt::format("--hold must be positive (s; got {})", o.hold));
    if (o.settle_given && !(o.settle >= 0)) throw CaseError(fmt::format("--settle must be at least 0 (s; got {})", o.settle));
    if (!(o.lo >= 0)) throw CaseError(fmt::format("--lo must be at least 0 (got {})", o.lo));
    if (!(o.hi >= o.lo)) throw CaseError(fmt::format("--hi ({}) must be at least --lo ({})", o.hi, o.lo));
    base = load_case(o.case_path, o.sets);
    if (boom_is_towed(base))
      throw CaseError(fmt::format("{}: the boom is towed (boom.speed or boom.speed_ramp): a towed boom's course is too "
                                  "short for a stepped test, which holds each speed for --hold seconds; hold the boom "
                                  "(boom.speed = 0) in a current flume, or use --method ramp or bisection",
                                  o.case_path));
    if (!base.current.enabled)
      throw CaseError(fmt::format("{}: --method stepped needs a [current] (a current flume)", o.case_path));
    if (base.current.speed_ramp > 0)
      throw CaseError(fmt::format("{}: current.speed_ramp is a linear rise; the stepped test sets its own staircase "
                                  "(remove it)", o.case_path));
    settle = o.settle_given ? o.settle : o.hold;
    stairs.base = o.lo, stairs.step = o.step, stairs.hold = o.hold, stairs.settle = settle, stairs.max = o.hi;
    // time.end is only a cap: the run ends at the last hold's end; the case's own time.end is the
    // allowance for the oil to reach the boom
    t_end = base.t_end + settle + stairs.stairs() * o.hold;
    job.sets = o.sets;
    for (const std::string& kv : {fmt::format("current.speed={}", sweep_value_text(o.lo)),
                                  fmt::format("current.speed_step={}", sweep_value_text(o.step)),
                                  fmt::format("current.step_hold={}", sweep_value_text(o.hold)),
                                  fmt::format("current.step_settle={}", sweep_value_text(settle)),
                                  fmt::format("current.speed_max={}", sweep_value_text(o.hi)),
                                  std::string("failure.end_run=false"), fmt::format("time.end={}", sweep_value_text(t_end))})
      job.sets.push_back(kv);
    base = load_case(o.case_path, job.sets);
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 2;
  }
  if (other_mpi_rank_leaves()) return 0;
  const int threads = threads_opt > 0 ? threads_opt : threads_per_job(1);
  job.name = sweep_run_name({"current.speed_stepped"}, {fmt::format("{}_from_{}_to_{}_hold_{}", sweep_value_text(o.step),
                                                                     sweep_value_text(o.lo), sweep_value_text(o.hi),
                                                                     sweep_value_text(o.hold))});
  job.case_path = o.case_path;
  job.dir = o.out + "/runs/" + job.name;
  job.log = job.dir + ".log";
  fs::create_directories(o.out + "/runs");
  fmt::print("boomsph critical: current.speed of {} in steps of {} m/s from {} to {} m/s ({} steps), each held {} s once "
             "the boom has met the oil and {} s have passed (time.end {} s at most), {} thread(s), into {}\n",
             o.case_path, sweep_value_text(o.step), sweep_value_text(o.lo), sweep_value_text(o.hi), stairs.stairs(),
             sweep_value_text(o.hold), sweep_value_text(settle), sweep_value_text(t_end), threads, o.out);
  RunEstimate est;
  try {
    est = estimate_run(base);
  } catch (const std::exception&) {
  }
  const JobState js = job_state(job, o.force);
  const bool kept = js == JobState::Finished || js == JobState::Unstable;
  const double speed = kept ? 0.0 : measure_speed(base, threads);
  const PoolEstimate pe = estimate_pool({est}, {kept}, {js == JobState::Stopped ? run_simulated_time(job.dir) : 0.0}, 1,
                                        threads, speed);
  fmt::print("boomsph critical: it will take {}\n", pe.words);
  Progress progress("boomsph critical", {{job.name, job.dir, est.simulated, pe.walls[0]}}, 1);
  const std::vector<int> rcs = run_all({job}, 1, threads, o.force, &progress);
  RunOutcome r = read_run_outcome(job.dir, rcs[0], base.failure.threshold);
  r.values = {sweep_value_text(o.lo)};
  fmt::print("    {}: {}\n", job.name, r.verdict_words());
  std::vector<StepResult> steps;
  std::vector<std::string> gauge_names;  // the case's gauges, whose means each step row carries
  std::string note;
  try {
    std::vector<double> speeds;
    for (int k = 0; k < stairs.stairs(); ++k) speeds.push_back(stairs.stair_speed(k));
    const std::string csv = job.dir + "/timeseries.csv";
    steps = reduce_steps(read_step_rows(read_file(csv), csv, &gauge_names), speeds, o.hold, kStepReducedPart);
  } catch (const std::exception& e) {
    note = e.what();
  }
  const FailureDef& fd = base.failure;
  const int first = first_step_at_loss(steps, fd.first_loss_rate), gross = first_step_at_loss(steps, fd.gross_loss_rate);
  const std::size_t reported = gross >= 0 ? static_cast<std::size_t>(gross) + 1 : steps.size();
  const bool all_held = !steps.empty() && steps.size() == static_cast<std::size_t>(stairs.stairs()) && steps.back().complete;
  const std::string stopped = gross >= 0 ? "gross_loss" : all_held ? "hi" : "run_end";
  if (note.empty() && stopped == "run_end")
    note = fmt::format("{}: {} (status {}, exit {}): the run ended before the hold at --hi", job.name, r.verdict_words(),
                       r.status, r.exit_status);
  auto speed_json = [&](int i) {
    return i >= 0 ? json(std::stod(sweep_value_text(steps[static_cast<std::size_t>(i)].speed))) : json(nullptr);
  };
  auto froude_json = [&](int i) {
    if (i < 0) return json(nullptr);
    const double fr = densimetric_froude(base, steps[static_cast<std::size_t>(i)].speed);
    return std::isfinite(fr) ? json(fr) : json(nullptr);
  };
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["param"] = o.param;
  j["method"] = "stepped";
  j["failure_rule"] = "loss_rate";
  j["lo"] = o.lo;
  j["hi"] = o.hi;
  j["step"] = o.step;
  j["hold"] = o.hold;
  j["settle"] = settle;
  j["reduced_part"] = kStepReducedPart;
  j["loss_volume_column"] = kLossVolumeColumn;
  j["first_loss_rate"] = fd.first_loss_rate;
  j["gross_loss_rate"] = fd.gross_loss_rate;
  j["case"] = fs::absolute(o.case_path).string();
  j["overrides"] = o.sets;
  j["first_loss_speed"] = speed_json(first);
  j["gross_loss_speed"] = speed_json(gross);
  j["first_loss_froude"] = froude_json(first);
  j["gross_loss_froude"] = froude_json(gross);
  j["stopped_at"] = stopped;
  case_keys(j, base);
  json sj = json::array();
  for (std::size_t i = 0; i < reported; ++i) {
    const StepResult& s = steps[i];
    json gj = json::object();
    for (std::size_t k = 0; k < gauge_names.size() && k < s.gauges.size(); ++k) gj[gauge_names[k]] = num(s.gauges[k]);
    // the speed as the staircase's text gives it (0.6, not 0.6000000000000001)
    sj.push_back({{"speed", std::stod(sweep_value_text(s.speed))},
                  {"tow_force", num(s.tow_force)},
                  {"loss_rate", num(s.loss_rate)},
                  {"head_thickness", num(s.head_thickness)},
                  {"face_thickness", num(s.face_thickness)},
                  {"contained_volume", num(s.contained_volume)},
                  {"modes", s.modes},
                  {"gauges", gj},
                  {"t_start", s.t_start},
                  {"t_end", s.t_end},
                  {"window_start", s.window_start},
                  {"complete", s.complete}});
  }
  j["steps"] = sj;
  if (!note.empty()) j["note"] = note;
  j["runs"] = json::array({critical_run_json(r, o.lo)});
  const std::vector<StepResult> shown(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(reported));
  try {
    write_file_atomic(o.out + "/critical.json", j.dump(2) + "\n");
    std::string title = fs::path(o.case_path).stem().string() + ": stepped-speed test";
    title += fmt::format("\nsteps of {} m/s from {} to {} m/s, each held {} s", sweep_value_text(o.step),
                         sweep_value_text(o.lo), sweep_value_text(o.hi), sweep_value_text(o.hold));
    if (!o.sets.empty()) title += " · --set " + joined(o.sets, " --set ");
    write_stepped_png(shown, fd.first_loss_rate, fd.gross_loss_rate, title, o.out + "/stepped.png");
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: file error: {}\n", e.what());
    return 4;
  }
  auto words = [&](int i) { return i >= 0 ? fmt::format("{:.4g} m/s", steps[static_cast<std::size_t>(i)].speed) : std::string("not reached"); };
  fmt::print("boomsph critical: {} steps; first loss {}, gross loss {} -> {}/critical.json, {}/stepped.png\n", reported,
             words(first), words(gross), o.out, o.out);
  if (!note.empty()) fmt::print("boomsph critical: note: {}\n", note);
  if (pool_stop_signal()) return 128 + pool_stop_signal();
  // 0: the test ended at gross loss or held --hi; 1: the run ended before (unstable, stopped)
  return stopped == "run_end" ? 1 : 0;
}

int cmd_critical(const CriticalOpts& o, int threads_opt) {
  if (o.method == "ramp") return cmd_critical_ramp(o, threads_opt);
  if (o.method == "stepped") return cmd_critical_stepped(o, threads_opt);
  Case base;
  try {
    if (o.method != "bisection") throw CaseError(fmt::format("--method {}: bisection, ramp or stepped", o.method));
    if (!o.lo_given || !o.hi_given) throw CaseError("the bisection needs --lo and --hi");
    if (!(o.lo < o.hi)) throw CaseError("--lo must be below --hi");
    if (!(o.tol > 0)) throw CaseError("--tol must be positive");
    if (o.param.find('.') == std::string::npos) throw CaseError("--param must be section.key (e.g. boom.speed)");
    base = load_case(o.case_path, o.sets);
    for (double v : {o.lo, o.hi}) {
      auto s = o.sets;
      s.push_back(o.param + "=" + sweep_value_text(v));
      load_case(o.case_path, s);
    }
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 2;
  }
  if (launched_by_mpi() && env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1)) > 1) {
    // the bisection is sequential: under mpirun rank 0 runs it (use --jobs for more runs at once)
    if (env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0)) != 0) return 0;
    fmt::print("boomsph critical: under mpirun rank 0 runs the bisection; the other ranks leave\n");
  }
  const int slots = std::max(1, o.jobs);
  const int threads = threads_opt > 0 ? threads_opt : threads_per_job(slots);
  fs::create_directories(o.out + "/runs");
  fmt::print("boomsph critical: {} of {} in [{}, {}] to {}, {} run(s) at a time, {} thread(s) each, into {}\n", o.param,
             o.case_path, o.lo, o.hi, o.tol, slots, threads, o.out);
  std::map<std::string, std::pair<double, RunOutcome>> done;  // by value text
  auto job_of = [&](double v) {
    const std::string t = sweep_value_text(v);
    PoolJob j;
    j.name = sweep_run_name({o.param}, {t});
    j.case_path = o.case_path;
    j.sets = o.sets;
    j.sets.push_back(o.param + "=" + t);
    j.dir = o.out + "/runs/" + j.name;
    j.log = j.dir + ".log";
    return j;
  };
  auto estimate_of = [&](const PoolJob& j) {
    try {
      return estimate_run(load_case(o.case_path, j.sets));
    } catch (const std::exception&) {
      return RunEstimate{};
    }
  };
  // the runs' estimates and the pool's (finished runs are kept, stopped ones resumed)
  struct Plan {
    std::vector<RunEstimate> est;
    PoolEstimate pool;
  };
  double speed = 0;
  auto plan_of = [&](const std::vector<PoolJob>& jobs) {
    Plan pl;
    std::vector<bool> kept;
    std::vector<double> until;
    for (const auto& j : jobs) {
      pl.est.push_back(estimate_of(j));
      const JobState js = job_state(j, o.force);
      kept.push_back(js == JobState::Finished || js == JobState::Unstable);
      until.push_back(js == JobState::Stopped ? run_simulated_time(j.dir) : 0.0);
    }
    pl.pool = estimate_pool(pl.est, kept, until, slots, threads, speed);
    return pl;
  };
  // how long it will take: the first round (--lo and --hi), then rounds of `slots` runs near the
  // middle of the bracket, each shrinking it (slots + 1) times, at the speed of a few steps there
  const int rounds = bisection_rounds(o.lo, o.hi, o.tol, slots);
  const double mid = 0.5 * (o.lo + o.hi);
  double mid_wall = 0;
  {
    const PoolJob jm = job_of(mid);
    try {
      speed = measure_speed(load_case(o.case_path, jm.sets), threads);
    } catch (const std::exception&) {
    }
    const PoolEstimate first = plan_of({job_of(o.lo), job_of(o.hi)}).pool;
    const PoolEstimate round = estimate_pool(std::vector<RunEstimate>(static_cast<std::size_t>(slots), estimate_of(jm)),
                                             std::vector<bool>(static_cast<std::size_t>(slots), false),
                                             std::vector<double>(static_cast<std::size_t>(slots), 0.0), slots, threads, speed);
    mid_wall = round.total;
    fmt::print("boomsph critical: it will take about {} (an estimate: --lo and --hi, {}: {}; then about {} round(s) of "
               "{} run(s) near {} = {}, {} a round)\n",
               duration_words(first.total + rounds * mid_wall), duration_words(first.total), first.detail, rounds, slots,
               o.param, sweep_value_text(mid), duration_words(mid_wall));
  }
  // one round: the values not run yet, `slots` at a time; their verdicts
  Bisection bis(o.lo, o.hi, o.tol, slots);
  auto evaluate = [&](const std::vector<double>& vals) {
    std::vector<PoolJob> jobs;
    for (double v : vals) jobs.push_back(job_of(v));
    const Plan pl = plan_of(jobs);
    std::vector<Progress::Job> pj;
    for (std::size_t i = 0; i < jobs.size(); ++i) pj.push_back({jobs[i].name, jobs[i].dir, pl.est[i].simulated, pl.pool.walls[i]});
    Progress progress("boomsph critical", pj, slots);
    progress.set_after(std::max(0, rounds - bis.narrowed()) * mid_wall);
    const std::vector<int> rcs = run_all(jobs, slots, threads, o.force, &progress);
    std::vector<int> verdicts;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      RunOutcome r = read_run_outcome(jobs[i].dir, rcs[i], base.failure.threshold);
      r.values = {sweep_value_text(vals[i])};
      fmt::print("    {} = {}: {}\n", o.param, r.values[0], r.verdict_words());
      done[r.values[0]] = {vals[i], r};
      verdicts.push_back(r.sign());
    }
    return verdicts;
  };
  auto outcome = [&](double v) -> const RunOutcome& { return done.at(sweep_value_text(v)).second; };
  while (!bis.finished()) {
    if (!bis.history().empty() && pool_stop_signal()) {
      bis.stop();
      break;
    }
    const int narrowed = bis.narrowed();
    bis.record(evaluate(bis.needed()));
    if (bis.narrowed() > narrowed) fmt::print("  bracket [{}, {}]\n", sweep_value_text(bis.lo()), sweep_value_text(bis.hi()));
  }
  const double lo = bis.lo(), hi = bis.hi();
  std::string note;
  if (!bis.bracketed()) {
    note = fmt::format("no bracket: at {} = {}: {}; at {} = {}: {} (need contained at --lo and failed at --hi)", o.param,
                       sweep_value_text(lo), outcome(lo).verdict_words(), o.param, sweep_value_text(hi),
                       outcome(hi).verdict_words());
  } else if (const auto p = bis.undecided()) {
    const RunOutcome& r = outcome(*p);
    note = fmt::format("{} = {}: {} (status {}, exit {}): stopped; the bracket is the last one found", o.param,
                       sweep_value_text(*p), r.verdict_words(), r.status, r.exit_status);
  }
  const bool converged = bis.converged(), monotone = bis.monotone();
  json j;
  j["param"] = o.param;
  j["method"] = "bisection";
  j["case"] = fs::absolute(o.case_path).string();
  j["overrides"] = o.sets;
  j["tol"] = o.tol;
  j["converged"] = converged;
  const double crit = 0.5 * (lo + hi);
  j["critical_value"] = converged ? json(crit) : json(nullptr);
  j["failure_rule"] = base.failure.rule == FailureDef::Rule::LossRate ? "loss_rate" : "escaped_fraction";
  // by the loss-rate rule the critical value is the first-loss speed; the lowest value run at
  // which gross loss came is a bound on the gross-loss speed (a bisection of it is a second search)
  j["first_loss_speed"] = converged && base.failure.rule == FailureDef::Rule::LossRate ? json(crit) : json(nullptr);
  {
    double g = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [text, run] : done)
      if (std::isfinite(run.second.verdict.gross_loss_time) && (!std::isfinite(g) || run.first < g)) g = run.first;
    j["gross_loss_speed_at_most"] = std::isfinite(g) ? json(g) : json(nullptr);
  }
  if (done.count(sweep_value_text(lo)) && done.count(sweep_value_text(hi)))
    j["bracket"] = json::array({critical_run_json(done.at(sweep_value_text(lo)).second, lo),
                                critical_run_json(done.at(sweep_value_text(hi)).second, hi)});
  const double past = speed_past_boom(base, o.param, crit);
  const double fr = densimetric_froude(base, past);
  j["froude"] = converged && std::isfinite(fr) ? json(fr) : json(nullptr);
  j["froude_speed"] = past;
  case_keys(j, base);
  j["monotone"] = monotone;
  if (!note.empty()) j["note"] = note;
  json runs = json::array();
  std::vector<std::pair<double, RunOutcome>> all;
  for (const auto& [t, vr] : done) all.push_back(vr);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [v, r] : all) runs.push_back(critical_run_json(r, v));
  j["runs"] = runs;
  try {
    write_file_atomic(o.out + "/critical.json", j.dump(2) + "\n");
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: file error: {}\n", e.what());
    return 4;
  }
  if (converged)
    fmt::print("boomsph critical: {} = {} (contained at {}, failed at {}), densimetric Froude number {:.3g} -> {}/critical.json\n",
               o.param, sweep_value_text(crit), sweep_value_text(lo), sweep_value_text(hi), fr, o.out);
  else
    fmt::print("boomsph critical: not found: {} -> {}/critical.json\n", note.empty() ? "bracket not narrowed" : note, o.out);
  if (pool_stop_signal()) return 128 + pool_stop_signal();
  return converged ? 0 : 1;
}

}  // namespace

void add_sweep_subcommands(CLI::App& app, int& threads) {
  auto& s = g_sweep;
  g_sweep_cmd = app.add_subcommand(
      "sweep",
      "Run a case over a grid of values, N at a time (or over MPI ranks under mpirun); writes sweep.csv and envelope.png");
  g_sweep_cmd->add_option("case", s.case_path, "Case file")->required()->check(CLI::ExistingFile);
  g_sweep_cmd->add_option("--vary", s.vary, "A key and its values: key=v1,v2,... or key=lo:hi:step (repeatable)")
      ->required();
  g_sweep_cmd->add_option("--set", s.sets, "Override a value in every run: section.key=value");
  g_sweep_cmd->add_option("--jobs", s.jobs, "Runs at once (per MPI rank; default: one per core, 1 under mpirun)")
      ->check(CLI::Range(1, 1024));
  g_sweep_cmd->add_option("--out,-o", s.out, "Output folder (runs/, sweep.csv, envelope.png)")->required();
  g_sweep_cmd->add_flag("--force", s.force,
                        "Run every point afresh (default: keep finished runs, resume stopped ones from checkpoints)");
  g_sweep_cmd->add_option("--threads", threads, "OpenMP threads per run (default: the cores shared among the runs)")
      ->check(CLI::Range(1, 1024));
  g_sweep_cmd->footer(
      "Example: boomsph sweep cases/paper/fig5-u07.toml --vary boom.speed=0.3:0.7:0.1 --vary boom.skirt_angle=-30,0,30 "
      "--jobs 2 --out sweep-u07\nUnder MPI: mpirun -np K boomsph sweep ... (rank 0 hands out the runs and writes the "
      "table; DIR must be on a file system every rank sees).");
  auto& c = g_crit;
  g_crit_cmd = app.add_subcommand(
      "critical", "Find the value of one key (e.g. boom.speed) at which the boom starts to fail: by bisection, or in one "
                  "run whose speed rises or (a current flume) steps up");
  g_crit_cmd->add_option("case", c.case_path, "Case file")->required()->check(CLI::ExistingFile);
  g_crit_cmd->add_option("--param", c.param, "The key to vary (e.g. boom.speed; with --method ramp: boom.speed or current.speed; with --method "
                         "stepped: current.speed)")
      ->required();
  g_crit_cmd->add_option("--method", c.method,
                         "bisection (default): runs at constant values, narrowing a bracket; ramp: one run whose speed "
                         "rises at --ramp once the boom has met the oil, the answer the speed at which it fails; "
                         "stepped: one current-flume run whose speed steps by --step from --lo to --hi, each held "
                         "--hold s (ASTM F2084), the answers the first-loss and gross-loss speeds")
      ->check(CLI::IsMember({"bisection", "ramp", "stepped"}));
  g_crit_cmd->add_option("--lo", c.lo,
                         "Bisection: a value at which the boom contains the oil; ramp, stepped: the speed to start at (default 0.1)");
  g_crit_cmd->add_option("--hi", c.hi,
                         "Bisection: a value at which it fails; ramp: the run ends when the speed reaches it; stepped: the last "
                         "step, held like the others (default 1.5)");
  g_crit_cmd->add_option("--ramp", c.ramp, "With --method ramp: how fast the speed rises, m/s per second (default 0.01)");
  g_crit_cmd->add_option("--step", c.step,
                         fmt::format("With --method stepped: the speed step, m/s (default {}, about 0.1 knot)", kDefaultSpeedStep));
  g_crit_cmd->add_option("--hold", c.hold,
                         fmt::format("With --method stepped: how long each speed is held, s (default {})", kDefaultStepHold));
  g_crit_cmd->add_option("--settle", c.settle,
                         "With --method stepped: the time the slick settles at --lo once the boom has met the oil (in "
                         "the current flume: the first step), before the first hold, s (default: one --hold)");
  g_crit_cmd->add_option("--tol", c.tol, "Bisection: stop when the bracket is this narrow (default 0.02)");
  g_crit_cmd->add_option("--set", c.sets, "Override a value in every run: section.key=value");
  g_crit_cmd->add_option("--jobs", c.jobs, "Runs at once: that many points inside the bracket per round (default 1)")
      ->check(CLI::Range(1, 1024));
  g_crit_cmd->add_option("--out,-o", c.out, "Output folder (runs/, critical.json; stepped: stepped.png)")->required();
  g_crit_cmd->add_flag("--force", c.force, "Rerun every point (default: reuse finished runs)");
  g_crit_cmd->add_option("--threads", threads, "OpenMP threads per run")->check(CLI::Range(1, 1024));
  g_crit_cmd->footer(
      "Example: boomsph critical cases/paper/fig4-light.toml --param boom.speed --lo 0.1 --hi 1.0 --tol 0.02 --out crit-light\n"
      "         boomsph critical cases/current/light.toml --param current.speed --method ramp --ramp 0.01 --out crit-current\n"
      "         boomsph critical cases/current/light.toml --param current.speed --method stepped --lo 0.4 --hi 0.7 --step 0.05 "
      "--hold 16 --settle 20 --out stepped-light\n"
      "Writes DIR/critical.json: param, critical_value, bracket (the last contained and the first failed value with their "
      "runs), froude (U/sqrt(g D (1 - rho_oil/rho_water)), D the skirt tip's depth). An unstable run (exit 3) counts as "
      "failed when more than failure.threshold of the oil had escaped, else it has no verdict and the bisection stops. "
      "With --method ramp: critical_value is the speed when the boom failed (the run's summary.json failure_speed), with "
      "method, ramp, lo, hi and failure_time; --tol and --jobs are not used. "
      "With --method stepped (a boom held in a current flume, --param current.speed; a towed boom's course is too short): "
      "first_loss_speed and gross_loss_speed, the lowest steps whose net loss rate (m^2/s per metre, over the last half "
      "of the hold) reaches failure.first_loss_rate and failure.gross_loss_rate, their Froude numbers, and steps (speed, "
      "tow_force, loss_rate, head_thickness, face_thickness, contained_volume, modes, gauges: each [[gauges]] mean), up to gross loss (the run goes on "
      "to --hi; the steps above gross loss are left out after it); the slick is not topped up, so contained_volume falls "
      "as it loses oil; DIR/stepped.png plots the loss rate and the tow force against the speed. See "
      "docs/critical-speed.md.");
}

int run_sweep_subcommands(int threads) {
  if (g_sweep_cmd && *g_sweep_cmd) return cmd_sweep(g_sweep, threads);
  if (g_crit_cmd && *g_crit_cmd) {
    CriticalOpts o = g_crit;
    o.lo_given = g_crit_cmd->count("--lo") > 0;
    o.hi_given = g_crit_cmd->count("--hi") > 0;
    o.settle_given = g_crit_cmd->count("--settle") > 0;
    if (o.method == "ramp" || o.method == "stepped") {
      if (!o.lo_given) o.lo = 0.1;
      if (!o.hi_given) o.hi = 1.5;
    }
    return cmd_critical(o, threads);
  }
  return -1;
}

}  // namespace boomsph

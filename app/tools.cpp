// `boomsph paper` and `boomsph bench`.
#include "tools.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/output.hpp"
#include "post/paper.hpp"
#include "post/report.hpp"
#include "run.hpp"
#include "flume/simulation.hpp"
#include "post/sweep.hpp"
#include "pool.hpp"
#include "progress.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

namespace {

// The two case sets (docs/model.md §6): the paper's literal model and the consistent one.
std::string model_words(const std::string& model) {
  return model == "consistent" ? "the consistent model (docs/model.md §6.2)" : "the paper's literal model (docs/model.md §6.1)";
}

int cmd_paper(const std::string& out, const std::string& model, std::string cases_dir, const std::vector<std::string>& sets,
              int jobs, const std::vector<std::string>& only, bool force, int threads_opt) {
  if (cases_dir.empty()) cases_dir = std::string(BOOMSPH_SOURCE_DIR) + "/cases/" + model;
  if (!fs::exists(cases_dir)) {
    fmt::print(stderr, "boomsph: error: {}: the case folder of {} is missing (use --cases DIR)\n", cases_dir,
               model_words(model));
    return 2;
  }
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (const auto& name : only)
    if (std::none_of(paper_runs().begin(), paper_runs().end(), [&](const PaperRun& r) { return r.name == name; })) {
      std::string names;
      for (const auto& r : paper_runs()) {
        if (!names.empty()) names += ", ";
        names += r.name;
      }
      fmt::print(stderr, "boomsph: error: --only {}: no such paper run (the runs: {})\n", name, names);
      return 2;
    }
  std::vector<const PaperRun*> todo;
  for (const auto& r : paper_runs())
    if (only.empty() || std::find(only.begin(), only.end(), r.name) != only.end()) todo.push_back(&r);
  const std::vector<const PaperRun*> requested = todo;
  // load each case first: a bad --set fails before anything runs
  // failure.threshold, for reading a run that did not finish, and boom.x_end, for the words about the tow
  std::map<std::string, double> threshold, x_end;
  std::vector<Case> cases;
  for (const auto* r : todo) {
    try {
      const Case c = load_case(cases_dir + "/" + r->name + ".toml", sets);
      threshold[r->name] = c.failure.threshold;
      x_end[r->name] = c.boom.x_end;
      cases.push_back(c);
    } catch (const CaseError& e) {
      fmt::print(stderr, "boomsph: error: {}\n", e.what());
      return 2;
    }
  }
  fs::create_directories(out);  // only once every case loads: bad input leaves nothing behind
  const int threads = threads_opt > 0 ? threads_opt : threads_per_job(jobs);
  fmt::print("boomsph paper: {} runs of {}, {} at a time, {} thread(s) each, into {}\n", todo.size(), model_words(model),
             jobs, threads, out);
  std::vector<PoolJob> pool;
  for (const auto* r : todo)
    pool.push_back({r->name, cases_dir + "/" + r->name + ".toml", sets, out + "/" + r->name, out + "/" + r->name + ".log"});
  // how long it will take: each case's particles and steps, at the speed of a few steps of the
  // first one to run
  std::vector<RunEstimate> est;
  std::vector<bool> kept;
  std::vector<double> done_until;
  const Case* first = nullptr;
  for (std::size_t i = 0; i < pool.size(); ++i) {
    try {
      est.push_back(estimate_run(cases[i]));
    } catch (const std::exception&) {
      est.emplace_back();  // the run will say what is wrong
    }
    const JobState js = job_state(pool[i], force);
    kept.push_back(js == JobState::Finished || js == JobState::Unstable);
    done_until.push_back(js == JobState::Stopped ? run_simulated_time(pool[i].dir) : 0.0);
    if (!kept.back() && !first) first = &cases[i];
  }
  const double speed = first ? measure_speed(*first, threads) : 0.0;
  const PoolEstimate pe = estimate_pool(est, kept, done_until, jobs, threads, speed);
  fmt::print("boomsph paper: it will take {}\n", pe.words);
  std::vector<Progress::Job> progress_jobs;
  for (std::size_t i = 0; i < pool.size(); ++i)
    progress_jobs.push_back({pool[i].name, pool[i].dir, est[i].simulated, pe.walls[i]});
  Progress progress("boomsph paper", progress_jobs, jobs);
  std::map<std::string, int> status;
  const std::vector<int> rcs = run_all(pool, jobs, threads, force, &progress);
  for (std::size_t i = 0; i < todo.size(); ++i) status[todo[i]->name] = rcs[i];
  // the tables
  json pj = json::array();
  // the folder as the user knows it: cases/paper or cases/consistent in the source tree, else the path given
  const std::string folder = fs::path(cases_dir).lexically_normal() ==
                                     fs::path(std::string(BOOMSPH_SOURCE_DIR) + "/cases/" + model).lexically_normal()
                                 ? "cases/" + model
                                 : cases_dir;
  std::string md = "# The paper's eight runs: Yang & Liu (2013) beside boomsph\n\n";
  md += fmt::format("Model: {}, the case files of {}.\n\n", model_words(model), folder);
  md += paper_table_header();
  std::vector<PaperRunInfo> infos;
  for (const auto* r : requested) {
    // the same reading of a run folder as sweep and critical: a run stopped by a signal (its summary
    // says "interrupted") has no result, and a finished one in which the oil never reached the
    // boom has no verdict
    const int rc = status.count(r->name) ? status[r->name] : -1;
    const RunOutcome o = read_run_outcome(out + "/" + r->name, rc, threshold[r->name], x_end[r->name]);
    PaperRow row = paper_row(*r, o);
    row.json["exit_status"] = rc;
    md += row.markdown;
    pj.push_back(row.json);
    infos.push_back(row.info);
  }
  md += "\nSettings: ";
  md += sets.empty() ? fmt::format("those of {}", folder) : fmt::format("{} with --set {}", folder, fmt::join(sets, " --set "));
  md += ". A run is judged by its failure.rule (the table's last column; docs/model.md §4). By \"loss_rate\" (the\n"
        "default) it fails at first loss: the net oil volume crossing the boom's trailing plane, a mean over\n"
        "failure.window (1 s), stays above failure.first_loss_rate (0.002 m²/s per metre) for a whole window. By\n"
        "\"escaped_fraction\" it fails when more than failure.threshold (5%) of the released oil escapes after the\n"
        "initial transient. A run in which the oil never reached the boom has no verdict.\n";
  md += "Where boomsph differs from the paper, docs/paper.md discusses why.\n";
  write_file_atomic(out + "/paper.md", md);
  write_file_atomic(out + "/paper.json", json{{"model", model}, {"cases", folder}, {"runs", pj}, {"overrides", sets}}.dump(2) + "\n");
  try {
    write_paper_index(out, infos, model_words(model));
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: warning: index.html not written: {}\n", e.what());
  }
  fmt::print("{}", md);
  for (const auto& [n, rc] : status)
    if (rc != 0) return 1;
  return 0;
}

int cmd_bench(const std::string& case_path, const std::vector<std::string>& sets, long steps, long warmup,
              int threads, const std::string& out) {
  try {
    if (threads > 0) omp_set_num_threads(threads);
    const Case c = load_case(case_path, sets);
    Simulation sim(c);
    for (long i = 0; i < warmup; ++i) sim.step();
    const StepTimes t0 = sim.times();
    const long builds0 = sim.list_builds();
    double pairs = 0;
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < steps; ++i) {
      sim.step();
      pairs += static_cast<double>(sim.pairs_last_step());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const StepTimes& t1 = sim.times();
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    const double peak = static_cast<double>(ru.ru_maxrss) * 1024.0;
    const double nf = static_cast<double>(sim.fluid_count());
    json j;
    j["case"] = c.name;
    j["particles"] = sim.particles().size();
    j["fluid_particles"] = sim.fluid_count();
    j["steps"] = steps;
    j["threads"] = threads > 0 ? threads : omp_get_max_threads();
    j["wall_seconds"] = wall;
    j["fluid_particle_steps_per_second"] = nf * static_cast<double>(steps) / wall;
    j["pairs_per_second"] = pairs / wall;
    j["phase_seconds"] = {{"neighbour_search", t1.neighbour - t0.neighbour},
                          {"interactions", t1.interaction - t0.interaction},
                          {"integration", t1.integration - t0.integration},
                          {"bodies", t1.bodies - t0.bodies},
                          {"output", t1.output - t0.output}};
    j["peak_bytes_per_particle"] = peak / static_cast<double>(sim.particles().size());
    j["array_bytes_per_particle"] = static_cast<double>(sim.bytes()) / static_cast<double>(sim.particles().size());
    j["simulated_time"] = sim.time();
    j["list_builds"] = sim.list_builds() - builds0;  // neighbour-list rebuilds in the timed steps
    j["threads_at_end"] = sim.system().threads.threads();  // fewer than "threads" when cores were busy
    j["version"] = version();
    const std::string path = out.empty() ? std::string("bench.json") : out;
    write_file_atomic(path, j.dump(2) + "\n");
    fmt::print("{}: {} particles ({} fluid), {} steps on {} threads in {:.3f} s: {:.4g} fluid-particle-steps/s, "
               "{:.4g} pairs/s, peak {:.0f} bytes/particle -> {}\n",
               c.name, sim.particles().size(), sim.fluid_count(), steps,
               sim.system().threads.threads() == j["threads"].get<int>()
                   ? fmt::format("{}", j["threads"].get<int>())
                   : fmt::format("{} (at the end {}: the cores were busy)", j["threads"].get<int>(), sim.system().threads.threads()),
               wall,
               j["fluid_particle_steps_per_second"].get<double>(), pairs / wall, j["peak_bytes_per_particle"].get<double>(),
               path);
    return 0;
  } catch (const CaseError& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 2;
  } catch (const InstabilityError& e) {
    fmt::print(stderr, "boomsph: the run went unstable: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: error: {}\n", e.what());
    return 4;
  }
}

struct Opts {
  std::string paper_out, paper_model = "paper", paper_cases;  // paper_cases empty: cases/<paper_model>
  std::vector<std::string> paper_sets, paper_only;
  int paper_jobs = 0;
  bool paper_force = false;
  std::string bench_case, bench_out;
  std::vector<std::string> bench_sets;
  long bench_steps = 200, bench_warmup = 20;
};
Opts g_opts;
CLI::App* g_paper = nullptr;
CLI::App* g_bench = nullptr;

}  // namespace

void add_tool_subcommands(CLI::App& app, int& threads) {
  auto& o = g_opts;
  g_paper = app.add_subcommand("paper", "Run the paper's eight cases (Figures 4-7) and compare with the paper");
  g_paper->add_option("--out,-o", o.paper_out, "Output folder (one subfolder per run, paper.md, paper.json)")->required();
  g_paper->add_option("--set", o.paper_sets, "Override a value in every case: section.key=value");
  g_paper->add_option("--jobs", o.paper_jobs, "Runs at once (default: one per core)");
  g_paper->add_option("--only", o.paper_only, "Run only these (e.g. fig5-u07)");
  g_paper->add_option("--model", o.paper_model,
                      "paper: the paper's literal model (cases/paper); consistent: the interface terms that pass the "
                      "oil-drift and two-layer tests (cases/consistent); docs/model.md §6")
      ->check(CLI::IsMember({"paper", "consistent"}));
  g_paper->add_option("--cases", o.paper_cases, "Folder holding the eight case files (default: the --model's folder)");
  g_paper->add_option("--threads", threads, "OpenMP threads per run (default: the cores shared among the runs)")
      ->check(CLI::Range(1, 1024));
  g_paper->add_flag("--force", o.paper_force,
                    "Run every case afresh (default: keep runs that finished with the same settings, resume stopped ones)");
  g_bench = app.add_subcommand("bench", "Time a case for S steps after a warm-up; writes bench.json");
  g_bench->add_option("case", o.bench_case, "Case file")->required();
  g_bench->add_option("--steps", o.bench_steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  g_bench->add_option("--warmup", o.bench_warmup, "Untimed steps first")->check(CLI::Range(0L, 100000000L));
  g_bench->add_option("--set", o.bench_sets, "Override a case value: section.key=value");
  g_bench->add_option("--output,-o", o.bench_out, "Where to write bench.json (default: ./bench.json)");
  g_bench->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  add_sweep_subcommands(app, threads);
}

int run_tool_subcommands(CLI::App&, int threads) {
  auto& o = g_opts;
  if (g_paper && *g_paper) return cmd_paper(o.paper_out, o.paper_model, o.paper_cases, o.paper_sets, o.paper_jobs, o.paper_only, o.paper_force, threads);
  if (g_bench && *g_bench) return cmd_bench(o.bench_case, o.bench_sets, o.bench_steps, o.bench_warmup, threads, o.bench_out);
  const int rc = run_sweep_subcommands(threads);
  return rc >= 0 ? rc : 2;
}

}  // namespace boomsph

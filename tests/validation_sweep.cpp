// `boomsph sweep` and `boomsph critical` on a tiny flume (dx = 0.2 m, 3 s, a short skirt that fails by
// splash-over at high speed): the grid, sweep.csv, the envelope, keep-and-resume, an unstable run as
// a row, the bisection, and the same sweep under mpirun -np 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

std::string src(const std::string& rel) { return tu::source(rel); }
std::string tmp(const std::string& n) { return tu::scratch("boomsph-sweep-", n); }
using tu::slurp;
/// Run a command line; its standard output and error go to `log`. Returns the exit status.
int sh(const std::string& cmd, const std::string& log) {
  const int rc = std::system(("export OMP_WAIT_POLICY=passive; " + cmd + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}
int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

const std::string kCase = src("cases/paper/fig4-light.toml");
// The inlet pours its 0.4 m² per metre (0.5 m/s for 0.8 s, as much as 0.2 m/s for 2 s) before the
// boom, towed at up to 1.5 m/s from x0 = 10, reaches its zone (a boom that reaches the inlet while
// it pours is refused). By t = 3 s the oil splashes over the float at 1.5 m/s; at 1.0 m/s (skirt 10°)
// it is held.
const std::string kTiny = " --set resolution.dx=0.2 --set time.end=3 --set output.pictures=[] --set output.snapshots=false "
                          "--set boom.x0=10 --set boom.skirt_length=0.2 --set failure.transient=0.5 "
                          "--set inlet.duration=0.8 --set inlet.speed=0.5";
const std::vector<std::string> kTinySets = {"resolution.dx=0.2", "time.end=3", "output.pictures=[]", "output.snapshots=false",
                                            "boom.x0=10", "boom.skirt_length=0.2", "failure.transient=0.5",
                                            "inlet.duration=0.8", "inlet.speed=0.5"};

using Table = std::vector<std::map<std::string, std::string>>;
Table read_table(const std::string& path) {
  Table t;
  std::ifstream in(path);
  std::string line, f;
  std::vector<std::string> head;
  if (!std::getline(in, line)) return t;
  std::stringstream hs(line);
  while (std::getline(hs, f, ',')) head.push_back(f);
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ss(line);
    for (const auto& h : head) {
      if (!std::getline(ss, f, ',')) f.clear();
      row[h] = f;
    }
    t.push_back(row);
  }
  return t;
}

}  // namespace

TEST(Sweep, GridTableEnvelopeKeepAndResume) {
  const std::string d = tmp("grid"), log = d + ".log";
  // one point of the grid stopped early, as by SIGTERM, with exactly the settings the sweep gives it
  std::string stopped = std::string(BOOMSPH_EXE) + " --threads 1 run " + kCase + " --out " + d +
                        "/runs/boom.speed_1.5__boom.skirt_angle_0 --no-progress --stop-after-steps 40";
  for (const auto& s : kTinySets) stopped += " --set " + s;
  stopped += " --set boom.speed=1.5 --set boom.skirt_angle=0";
  // its standard error where the sweep keeps a run's: the resumed part adds to it
  const std::string run_log = d + "/runs/boom.speed_1.5__boom.skirt_angle_0.log";
  fs::create_directories(d + "/runs");
  ASSERT_EQ(sh(stopped, run_log), 143);
  ASSERT_EQ(count(slurp(run_log), "stopped by signal 15"), 1) << slurp(run_log);
  const std::string sweep = std::string(BOOMSPH_EXE) + " --threads 1 sweep " + kCase +
                            " --vary boom.speed=1.0,1.5 --vary boom.skirt_angle=0:10:10 --jobs 2 --out " + d + kTiny;
  ASSERT_EQ(sh(sweep, log), 0) << slurp(log);
  EXPECT_EQ(count(slurp(run_log), "stopped by signal 15"), 1) << "the resumed run replaced its log: " << slurp(run_log);
  const std::string out1 = slurp(log);
  EXPECT_EQ(count(out1, "boom.speed_1.5__boom.skirt_angle_0: resuming from its checkpoint"), 1) << out1;
  const Table t = read_table(d + "/sweep.csv");
  ASSERT_EQ(t.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> grid = {{"1.0", "0"}, {"1.0", "10"}, {"1.5", "0"}, {"1.5", "10"}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(t[i].at("boom.speed"), grid[i].first);
    EXPECT_EQ(t[i].at("boom.skirt_angle"), grid[i].second);
    EXPECT_EQ(t[i].at("status"), "finished");
    const double ef = std::stod(t[i].at("escaped_fraction"));
    EXPECT_GE(ef, 0.0);
    EXPECT_LE(ef, 1.0);
    EXPECT_GT(std::stod(t[i].at("wall_seconds")), 0.0);
    // the table agrees with the run's own summary
    std::ifstream sj(d + "/runs/" + t[i].at("run") + "/summary.json");
    const auto s = nlohmann::json::parse(sj);
    EXPECT_EQ(t[i].at("failed"), s["failed"].get<bool>() ? "true" : "false");
    EXPECT_NEAR(ef, s["oil_escaped_fraction"].get<double>(), 1e-6);
    // time.end = 3 s stops every run 2.75-4.1 m into its 7-m tow
    EXPECT_EQ(t[i].at("tow_complete"), "false");
    EXPECT_EQ(s["tow_complete"], false);
  }
  // the fast short-skirted boom loses oil over the float, the slow one keeps it (at skirt 10°)
  EXPECT_EQ(t[3].at("failed"), "true");
  EXPECT_NE(t[3].at("failure_modes"), "");
  EXPECT_EQ(t[1].at("failed"), "false");
  const std::string png = slurp(d + "/envelope.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // again: every run is kept, the table is the same
  const std::string csv1 = slurp(d + "/sweep.csv");
  ASSERT_EQ(sh(sweep, log), 0);
  EXPECT_EQ(count(slurp(log), "already finished with these settings: kept"), 4) << slurp(log);
  EXPECT_EQ(slurp(d + "/sweep.csv"), csv1);
  fs::remove_all(d);
  fs::remove(log);
}

TEST(Sweep, UnstableRunIsARow) {
  // a time-step floor above the CFL step: the run stops unstable (exit 3) at once
  const std::string d = tmp("unstable"), log = d + ".log";
  const std::string sweep = std::string(BOOMSPH_EXE) + " --threads 1 sweep " + kCase +
                            " --vary time.dt_min=1e-9,0.01 --jobs 2 --out " + d + kTiny + " --set time.end=0.2";
  ASSERT_EQ(sh(sweep, log), 0) << slurp(log);
  const Table t = read_table(d + "/sweep.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].at("status"), "finished");
  EXPECT_EQ(t[0].at("exit_status"), "0");
  EXPECT_EQ(t[1].at("status"), "unstable");
  EXPECT_EQ(t[1].at("exit_status"), "3");
  EXPECT_EQ(t[1].at("failed"), "false");  // no oil had escaped
  EXPECT_NE(t[1].at("wall_seconds"), "");  // timed by the sweep: the run wrote no summary
  // kept on a rerun: it would only go unstable again
  ASSERT_EQ(sh(sweep, log), 0);
  EXPECT_EQ(count(slurp(log), "already unstable with these settings: kept"), 1) << slurp(log);
  // a bad key fails before anything runs
  EXPECT_EQ(sh(std::string(BOOMSPH_EXE) + " sweep " + kCase + " --vary boom.nonsense=1,2 --out " + d + "-bad", log), 2);
  EXPECT_FALSE(fs::exists(d + "-bad"));
  EXPECT_EQ(sh(std::string(BOOMSPH_EXE) + " sweep " + kCase + " --vary boom.speed=1:0:1 --out " + d + "-bad", log), 2);
  fs::remove_all(d);
  fs::remove(log);
}

TEST(Sweep, SigtermStopsTheRunsWithCheckpoints) {
  const std::string d = tmp("stop"), log = d + ".log";
  const std::string sweep = std::string(BOOMSPH_EXE) + " --threads 1 sweep " + kCase +
                            " --vary boom.speed=1.0,1.5 --jobs 1 --out " + d + kTiny + " --set time.end=20";
  // the sweep itself gets SIGTERM (long before its first run could end): its running child checkpoints, the run not started is reported
  const int rc = sh("(" + sweep + " & p=$!; sleep 2; kill -TERM $p; wait $p)", log);
  EXPECT_EQ(rc, 143) << slurp(log);
  const Table t = read_table(d + "/sweep.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].at("status"), "interrupted");
  EXPECT_EQ(t[1].at("status"), "interrupted");
  EXPECT_TRUE(fs::exists(d + "/runs/boom.speed_1.0/checkpoint.bin"));
  EXPECT_FALSE(fs::exists(d + "/runs/boom.speed_1.5"));
  fs::remove_all(d);
  fs::remove(log);
}

// A paper run stopped by SIGTERM leaves a summary with status "interrupted" and no verdict: the
// paper's table says it did not finish rather than reading its "failed": false as contained.
TEST(Sweep, PaperTableSaysAStoppedRunDidNotFinish) {
  const std::string d = tmp("paper-stop"), log = d + ".log";
  const std::string paper = std::string(BOOMSPH_EXE) + " paper --only fig6-plus30 --jobs 1 --threads 1 --out " + d +
                            " --set resolution.dx=0.2 --set time.end=20 --set output.pictures=[] --set output.snapshots=false";
  const int rc = sh("(" + paper + " & p=$!; sleep 2; kill -TERM $p; wait $p)", log);
  EXPECT_NE(rc, 0) << slurp(log);
  EXPECT_NE(slurp(d + "/fig6-plus30/summary.json").find("\"interrupted\""), std::string::npos);
  const std::string md = slurp(d + "/paper.md");
  const auto cells = tu::md_cells(tu::md_row_with(md, "fig6-plus30"));
  ASSERT_EQ(cells.size(), 10u) << md;
  EXPECT_EQ(cells[9], "loss_rate");  // the rule it would have been judged by (run.json)
  EXPECT_EQ(cells[2], "fails (planing)");
  EXPECT_EQ(cells[7], "n/a") << md;
  const auto pj = nlohmann::json::parse(slurp(d + "/paper.json"));
  ASSERT_EQ(pj["runs"].size(), 1u);
  const auto& run = pj["runs"][0];
  EXPECT_EQ(run["status"], "interrupted");
  EXPECT_EQ(run["verdict"], "no_verdict");
  EXPECT_FALSE(run.contains("failed"));  // no verdict read into it
  // paper.md's cell says what paper.json's words say (their first letter in upper case)
  std::string words = run["verdict_words"].get<std::string>();
  ASSERT_FALSE(words.empty());
  words[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(words[0])));
  EXPECT_EQ(cells[3].rfind(words, 0), 0u) << cells[3];
  EXPECT_NE(cells[3].find("status interrupted"), std::string::npos) << cells[3];
  fs::remove_all(d);
  fs::remove(log);
}

TEST(Sweep, CriticalSpeedByBisection) {
  const std::string d = tmp("critical"), log = d + ".log";
  const std::string cmd = std::string(BOOMSPH_EXE) + " --threads 1 critical " + kCase +
                          " --param boom.speed --lo 1.0 --hi 1.5 --tol 0.3 --jobs 2 --out " + d + kTiny;
  ASSERT_EQ(sh(cmd, log), 0) << slurp(log);
  std::ifstream in(d + "/critical.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["param"], "boom.speed");
  EXPECT_TRUE(j["converged"].get<bool>());
  const auto& b = j["bracket"];
  ASSERT_EQ(b.size(), 2u);
  const double lo = b[0]["value"].get<double>(), hi = b[1]["value"].get<double>(), crit = j["critical_value"].get<double>();
  EXPECT_EQ(b[0]["verdict"], "contained");
  EXPECT_EQ(b[1]["verdict"], "failed");
  EXPECT_GE(lo, 1.0);
  EXPECT_LE(hi, 1.5);
  EXPECT_LE(hi - lo, 0.3 + 1e-9);
  EXPECT_GT(crit, lo);
  EXPECT_LT(crit, hi);
  EXPECT_TRUE(fs::exists(d + "/" + b[0]["run"].get<std::string>() + "/summary.json"));
  EXPECT_TRUE(fs::exists(d + "/" + b[1]["run"].get<std::string>() + "/summary.json"));
  // U / sqrt(g D (1 - rho_oil / rho_water)), D the skirt tip's depth at rest: the physical boom
  // (B/W = 4) floats its 0.4 m float 0.4 / 4 deep, and the 0.2 m skirt hangs at 10°
  const double D = 0.4 / 4 + 0.2 * std::cos(10.0 * M_PI / 180.0);
  EXPECT_NEAR(j["froude"].get<double>(), crit / std::sqrt(9.81 * D * (1 - 850.0 / 1000.0)), 1e-9);
  // again: every finished run is reused, nothing runs, the same answer
  ASSERT_EQ(sh(cmd, log), 0) << slurp(log);
  const std::string again = slurp(log);
  EXPECT_EQ(count(again, "already finished with these settings: kept"), static_cast<int>(j["runs"].size())) << again;
  EXPECT_EQ(count(again, " finished\n"), 0) << again;
  std::ifstream in2(d + "/critical.json");
  const auto j2 = nlohmann::json::parse(in2);
  EXPECT_EQ(j2["critical_value"], j["critical_value"]);
  EXPECT_EQ(j2["runs"], j["runs"]);
  fs::remove_all(d);
  fs::remove(log);
}

// --method ramp on the tiny flume: one run whose tow speed rises at 0.5 m/s per second from 0.5 m/s
// once the boom has met the oil; the speed follows the ramp, failure_speed is the speed at the
// failure time, critical.json has the keys; a --hi below it is "held up to" it, not converged.
TEST(Sweep, CriticalSpeedByRamp) {
  const std::string d = tmp("critical-ramp"), log = d + ".log";
  const std::string cmd = std::string(BOOMSPH_EXE) + " --threads 1 critical " + kCase +
                          " --param boom.speed --method ramp --lo 0.5 --hi 2.5 --ramp 0.5 --out " + d + kTiny;
  ASSERT_EQ(sh(cmd, log), 0) << slurp(log);
  // it said how long it would take before it started, as an estimate
  EXPECT_NE(slurp(log).find("boomsph critical: it will take at most about "), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("(an estimate: 1 run(s) of about "), std::string::npos) << slurp(log);
  std::ifstream in(d + "/critical.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["param"], "boom.speed");
  EXPECT_EQ(j["method"], "ramp");
  EXPECT_DOUBLE_EQ(j["ramp"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["lo"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["hi"].get<double>(), 2.5);
  ASSERT_TRUE(j["converged"].get<bool>()) << j.dump(2);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["verdict"], "failed");
  const std::string run = d + "/" + j["runs"][0]["run"].get<std::string>();
  std::ifstream sj(run + "/summary.json");
  const auto s = nlohmann::json::parse(sj);
  const double t_rise = s["speed_rise_start"].get<double>(), t_fail = s["failure_time"].get<double>();
  EXPECT_GT(t_rise, 0.5) << "the rise starts when the boom meets the oil, after the start-up";
  EXPECT_GT(t_fail, t_rise);
  // the tow: 0.5 t / 0.5 during boom.ramp = 0.5 s, 0.5 m/s until the boom meets the oil, then the ramp
  const auto speed = [&](double t) { return std::min(2.5, std::min(1.0, t / 0.5) * 0.5 + 0.5 * std::max(0.0, t - t_rise)); };
  EXPECT_NEAR(s["failure_speed"].get<double>(), speed(t_fail), 1e-12);
  EXPECT_DOUBLE_EQ(j["critical_value"].get<double>(), s["failure_speed"].get<double>());
  EXPECT_NEAR(j["failure_time"].get<double>(), t_fail, 1e-12);
  EXPECT_EQ(s["failed"], true);
  EXPECT_NEAR(s["simulated_time"].get<double>(), t_fail, 1e-12) << "failure.end_run ends the run at the failure";
  // D at rest: the physical boom (B/W = 4) floats its 0.4 m float 0.4 / 4 deep, the 0.2 m skirt at 10°
  const double D = 0.4 / 4 + 0.2 * std::cos(10.0 * M_PI / 180.0);
  EXPECT_NEAR(j["froude"].get<double>(), j["critical_value"].get<double>() / std::sqrt(9.81 * D * (1 - 850.0 / 1000.0)), 1e-9);
  // the speed column and the boom's position follow the ramp
  const Table t = read_table(run + "/timeseries.csv");
  ASSERT_GT(t.size(), 10u);
  double x_prev = 10.0, t_prev = 0.0;
  for (const auto& r : t) {
    const double tt = std::stod(r.at("t")), v = std::stod(r.at("boom_speed")), x = std::stod(r.at("boom_x"));
    EXPECT_NEAR(v, speed(tt), 1e-8) << "t = " << tt;
    if (tt > t_prev) {  // the mean speed over the interval, by the trapezoid rule (exact to O(dt^2) at the kinks)
      EXPECT_NEAR((x_prev - x) / (tt - t_prev), 0.5 * (speed(tt) + speed(t_prev)), 0.02) << "t = " << tt;
    }
    x_prev = x, t_prev = tt;
  }
  // a --hi the boom does not fail below: held up to it, no critical value, exit 1
  const std::string held = std::string(BOOMSPH_EXE) + " --threads 1 critical " + kCase +
                           " --param boom.speed --method ramp --lo 0.5 --hi 0.6 --ramp 0.5 --out " + d + "-held" + kTiny;
  ASSERT_EQ(sh(held, log), 1) << slurp(log);
  std::ifstream in2(d + "-held/critical.json");
  const auto h = nlohmann::json::parse(in2);
  EXPECT_FALSE(h["converged"].get<bool>());
  EXPECT_TRUE(h["critical_value"].is_null());
  EXPECT_NE(h["note"].get<std::string>().find("held up to boom.speed = 0.6"), std::string::npos) << h["note"];
  // --method ramp raises a speed: another key is refused
  EXPECT_EQ(sh(std::string(BOOMSPH_EXE) + " critical " + kCase + " --param boom.skirt_angle --method ramp --out " + d +
                   "-bad" + kTiny, log), 2);
  fs::remove_all(d);
  fs::remove_all(d + "-held");
  fs::remove(log);
}

// A run whose tow speed rises, stopped after the rise has started and resumed, ends bit-identical
// to an uninterrupted one (the boom's checkpoint keeps when the rise started).
TEST(Sweep, RisingTowResumesBitIdentical) {
  const std::string whole = tmp("rise-whole"), parts = tmp("rise-parts"), log = whole + ".log";
  std::string run = std::string(BOOMSPH_EXE) + " --threads 1 run " + kCase + " --no-progress --set boom.speed=0.5 "
                    "--set boom.speed_ramp=0.5 --set boom.speed_max=2.5 --set failure.end_run=true";
  for (const auto& s : kTinySets) run += " --set " + s;
  run += " --set time.end=6";
  ASSERT_EQ(sh(run + " --out " + whole, log), 0) << slurp(log);
  // the boom meets the oil at about t = 3.79 s (step 5390) and fails at step 7213
  ASSERT_EQ(sh(run + " --out " + parts + " --stop-after-steps 6000", log), 143) << slurp(log);
  {
    std::ifstream in(parts + "/summary.json");
    const auto s = nlohmann::json::parse(in);
    ASSERT_TRUE(s["speed_rise_start"].is_number()) << "the stop should come after the rise has started";
  }
  ASSERT_EQ(sh(std::string(BOOMSPH_EXE) + " --threads 2 resume " + parts + " --no-progress", log), 0) << slurp(log);
  EXPECT_EQ(slurp(whole + "/timeseries.csv"), slurp(parts + "/timeseries.csv"));
  std::ifstream a(whole + "/summary.json"), b(parts + "/summary.json");
  const auto sa = nlohmann::json::parse(a), sb = nlohmann::json::parse(b);
  for (const char* k : {"failure_speed", "failure_time", "speed_rise_start", "steps", "boom_x", "boom_y"})
    EXPECT_EQ(sa[k], sb[k]) << k;
  fs::remove_all(whole);
  fs::remove_all(parts);
  fs::remove(log);
}

TEST(Sweep, UnderMpirun) {
#if !BOOMSPH_HAVE_MPI
  GTEST_SKIP() << "boomsph was built without MPI (install libopenmpi-dev and reconfigure)";
#else
  const std::string d = tmp("mpi"), log = d + ".log";
  const std::string cmd = "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(BOOMSPH_EXE) +
                          " --threads 1 sweep " + kCase + " --vary boom.speed=1.0,1.5 --out " + d + kTiny;
  ASSERT_EQ(sh(cmd, log), 0) << slurp(log);
  const std::string out = slurp(log);
  // rank 0 hands out the two runs: each rank takes one
  EXPECT_EQ(count(out, "[rank 0] boom.speed_"), 1) << out;
  EXPECT_EQ(count(out, "[rank 1] boom.speed_"), 1) << out;
  EXPECT_EQ(count(out, "boomsph sweep: 2 runs:"), 1) << out;  // one table, from rank 0
  const Table t = read_table(d + "/sweep.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].at("status"), "finished");
  EXPECT_EQ(t[1].at("status"), "finished");
  EXPECT_EQ(t[0].at("failed"), "false");
  EXPECT_EQ(t[1].at("failed"), "true");
  fs::remove_all(d);
  fs::remove(log);
#endif
}

// Whole runs of the command: determinism across thread counts, checkpoint/resume bit for bit,
// outputs readable and consistent.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/output.hpp"
#include "post/report.hpp"
#include "post/sweep.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return tu::source(rel); }
std::string tmp(const std::string& n) { return tu::scratch("boomsph-run-", n); }
int sh(const std::string& args) {
  const int rc = std::system((std::string(BOOMSPH_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}
using tu::slurp;
/// The same, with its standard output and error in `log`.
int sh_log(const std::string& args, const std::string& log) {
  const int rc = std::system((std::string(BOOMSPH_EXE) + " " + args + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}
// A small flume run with every moving part: flap, inlet, absorber, towed heaving boom.
const std::string kFlume = " --no-progress --set resolution.dx=0.15 --set time.end=0.4 --set time.output_interval=0.1 "
                           "--set boom.x0=12.0 --set output.pictures=[]";

std::string last_snapshot(const std::string& dir) {
  const auto entries = boomsph::read_pvd(dir + "/snapshots.pvd");
  return entries.empty() ? std::string() : slurp(dir + "/" + entries.back().second);
}
}  // namespace

TEST(Run, SameBitsWithOneAndTwoThreads) {
  const std::string a = tmp("t1"), b = tmp("t2");
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + a + " --threads 1" + kFlume), 0);
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + b + " --threads 2" + kFlume), 0);
  const std::string sa = last_snapshot(a), sb = last_snapshot(b);
  ASSERT_FALSE(sa.empty());
  EXPECT_TRUE(sa == sb) << "final snapshots differ between 1 and 2 threads";
  EXPECT_EQ(slurp(a + "/timeseries.csv"), slurp(b + "/timeseries.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Run, SameBitsOnARerun) {
  const std::string a = tmp("r1"), b = tmp("r2");
  ASSERT_EQ(sh("run " + src("cases/validation/hydrostatic.toml") + " --out " + a +
               " --no-progress --set resolution.dx=0.05 --set time.end=0.05"), 0);
  ASSERT_EQ(sh("run " + src("cases/validation/hydrostatic.toml") + " --out " + b +
               " --no-progress --set resolution.dx=0.05 --set time.end=0.05"), 0);
  EXPECT_TRUE(last_snapshot(a) == last_snapshot(b));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Run, StopAndResumeIsBitIdentical) {
  const std::string whole = tmp("whole"), parts = tmp("parts");
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + whole + kFlume), 0);
  // stopped as if by SIGTERM: exit 143 and a checkpoint
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + parts + kFlume + " --stop-after-steps 150"), 143);
  ASSERT_TRUE(fs::exists(parts + "/checkpoint.bin"));
  // stopped again during the resumed part, then resumed to the end
  ASSERT_EQ(sh("resume " + parts + " --no-progress --stop-after-steps 200"), 143);
  ASSERT_EQ(sh("resume " + parts + " --no-progress"), 0);
  const std::string a = last_snapshot(whole), b = last_snapshot(parts);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "resumed run differs from the uninterrupted one";
  EXPECT_EQ(slurp(whole + "/timeseries.csv"), slurp(parts + "/timeseries.csv"));
  EXPECT_EQ(slurp(whole + "/snapshots.pvd"), slurp(parts + "/snapshots.pvd"));
  fs::remove_all(whole);
  fs::remove_all(parts);
}

// A finished run continued to a later time (`resume --end`, a longer tow) ends bit-identical to a
// run made that long from the start; the longer time.end is recorded in run.json's overrides;
// an --end that is not after the run's time is refused (exit 2) and leaves the run as it was.
TEST(Run, ResumeToALaterEndIsBitIdentical) {
  const std::string whole = tmp("end-whole"), part = tmp("end-part");
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + whole + kFlume), 0);  // to t = 0.4 s
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-waves.toml") + " --out " + part + kFlume + " --set time.end=0.2"), 0);
  ASSERT_NE(slurp(whole + "/timeseries.csv"), slurp(part + "/timeseries.csv"));
  const std::string csv_before = slurp(part + "/timeseries.csv");
  EXPECT_EQ(sh("resume " + part + " --no-progress --end 0.2"), 2) << "an --end that is not after the run's time";
  EXPECT_EQ(sh("resume " + part + " --no-progress --end 0.1"), 2);
  EXPECT_EQ(slurp(part + "/timeseries.csv"), csv_before) << "a refused --end changed the run";
  EXPECT_EQ(sh("resume " + part + " --no-progress --end 0.4"), 0);
  const std::string a = last_snapshot(whole);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == last_snapshot(part)) << "the continued run differs from the longer one";
  EXPECT_EQ(slurp(whole + "/timeseries.csv"), slurp(part + "/timeseries.csv"));
  EXPECT_EQ(slurp(whole + "/snapshots.pvd"), slurp(part + "/snapshots.pvd"));
  const std::string rj = slurp(part + "/run.json");
  EXPECT_NE(rj.find("\"time.end=0.4\""), std::string::npos) << rj;
  EXPECT_EQ(rj.find("\"time.end=0.2\""), std::string::npos) << "the earlier time.end is replaced: " << rj;
  auto line_of = [](const std::string& text, const std::string& key) {
    const auto at = text.find("\"" + key + "\"");
    return at == std::string::npos ? std::string("(none)") : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_EQ(line_of(slurp(part + "/summary.json"), "simulated_time"), line_of(slurp(whole + "/summary.json"), "simulated_time"));
  EXPECT_EQ(line_of(slurp(part + "/summary.json"), "steps"), line_of(slurp(whole + "/summary.json"), "steps"));
  // and a resume without --end now finds it finished
  EXPECT_EQ(sh("resume " + part + " --no-progress"), 0);
  fs::remove_all(whole);
  fs::remove_all(part);
}

// A run that time.end stops before the boom reaches boom.x_end says so (summary.json's
// tow_complete false and a line after the verdict); one whose boom reaches x_end does not.
TEST(Run, SaysWhenTheTowIsNotComplete) {
  const std::string cut = tmp("tow-cut"), whole = tmp("tow-whole");
  auto run = [](const std::string& args, const std::string& log) {
    const int rc = std::system((std::string(BOOMSPH_EXE) + " " + args + " > '" + log + "' 2>&1").c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
  };
  // x0 = 12 m, 0.7 m/s after a 0.5-s ramp: about 0.11 m of tow by t = 0.4 s
  ASSERT_EQ(run("run " + src("cases/paper/fig4-light.toml") + " --out " + cut + kFlume, cut + ".log"), 0);
  ASSERT_EQ(run("run " + src("cases/paper/fig4-light.toml") + " --out " + whole + kFlume + " --set boom.x_end=11.95",
                whole + ".log"), 0);
  const std::string log_cut = slurp(cut + ".log"), log_whole = slurp(whole + ".log");
  // the line after the verdict is the tow's words of the verdict summary.json records, and names
  // what ended the run and how to continue it
  const auto v_cut = boomsph::read_run_verdict(cut), v_whole = boomsph::read_run_verdict(whole);
  ASSERT_TRUE(v_cut && v_whole);
  EXPECT_EQ(v_cut->tow_complete, 0);
  EXPECT_EQ(v_whole->tow_complete, 1);
  ASSERT_NE(boomsph::tow_words(*v_cut), "");
  EXPECT_NE(log_cut.find("\n  " + boomsph::tow_words(*v_cut) + "; time.end = 0.4 s ended it"), std::string::npos)
      << log_cut;
  EXPECT_NE(log_cut.find("boomsph resume " + cut + " --end T"), std::string::npos) << log_cut;
  EXPECT_EQ(log_whole.find("the tow is not complete"), std::string::npos) << log_whole;
  EXPECT_EQ(nlohmann::json::parse(slurp(cut + "/summary.json"))["tow_complete"], false);
  EXPECT_EQ(nlohmann::json::parse(slurp(whole + "/summary.json"))["tow_complete"], true);
  fs::remove_all(cut);
  fs::remove_all(whole);
  fs::remove(cut + ".log");
  fs::remove(whole + ".log");
}

// The Verlet scheme (time.scheme = "verlet", the speed benchmark's): the same bits with 1 and 2
// threads, and a run stopped twice and resumed ends bit-identical to an uninterrupted one (its
// checkpoint holds the second time level).
TEST(Run, VerletSchemeSameBitsAndResume) {
  const std::string sets = " --no-progress --set resolution.dx=0.05 --set time.end=0.1 --set time.output_interval=0.05 --set time.scheme=verlet"
                           " --set domain.min=[-0.3,-0.3] --set domain.max=[4.3,3.0]";
  const std::string c = src("cases/bench/dambreak-2d.toml");
  const std::string a = tmp("v1"), b = tmp("v2"), parts = tmp("vparts");
  ASSERT_EQ(sh("run " + c + " --out " + a + " --threads 1" + sets), 0);
  ASSERT_EQ(sh("run " + c + " --out " + b + " --threads 2" + sets), 0);
  const std::string sa = last_snapshot(a);
  ASSERT_FALSE(sa.empty());
  EXPECT_TRUE(sa == last_snapshot(b)) << "final snapshots differ between 1 and 2 threads";
  ASSERT_EQ(sh("run " + c + " --out " + parts + sets + " --stop-after-steps 117"), 143);
  ASSERT_EQ(sh("resume " + parts + " --no-progress --stop-after-steps 95"), 143);
  ASSERT_EQ(sh("resume " + parts + " --no-progress"), 0);
  EXPECT_TRUE(sa == last_snapshot(parts)) << "resumed run differs from the uninterrupted one";
  EXPECT_EQ(slurp(a + "/timeseries.csv"), slurp(parts + "/timeseries.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(parts);
}

TEST(Run, OutputsAreConsistent) {
  const std::string d = tmp("out");
  ASSERT_EQ(sh("run " + src("cases/paper/fig4-light.toml") + " --out " + d + kFlume), 0);
  for (const char* f : {"summary.json", "timeseries.csv", "snapshots.pvd", "case.toml", "run.json", "checkpoint.bin"})
    EXPECT_TRUE(fs::exists(d + "/" + f)) << f;
  const auto entries = boomsph::read_pvd(d + "/snapshots.pvd");
  ASSERT_EQ(entries.size(), 5u);  // t = 0, 0.1, 0.2, 0.3, 0.4
  std::ifstream csv(d + "/timeseries.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 5);
  const auto s = boomsph::read_vtu(d + "/" + entries.back().second);
  for (const char* f : {"rho", "p", "velx", "vely", "phase", "mass", "id", "kind"}) EXPECT_TRUE(s.scalars.count(f)) << f;
  // oil mass is conserved to round-off while the inlet creates oil
  {
    std::ifstream in(d + "/timeseries.csv");
    std::string head, row;
    std::getline(in, head);
    int col = 0, k = 0;
    for (std::size_t p = 0; p < head.size(); ++p)
      if (head[p] == ',') ++k;
      else if (head.compare(p, 14, "oil_mass_error") == 0) col = k;
    ASSERT_GT(col, 0);
    while (std::getline(in, row)) {
      std::stringstream ss(row);
      std::string f;
      for (int i = 0; i <= col; ++i) std::getline(ss, f, ',');
      EXPECT_LT(std::stod(f), 1e-12) << row;
    }
  }
  const std::string summary = slurp(d + "/summary.json");
  for (const char* k : {"\"particles\"", "\"fluid_particles\"", "\"steps\"", "\"simulated_time\"", "\"wall_seconds\"",
                        "\"particle_steps_per_second\"", "\"threads\"", "\"version\"", "\"case\"", "\"oil_released\"",
                        "\"oil_escaped_fraction\"", "\"failed\"", "\"failure_mode\"", "\"failure_time\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
  fs::remove_all(d);
}

// A boom three times heavier than the water its design draft displaces cannot float: it sinks,
// the run reports failure by submergence (from when its top went under), and ends normally when
// the boom reaches the flume bottom, instead of being pushed through it.
TEST(Run, SinkingBoomFailsBySubmergence) {
  const std::string d = tmp("sink");
  const std::string sets = " --no-progress --set resolution.dx=0.15 --set time.end=8 --set time.output_interval=0.1"
                           " --set boom.speed=0 --set boom.mass=600 --set output.pictures=[] --set output.snapshots=false";
  ASSERT_EQ(sh("run " + src("cases/paper/fig7-calm.toml") + " --out " + d + sets), 0);
  const std::string summary = slurp(d + "/summary.json");
  auto value = [&](const std::string& key) {
    const auto p = summary.find("\"" + key + "\"");
    return p == std::string::npos ? std::string() : summary.substr(p + key.size() + 4, 12);
  };
  EXPECT_EQ(value("failed").substr(0, 4), "true");
  EXPECT_EQ(value("boom_submerged").substr(0, 4), "true");
  EXPECT_EQ(value("boom_lost").substr(0, 4), "true");
  EXPECT_NE(summary.find("\"submergence\""), std::string::npos) << summary;
  const double t_end = std::stod(value("simulated_time")), t_sub = std::stod(value("submergence_time"));
  EXPECT_LT(t_end, 8.0);      // ended at the bottom, not at time.end
  EXPECT_LT(t_sub, t_end);    // under water before it reached the bottom
  fs::remove_all(d);
}

TEST(Run, MeasureInterpolatesSnapshots) {
  const std::string d = tmp("measure");
  ASSERT_EQ(sh("run " + src("cases/validation/hydrostatic.toml") + " --out " + d +
               " --no-progress --set resolution.dx=0.05 --set time.end=0.02 --set time.output_interval=0.01"), 0);
  ASSERT_EQ(sh("measure " + d + " --points \"0.5,0.5;0.25,0.25\" --fields p,vel,rho --output " + d + "/m.csv"), 0);
  std::ifstream in(d + "/m.csv");
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,p,velx,vely,rho");
  std::getline(in, row);  // t = 0 at (0.5, 0.5): hydrostatic pressure about rho g 0.5
  const auto c1 = row.find(',', row.find(',', row.find(',') + 1) + 1);
  const double p = std::stod(row.substr(c1 + 1));
  EXPECT_NEAR(p, 1000 * 9.81 * 0.5, 0.03 * 4905);
  EXPECT_NE(sh("measure " + d + " --points \"nonsense\""), 0);
  fs::remove_all(d);
}

TEST(Run, PaperCommandWritesItsTables) {
  const std::string d = tmp("paper"), log = d + ".log";
  ASSERT_EQ(sh_log("paper --out " + d + " --only fig5-u03 --only fig6-plus30 --jobs 2 --threads 2 --set resolution.dx=0.25 "
                   "--set time.end=0.2 --set output.pictures=[]", log), 0);
  // before it starts, how long it will take, as an estimate
  EXPECT_NE(slurp(log).find("boomsph paper: it will take about "), std::string::npos) << slurp(log);
  EXPECT_NE(slurp(log).find("(an estimate: 2 run(s) of about "), std::string::npos) << slurp(log);
  // --threads sets each run's OpenMP threads (the default would share the cores among the 2 runs)
  EXPECT_NE(slurp(d + "/fig5-u03/summary.json").find("\"threads\": 2"), std::string::npos);
  for (const char* f : {"paper.md", "paper.json", "index.html", "fig5-u03/summary.json", "fig6-plus30/report.html"})
    EXPECT_TRUE(fs::exists(d + "/" + f)) << f;
  const std::string md = slurp(d + "/paper.md");
  // the paper's outcome, ours (a 0.2 s run: the boom has not met the oil) and no failure time
  const auto cells = tu::md_cells(tu::md_row_with(md, "fig5-u03"));
  ASSERT_EQ(cells.size(), 10u) << md;
  EXPECT_EQ(cells[9], "loss_rate");  // the rule the verdict is by: the default
  EXPECT_EQ(cells[0], "5 left");
  EXPECT_EQ(cells[2], "contained");
  const auto v = boomsph::read_run_verdict(d + "/fig5-u03");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->kind, boomsph::VerdictKind::NoVerdict);
  EXPECT_EQ(cells[3], boomsph::verdict_sentences(*v));
  EXPECT_EQ(cells[4], "—");
  EXPECT_EQ(cells[7], "no verdict");
  EXPECT_NE(md.find("| boomsph | failed at t (s) |"), std::string::npos) << md;
  EXPECT_NE(md.find("fig6-plus30"), std::string::npos);
  // run again with the same settings: the finished runs are kept, not run again
  const auto before = fs::last_write_time(d + "/fig5-u03/summary.json");
  ASSERT_EQ(sh_log("paper --out " + d + " --only fig5-u03 --jobs 1 --set resolution.dx=0.25 --set time.end=0.2 "
                   "--set output.pictures=[]", log), 0);
  EXPECT_EQ(fs::last_write_time(d + "/fig5-u03/summary.json"), before);
  EXPECT_NE(slurp(log).find("it will take no time: nothing to run (every run is kept)"), std::string::npos) << slurp(log);
  // a bad --set stops before anything runs
  EXPECT_EQ(sh("paper --out " + d + "-bad --only fig5-u03 --set boom.speed=abc"), 2);
  EXPECT_FALSE(fs::exists(d + "-bad"));
  // so does a run name that is not one of the eight
  EXPECT_EQ(sh("paper --out " + d + "-bad --only fig9-u07"), 2);
  EXPECT_FALSE(fs::exists(d + "-bad"));
  fs::remove_all(d);
  fs::remove(log);
}

// `boomsph paper --model consistent` runs cases/consistent/ (docs/model.md §6.2) and its tables say
// so. Run again into the same folder with the paper's model, the consistent run is not taken for
// the paper's (its case file differs): as for other settings, the folder is not overwritten
// without --force, and with it the paper's case runs.
TEST(Run, PaperCommandRunsTheConsistentModel) {
  const std::string d = tmp("paper-consistent");
  const std::string sets = " --only fig5-u03 --jobs 1 --threads 2 --set resolution.dx=0.25 --set time.end=0.2 --set output.pictures=[]";
  ASSERT_EQ(sh("paper --out " + d + " --model consistent" + sets), 0);
  EXPECT_EQ(slurp(d + "/fig5-u03/case.toml"), slurp(src("cases/consistent/fig5-u03.toml")));
  EXPECT_NE(slurp(d + "/paper.md").find("Model: the consistent model (docs/model.md §6.2), the case files of cases/consistent."),
            std::string::npos)
      << slurp(d + "/paper.md");
  EXPECT_NE(slurp(d + "/paper.md").find("Settings: cases/consistent with --set resolution.dx=0.25"), std::string::npos);
  auto pj = nlohmann::json::parse(slurp(d + "/paper.json"));
  EXPECT_EQ(pj.value("model", ""), "consistent");
  EXPECT_EQ(pj.value("cases", ""), "cases/consistent");
  EXPECT_NE(slurp(d + "/index.html").find("with the consistent model"), std::string::npos);
  EXPECT_EQ(sh("paper --out " + d + sets), 1);  // --model paper is the default
  EXPECT_EQ(slurp(d + "/fig5-u03/case.toml"), slurp(src("cases/consistent/fig5-u03.toml")));
  ASSERT_EQ(sh("paper --out " + d + sets + " --force"), 0);
  EXPECT_EQ(slurp(d + "/fig5-u03/case.toml"), slurp(src("cases/paper/fig5-u03.toml")));
  EXPECT_NE(slurp(d + "/paper.md").find("Model: the paper's literal model (docs/model.md §6.1), the case files of cases/paper."),
            std::string::npos);
  pj = nlohmann::json::parse(slurp(d + "/paper.json"));
  EXPECT_EQ(pj.value("model", ""), "paper");
  // a model that is not one of the two is refused before anything runs
  EXPECT_EQ(sh("paper --out " + d + "-bad --model literal"), 2);
  EXPECT_FALSE(fs::exists(d + "-bad"));
  fs::remove_all(d);
}

TEST(Run, UnstableRunStopsWithExit3AndNamesTheParticle) {
  const std::string d = tmp("unstable");
  // a sound speed far too low for the dam break: the density leaves its band within a few steps
  const std::string cmd = std::string(BOOMSPH_EXE) + " run " + src("cases/validation/dambreak.toml") + " --out " + d +
                          " --no-progress --set physics.sound_speed=0.3 --set time.end=0.3 2> " + d + ".err";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  const std::string err = slurp(d + ".err");
  EXPECT_NE(err.find("step "), std::string::npos) << err;
  EXPECT_NE(err.find("particle "), std::string::npos) << err;
  EXPECT_NE(err.find("Likely cause"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(d + "/snapshots.pvd"));  // the last good outputs stay
  fs::remove_all(d);
  fs::remove(d + ".err");
}

TEST(Run, KilledRunResumesFromItsLastCheckpoint) {
  const std::string whole = tmp("kwhole"), killed = tmp("killed");
  // long enough (0.8 s simulated) that the run is still going a moment after its first checkpoint
  const std::string args = kFlume + " --set output.checkpoint_interval=0.05 --set time.end=0.8";
  ASSERT_EQ(sh("run " + src("cases/paper/fig5-u03.toml") + " --out " + whole + args), 0);
  // start, wait for a checkpoint, then SIGKILL (no handler runs)
  const std::string cmd = std::string(BOOMSPH_EXE) + " run " + src("cases/paper/fig5-u03.toml") + " --out " + killed +
                          args + " > /dev/null 2>&1 & echo $!";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  long pid = 0;
  ASSERT_EQ(std::fscanf(p, "%ld", &pid), 1);
  ::pclose(p);
  for (int i = 0; i < 3000 && !fs::exists(killed + "/checkpoint.bin"); ++i) ::usleep(10000);
  ::usleep(100000);
  ::kill(static_cast<pid_t>(pid), SIGKILL);
  for (int i = 0; i < 100 && ::kill(static_cast<pid_t>(pid), 0) == 0; ++i) ::usleep(50000);
  ASSERT_TRUE(fs::exists(killed + "/checkpoint.bin"));
  if (fs::exists(killed + "/summary.json")) GTEST_SKIP() << "the run finished before it was killed";
  // no half-written file: every snapshot listed in the .pvd reads back
  for (const auto& [t, f] : boomsph::read_pvd(killed + "/snapshots.pvd")) EXPECT_NO_THROW(boomsph::read_vtu(killed + "/" + f));
  ASSERT_EQ(sh("resume " + killed + " --no-progress"), 0);
  EXPECT_TRUE(last_snapshot(whole) == last_snapshot(killed));
  EXPECT_EQ(slurp(whole + "/timeseries.csv"), slurp(killed + "/timeseries.csv"));
  fs::remove_all(whole);
  fs::remove_all(killed);
}

namespace {

// A 3-m flume at dx = 0.1 m: a slick on the water and a boom towed from x0 toward boom.x_end.
std::string verdict_case(double slick_x, double x0, double x_end, double t_end, const std::string& more = "") {
  return "[case]\nname = \"verdict\"\n[resolution]\ndx = 0.1\n"
         "[[phases]]\nname = \"water\"\nrho0 = 1000.0\nnu = 1.0e-6\n"
         "[[phases]]\nname = \"oil\"\nrho0 = 850.0\nnu = 3.32e-6\n"
         "[time]\nend = " + std::to_string(t_end) + "\noutput_interval = 0.1\n"
         "[output]\npictures = []\nsnapshots = false\n"
         "[flume]\nlength = 3.0\ndepth = 0.6\nwall_height = 1.0\n"
         "[[slick]]\nphase = \"oil\"\nmin = [" + std::to_string(slick_x) + ", 0.6]\nmax = [" +
         std::to_string(slick_x + 0.5) + ", 0.7]\n"
         "[boom]\nx0 = " + std::to_string(x0) + "\nspeed = 0.5\nx_end = " + std::to_string(x_end) +
         "\nfloat_width = 0.3\nfloat_height = 0.2\nskirt_length = 0.2\n" + more;
}

// The verdict the outputs of the run in `dir` give, each parsed, checked against the others;
// `log` is the command's standard output. Returns summary.json's verdict.
std::string one_verdict_everywhere(const std::string& dir, const std::string& log) {
  const auto s = nlohmann::json::parse(slurp(dir + "/summary.json"));
  const std::string kind = s.at("verdict").get<std::string>();
  // the command's last lines: "boomsph: finished at t = … s (… steps, … s): <verdict>" and, when
  // the tow is not complete, "  <the tow's words>; <what ended it and how to continue it>"
  std::string words, tow;
  {
    std::stringstream ss(log);
    std::string line;
    while (std::getline(ss, line)) {
      if (line.rfind("boomsph: finished at t = ", 0) == 0) words = line.substr(line.find("): ") + 3);
      if (line.rfind("  the tow is not complete", 0) == 0) tow = line.substr(2, line.find("; ") - 2);
    }
  }
  EXPECT_FALSE(words.empty()) << log;
  const std::string said = words.rfind("the boom failed", 0) == 0 ? "failed"
                           : words.rfind("the boom held", 0) == 0 ? "held"
                           : words.rfind("no verdict", 0) == 0    ? "no_verdict"
                                                                  : "?";
  EXPECT_EQ(said, kind) << words;
  // the same words as those summary.json's data give
  const auto v = boomsph::read_run_verdict(dir);
  EXPECT_TRUE(v.has_value());
  if (!v) return kind;
  EXPECT_EQ(words, boomsph::verdict_words(*v));
  EXPECT_EQ(boomsph::verdict_key(v->kind), kind);
  EXPECT_EQ(tow.empty(), s.at("tow_complete") != false) << log;
  EXPECT_EQ(tow, boomsph::tow_words(*v));
  // report.html's banner
  const std::string html = slurp(dir + "/report.html");
  const auto at = html.find("<section class=\"verdict");
  EXPECT_NE(at, std::string::npos);
  const auto end = html.find("</section>", at);
  EXPECT_EQ(tu::attribute(html, at, "data-verdict"), kind);
  EXPECT_EQ(tu::attribute(html, at, "class"),
            kind == "failed" ? "verdict failed" : kind == "held" ? "verdict held" : "verdict none");
  EXPECT_EQ(tu::element_text(html, at, "<p class=\"verdict-line\"", "p", end), boomsph::as_sentence(words));
  EXPECT_EQ(tu::element_text(html, at, "<p class=\"tow\"", "p", end),
            tow.empty() ? std::string("(none)") : boomsph::as_sentence(tow));
  // sweep.csv's row and critical.json's entry for the run
  boomsph::RunOutcome o = boomsph::read_run_outcome(dir, 0, v->threshold, v->boom_x_end);
  o.values = {"0.5"};
  std::stringstream csv(boomsph::sweep_csv({{"boom.speed", {"0.5"}}}, {o}));
  std::string head, row;
  std::getline(csv, head), std::getline(csv, row);
  const auto h = tu::csv_fields(head), r = tu::csv_fields(row);
  std::map<std::string, std::string> col;
  for (std::size_t i = 0; i < h.size() && i < r.size(); ++i) col[h[i]] = r[i];
  EXPECT_EQ(col["verdict"], kind);
  EXPECT_EQ(col["verdict_words"], words);
  EXPECT_EQ(col["failed"], kind == "failed" ? "true" : "false");
  EXPECT_EQ(col["tow_complete"], s.at("tow_complete").get<bool>() ? "true" : "false");
  const auto cj = boomsph::critical_run_json(o, 0.5);
  EXPECT_EQ(cj["run_verdict"], kind);
  EXPECT_EQ(cj["verdict_words"], words);
  EXPECT_EQ(cj["tow_complete"], s.at("tow_complete"));
  EXPECT_EQ(cj["failure_time"], s.at("failure_time"));
  return kind;
}

}  // namespace

// Two short runs of a towed boom: in the first the oil is far ahead and time.end comes first (no
// verdict, the tow not complete); in the second the slick starts behind the boom, over the
// float (failed at once by splash-over under the escaped fraction's rule: no oil crosses the
// trailing plane, so the loss rate would give no verdict), and the boom reaches boom.x_end. The command's last
// lines, summary.json, report.html, sweep.csv's row and critical.json's entry say the same.
TEST(Run, VerdictIsTheSameInEveryOutput) {
  const std::string d = tmp("verdict");
  fs::create_directories(d);
  auto run = [&](const std::string& name, const std::string& case_text) {
    tu::put(d + "/" + name + ".toml", case_text);
    const std::string cmd = std::string(BOOMSPH_EXE) + " --threads 1 run " + d + "/" + name + ".toml --out " + d + "/" +
                            name + " --no-progress > " + d + "/" + name + ".log 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(d + "/" + name + ".log");
    return slurp(d + "/" + name + ".log");
  };
  const std::string far = run("far", verdict_case(0.3, 2.5, 0.5, 0.3));
  EXPECT_EQ(one_verdict_everywhere(d + "/far", far), "no_verdict");
  EXPECT_EQ(nlohmann::json::parse(slurp(d + "/far/summary.json"))["tow_complete"], false);
  const std::string behind = run("behind", verdict_case(2.4, 2.0, 1.95, 2.0, "[failure]\nrule = \"escaped_fraction\"\n"));
  EXPECT_EQ(one_verdict_everywhere(d + "/behind", behind), "failed");
  EXPECT_EQ(nlohmann::json::parse(slurp(d + "/behind/summary.json"))["tow_complete"], true);
  fs::remove_all(d);
}

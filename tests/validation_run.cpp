// Whole runs of the command: determinism across thread counts, checkpoint/resume bit for bit,
// outputs readable and consistent.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "boomsph/output.hpp"

namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return std::string(BOOMSPH_SOURCE_DIR) + "/" + rel; }
std::string tmp(const std::string& n) {
  const auto d = fs::temp_directory_path() / ("boomsph-run-" + n + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d.string();
}
int sh(const std::string& args) {
  const int rc = std::system((std::string(BOOMSPH_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// A small flume run with every moving part: flap, inlet, absorber, towed heaving boom.
const std::string kFlume = " --no-progress --set resolution.dx=0.15 --set time.end=0.4 --set time.output_interval=0.1 "
                           "--set boom.x0=9.0 --set output.pictures=[]";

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
  const std::string summary = slurp(d + "/summary.json");
  for (const char* k : {"\"particles\"", "\"fluid_particles\"", "\"steps\"", "\"simulated_time\"", "\"wall_seconds\"",
                        "\"particle_steps_per_second\"", "\"threads\"", "\"version\"", "\"case\"", "\"oil_released\"",
                        "\"oil_escaped_fraction\"", "\"failed\"", "\"failure_mode\"", "\"failure_time\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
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

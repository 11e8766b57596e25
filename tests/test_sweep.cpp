// Sweeps: --vary parsing, the grid, run outcomes, sweep.csv, the envelope picture, draft and Froude number.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/files.hpp"
#include "post/sweep.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace boomsph;

namespace {

using tu::TempDir;

using tu::put;
using tu::slurp;

}  // namespace

TEST(Sweep, VaryList) {
  const VaryKey k = parse_vary("boom.speed=0.3, 0.5,0.7");
  EXPECT_EQ(k.key, "boom.speed");
  EXPECT_EQ(k.values, (std::vector<std::string>{"0.3", "0.5", "0.7"}));
}

TEST(Sweep, VaryRangeIncludesTheEnd) {
  // 0.1 + 2 * 0.1 is 0.30000000000000004: the end is still in, written as 0.3
  EXPECT_EQ(parse_vary("boom.speed=0.1:0.3:0.1").values, (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(parse_vary("boom.skirt_angle=-30:30:30").values, (std::vector<std::string>{"-30", "0", "30"}));
  EXPECT_EQ(parse_vary("boom.speed=0.2:0.5:0.2").values, (std::vector<std::string>{"0.2", "0.4"}));
  EXPECT_EQ(parse_vary("a.b=1:1:1").values, (std::vector<std::string>{"1"}));
}

TEST(Sweep, VaryRejectsNonsense) {
  for (const char* bad : {"boom.speed", "=1,2", "speed=1,2", "boom.speed=", "boom.speed=1,,2", "boom.speed=1:0:0.1",
                          "boom.speed=0:1:0", "boom.speed=0:1:-1", "boom.speed=a:1:0.1", "boom.speed=0:1",
                          "boom.speed=0:1e9:1e-3"})
    EXPECT_THROW(parse_vary(bad), CaseError) << bad;
}

TEST(Sweep, GridLastKeyFastest) {
  const auto g = sweep_grid({{"a.x", {"1", "2"}}, {"b.y", {"p", "q", "r"}}});
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0], (std::vector<std::string>{"1", "p"}));
  EXPECT_EQ(g[2], (std::vector<std::string>{"1", "r"}));
  EXPECT_EQ(g[3], (std::vector<std::string>{"2", "p"}));
  EXPECT_TRUE(sweep_grid({}).empty());
}

TEST(Sweep, RunNamesAreSafeAndDistinct) {
  EXPECT_EQ(sweep_run_name({"boom.speed", "boom.skirt_angle"}, {"0.5", "-10"}), "boom.speed_0.5__boom.skirt_angle_-10");
  EXPECT_EQ(sweep_run_name({"output.pictures"}, {"[1, 2]"}), "output.pictures_-1--2-");
  EXPECT_NE(sweep_run_name({"a.b"}, {"1"}), sweep_run_name({"a.b"}, {"10"}));
}

TEST(Sweep, FinishedRunOutcome) {
  TempDir t("sweep-out");
  put(t.path + "/r/summary.json",
      R"({"status":"finished","oil_escaped_fraction":0.12,"failed":true,"failure_mode":["drainage","entrainment"],
          "failure_time":7.5,"wall_seconds":42.0,"transient_end":3.0,"tow_complete":false})");
  const RunOutcome o = read_run_outcome(t.path + "/r", 0, 0.05);
  EXPECT_EQ(o.verdict.tow_complete, 0);
  put(t.path + "/whole/summary.json", R"({"status":"finished","oil_escaped_fraction":0,"tow_complete":true})");
  EXPECT_EQ(read_run_outcome(t.path + "/whole", 0, 0.05).verdict.tow_complete, 1);
  put(t.path + "/old/summary.json", R"({"status":"finished","oil_escaped_fraction":0})");  // before the key
  EXPECT_EQ(read_run_outcome(t.path + "/old", 0, 0.05).verdict.tow_complete, -1);
  EXPECT_EQ(o.status, "finished");
  EXPECT_DOUBLE_EQ(o.verdict.escaped_fraction, 0.12);
  EXPECT_TRUE(o.failed());
  EXPECT_EQ(o.sign(), 1);
  EXPECT_EQ(o.verdict.modes.size(), 2u);
  EXPECT_DOUBLE_EQ(o.wall_seconds, 42.0);
  EXPECT_DOUBLE_EQ(o.verdict.failure_time, 7.5);
}

TEST(Sweep, NoVerdictWhereTheOilNeverReachedTheBoom) {
  TempDir t("sweep-contact");
  put(t.path + "/far/summary.json",
      R"({"status":"finished","oil_escaped_fraction":0,"failed":false,"failure_mode":[],"transient_end":null})");
  put(t.path + "/near/summary.json",
      R"({"status":"finished","oil_escaped_fraction":0.01,"failed":false,"failure_mode":[],"transient_end":4.5})");
  const RunOutcome far = read_run_outcome(t.path + "/far", 0, 0.05), near = read_run_outcome(t.path + "/near", 0, 0.05);
  EXPECT_FALSE(far.verdict.oil_reached_boom);
  EXPECT_EQ(far.sign(), -1);
  EXPECT_EQ(far.verdict.kind, VerdictKind::NoVerdict);
  EXPECT_NE(far.verdict_words().find("never reached"), std::string::npos);
  EXPECT_TRUE(near.verdict.oil_reached_boom);
  EXPECT_EQ(near.sign(), 0);
  EXPECT_EQ(near.verdict.kind, VerdictKind::Held);
  EXPECT_EQ(near.verdict_words(), verdict_words(near.verdict));
}

TEST(Sweep, UnstableRunTakesTheLastRow) {
  TempDir t("sweep-unstable");
  const std::string head = "t,step,dt,kinetic_energy,fluid_particles,oil_released,oil_not_released,oil_contained,"
                           "oil_escaped,oil_escaped_fraction,oil_mass_error\n";
  put(t.path + "/a/timeseries.csv", head + "0,0,0,0,10,1,0,1,0,0,0\n1,5,0,0,10,1,0,0.9,0.1,0.1,0\n");
  put(t.path + "/b/timeseries.csv", head + "0,0,0,0,10,1,0,1,0,0,0\n1,5,0,0,10,1,0,0.99,0.01,0.01,0\n");
  const RunOutcome a = read_run_outcome(t.path + "/a", 3, 0.05), b = read_run_outcome(t.path + "/b", 3, 0.05);
  EXPECT_EQ(a.status, "unstable");
  EXPECT_DOUBLE_EQ(a.verdict.escaped_fraction, 0.1);
  EXPECT_TRUE(a.failed());
  EXPECT_EQ(a.sign(), 1);  // oil had escaped: counts as failed
  EXPECT_EQ(b.status, "unstable");
  EXPECT_FALSE(b.failed());
  EXPECT_EQ(b.sign(), -1);  // unstable before the oil escaped: no verdict
  EXPECT_EQ(b.verdict.reason, NoVerdictReason::UnstableEarly);
  const RunOutcome m = read_run_outcome(t.path + "/none", -1, 0.05);
  EXPECT_EQ(m.status, "missing");
  EXPECT_EQ(m.sign(), -1);
  EXPECT_EQ(read_run_outcome(t.path + "/a", 143, 0.05).status, "interrupted");
}

TEST(Sweep, CsvHasOneRowARunAndQuotes) {
  RunOutcome a;
  a.name = "x_1";
  a.values = {"1", "a,b"};
  a.status = "finished";
  a.exit_status = 0;
  a.verdict.kind = VerdictKind::Failed;
  a.verdict.escaped_fraction = 0.25;
  a.verdict.modes = {"drainage", "planing"};
  a.verdict.oil_reached_boom = true;
  a.verdict.tow_complete = 0;
  a.wall_seconds = 3;
  RunOutcome b;
  b.name = "x_2";
  b.values = {"2", "c"};
  b.status = "unstable";
  b.exit_status = 3;
  b.verdict.status = "unstable";
  b.verdict.reason = NoVerdictReason::UnstableEarly;
  b.verdict.rule = "escaped_fraction";
  const std::string csv = sweep_csv({{"a.x", {"1", "2"}}, {"b.y", {"a,b", "c"}}}, {a, b});
  std::stringstream ss(csv);
  std::string l0, l1, l2, l3;
  std::getline(ss, l0), std::getline(ss, l1), std::getline(ss, l2);
  EXPECT_FALSE(std::getline(ss, l3));
  EXPECT_EQ(l0, "run,a.x,b.y,status,exit_status,escaped_fraction,failed,oil_reached_boom,failure_modes,failure_time,"
                "wall_seconds,tow_complete,verdict,verdict_words,failure_rule");
  // the verdict's words are quoted where they hold a comma
  EXPECT_EQ(l1.rfind("x_1,1,\"a,b\",finished,0,0.250000,true,true,drainage;planing,,3.0,false,failed,", 0), 0u) << l1;
  EXPECT_EQ(l2.rfind("x_2,2,c,unstable,3,,,,,,,,no_verdict,", 0), 0u) << l2;
  // the rule each verdict is by, last
  EXPECT_EQ(l1.substr(l1.rfind(',')), ",loss_rate") << l1;
  EXPECT_EQ(l2.substr(l2.rfind(',')), ",escaped_fraction") << l2;
}

TEST(Sweep, EnvelopePicture) {
  TempDir t("sweep-png");
  std::vector<VaryKey> keys = {{"boom.speed", {"0.3", "0.5", "0.7"}}, {"boom.skirt_angle", {"0", "10"}}};
  std::vector<RunOutcome> runs;
  for (const auto& v : sweep_grid(keys)) {
    RunOutcome r;
    r.values = v;
    r.status = v[0] == "0.5" && v[1] == "10" ? "unstable" : "finished";
    r.verdict.escaped_fraction = v[0] == "0.7" ? 0.3 : 0.0;
    r.verdict.kind = v[0] == "0.7" ? VerdictKind::Failed : VerdictKind::Held;
    if (r.failed()) r.verdict.modes = {"drainage"};
    runs.push_back(r);
  }
  write_envelope_png(keys, runs, 0.05, "test\n--set a.b=1", t.path + "/e.png");
  const std::string png = slurp(t.path + "/e.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_THROW(write_envelope_png({keys[0], keys[1], keys[1]}, runs, 0.05, "x", t.path + "/f.png"), CaseError);
  EXPECT_FALSE(fs::exists(t.path + "/f.png"));
}

TEST(Sweep, DraftAndFroudeNumber) {
  const std::string dir = std::string(BOOMSPH_SOURCE_DIR) + "/cases/paper/";
  // heavy oil, skirt 0°, the physical boom at B/W = 4: the float draws 0.40/4 = 0.10 m, so the
  // skirt's tip is D = 0.10 + 0.75 = 0.85 m below the waterline
  const Case heavy = load_case(dir + "fig5-u07.toml");
  EXPECT_NEAR(boom_draft(heavy), 0.85, 1e-12);
  EXPECT_NEAR(densimetric_froude(heavy, 0.36), 0.36 / std::sqrt(9.81 * 0.85 * (1 - 995.0 / 1000.0)), 1e-12);
  // the mid-float rule: D = 0.40/2 + 0.75 = 0.95 m
  const Case mid = load_case(dir + "fig5-u07.toml", {"boom.mass_rule=\"mid_float\""});
  EXPECT_NEAR(boom_draft(mid), 0.95, 1e-12);
  // light oil, skirt 10°: the tip rises by 0.75 (1 - cos 10°)
  const Case light = load_case(dir + "fig4-light.toml");
  const double D = 0.1 + 0.75 * std::cos(10.0 * M_PI / 180.0);
  EXPECT_NEAR(boom_draft(light), D, 1e-12);
  EXPECT_NEAR(densimetric_froude(light, 0.5), 0.5 / std::sqrt(9.81 * D * 0.15), 1e-12);
  // no oil lighter than water: no Froude number
  const Case same = load_case(dir + "fig4-light.toml", {"phases.1.rho0=1000"});
  EXPECT_TRUE(std::isnan(densimetric_froude(same, 0.5)));
}

// The command line's numbers (--vary, --view, --points): the whole text one finite number.
TEST(CommandLineNumber, WholeTextOneFiniteNumber) {
  EXPECT_EQ(parse_number_text("0.25"), 0.25);
  EXPECT_EQ(parse_number_text(" -3e-2 \t"), -0.03);
  for (const char* bad : {"", " ", "a", "1.0x", "1,2", "nan", "inf", "1e999"})
    EXPECT_FALSE(parse_number_text(bad).has_value()) << "'" << bad << "'";
}

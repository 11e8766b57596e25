// The current flume through the command: a run stopped and resumed ends bit-identical to an
// uninterrupted one (with the sink's removals on both sides of the stop), and `boomsph critical`
// varies current.speed by bisection and by a ramp of the controller's target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/output.hpp"
#include "validation_common.hpp"

namespace fs = std::filesystem;

namespace {

// The tiny current flume (tests/test_util.hpp) and (kBehind) a second slick behind the boom that
// the current carries to the sink at x = 4.5 m.
const std::string& kFront = tu::kTinyCurrentFlume;
const std::string& kBehind = tu::kSlickBehindTheBoom;

std::string write_case(const std::string& name, const std::string& text) {
  const std::string p = vt::temp_dir(name) + ".toml";
  tu::put(p, text);
  return p;
}

std::string last_snapshot(const std::string& dir) {
  const auto entries = boomsph::read_pvd(dir + "/snapshots.pvd");
  return entries.empty() ? std::string() : tu::slurp(dir + "/" + entries.back().second);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(Current, StopAndResumeIsBitIdentical) {
  const std::string c = write_case("current-resume", kFront + kBehind);
  const std::string whole = vt::temp_dir("current-whole"), parts = vt::temp_dir("current-parts");
  ASSERT_EQ(vt::boomsph("--threads 2 run " + c + " --out " + whole + " --no-progress"), 0);
  // stopped once before the oil behind the boom reaches the sink (about t = 1 s) and once after
  ASSERT_EQ(vt::boomsph("--threads 2 run " + c + " --out " + parts + " --no-progress --stop-after-steps 700"), 143);
  {
    const auto s = read_json(parts + "/summary.json");
    EXPECT_EQ(s["oil_removed_particles"], 0) << "the first stop should come before the sink takes oil out";
  }
  ASSERT_EQ(vt::boomsph("--threads 1 resume " + parts + " --no-progress --stop-after-steps 2000"), 143);
  {
    const auto s = read_json(parts + "/summary.json");
    EXPECT_GT(s["oil_removed_particles"].get<long>(), 0) << "the second stop should come after the sink took oil out";
  }
  ASSERT_EQ(vt::boomsph("--threads 2 resume " + parts + " --no-progress"), 0);
  const std::string a = last_snapshot(whole);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == last_snapshot(parts)) << "the resumed run differs from the uninterrupted one";
  EXPECT_EQ(tu::slurp(whole + "/timeseries.csv"), tu::slurp(parts + "/timeseries.csv"));
  const auto s = read_json(whole + "/summary.json");
  EXPECT_GT(s["oil_removed"].get<double>(), 0.0);
  EXPECT_LT(s["oil_mass_error"].get<double>(), 1e-12);
  EXPECT_NEAR(s["current_target"].get<double>(), 0.3, 1e-12);
  // how closely the speed follows the target is CurrentFlume.ReachesItsTargetMeanSpeed's
  EXPECT_NEAR(s["current_speed"].get<double>(), 0.3, 0.1 * 0.3);
  EXPECT_TRUE(s["tow_complete"].is_null()) << "a boom held in place has no tow";
  for (const char* k : {"failed", "failure_mode", "failure_time", "verdict"}) EXPECT_TRUE(s.contains(k)) << k;
  // the removed oil is counted as escaped: the last row's escaped oil is at least what was removed
  const vt::Csv t = vt::read_csv(whole + "/timeseries.csv");
  const int esc = t.col("oil_escaped"), rem = t.col("oil_removed"), tgt = t.col("current_target");
  ASSERT_GE(esc, 0);
  ASSERT_GE(rem, 0);
  ASSERT_GE(tgt, 0);
  EXPECT_GE(t.rows.back()[static_cast<std::size_t>(esc)], t.rows.back()[static_cast<std::size_t>(rem)]);
  fs::remove_all(whole);
  fs::remove_all(parts);
  fs::remove(c);
}

// --param current.speed: the bisection varies the current's speed (froude_speed is the critical
// value, the boom being held in place); the ramp raises the controller's target at the ramp rate
// from the time the boom meets the slick, and the answer is the target when the boom failed.
TEST(Current, CriticalCurrentSpeedByBisectionAndRamp) {
  const std::string d = vt::temp_dir("current-critical");
  // the front slick alone; the short float loses oil over its top at high speed
  const std::string cs = vt::temp_dir("current-critical-case") + ".toml";
  std::string text = kFront;
  text.replace(text.find("[output]\npictures = []"), 22, "[output]\npictures = []\nsnapshots = false");
  tu::put(cs, text);
  ASSERT_EQ(vt::boomsph("--threads 1 critical " + cs + " --param current.speed --lo 0.1 --hi 1.0 --tol 0.5 --out " + d), 0);
  {
    const auto j = read_json(d + "/critical.json");
    EXPECT_EQ(j["method"], "bisection");
    EXPECT_TRUE(j["converged"].get<bool>());
    EXPECT_DOUBLE_EQ(j["froude_speed"].get<double>(), j["critical_value"].get<double>());
  }
  const double lo = 0.2, rate = 0.5;
  ASSERT_EQ(vt::boomsph("--threads 1 critical " + cs + " --param current.speed --method ramp --lo 0.2 --hi 2.0 --ramp 0.5 --out " + d),
            0);
  const auto j = read_json(d + "/critical.json");
  EXPECT_EQ(j["method"], "ramp");
  EXPECT_DOUBLE_EQ(j["ramp"].get<double>(), rate);
  ASSERT_TRUE(j["converged"].get<bool>()) << j.dump(2);
  const std::string run = d + "/" + j["runs"][0]["run"].get<std::string>();
  const auto s = read_json(run + "/summary.json");
  const double t_rise = s["speed_rise_start"].get<double>(), t_fail = s["failure_time"].get<double>();
  EXPECT_LT(t_rise, 0.01) << "the slick lies against the boom: the rise starts at the first step";
  EXPECT_DOUBLE_EQ(j["critical_value"].get<double>(), s["failure_speed"].get<double>());
  // the target: the start-up to 0.2 m/s over current.ramp = 0.5 s, plus the rise since t_rise
  const auto target = [&](double t) { return std::min(2.0, lo * std::min(1.0, t / 0.5) + rate * std::max(0.0, t - t_rise)); };
  EXPECT_NEAR(s["failure_speed"].get<double>(), target(t_fail), 1e-9);
  const vt::Csv t = vt::read_csv(run + "/timeseries.csv");
  const int tc = t.col("t"), tg = t.col("current_target"), sp = t.col("current_speed");
  ASSERT_GE(tg, 0);
  ASSERT_GT(t.rows.size(), 5u);
  for (const auto& r : t.rows) {
    EXPECT_NEAR(r[static_cast<std::size_t>(tg)], target(r[static_cast<std::size_t>(tc)]), 1e-8);  // 9 digits
    if (r[static_cast<std::size_t>(tc)] > 0.6) {  // the water follows it, a little behind
      EXPECT_NEAR(r[static_cast<std::size_t>(sp)], r[static_cast<std::size_t>(tg)], 0.1);
    }
  }
  fs::remove_all(d);
  fs::remove(cs);
}

// The stepped-speed test's reduction (post/stepped.hpp) on rows made up here: each step over the
// last part of its hold, the loss rate from the cumulative lost volume, the first-loss and
// gross-loss steps, the time series' columns, the chart.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/errors.hpp"
#include "post/stepped.hpp"
#include "test_util.hpp"

using namespace boomsph;

namespace {

// Three stairs of 10 s from t = 0 (0.3, 0.35, 0.4 m/s), rows every 0.5 s. In stair k the force is
// 100 (k + 1) N/m, +-20 alternately; the lost volume rises by 0.5 rate_k at each row from 5 s into
// the stair on (rate 0.001, 0.004 and 0.03 m^2/s); the head is 0.1 + 0.01 k m (one NaN row), the face half of it;
// the contained volume is 0.4 less what was lost.
std::vector<StepRow> rows() {
  std::vector<StepRow> out;
  const double rate[3] = {0.001, 0.004, 0.03};
  double lost = 0;
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.5 * i;
    const int k = std::min(2, static_cast<int>(std::floor(t / 10.0)));  // 30 s is stair 2's last row
    const double in = t - 10.0 * k;  // time into the stair
    if (in >= 5.0) lost += 0.5 * rate[k];
    StepRow r;
    r.t = t;
    r.target = 0.3 + 0.05 * k;
    r.force = 100.0 * (k + 1) + (i % 2 ? 20.0 : -20.0);
    r.lost = lost;
    r.head = i == 55 ? std::numeric_limits<double>::quiet_NaN() : 0.1 + 0.01 * k;
    r.face = 0.5 * r.head;
    r.contained = 0.4 - lost;
    out.push_back(r);
  }
  return out;
}

}  // namespace

TEST(Stepped, EachStepIsReducedOverTheLastHalfOfItsHold) {
  const std::vector<StepResult> s = reduce_steps(rows(), {0.3, 0.35, 0.4, 0.45}, 10.0, 0.5);
  ASSERT_EQ(s.size(), 3u) << "0.45 m/s has no rows: no step";
  const double rate[3] = {0.001, 0.004, 0.03};
  for (int k = 0; k < 3; ++k) {
    const StepResult& x = s[static_cast<std::size_t>(k)];
    SCOPED_TRACE(k);
    EXPECT_DOUBLE_EQ(x.speed, 0.3 + 0.05 * k);
    EXPECT_TRUE(x.complete);
    EXPECT_NEAR(x.loss_rate, rate[k], 1e-12);
    EXPECT_NEAR(x.head_thickness, 0.1 + 0.01 * k, 1e-12) << "the NaN row is left out";
    EXPECT_NEAR(x.face_thickness, 0.5 * (0.1 + 0.01 * k), 1e-12);
    EXPECT_TRUE(x.modes.empty());
  }
  // stair 0 is rows 0 .. 9.5 s: its part is [4.5, 9.5], ten rises of 0.0005
  EXPECT_DOUBLE_EQ(s[0].t_start, 0.0);
  EXPECT_DOUBLE_EQ(s[0].t_end, 9.5);
  EXPECT_DOUBLE_EQ(s[0].window_start, 4.5);
  EXPECT_DOUBLE_EQ(s[2].t_end, 30.0);
  // the force: the window's rows but its first (a mean over the interval before it), +-20 even
  EXPECT_NEAR(s[1].tow_force, 200.0, 1e-9);
  // the contained volume at the step's last row: 0.4 less the loss so far
  EXPECT_NEAR(s[0].contained_volume, 0.4 - 0.005, 1e-12);
  EXPECT_NEAR(s[2].contained_volume, 0.4 - (0.005 + 0.02 + 11 * 0.015), 1e-12);
}

TEST(Stepped, FirstAndGrossLossAreTheLowestCompleteStepsAtTheirRates) {
  std::vector<StepResult> s = reduce_steps(rows(), {0.3, 0.35, 0.4}, 10.0, 0.5);
  EXPECT_EQ(first_step_at_loss(s, 0.002), 1);
  EXPECT_EQ(first_step_at_loss(s, 0.02), 2);
  EXPECT_EQ(first_step_at_loss(s, 0.0009), 0);
  EXPECT_EQ(first_step_at_loss(s, 0.05), -1) << "not reached";
  // a step the run did not hold for the part is not counted
  std::vector<StepRow> short_run = rows();
  short_run.resize(45);  // up to 22 s: stair 2 held 2 s
  s = reduce_steps(short_run, {0.3, 0.35, 0.4}, 10.0, 0.5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FALSE(s[2].complete);
  EXPECT_TRUE(s[1].complete);
  EXPECT_EQ(first_step_at_loss(s, 0.02), -1);
  // nor one the run left after the part but before the hold's end (its last part would be the
  // step's first seconds)
  short_run = rows();
  short_run.resize(53);  // up to 26 s: stair 2 held 6 s of 10
  s = reduce_steps(short_run, {0.3, 0.35, 0.4}, 10.0, 0.5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FALSE(s[2].complete);
  EXPECT_EQ(first_step_at_loss(s, 0.02), -1);
}

TEST(Stepped, ReadsTheTimeSeriesColumnsByName) {
  const std::string head = std::string("t,step,boom_fx_mean,current_target,oil_contained,") + kLossVolumeColumn +
                           ",slick_head_thickness,slick_face_thickness";
  const auto r = read_step_rows(head + "\n0,0,nan,0,0.4,0,0.2,nan\n0.5,10,12.5,0.3,0.39,0.01,0.18,0.09\n", "ts.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_TRUE(std::isnan(r[0].force));
  EXPECT_DOUBLE_EQ(r[1].t, 0.5);
  EXPECT_DOUBLE_EQ(r[1].force, 12.5);
  EXPECT_DOUBLE_EQ(r[1].target, 0.3);
  EXPECT_DOUBLE_EQ(r[1].contained, 0.39);
  EXPECT_DOUBLE_EQ(r[1].lost, 0.01);
  EXPECT_DOUBLE_EQ(r[1].head, 0.18);
  EXPECT_DOUBLE_EQ(r[1].face, 0.09);
  try {
    read_step_rows("t,boom_fx_mean\n0,1\n", "towed/timeseries.csv");
    ADD_FAILURE() << "no current_target column, accepted";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("towed/timeseries.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("current_target"), std::string::npos) << m;
  }
  EXPECT_THROW(read_step_rows(head + "\n0,0,1\n", "short.csv"), IoError);
  EXPECT_THROW(read_step_rows(head + "\n0,0,x,0,0,0,0,0\n", "word.csv"), IoError);
}

// The gauges' columns (between t and step) are read by name, and each step carries their means
// over its reduced part, NaN rows left out: here u_surface is 0.1 k + 0.01 i in stair k's row i of
// 10 at 1 s, so over the last half (the rows from 5 s before the stair's last one: 4 to 9, row 6
// NaN) 0.1 k + 0.066.
TEST(Stepped, GaugeMeansOverTheReducedPart) {
  std::string csv = std::string("t,u_surface,q_up,step,boom_fx_mean,current_target,oil_contained,") + kLossVolumeColumn +
                    ",slick_head_thickness,slick_face_thickness\n";
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 10; ++i) {
      const double u = i == 6 ? std::nan("") : 0.1 * k + 0.01 * i;
      csv += fmt::format("{},{},{},{},0,{},0.4,0,nan,nan\n", 10 * k + i, u, 2.0 + k, 10 * k + i, 0.3 + 0.05 * k);
    }
  std::vector<std::string> names;
  const auto r = read_step_rows(csv, "ts.csv", &names);
  ASSERT_EQ(names, (std::vector<std::string>{"u_surface", "q_up"}));
  ASSERT_EQ(r.size(), 20u);
  ASSERT_EQ(r[3].gauges.size(), 2u);
  EXPECT_DOUBLE_EQ(r[3].gauges[0], 0.03);
  const std::vector<StepResult> s = reduce_steps(r, {0.3, 0.35}, 10.0, 0.5);
  ASSERT_EQ(s.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(s[k].gauges.size(), 2u);
    EXPECT_NEAR(s[k].gauges[0], 0.1 * k + (0.04 + 0.05 + 0.07 + 0.08 + 0.09) / 5, 1e-12) << "step " << k;
    EXPECT_DOUBLE_EQ(s[k].gauges[1], 2.0 + k);
  }
  // a series without gauges has none
  EXPECT_TRUE(read_step_rows(csv.substr(0, 0) + "t,step,boom_fx_mean,current_target,oil_contained," + kLossVolumeColumn +
                                 ",slick_head_thickness,slick_face_thickness\n0,0,0,0.3,0.4,0,nan,nan\n",
                             "ts.csv", &names)[0].gauges.empty());
  EXPECT_TRUE(names.empty());
}

// The modes of a step are those of the volume lost by mode over its reduced part: here, of the
// 0.010 m^2 the second step lost over [15, 20] s, 0.007 by drainage and 0.003 by entrainment
// (each at least 10%); the 0.0005 by splash-over in the first step's [5, 10] s is not its.
TEST(Stepped, ModesAreThoseOfTheLossInTheReducedPart) {
  std::vector<StepRow> r;
  auto row = [&](double t, double u, double lost, std::vector<double> by) {
    StepRow x;
    x.t = t, x.target = u, x.lost = lost, x.lost_by_mode = std::move(by);
    r.push_back(x);
  };
  // FailureMode's order: entrainment, drainage, critical accumulation, splash-over, planing
  row(0, 0.3, 0.0, {0, 0, 0, 0, 0});
  row(5, 0.3, 0.0, {0, 0, 0, 0, 0});
  row(10, 0.3, 0.0005, {0, 0, 0, 0.0005, 0});
  row(15, 0.35, 0.0005, {0, 0, 0, 0.0005, 0});
  row(20, 0.35, 0.0105, {0.003, 0.007, 0, 0.0005, 0});
  const auto s = reduce_steps(r, {0.3, 0.35}, 10.0, 0.5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].modes, std::vector<std::string>{"splash_over"});
  EXPECT_EQ(s[1].modes, (std::vector<std::string>{"drainage", "entrainment"}));
  EXPECT_NEAR(s[1].loss_rate, 0.01 / 5.0, 1e-12);
  // without the columns, no modes
  for (auto& x : r) x.lost_by_mode.clear();
  EXPECT_TRUE(reduce_steps(r, {0.3, 0.35}, 10.0, 0.5)[1].modes.empty());
}

TEST(Stepped, ChartIsAPng) {
  const std::string p = (std::filesystem::temp_directory_path() / "boomsph-test-stepped.png").string();
  std::filesystem::remove(p);
  write_stepped_png(reduce_steps(rows(), {0.3, 0.35, 0.4}, 10.0, 0.5), 0.002, 0.02, "tiny: stepped\nsub", p);
  const std::string png = tu::slurp(p);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  std::filesystem::remove(p);
}

// The current flume ([current]): a periodic flume driven to a mean speed by the controller, and
// the oil sink downstream of the boom, whose oil the account keeps as escaped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/archive.hpp"
#include "core/errors.hpp"
#include "core/system.hpp"
#include "flume/boom.hpp"
#include "flume/current.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"
#include "io/case_file.hpp"

#include "test_util.hpp"

using namespace boomsph;

namespace {

// The tiny current flume (tests/test_util.hpp) with a second slick behind the boom that the
// current carries to the sink at x = 4.5 m.
const std::string kTiny = tu::kTinyCurrentFlume + tu::kSlickBehindTheBoom;

Case tiny(const std::vector<std::string>& sets = {}) { return parse_case(kTiny, "tiny-current.toml", sets); }

double mean_water_speed(const Simulation& sim) {
  const Particles& P = sim.particles();
  double m = 0, mu = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i) && P.phase[i] == 0) m += P.mass[i], mu += P.mass[i] * P.vx[i];
  return mu / m;
}

}  // namespace

TEST(CurrentFlume, IsPeriodicWithABottomAndNoEndWalls) {
  const Simulation sim(tiny());
  const System& S = sim.system();
  EXPECT_TRUE(S.grid.periodic_x);
  EXPECT_DOUBLE_EQ(S.grid.period, 6.0);  // 60 spacings
  const Particles& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] == static_cast<std::uint8_t>(Kind::Wall)) {
      EXPECT_LT(P.y[i], 0.0) << "a wall above the bottom";
    }
    EXPECT_GE(P.x[i], 0.0);
    EXPECT_LT(P.x[i], 6.0);
  }
  ASSERT_NE(sim.current(), nullptr);
  ASSERT_NE(sim.sink(), nullptr);
  EXPECT_DOUBLE_EQ(sim.sink()->x(), 4.5);
  // a length that is not a whole number of spacings is rounded to one
  EXPECT_NEAR(Simulation(tiny({"flume.length=6.04"})).system().grid.period, 6.0, 1e-12);
}

// The water starts at rest; the target rises to 0.3 m/s over 0.5 s. With the default gains
// (2 /s, 1 /s^2) the water's mean x-velocity is within 2% of the target from t = 2 s to 3 s
// (docs/model.md §3.10). The boom, which blocks two thirds of this flume's depth, drags the water
// back by about 0.04 m/s^2; its drag is fed forward, so the controller's terms make up only the
// bed's (without that, the mean strayed by 2.04%).
TEST(CurrentFlume, ReachesItsTargetMeanSpeed) {
  Simulation sim(tiny());
  while (sim.time() < 0.25) sim.step();
  EXPECT_NEAR(sim.current()->target(sim.time()), 0.3 * sim.time() / 0.5, 1e-12);
  double worst = 0;
  while (sim.time() < 3.0) {
    sim.step();
    if (sim.time() >= 2.0) worst = std::max(worst, std::abs(mean_water_speed(sim) - 0.3));
  }
  EXPECT_DOUBLE_EQ(sim.current()->target(sim.time()), 0.3);
  EXPECT_LT(worst, 0.02 * 0.3) << "the mean speed strays from the target by " << worst << " m/s";
  // what the controller measured is the water's mean velocity
  EXPECT_NEAR(sim.current()->mean_speed(), mean_water_speed(sim), 0.01);
}

// The oil behind the boom reaches the sink and is taken out; the neighbour list is rebuilt for
// the new count; the account keeps the removed oil as released and escaped, and its mass to 1e-12.
// With either scheme: the Verlet scheme's one pass follows the removal as position Verlet's do.
class SinkWithScheme : public ::testing::TestWithParam<const char*> {};

TEST_P(SinkWithScheme, SinkRemovesOilAndTheAccountKeepsIt) {
  Simulation sim(tiny({std::string("time.scheme=\"") + GetParam() + "\""}));
  OilTracker oil(sim);
  const Particles& P = sim.particles();
  const System& S = sim.system();
  auto oil_particles = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < P.size(); ++i) n += P.is_fluid(i) && P.phase[i] == 1;
    return n;
  };
  const std::size_t oil0 = oil_particles();
  const double released0 = oil.account(sim).released;
  double worst = 0;
  while (sim.time() < 3.0) {
    sim.step();
    oil.update(sim);
    const OilAccount a = oil.account(sim);
    worst = std::max(worst, a.mass_error);
    ASSERT_EQ(S.nlist.size(), P.size()) << "the neighbour list was not rebuilt after a removal";
    ASSERT_EQ(S.grid.cell_of.size(), P.size());
  }
  ASSERT_GT(sim.sink()->count(), 0) << "no oil reached the sink";
  EXPECT_EQ(oil_particles() + static_cast<std::size_t>(sim.sink()->count()), oil0);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i) && P.phase[i] == 1) {
      EXPECT_LE(P.x[i], 4.5 + 0.2) << "oil past the sink";
    }
  const OilAccount a = oil.account(sim);
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(a.released, released0, 1e-12);
  EXPECT_NEAR(a.contained + a.escaped, a.released, 1e-12);
  EXPECT_GE(a.escaped, sim.oil_removed_volume());
  EXPECT_NEAR(sim.oil_removed_volume(), sim.oil_removed_mass() / 850.0, 1e-15);
}
INSTANTIATE_TEST_SUITE_P(CurrentFlume, SinkWithScheme, ::testing::Values("position_verlet", "verlet"),
                         [](const auto& info) { return std::string(info.param); });

TEST(CurrentFlume, CaseKeysAreChecked) {
  EXPECT_NO_THROW(tiny({"current.speed_ramp=0.01", "current.speed_max=1.0"}));
  EXPECT_THROW(tiny({"current.speed_max=1.0"}), CaseError);                        // no rise to stop
  EXPECT_THROW(tiny({"current.sink_x=6.5"}), CaseError);                          // outside the flume
  EXPECT_THROW(Simulation(tiny({"current.sink_x=2.5"})), CaseError);              // too near the boom
  EXPECT_THROW(tiny({"absorber.x0=5.0"}), CaseError);                             // it would brake the current
  EXPECT_THROW(tiny({"wavemaker.amplitude=0"}), CaseError);                       // a periodic flume has no flap
  EXPECT_THROW(tiny({"domain.min=[0,0]", "domain.max=[6,1]"}), CaseError);        // it sets its own domain
}

// The flow straightener (current.straightener): the relaxation's weight is sin^2 over the zone,
// nothing outside it, and the keys are checked.
TEST(CurrentFlume, StraightenerRelaxesInsideItsZoneOnly) {
  CurrentDef d;
  d.straightener_x0 = 1.0, d.straightener_x1 = 3.0, d.straightener_rate = 2.0;
  const Vec2 mid = straightener_accel(d, 0.3, 2.0, 0.5, 0.1);  // the middle: the whole rate
  EXPECT_NEAR(mid[0], 2.0 * (0.3 - 0.5), 1e-12);
  EXPECT_NEAR(mid[1], -2.0 * 0.1, 1e-12);
  EXPECT_NEAR(straightener_accel(d, 0.0, 1.5, 1.0, 0.0)[0], -1.0, 1e-12);  // a quarter in: sin^2 = 1/2
  for (double x : {0.5, 1.0, 3.0, 3.5}) {
    const Vec2 a = straightener_accel(d, 0.0, x, 1.0, 1.0);
    EXPECT_NEAR(a[0], 0.0, 1e-12) << x;
    EXPECT_NEAR(a[1], 0.0, 1e-12) << x;
  }
  EXPECT_NO_THROW(tiny({"current.straightener=[5.0, 6.0]", "current.straightener_rate=5"}));
  EXPECT_THROW(tiny({"current.straightener=[5.0, 6.5]"}), CaseError);   // beyond the flume
  EXPECT_THROW(tiny({"current.straightener=[3.0, 2.0]"}), CaseError);   // empty
  EXPECT_THROW(tiny({"current.straightener_rate=5"}), CaseError);       // without a zone
  EXPECT_THROW(tiny({"current.straightener=[5.0, 6.0]", "current.straightener_rate=500"}), CaseError);
}

// The straightener in the controller's pass, on a designed eddy (u = 0.3 + 0.1 cos, v = 0.1 sin
// over the flume): outside the zone only the controller's uniform acceleration; inside it the
// relaxation toward the zone's weighted mean, which changes the zone's x-momentum by nothing (to
// round-off) and takes out vertical momentum; the oil is left alone.
TEST(CurrentFlume, StraightenerKeepsItsZonesMomentumAndLeavesTheOil) {
  Simulation sim(tiny({"current.straightener=[4.8, 6.0]", "current.straightener_rate=5"}));
  System& S = sim.system();
  Particles& P = S.P;
  const double k = 2 * std::numbers::pi / 1.2;
  int moved = 0;  // three oil particles into the zone (the pass reads no neighbours)
  for (std::size_t i = 0; i < P.size() && moved < 3; ++i)
    if (P.is_fluid(i) && P.phase[i] == 1) P.x[i] = 5.3 + 0.1 * moved++;
  ASSERT_EQ(moved, 3);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i)) {
      P.vx[i] = 0.3 + 0.1 * std::cos(k * P.x[i]) * std::cos(3.0 * P.y[i]);
      P.vy[i] = 0.1 * std::sin(k * P.x[i]);
    }
  std::fill(P.ax.begin(), P.ax.end(), 0.0);
  std::fill(P.ay.begin(), P.ay.end(), 0.0);
  const std::vector<double> vx = P.vx, vy = P.vy;
  Current c(sim.config().current, 0, nullptr);
  c.forces(S);
  const double a = c.acceleration();
  double dmom = 0, mom_scale = 0, ymom = 0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    const bool zone = P.x[i] > 4.8 && P.x[i] < 6.0;
    if (!zone || P.phase[i] != 0) {
      EXPECT_DOUBLE_EQ(P.ax[i], a) << i;
      EXPECT_DOUBLE_EQ(P.ay[i], 0.0) << i;
      continue;
    }
    ++inside;
    dmom += P.mass[i] * (P.ax[i] - a);
    mom_scale += P.mass[i] * std::abs(P.ax[i] - a);
    ymom += P.mass[i] * P.ay[i] * vy[i];  // the relaxation works against v: <= 0
  }
  ASSERT_GT(inside, 10u);
  EXPECT_GT(mom_scale, 0.0);
  EXPECT_LT(std::abs(dmom), 1e-12 * mom_scale) << "the zone's x-momentum changed";
  EXPECT_LT(ymom, 0.0);
}

// The stepped-speed test's staircase (current.speed_step): it starts when the boom meets the oil
// (at the first step: the slick lies against it); the target holds each speed, steps up, and the
// rise has reached its max once the last hold has ended; a checkpoint carries its start.
TEST(CurrentFlume, StaircaseTargetStepsFromTheContactAndEndsAfterTheLastHold) {
  const Case c = tiny({"current.speed_step=0.1", "current.step_hold=0.4", "current.step_settle=0.2",
                       "current.speed_max=0.5"});
  Simulation sim(c);
  ASSERT_TRUE(sim.speed_rise_pending());
  sim.step();
  const double t0 = sim.current()->speed_rise_start();
  ASSERT_GE(t0, 0.0) << "the slick lies against the boom: the staircase starts at the first step";
  EXPECT_FALSE(sim.speed_rise_pending());
  const SpeedRamp& r = sim.current()->speed_ramp();
  EXPECT_EQ(r.stairs(), 3);
  ArchiveWriter w;
  sim.save(w);
  Simulation resumed(c);
  ArchiveReader rd{w.buf};
  resumed.load(rd);
  EXPECT_EQ(resumed.current()->speed_rise_start(), t0);
  std::vector<double> seen;
  while (!sim.speed_max_reached()) {
    ASSERT_LT(sim.time(), t0 + 1.5) << "the staircase did not end after its last hold";
    const double t = sim.time(), u = sim.current()->target(t);
    if (t > 0.5) {  // after the start-up: one of the stairs, the right one
      const double expect = t < t0 + 0.6 ? 0.3 : t < t0 + 1.0 ? 0.4 : 0.5;
      EXPECT_NEAR(u, expect, 1e-12) << "t = " << t;
    }
    if (seen.empty() || seen.back() != u) seen.push_back(u);
    sim.step();
  }
  EXPECT_GE(sim.time(), t0 + 1.4);
  EXPECT_NEAR(seen.back(), 0.5, 1e-12);
  // the water follows the last stair
  EXPECT_NEAR(sim.current()->mean_speed(), 0.5, 0.05);
}

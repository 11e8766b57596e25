// A speed that rises once the boom has met the oil (flume/speed_ramp.hpp) and a boom towed with
// it: the speed follows the ramp, the position is its integral, the rise stops at speed_max.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/archive.hpp"
#include "core/errors.hpp"
#include "flume/boom.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"
#include "flume/speed_ramp.hpp"
#include "io/case_file.hpp"

using namespace boomsph;

namespace {

// The distance by the midpoint rule on a fine grid: the exact integral to about 1e-9 m.
double numeric_distance(const SpeedRamp& r, double t, double t_rise) {
  const int n = 200000;
  double d = 0;
  for (int k = 0; k < n; ++k) d += r.speed((k + 0.5) * t / n, t_rise) * t / n;
  return d;
}

}  // namespace

TEST(SpeedRamp, SpeedRisesAtTheRateAfterTheStartAndStopsAtTheMax) {
  SpeedRamp r;
  r.base = 0.5, r.startup = 0.5, r.rate = 0.02, r.max = 0.9;
  EXPECT_DOUBLE_EQ(r.speed(0.25, -1), 0.25);  // the start-up: 0.5 t / 0.5
  EXPECT_DOUBLE_EQ(r.speed(3.0, -1), 0.5);    // no rise before the boom meets the oil
  EXPECT_DOUBLE_EQ(r.speed(3.0, 4.0), 0.5);   // nor before it starts
  EXPECT_NEAR(r.speed(14.0, 4.0), 0.5 + 0.02 * 10.0, 1e-15);
  EXPECT_FALSE(r.at_max(14.0, 4.0));
  EXPECT_DOUBLE_EQ(r.speed(30.0, 4.0), 0.9);  // 0.5 + 0.02 * 26 = 1.02, held at the max
  EXPECT_TRUE(r.at_max(30.0, 4.0));
  EXPECT_FALSE(r.at_max(30.0, -1));
}

TEST(SpeedRamp, DistanceIsTheIntegralOfTheSpeed) {
  SpeedRamp r;
  r.base = 0.5, r.startup = 0.5, r.rate = 0.02, r.max = 0.9;
  for (const double t_rise : {-1.0, 0.2, 4.0})  // no rise; a rise that starts during the start-up; after it
    for (const double t : {0.3, 0.5, 3.0, 10.0, 25.0, 40.0})
      EXPECT_NEAR(r.distance(t, t_rise), numeric_distance(r, t, t_rise), 1e-8) << "t = " << t << ", rise at " << t_rise;
  // no cap: the rise adds rate (t - t_rise)^2 / 2 to the start-up's distance
  r.max = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(r.distance(10.0, 4.0), 0.5 * (0.25 + 9.5) + 0.01 * 36.0, 1e-12);
  // without a rise it is the tow of boom.speed and boom.ramp, to the bit
  for (const double t : {0.1, 0.4, 0.5, 7.0})
    EXPECT_EQ(13.0 - r.distance(t, -1), Boom::tow_position(13.0, 0.5, 0.5, t));
}

// A boom in a small flume whose tow speed rises from the time it is told the oil is met: it moves
// at boom.speed until then, then at the ramp, and its position is the integral of its speed.
TEST(SpeedRamp, BoomTowedAtARisingSpeed) {
  const Case c = parse_case(R"toml(
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
[time]
end = 1.0
[flume]
length = 4.0
depth = 0.6
wall_height = 1.0
[boom]
x0 = 3.0
speed = 0.3
ramp = 0.1
speed_ramp = 2.0
speed_max = 0.8
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
x_end = 1.0
)toml",
                            "ramp.toml");
  Simulation sim(c);
  while (sim.time() < 0.2) sim.step();
  const Boom& b = *sim.boom();
  EXPECT_DOUBLE_EQ(b.vx, -0.3);
  EXPECT_DOUBLE_EQ(b.xc, Boom::tow_position(3.0, 0.3, 0.1, sim.time()));
  const double t0 = sim.time();
  sim.begin_speed_rise(t0);
  sim.begin_speed_rise(t0 + 1.0);  // only the first call counts
  EXPECT_EQ(b.speed_rise_start(), t0);
  while (sim.time() < t0 + 0.1) sim.step();
  const double t1 = sim.time();
  EXPECT_NEAR(-b.vx, 0.3 + 2.0 * (t1 - t0), 1e-12);
  EXPECT_NEAR(sim.imposed_speed(t1), -b.vx, 1e-12);
  SpeedRamp r;
  r.base = 0.3, r.startup = 0.1, r.rate = 2.0, r.max = 0.8;
  EXPECT_NEAR(b.xc, 3.0 - numeric_distance(r, t1, t0), 1e-8);
  EXPECT_FALSE(sim.speed_max_reached());
  while (sim.time() < t0 + 0.3) sim.step();
  EXPECT_DOUBLE_EQ(-b.vx, 0.8);  // 0.3 + 2 * 0.3 = 0.9, held at speed_max
  EXPECT_TRUE(sim.speed_max_reached());
  // its checkpoint keeps the rise's start
  ArchiveWriter w;
  sim.save(w);
  Simulation again(c);
  ArchiveReader rd{w.buf};
  again.load(rd);
  EXPECT_EQ(again.boom()->speed_rise_start(), t0);
  EXPECT_EQ(rd.pos, w.buf.size());
}

// A driver that only steps (and keeps the oil account, as the run does) gets the rise: the step
// starts it when the oil first meets the boom, at the time the oil account records the contact.
// Here the slick's front lies 0.675 m in front of the float's face and failure.contact_distance
// is 0.66 m: the tow brings the boom within it during its start-up. A simulation restored from a
// checkpoint before the contact starts the rise at the same step.
TEST(SpeedRamp, StepStartsTheRiseWhenTheOilMeetsTheBoom) {
  const Case c = parse_case(R"toml(
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
[[phases]]
name = "oil"
rho0 = 850.0
[time]
end = 1.0
[flume]
length = 3.0
depth = 0.6
wall_height = 1.0
[boom]
x0 = 2.0
speed = 0.3
ramp = 0.2
speed_ramp = 2.0
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
x_end = 0.5
[failure]
contact_distance = 0.66
[[slick]]
phase = "oil"
min = [0.5, 0.6]
max = [1.2, 0.7]
)toml",
                            "rise.toml");
  Simulation sim(c);  // stepped, its oil account updated after each step
  OilTracker oil(sim);
  Simulation bare(c);  // stepped, nothing else
  ASSERT_TRUE(sim.speed_rise_pending());
  std::unique_ptr<Simulation> resumed;
  while (oil.t_contact() < 0 && sim.time() < 0.5) {
    ASSERT_LT(sim.boom()->speed_rise_start(), 0) << "a rise before the contact";
    ASSERT_LT(bare.boom()->speed_rise_start(), 0);
    sim.step();
    oil.update(sim);
    bare.step();
    if (sim.steps() == 10) {  // a checkpoint, well before the contact
      ASSERT_LT(oil.t_contact(), 0);
      ArchiveWriter w;
      bare.save(w);
      resumed = std::make_unique<Simulation>(c);
      ArchiveReader rd{w.buf};
      resumed->load(rd);
    }
  }
  const double t0 = oil.t_contact();
  ASSERT_GT(t0, 0.0) << "the contact comes after the start";
  ASSERT_TRUE(resumed);
  EXPECT_GT(sim.steps(), 10);
  EXPECT_LT(t0, 0.2) << "within the start-up";
  EXPECT_EQ(sim.boom()->speed_rise_start(), t0);
  EXPECT_EQ(bare.boom()->speed_rise_start(), t0);
  EXPECT_FALSE(sim.speed_rise_pending());
  while (resumed->steps() < bare.steps()) {
    EXPECT_LT(resumed->boom()->speed_rise_start(), 0);
    resumed->step();
  }
  EXPECT_EQ(resumed->time(), t0);
  EXPECT_EQ(resumed->boom()->speed_rise_start(), t0);
  // the tow speed then rises
  while (sim.time() < t0 + 0.1) sim.step();
  SpeedRamp r;
  r.base = 0.3, r.startup = 0.2, r.rate = 2.0;
  const double t1 = sim.time();
  EXPECT_NEAR(-sim.boom()->vx, r.speed(t1, t0), 1e-12);
  EXPECT_GT(r.speed(t1, t0), r.speed(t1, -1) + 0.1);
}

TEST(SpeedRamp, CaseKeysAreChecked) {
  const std::string flume = "[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n[time]\nend = 1.0\n"
                            "[flume]\nlength = 4.0\ndepth = 0.6\nwall_height = 1.0\n[boom]\nx0 = 3.0\nspeed = 0.3\n";
  EXPECT_NO_THROW(parse_case(flume + "speed_ramp = 0.01\nspeed_max = 1.0\n", "ok.toml"));
  EXPECT_THROW(parse_case(flume + "speed_max = 1.0\n", "no-ramp.toml"), CaseError);
  EXPECT_THROW(parse_case(flume + "speed_ramp = 0.01\nspeed_max = 0.2\n", "below.toml"), CaseError);
  EXPECT_THROW(parse_case(flume + "speed_ramp = -0.01\n", "negative.toml"), CaseError);
}

// The staircase of the stepped-speed test: base, then base + step, ... each held `hold` seconds
// (the first one `settle` more, from t_rise), the last stair at max; the run's end is the last
// hold's end.
TEST(SpeedRamp, StaircaseHoldsEachSpeedThenStepsUpToTheMax) {
  SpeedRamp r;
  r.base = 0.3, r.startup = 2.0, r.step = 0.05, r.hold = 10.0, r.settle = 5.0, r.max = 0.42;
  ASSERT_EQ(r.stairs(), 4);  // 0.3, 0.35, 0.4 and 0.42 (max, off the grid)
  EXPECT_DOUBLE_EQ(r.stair_speed(0), 0.3);
  EXPECT_DOUBLE_EQ(r.stair_speed(1), 0.35);
  EXPECT_DOUBLE_EQ(r.stair_speed(3), 0.42);
  const double t0 = 1.0;  // the boom met the oil during the start-up
  EXPECT_DOUBLE_EQ(r.speed(1.5, t0), 0.225);  // the start-up: 0.3 t / 2
  EXPECT_EQ(r.stair(0.5, t0), -1);
  EXPECT_EQ(r.stair(3.0, -1), -1);  // not started: the base speed
  EXPECT_DOUBLE_EQ(r.speed(40.0, -1), 0.3);
  EXPECT_FALSE(r.at_max(100.0, -1));
  // the first stair: settle + hold from t0
  EXPECT_DOUBLE_EQ(r.speed(t0 + 15.0 - 1e-9, t0), 0.3);
  EXPECT_EQ(r.stair(t0 + 15.0 - 1e-9, t0), 0);
  EXPECT_DOUBLE_EQ(r.stair_end(0, t0), t0 + 15.0);
  EXPECT_NEAR(r.speed(t0 + 15.0 + 1e-9, t0), 0.35, 1e-12);
  EXPECT_NEAR(r.speed(t0 + 34.0, t0), 0.40, 1e-12);
  EXPECT_DOUBLE_EQ(r.speed(t0 + 36.0, t0), 0.42);
  EXPECT_FALSE(r.at_max(t0 + 36.0, t0)) << "at max, but its hold has not ended";
  EXPECT_DOUBLE_EQ(r.stair_end(3, t0), t0 + 45.0);
  EXPECT_FALSE(r.at_max(t0 + 45.0 - 1e-9, t0));
  EXPECT_TRUE(r.at_max(t0 + 45.0, t0));
  EXPECT_EQ(r.stair(t0 + 80.0, t0), 3);  // past its end the last stair stays
  EXPECT_DOUBLE_EQ(r.speed(t0 + 80.0, t0), 0.42);
  // a max on the grid is the last grid stair; one a hair above it is too (no stair of 1e-12 m/s)
  r.max = 0.45;
  EXPECT_EQ(r.stairs(), 4);
  r.max = 0.45 + 1e-12;
  EXPECT_EQ(r.stairs(), 4);
  r.max = 0.3;
  EXPECT_EQ(r.stairs(), 1);
  // no max: it does not end
  r.max = std::numeric_limits<double>::infinity();
  EXPECT_EQ(r.stairs(), 0);
  EXPECT_NEAR(r.speed(t0 + 15.0 + 100.0, t0), 0.3 + 11 * 0.05, 1e-12);  // stair 11 starts at t0 + 5 + 110
  EXPECT_FALSE(r.at_max(1e6, t0));
}

TEST(SpeedRamp, StaircaseDistanceIsTheIntegralOfItsSpeedAndItsSlopeOnlyTheStartUps) {
  SpeedRamp r;
  r.base = 0.3, r.startup = 2.0, r.step = 0.05, r.hold = 1.0, r.settle = 0.5, r.max = 0.42;
  // a staircase that starts during the start-up (its first steps are on the start-up's speed,
  // capped at max), one after it; with and without a max
  for (const double mx : {0.42, std::numeric_limits<double>::infinity()}) {
    r.max = mx;
    for (const double t_rise : {-1.0, 0.1, 3.0})
      for (const double t : {0.3, 1.7, 2.5, 5.2, 9.0})
        // the midpoint rule is off by up to step * (t / 200000) / 2 at each jump (at most 4 here)
        EXPECT_NEAR(r.distance(t, t_rise), numeric_distance(r, t, t_rise), 5e-6)
            << "t = " << t << ", rise at " << t_rise << ", max " << mx;
  // one by hand: rise at 3 (after the start-up), t = 5.2: 0.3 m/s throughout, plus 0.05 from
  // 4.5 to 5.2 and another 0.05 from 5.2 on (the second jump is at 3 + 0.5 + 2 = 5.5: not yet)
  r.max = 0.42;
  EXPECT_NEAR(r.distance(5.2, 3.0), 0.3 * (0.5 * 2.0 + 3.2) + 0.05 * 0.7, 1e-12);
  }
  EXPECT_DOUBLE_EQ(r.slope(1.0, 0.1), 0.15);  // the start-up's 0.3 / 2
  EXPECT_EQ(r.slope(5.0, 0.1), 0.0);          // the steps are jumps, not fed forward
}

// [current]'s staircase keys: speed_step with step_hold (and step_settle), not with speed_ramp;
// speed_max ends it.
TEST(SpeedRamp, StaircaseCaseKeysAreChecked) {
  const std::string base = "[resolution]\ndx = 0.1\n[[phases]]\nname = \"water\"\nrho0 = 1000.0\n[time]\nend = 1.0\n"
                           "[flume]\nlength = 6.0\ndepth = 0.6\nwall_height = 1.0\n[current]\nspeed = 0.3\n";
  const Case c = parse_case(base + "speed_step = 0.05\nstep_hold = 8\nstep_settle = 3\nspeed_max = 0.5\n", "ok.toml");
  EXPECT_DOUBLE_EQ(c.current.speed_step, 0.05);
  EXPECT_DOUBLE_EQ(c.current.step_hold, 8.0);
  EXPECT_DOUBLE_EQ(c.current.step_settle, 3.0);
  EXPECT_DOUBLE_EQ(c.current.speed_max, 0.5);
  EXPECT_DOUBLE_EQ(parse_case(base + "speed_step = 0.05\nstep_hold = 8\n", "no-settle.toml").current.step_settle, 0.0);
  auto refused = [&](const std::string& keys, const std::string& words) {
    try {
      parse_case(base + keys, "bad.toml");
      ADD_FAILURE() << "accepted: " << keys;
    } catch (const CaseError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.toml"), std::string::npos) << m;
      EXPECT_NE(m.find(words), std::string::npos) << m;
    }
  };
  refused("speed_step = 0.05\n", "current.step_hold");                      // no hold
  refused("step_hold = 8\n", "current.speed_step > 0");                    // a hold without steps
  refused("step_settle = 8\n", "current.speed_step > 0");
  refused("speed_step = 0\nstep_hold = 8\n", "current.speed_step");       // no step
  refused("speed_step = -0.1\nstep_hold = 8\n", "current.speed_step");
  refused("speed_step = 0.05\nstep_hold = 0\n", "current.step_hold");      // no hold
  refused("speed_step = 0.05\nstep_hold = 8\nstep_settle = -1\n", "current.step_settle");
  refused("speed_step = 0.05\nstep_hold = 8\nspeed_ramp = 0.01\n", "give one of them");
  refused("speed_step = 0.05\nstep_hold = 8\nspeed_max = 0.2\n", "current.speed_max");  // below speed
  refused("speed_max = 0.5\n", "current.speed_ramp");  // neither a rise nor a staircase
}

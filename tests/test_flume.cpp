// The flume's components: the flap, the boom, the inlet and the absorber through their hooks,
// with either integrator, and their checkpoint state; and the two case sets of the paper's runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "core/errors.hpp"
#include "flume/absorber.hpp"
#include "flume/boom.hpp"
#include "flume/flap.hpp"
#include "flume/inlet.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"
#include "flume/spray_outlet.hpp"
#include "flume/tow.hpp"
#include "core/passes.hpp"
#include "io/case_file.hpp"

#include "test_util.hpp"

using namespace boomsph;

namespace {

// A short flume with a flap, an inlet, an absorber and a boom; `extra`: overrides.
Case small_flume(const std::vector<std::string>& extra = {}) {
  return parse_case(std::string(R"toml(
[case]
name = "small-flume"
[resolution]
dx = 0.05
)toml") + tu::kWaterAndLightOil + R"toml(
[time]
end = 1.0
[flume]
length = 4.0
depth = 0.6
wall_height = 1.0
[wavemaker]
amplitude = 6
period = 1.0
height = 1.0
[absorber]
x0 = 3.2
x1 = 4.0
[inlet]
phase = "oil"
x = 1.5
width = 0.4
speed = 0.2
duration = 0.5
[boom]
x0 = 2.8
speed = 0.5
ramp = 0.2
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
x_end = 1.0
)toml",
                    "small-flume.toml", extra);
}

TEST(Flume, ComponentsInHookOrder) {
  const Simulation sim(small_flume());
  const auto& cs = sim.system().components();
  ASSERT_EQ(cs.size(), 5u);
  EXPECT_STREQ(cs[0]->name(), "flap");
  EXPECT_STREQ(cs[1]->name(), "boom");
  EXPECT_STREQ(cs[2]->name(), "inlet");
  EXPECT_STREQ(cs[3]->name(), "absorber");
  EXPECT_STREQ(cs[4]->name(), "spray outlet");
  ASSERT_NE(sim.boom(), nullptr);
  ASSERT_NE(sim.flap(), nullptr);
  EXPECT_EQ(sim.system().bodies().size(), 2u);
}

// Both schemes move the bodies and release the oil: the tow follows its prescribed ramp, the
// flap its angle, and the inlet has released what its rows hold.
void expect_components_move(const std::vector<std::string>& sets) {
  Simulation sim(small_flume(sets));
  while (sim.time() < 0.3) sim.step();
  const double t = sim.time();
  const BoomDef& b = sim.config().boom;
  EXPECT_DOUBLE_EQ(sim.boom()->xc, Boom::tow_position(b.x0, b.speed, b.ramp, t));
  EXPECT_DOUBLE_EQ(sim.boom()->vx, -b.speed);
  double theta = 0, omega = 0;
  Flap::motion(sim.config().wavemaker, t, theta, omega);
  EXPECT_DOUBLE_EQ(sim.flap()->theta, theta);
  EXPECT_NE(sim.boom()->yc, sim.boom()->y_design);  // it heaves (free_heave)
  EXPECT_GT(sim.inlet_mass_released(), 0.0);
  // every boom particle sits where the pose puts it
  const Particles& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == sim.boom()->index()) {
      ASSERT_NEAR(P.x[i], sim.boom()->xc + P.lx[i], 1e-12);
      ASSERT_NEAR(P.y[i], sim.boom()->yc + P.ly[i], 1e-12);
    }
}

TEST(Flume, PositionVerletMovesTheBodiesAndReleasesOil) { expect_components_move({}); }

TEST(Flume, VerletSchemeMovesTheBodiesAndReleasesOil) {
  expect_components_move({"time.scheme=\"verlet\"", "physics.kernel_correction=false", "physics.smagorinsky_cs=0"});
}

// The domain's open top (domain.top = "open", the default): fluid thrown above the top is taken
// out the step it gets there, counted by phase, its oil kept in the oil account as escaped (the
// mass balance still closes); the lists are rebuilt; more than domain.top_out_max of the fluid
// stops the run as unstable, and with domain.top = "closed" one particle does.
void throw_up(Simulation& sim, std::size_t i) {
  Particles& P = sim.particles();
  P.y[i] = sim.grid().ymax - 1e-3;
  P.vy[i] = 50.0;  // above the top within one step
}

std::vector<std::size_t> fluid_of_phase(const Simulation& sim, int phase, std::size_t n) {
  std::vector<std::size_t> out;
  const Particles& P = sim.particles();
  for (std::size_t i = 0; i < P.size() && out.size() < n; ++i)
    if (P.is_fluid(i) && P.phase[i] == phase) out.push_back(i);
  return out;
}

TEST(Flume, OpenTopTakesOutSprayAndCountsIt) {
  Simulation sim(small_flume({"inlet.speed=1.0", "domain.top_out_max=0.01"}));
  OilTracker oil(sim);
  while (sim.time() < 0.2) sim.step(), oil.update(sim);
  const auto water = fluid_of_phase(sim, 0, 3), oils = fluid_of_phase(sim, 1, 1);
  ASSERT_EQ(water.size(), 3u);
  ASSERT_EQ(oils.size(), 1u) << "the inlet released no oil";
  const Particles& P = sim.particles();
  const std::size_t n0 = P.size();
  const double oil_vol = P.mass[oils[0]] / sim.rho0()[1];
  const OilAccount a0 = oil.account(sim);
  for (std::size_t i : water) throw_up(sim, i);
  throw_up(sim, oils[0]);
  const double released = sim.inlet_mass_released();
  sim.step();
  oil.update(sim);
  const SprayOutlet* out = sim.spray_outlet();
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->count(SprayOutlet::kTop).water, 3);
  EXPECT_EQ(out->count(SprayOutlet::kTop).oil, 1);
  EXPECT_DOUBLE_EQ(out->count(SprayOutlet::kTop).oil_volume, oil_vol);
  EXPECT_EQ(out->count(SprayOutlet::kBehindFlap).water, 0);
  const std::size_t made = static_cast<std::size_t>(std::lround((sim.inlet_mass_released() - released) / P.mass[oils[0]]));
  EXPECT_EQ(P.size(), n0 - 4 + made);
  for (std::size_t i = 0; i < P.size(); ++i) ASSERT_LE(P.y[i], sim.grid().ymax);
  EXPECT_EQ(sim.system().nlist.size(), P.size()) << "the neighbour list was not rebuilt after a removal";
  const OilAccount a = oil.account(sim);
  EXPECT_LT(a.mass_error, 1e-12);
  EXPECT_GE(a.escaped, a0.escaped + oil_vol - 1e-15);
  // its counts survive a checkpoint
  ArchiveWriter w;
  sim.save(w);
  Simulation b(small_flume({"inlet.speed=1.0", "domain.top_out_max=0.01"}));
  ArchiveReader r{w.buf};
  b.load(r);
  EXPECT_EQ(b.spray_outlet()->count(SprayOutlet::kTop).water, 3);
  EXPECT_DOUBLE_EQ(b.spray_outlet()->oil_volume(), oil_vol);
}

// Water that gets over the flap, behind its back face, is taken out as spray over the wave
// maker (wavemaker.back = "open", the default): it would otherwise fall on the floor behind the
// flap and through it (the literal fig7-waves at dx = 0.047 stopped so). The flap here leans
// (amplitude 6 degrees): the test is in its frame.
TEST(Flume, WaterBehindTheFlapIsTakenOut) {
  Simulation sim(small_flume({"domain.top_out_max=0.01"}));
  while (sim.time() < 0.2) sim.step();
  const Flap* flap = sim.flap();
  ASSERT_NE(flap, nullptr);
  ASSERT_NE(flap->theta, 0.0);
  Particles& P = sim.particles();
  const auto w = fluid_of_phase(sim, 0, 2);
  const double dx = 0.05, c = std::cos(flap->theta), s = std::sin(flap->theta);
  // one 1.5 spacings behind the hinge's line at 0.5 m up: 4 layers' worth behind the back face
  // (3 layers); one just in front of the face, which stays
  const double up = 0.5;
  P.x[w[0]] = flap->xc + c * (-4.0 * dx) - s * up, P.y[w[0]] = flap->yc + s * (-4.0 * dx) + c * up;
  P.vx[w[0]] = P.vy[w[0]] = 0;
  const long id_front = P.id[w[1]];
  P.x[w[1]] = flap->xc + c * (0.5 * dx) - s * (up + 0.2), P.y[w[1]] = flap->yc + s * (0.5 * dx) + c * (up + 0.2);
  P.vx[w[1]] = P.vy[w[1]] = 0;
  // one above the flap's top (1 m) and behind its back face, moving back over it toward the flume:
  // it stays; the same moving away is taken out
  const auto w2 = fluid_of_phase(sim, 0, 4);
  const long id_over = P.id[w2[2]];
  for (int k : {2, 3}) {
    P.x[w2[k]] = flap->xc + c * (-4.0 * dx) - s * 1.2, P.y[w2[k]] = flap->yc + s * (-4.0 * dx) + c * 1.2;
    P.vx[w2[k]] = k == 2 ? 1.0 : -1.0, P.vy[w2[k]] = 0;
  }
  P.x[w2[3]] -= s * 0.2, P.y[w2[3]] += c * 0.2;  // 0.2 m higher: not on top of the other
  sim.step();
  const SprayOutlet* out = sim.spray_outlet();
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->count(SprayOutlet::kBehindFlap).water, 2);
  EXPECT_EQ(out->count(SprayOutlet::kTop).water, 0);
  EXPECT_NE(std::find(P.id.begin(), P.id.end(), id_front), P.id.end()) << "the particle in front of the flap was taken out";
  EXPECT_NE(std::find(P.id.begin(), P.id.end(), id_over), P.id.end()) << "the particle over the flap moving back was taken out";
  // every fluid particle left below the flap's top is in front of its back face
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i) && -s * (P.x[i] - flap->xc) + c * (P.y[i] - flap->yc) < 1.0) {
      ASSERT_GE(c * (P.x[i] - flap->xc) + s * (P.y[i] - flap->yc), -3.5 * dx) << "fluid left behind the flap";
    }
}

TEST(Flume, TooMuchSprayOrAClosedTopStopsTheRun) {
  {
    Simulation sim(small_flume({"domain.top=\"closed\"", "wavemaker.back=\"closed\""}));
    sim.step();
    EXPECT_EQ(sim.spray_outlet(), nullptr);
    throw_up(sim, fluid_of_phase(sim, 0, 1)[0]);
    // one step may not rebuild the list: a few steps do
    EXPECT_THROW(for (int k = 0; k < 50; ++k) sim.step(), InstabilityError);
  }
  Simulation sim(small_flume({"domain.top_out_max=0.01"}));
  sim.step();
  const auto n = static_cast<std::size_t>(std::ceil(0.01 * static_cast<double>(sim.fluid_count())));
  ASSERT_GE(n, 2u);
  const auto some = fluid_of_phase(sim, 0, n + 1);
  for (std::size_t k = 0; k < n; ++k) throw_up(sim, some[k]);
  sim.step();  // n may leave
  EXPECT_EQ(sim.spray_outlet()->count(SprayOutlet::kTop).water, static_cast<long>(n));
  const auto more = fluid_of_phase(sim, 0, 1);
  throw_up(sim, more[0]);
  try {
    sim.step();
    FAIL() << "one more than domain.top_out_max left and the run went on";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("domain.top_out_max"), std::string::npos) << e.what();
  }
}

// The water fills a walled flume from wall to wall: its columns' cells end at the right wall's
// face, a whole number of spacings from x = 0 (within dx/2 of flume.length), and none is removed
// for standing too close to the wall, whether or not dx divides the length (3 m: 0.05 does,
// 0.047 does not; with the wall at x = 3 m the last column stood 0.83 dx from it and was removed).
TEST(Flume, WaterFillsTheFlumeFromWallToWall) {
  for (const double dx : {0.05, 0.047, 0.035}) {
    const Case c = parse_case(std::string(R"toml(
[case]
name = "tank"
[resolution]
dx = )toml") + std::to_string(dx) + R"toml(
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[time]
end = 1.0
[flume]
length = 3.0
depth = 1.5
wall_height = 2.0
)toml",
                              "tank.toml", {});
    const Simulation sim(c);
    const Particles& P = sim.particles();
    const double columns = cells_along(3.0, dx), rows = cells_along(1.5, dx);
    std::size_t fluid = 0;
    double fluid_max = -1e300, wall_min = 1e300;  // the last column; the right wall's first layer
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.is_fluid(i)) ++fluid, fluid_max = std::max(fluid_max, P.x[i]);
      else if (P.y[i] > 0 && P.x[i] > 1.5) wall_min = std::min(wall_min, P.x[i]);
    }
    EXPECT_EQ(fluid, static_cast<std::size_t>(columns * rows)) << "dx = " << dx;
    EXPECT_NEAR(fluid_max, (columns - 0.5) * dx, 1e-9) << "dx = " << dx;
    EXPECT_NEAR(wall_min - fluid_max, dx, 1e-9) << "the right wall's first layer, dx = " << dx;
    EXPECT_NEAR(c.flume_length(), 3.0, 0.5 * dx);
  }
}

// resolution.jitter moves every fluid particle, and no solid one, by up to jitter * dx in x and
// in y from its lattice site; the same seed gives the same start, another seed another one, and
// jitter = 0 (the default) the lattice itself.
TEST(Flume, JitterPerturbsTheFluidWithinItsAmplitude) {
  const Simulation lattice(small_flume());
  const Simulation a(small_flume({"resolution.jitter=0.01", "resolution.seed=3"}));
  const Simulation b(small_flume({"resolution.jitter=0.01", "resolution.seed=3"}));
  const Simulation c(small_flume({"resolution.jitter=0.01", "resolution.seed=4"}));
  const Particles &L = lattice.particles(), &A = a.particles(), &B = b.particles(), &C = c.particles();
  ASSERT_EQ(A.size(), L.size());
  ASSERT_EQ(C.size(), L.size());
  const double amp = 0.01 * 0.05;
  double largest = 0;
  std::size_t moved = 0, fluid = 0, differ = 0;
  for (std::size_t i = 0; i < L.size(); ++i) {
    const double dxi = A.x[i] - L.x[i], dyi = A.y[i] - L.y[i];
    if (!L.is_fluid(i)) {
      EXPECT_EQ(dxi, 0.0) << "solid particle " << i;
      EXPECT_EQ(dyi, 0.0) << "solid particle " << i;
      continue;
    }
    ++fluid;
    largest = std::max({largest, std::abs(dxi), std::abs(dyi)});
    moved += dxi != 0 && dyi != 0;
    differ += C.x[i] != A.x[i] || C.y[i] != A.y[i];
    EXPECT_EQ(A.x[i], B.x[i]);
    EXPECT_EQ(A.y[i], B.y[i]);
  }
  ASSERT_GT(fluid, 100u);
  EXPECT_LE(largest, amp);
  EXPECT_GT(largest, 0.9 * amp) << "the offsets fill the interval";
  EXPECT_EQ(moved, fluid);
  EXPECT_EQ(differ, fluid) << "another seed moves every particle elsewhere";
}

// The inlet releases all it should where flume.depth is not a whole number of spacings: the
// water is filled to the nearest whole cell, here 13 rows of 0.05 m for a depth of 0.63 m, so its
// top lies 0.02 m above flume.depth; rows made half a spacing above flume.depth would overlap the
// water's top row and never be made (they were not, and no oil came in).
TEST(Flume, InletReleasesAboveWaterFilledAboveTheDepth) {
  for (const char* depth : {"flume.depth=0.6", "flume.depth=0.63"}) {
    Simulation sim(small_flume({depth, "wavemaker.amplitude=0", "boom.speed=0.01", "inlet.duration=0.15"}));
    while (sim.time() < 0.2) sim.step();
    EXPECT_NEAR(sim.inlet_mass_released(), sim.inlet_mass_planned(), 1e-9 * sim.inlet_mass_planned()) << depth;
  }
}

// A slot whose particle would land within 0.8 dx of oil already there is skipped, and the row's
// other particles carry its mass: one oil particle put just left of the zone [1.3, 1.7] m at the
// inlet's height (0.03 m from the first slot, 0.8 dx = 0.04 m) takes the first row's first slot,
// and the release is still the planned speed x width x duration, each particle within 25% of its
// share sx x sy.
TEST(Flume, InletCarriesTheMassOfASkippedSlot) {
  Simulation sim(small_flume({"wavemaker.amplitude=0", "boom.speed=0.01", "slick=[{phase=\"oil\", min=[1.27, 0.6], max=[1.32, 0.65]}]"}));
  const Particles& P = sim.system().P;
  auto oil = [&] {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i) && P.phase[i] == 1) v.push_back(i);
    return v;
  };
  ASSERT_EQ(oil().size(), 1u);
  EXPECT_NEAR(P.x[oil()[0]], 1.295, 1e-9);
  EXPECT_NEAR(P.y[oil()[0]], 0.625, 1e-9);
  const std::int32_t slick_id = P.id[oil()[0]];  // the cell sort reorders the particles: known by id
  while (sim.time() < 0.6) sim.step();
  const double share = 850.0 * 0.05 * 0.05;  // rho0 sx sy: 8 slots of 0.05 m, 2 rows 0.05 m apart
  const auto made = oil();
  EXPECT_LT(made.size(), 1u + 16u) << "no slot was skipped";
  EXPECT_NEAR(sim.inlet_mass_released(), sim.inlet_mass_planned(), 1e-9 * sim.inlet_mass_planned());
  EXPECT_NEAR(sim.inlet_mass_planned(), 16 * share, 1e-9);
  for (const std::size_t i : made) {
    if (P.id[i] == slick_id) continue;
    EXPECT_GE(P.mass[i], share * (1 - 1e-12));
    EXPECT_LE(P.mass[i], 1.25 * share * (1 + 1e-12));
  }
}

TEST(Flume, AbsorberDragsOnlyInsideItsZone) {
  Simulation sim(small_flume());
  System& S = sim.system();
  Particles& P = S.P;
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.vx[i] = 0.3, P.vy[i] = 0.0, P.ax[i] = 0.0, P.ay[i] = 0.0;
  }
  Absorber* ab = S.find<Absorber>();
  ASSERT_NE(ab, nullptr);
  ab->forces(S);
  const AbsorberDef& d = sim.config().absorber;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    if (P.x[i] < d.x0 || P.x[i] > d.x1) {
      ASSERT_EQ(P.ax[i], 0.0) << "x = " << P.x[i];
    } else {
      // (24): u (nu n_w / K_p + C_f n_w^2 |u| / sqrt(K_p))
      const double nu = S.nu[static_cast<std::size_t>(P.phase[i])];
      const double k = nu * d.n_w / d.Kp + d.Cf * d.n_w * d.n_w / std::sqrt(d.Kp) * 0.3;
      ASSERT_NEAR(P.ax[i], -k * 0.3, 1e-9 * k);
    }
  }
  // its time-step limit is that of the explicit drag, 1/(2k)
  const double nu = S.nu[0];
  const double k = nu * d.n_w / d.Kp + d.Cf * d.n_w * d.n_w / std::sqrt(d.Kp) * 0.3;
  EXPECT_NEAR(ab->dt_limit(S), 0.5 / k, 1e-9 / k);
}

// Each component's checkpoint state: saved after 40 steps, loaded into the same component of a
// fresh simulation, saved again, gives the same bytes; and the whole simulation continues bit
// for bit from it.
void expect_state_round_trips(const std::vector<std::string>& sets) {
  Simulation a(small_flume(sets));
  for (int k = 0; k < 40; ++k) a.step();
  Simulation b(small_flume(sets));
  const auto& ca = a.system().components();
  const auto& cb = b.system().components();
  for (std::size_t k = 0; k < ca.size(); ++k) {
    ArchiveWriter w;
    ca[k]->save(w);
    ArchiveReader r{w.buf};
    cb[k]->load(r);
    EXPECT_EQ(r.pos, w.buf.size()) << ca[k]->name();
    ArchiveWriter w2;
    cb[k]->save(w2);
    EXPECT_EQ(w.buf, w2.buf) << ca[k]->name();
  }
  EXPECT_EQ(b.inlet_mass_released(), a.inlet_mass_released());
  ArchiveWriter w;
  a.save(w);
  Simulation c(small_flume(sets));
  ArchiveReader r{w.buf};
  c.load(r);
  for (int k = 0; k < 40; ++k) a.step(), c.step();
  EXPECT_EQ(a.particles().x, c.particles().x);
  EXPECT_EQ(a.particles().vy, c.particles().vy);
  EXPECT_EQ(a.particles().rho, c.particles().rho);
  EXPECT_EQ(a.boom()->yc, c.boom()->yc);
  EXPECT_EQ(a.inlet_mass_released(), c.inlet_mass_released());
}

TEST(Flume, EveryComponentsStateRoundTrips) { expect_state_round_trips({}); }

// the Verlet scheme with the full model: the correction matrix and the Reynolds stress it carries
// from one pass to the next are part of the state
TEST(Flume, EveryComponentsStateRoundTripsWithTheVerletScheme) { expect_state_round_trips({"time.scheme=\"verlet\""}); }

// The physical boom (docs/model.md §3.7) is the same at every dx: its mass from B/W and the
// geometry, M = rho (W H / (B/W) + L t) = 1000 (0.3 x 0.2 / 4 + 0.2 x 0.02) = 19 kg/m; its float
// draws (M - rho L t) / (rho W) = 0.05 m, a quarter of its height; its reserve buoyancy is
// rho g W (H - 0.05) = 441.45 N/m; its top stands 0.15 m above the still water (depth 0.6 m).
TEST(Flume, PhysicalBoomIsTheSameAtEveryResolution) {
  for (const char* dx : {"resolution.dx=0.05", "resolution.dx=0.025"}) {
    const Simulation sim(small_flume({dx}));
    const Boom& b = *sim.boom();
    const BoomDesign& d = b.design();
    EXPECT_FALSE(d.legacy);
    EXPECT_NEAR(b.mass, 19.0, 1e-9) << dx;
    EXPECT_NEAR(d.float_draft, 0.05, 1e-12) << dx;
    EXPECT_NEAR(b.yc, 0.6 + 0.1 - 0.05, 1e-12) << dx;
    EXPECT_NEAR(b.draft, 0.05 + 0.2, 1e-12) << dx;
    EXPECT_NEAR(b.freeboard, 0.15, 1e-12) << dx;
    EXPECT_NEAR(d.buoyancy_ratio, 4.0, 1e-12) << dx;
    EXPECT_NEAR(d.reserve_buoyancy, 1000 * 9.81 * 0.3 * 0.15, 1e-9) << dx;
    // the skirt's particles: two layers at either dx (0.02 m is thinner than both)
    EXPECT_EQ(d.skirt_layers, 2) << dx;
  }
  // a skirt thicker than three spacings gets that many layers
  const Simulation thick(small_flume({"resolution.dx=0.025", "boom.skirt_thickness=0.075"}));
  EXPECT_EQ(thick.boom()->design().skirt_layers, 3);
  // boom.mass instead of B/W: the float carries what the skirt does not
  const Simulation heavy(small_flume({"boom.mass=34.0"}));
  EXPECT_NEAR(heavy.boom()->design().float_draft, (34.0 - 4.0) / 300.0, 1e-12);
  EXPECT_NEAR(heavy.boom()->design().buoyancy_ratio, 60.0 / 30.0, 1e-12);
}

// Under the earlier mid-float rule the mass comes from the particles below the float's
// mid-height, so it changes with dx, and the float's centre starts on the waterline.
TEST(Flume, MidFloatBoomComesFromItsParticles) {
  const Simulation a(small_flume({"boom.mass_rule=\"mid_float\"", "resolution.dx=0.05"}));
  const Simulation b(small_flume({"boom.mass_rule=\"mid_float\"", "resolution.dx=0.025"}));
  EXPECT_TRUE(a.boom()->design().legacy);
  EXPECT_NEAR(a.boom()->yc, 0.6, 1e-12);
  // the float's lower half (0.3 x 0.1) and a skirt two particles thick (0.2 x 2 dx)
  EXPECT_NEAR(a.boom()->mass, 1000 * (0.03 + 0.2 * 0.1), 0.05 * 50.0);
  EXPECT_NEAR(b.boom()->mass, 1000 * (0.03 + 0.2 * 0.05), 0.05 * 40.0);
  EXPECT_GT(a.boom()->mass - b.boom()->mass, 5.0);
}

// The pressure a body's particles carry (the extrapolation of Adami, Hu & Adams 2012) is that of
// the fluid's pressure gradient rho (g - a): in free fall (a = g) a body's particles carry just
// the fluid's pressure, wherever they sit; accelerating upward at g they carry twice the
// hydrostatic difference they carry at rest.
TEST(Flume, BodyParticlesCarryThePressureOfGravityLessTheirAcceleration) {
  Simulation sim(small_flume({"boom.speed=0"}));
  sim.step();  // the neighbour lists
  System& S = sim.system();
  Particles& P = S.P;
  Boom& boom = const_cast<Boom&>(*sim.boom());
  const double p0 = 5000.0;
  auto pressures = [&](double ay) {
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) P.p[i] = p0;
    boom.acc_x = 0, boom.acc_y = ay, boom.acc_theta = 0;
    wall_pressures(S);
    std::vector<double> p;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.body[i] == boom.index()) p.push_back(P.p[i]);
    return p;
  };
  const std::vector<double> rest = pressures(0.0), fall = pressures(-9.81), up = pressures(9.81);
  int wetted = 0;
  for (std::size_t k = 0; k < rest.size(); ++k) {
    if (rest[k] == 0.0) continue;  // no fluid near it
    ++wetted;
    EXPECT_NEAR(fall[k], p0, 1e-9 * p0) << k;
    EXPECT_NEAR(up[k] - p0, 2.0 * (rest[k] - p0), 1e-9 * p0) << k;
  }
  EXPECT_GT(wetted, 10);
}

// A point of a spinning body accelerates toward its centre at omega^2 r, plus alpha x r.
TEST(Flume, RigidBodyPointAcceleration) {
  Boom b(0, BoomDef{}, BoomDesign{}, {0.0, -9.81});
  b.xc = 1.0, b.yc = 2.0, b.omega = 3.0, b.acc_theta = 0.5, b.acc_x = 0.1, b.acc_y = -0.2;
  const Vec2 a = b.acceleration_at(1.5, 2.0);  // r = (0.5, 0)
  EXPECT_NEAR(a[0], 0.1 - 9.0 * 0.5, 1e-12);
  EXPECT_NEAR(a[1], -0.2 + 0.5 * 0.5, 1e-12);
}

TEST(Flume, AbsorberWeight) {
  AbsorberDef ab;
  ab.enabled = true;
  ab.x0 = 10.0, ab.x1 = 16.0;
  // the paper's uniform layer: the drag of (24) in full on [x0, x1], nothing outside
  EXPECT_EQ(ab.weight(9.999), 0.0);
  EXPECT_EQ(ab.weight(10.0), 1.0);
  EXPECT_EQ(ab.weight(13.0), 1.0);
  EXPECT_EQ(ab.weight(16.0), 1.0);
  EXPECT_EQ(ab.weight(16.001), 0.0);
  ab.profile = AbsorberDef::Profile::Ramp;
  ab.ramp_power = 2.0;
  ab.scale = 0.5;
  EXPECT_EQ(ab.weight(10.0), 0.0);
  EXPECT_NEAR(ab.weight(13.0), 0.5 * 0.25, 1e-15);
  EXPECT_NEAR(ab.weight(16.0), 0.5, 1e-15);
  EXPECT_EQ(ab.weight(16.001), 0.0);
  ab.enabled = false;
  EXPECT_EQ(ab.weight(13.0), 0.0);
}

}  // namespace

namespace {
// Every case file shipped under cases/ loads (a renamed or removed key would name the file and
// line here rather than in a user's run).
TEST(CaseSets, EveryShippedCaseLoads) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(BOOMSPH_SOURCE_DIR) / "cases")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(load_case(e.path().string()));
    ++n;
  }
  EXPECT_GT(n, 20);
}

// The two case sets (docs/model.md §6): cases/consistent/ holds the same runs as cases/paper/,
// file for file, and differs from it only in the interface terms and the free surface.
TEST(CaseSets, ConsistentSetIsThePaperSetWithTheConvergingInterfaceTerms) {
  namespace fs = std::filesystem;
  const fs::path paper = fs::path(BOOMSPH_SOURCE_DIR) / "cases" / "paper";
  const fs::path consistent = fs::path(BOOMSPH_SOURCE_DIR) / "cases" / "consistent";
  std::vector<std::string> a, b;
  for (const auto& e : fs::directory_iterator(paper)) a.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(consistent)) b.push_back(e.path().filename().string());
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a.size(), 8u);
  EXPECT_EQ(a, b) << "the same eight files in both sets";
  for (const auto& f : a) {
    SCOPED_TRACE(f);
    const Case p = load_case((paper / f).string()), c = load_case((consistent / f).string());
    // the paper's terms as printed
    EXPECT_EQ(p.interface_viscosity, Model::InterfaceViscosity::Sum);
    EXPECT_EQ(p.interface_term, Model::InterfaceTerm::Paper);
    EXPECT_EQ(p.interface_cp, 0.2);
    EXPECT_EQ(p.pressure_form, Model::PressureForm::Paper);
    // the consistent model's (docs/validation.md, "Oil drift" and "Two-layer column")
    EXPECT_EQ(c.interface_viscosity, Model::InterfaceViscosity::Harmonic);
    EXPECT_EQ(c.interface_cp, 0.0);
    // Colagrossi's pressure form: an oil particle among water feels its own buoyancy
    // (docs/validation.md, "Interface models under shear")
    EXPECT_EQ(c.pressure_form, Model::PressureForm::Colagrossi);
    EXPECT_EQ(p.interface_pressure, 0.0);
    EXPECT_EQ(c.interface_pressure, 0.0);
    // the paper's free-surface rule (19) alone, and the consistent model's beside it (docs/model.md §6.2)
    EXPECT_EQ(p.free_surface_lambda, 0.0);
    EXPECT_EQ(p.free_surface_lambda_cap, 0.0);
    EXPECT_EQ(c.free_surface_lambda, 0.55);
    EXPECT_EQ(c.free_surface_lambda_cap, 0.75);
    EXPECT_EQ(c.free_surface_beta, p.free_surface_beta);
    // everything else the same
    EXPECT_EQ(c.name, p.name);
    EXPECT_EQ(c.dx, p.dx);
    EXPECT_EQ(c.h_over_dx, p.h_over_dx);
    EXPECT_EQ(c.kernel, p.kernel);
    ASSERT_EQ(c.phases.size(), p.phases.size());
    for (std::size_t i = 0; i < p.phases.size(); ++i) {
      EXPECT_EQ(c.phases[i].name, p.phases[i].name);
      EXPECT_EQ(c.phases[i].rho0, p.phases[i].rho0);
      EXPECT_EQ(c.phases[i].nu, p.phases[i].nu);
      EXPECT_EQ(c.phases[i].role, p.phases[i].role);
    }
    EXPECT_EQ(c.shepard_interval, p.shepard_interval);
    EXPECT_EQ(c.free_surface_beta, p.free_surface_beta);
    EXPECT_EQ(c.smagorinsky_cs, p.smagorinsky_cs);
    EXPECT_EQ(c.wall_pressure, p.wall_pressure);
    EXPECT_EQ(c.wall_no_slip, p.wall_no_slip);
    EXPECT_EQ(c.kernel_correction, p.kernel_correction);
    EXPECT_EQ(c.scheme, p.scheme);
    EXPECT_EQ(c.t_end, p.t_end);
    EXPECT_EQ(c.output_interval, p.output_interval);
    EXPECT_EQ(c.picture_times, p.picture_times);
    EXPECT_EQ(c.zoom, p.zoom);
    EXPECT_EQ(c.flume.length, p.flume.length);
    EXPECT_EQ(c.flume.depth, p.flume.depth);
    EXPECT_EQ(c.flume.wall_height, p.flume.wall_height);
    EXPECT_EQ(c.wavemaker.amplitude_deg, p.wavemaker.amplitude_deg);
    EXPECT_EQ(c.wavemaker.period, p.wavemaker.period);
    EXPECT_EQ(c.absorber.x0, p.absorber.x0);
    EXPECT_EQ(c.absorber.x1, p.absorber.x1);
    EXPECT_EQ(c.absorber.Kp, p.absorber.Kp);
    EXPECT_EQ(c.absorber.Cf, p.absorber.Cf);
    EXPECT_EQ(c.absorber.profile, p.absorber.profile);
    EXPECT_EQ(c.inlet.phase, p.inlet.phase);
    EXPECT_EQ(c.inlet.x_center, p.inlet.x_center);
    EXPECT_EQ(c.inlet.width, p.inlet.width);
    EXPECT_EQ(c.inlet.speed, p.inlet.speed);
    EXPECT_EQ(c.inlet.duration, p.inlet.duration);
    EXPECT_EQ(c.boom.x0, p.boom.x0);
    EXPECT_EQ(c.boom.speed, p.boom.speed);
    EXPECT_EQ(c.boom.ramp, p.boom.ramp);
    EXPECT_EQ(c.boom.skirt_angle_deg, p.boom.skirt_angle_deg);
    EXPECT_EQ(c.boom.x_end, p.boom.x_end);
    EXPECT_EQ(c.failure.threshold, p.failure.threshold);
  }
}
}  // namespace

// The towed boom's path against the inlet (flume/tow.hpp): the boom's float (0.3 m wide) starts
// at x0 = 6 m and is towed at 1.2 m/s after a 0.5-s ramp, so its upstream face, widened by dx =
// 0.1, reaches the inlet's zone [3.5, 4.5] after 1.25 m: at t = 0.25 + 1.25 / 1.2 = 1.2917 s.
TEST(Tow, BoomMeetsThePouringInletWhenItsFaceReachesTheZone) {
  Case c = parse_case(std::string(R"toml(
[resolution]
dx = 0.1
)toml") + tu::kWaterAndLightOil + R"toml(
[time]
end = 3.0
[flume]
length = 12.0
depth = 1.0
wall_height = 1.6
[inlet]
phase = "oil"
x = 4.0
width = 1.0
speed = 0.2
duration = 1.0
[boom]
x0 = 6.0
x_end = 1.0
speed = 1.2
float_width = 0.3
float_height = 0.2
skirt_length = 0.3
)toml",
                      "tow.toml");
  // pouring for 1 s, it has stopped before the boom arrives: the case loads
  EXPECT_LT(boom_meets_pouring_inlet(c), 0);
  c.inlet.duration = 2.0;
  EXPECT_NEAR(boom_meets_pouring_inlet(c), 0.25 + 1.25 / 1.2, 2e-3);
  // a tow that ends before the inlet never reaches it, nor does a run that ends first
  c.boom.x_end = 5.0;
  EXPECT_LT(boom_meets_pouring_inlet(c), 0);
  c.boom.x_end = 1.0;
  c.t_end = 1.2;
  EXPECT_LT(boom_meets_pouring_inlet(c), 0);
  c.t_end = 3.0;
  // a skirt raked 30 degrees forward: its tip 0.3 sin 30 = 0.15 m ahead of the centre, with half
  // the skirt's 0.02 m thickness, leads the float's face (0.15 m) by 0.01 m: it arrives sooner
  c.boom.x_end = 1.0;
  c.boom.skirt_angle_deg = -30.0;
  EXPECT_NEAR(boom_meets_pouring_inlet(c), 0.25 + (1.25 - 0.01) / 1.2, 2e-3);
  // a boom that starts past boom.x_end ends its run at once, before it gets there
  c.boom.x_end = 6.5;
  EXPECT_LT(boom_meets_pouring_inlet(c), 0);
  // the boom over the inlet from the start
  c.boom.x0 = 4.2;
  c.boom.x_end = 1.0;
  EXPECT_DOUBLE_EQ(boom_meets_pouring_inlet(c), 0.0);
  // held (boom.speed = 0) clear of the zone, it never reaches it
  c.boom.x0 = 6.0;
  c.boom.speed = 0.0;
  EXPECT_LT(boom_meets_pouring_inlet(c), 0);
}

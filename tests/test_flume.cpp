// The flume's components: the flap, the boom, the inlet and the absorber through their hooks,
// with either integrator, and their checkpoint state.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/archive.hpp"
#include "flume/absorber.hpp"
#include "flume/boom.hpp"
#include "flume/flap.hpp"
#include "flume/inlet.hpp"
#include "flume/simulation.hpp"
#include "io/case_file.hpp"

using namespace boomsph;

namespace {

// A short flume with a flap, an inlet, an absorber and a boom; `extra`: overrides.
Case small_flume(const std::vector<std::string>& extra = {}) {
  return parse_case(R"toml(
[case]
name = "small-flume"
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[phases]]
name = "oil"
rho0 = 850.0
nu = 3.32e-6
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
  ASSERT_EQ(cs.size(), 4u);
  EXPECT_STREQ(cs[0]->name(), "flap");
  EXPECT_STREQ(cs[1]->name(), "boom");
  EXPECT_STREQ(cs[2]->name(), "inlet");
  EXPECT_STREQ(cs[3]->name(), "absorber");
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

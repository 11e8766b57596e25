// The components' hooks: the integrators call them in the documented order; a rigid body's
// placing and its checkpoint state; and a whole system saved and loaded continues bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/passes.hpp"
#include "core/rigid_body.hpp"
#include "core/system.hpp"
#include "core_util.hpp"

namespace boomsph {
namespace {

class Recorder : public Component {
public:
  explicit Recorder(std::vector<std::string>& log) : log_(log) {}
  const char* name() const override { return "recorder"; }
  void forces(System&) override { log_.push_back("forces"); }
  void kick(System&, double) override { log_.push_back("kick"); }
  void drift(System&, double) override { log_.push_back("drift"); }
  void emit(System&) override { log_.push_back("emit"); }
  void constrain(System&) override { log_.push_back("constrain"); }

private:
  std::vector<std::string>& log_;
};

std::vector<std::string> one_step_hooks(Model::Scheme scheme) {
  Model m = testing::water_model(0.05);
  m.scheme = scheme;
  m.kernel_correction = scheme == Model::Scheme::PositionVerlet;
  m.smagorinsky_cs = 0;
  auto S = testing::make_system(m, testing::lattice(6, 6, 0.05, true), 0.3, 5.0);
  std::vector<std::string> log;
  S->add(std::make_unique<Recorder>(log));
  S->step();
  log.clear();
  S->step();  // the second step: the rates of the first are valid
  return log;
}

TEST(Components, PositionVerletCallsTheHooksInOrder) {
  // docs/architecture.md: kick and drift half a step, emit and constrain at the half step, the
  // second drift, the forces at the end of the step, constrain, the last kick
  const std::vector<std::string> want = {"kick", "drift", "emit", "constrain", "drift", "forces", "constrain", "kick"};
  EXPECT_EQ(one_step_hooks(Model::Scheme::PositionVerlet), want);
}

TEST(Components, VerletCallsTheHooksInOrder) {
  const std::vector<std::string> want = {"kick", "drift", "emit", "constrain", "forces", "kick", "constrain"};
  EXPECT_EQ(one_step_hooks(Model::Scheme::Verlet), want);
}

class Plate : public RigidBody {
public:
  using RigidBody::RigidBody;
};

TEST(Components, RigidBodyPlacesItsParticlesFromItsPose) {
  Model m = testing::water_model(0.05);
  Particles P = testing::lattice(4, 4, 0.05, false);
  const std::size_t i = P.add(0, 0, 0, 0, 1000, 1, -1, Kind::Body, 0);
  P.lx[i] = 0.1, P.ly[i] = 0.0;
  auto S = testing::make_system(m, std::move(P), 0.5, 5.0);
  auto plate = std::make_unique<Plate>(0, "plate");
  Plate* b = plate.get();
  S->add_body(std::move(plate));
  b->xc = 1.0, b->yc = 2.0, b->theta = std::numbers::pi / 2, b->vx = 0.5, b->omega = 3.0;
  b->place_particles(*S);
  std::size_t k = 0;
  while (S->P.body[k] != 0) ++k;
  // rotated a quarter turn: (0.1, 0) -> (0, 0.1); v = (vx, vy) + omega x r = (0.5 - 0.3, 0)
  EXPECT_NEAR(S->P.x[k], 1.0, 1e-12);
  EXPECT_NEAR(S->P.y[k], 2.1, 1e-12);
  EXPECT_NEAR(S->P.vx[k], 0.5 - 3.0 * 0.1, 1e-12);
  EXPECT_NEAR(S->P.vy[k], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(b->max_speed(*S), 0.5);
  // its checkpoint state round trip
  b->fx = 7, b->fy = -8, b->torque = 9;
  ArchiveWriter w;
  b->save(w);
  Plate c(0, "copy");
  ArchiveReader r{w.buf};
  c.load(r);
  EXPECT_EQ(r.pos, w.buf.size());
  for (auto [u, v] : {std::pair{b->xc, c.xc}, {b->yc, c.yc}, {b->theta, c.theta}, {b->vx, c.vx}, {b->vy, c.vy},
                      {b->omega, c.omega}, {b->fx, c.fx}, {b->fy, c.fy}, {b->torque, c.torque}})
    EXPECT_EQ(u, v);
  // a short buffer is refused, not read past
  const std::string half = w.buf.substr(0, w.buf.size() / 2);
  ArchiveReader rs{half};
  EXPECT_THROW(c.load(rs), ArchiveError);
}

std::unique_ptr<System> sloshing_tank() {
  Model m = testing::water_model(0.02);
  m.gravity = {0.0, -9.81};
  auto P = testing::lattice(20, 10, 0.02, true);
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i)) P.vx[i] = 0.2 * std::sin(3.0 * P.y[i]);
  return testing::make_system(m, std::move(P), 0.2, 20.0);
}

TEST(Components, SystemStateRoundTripContinuesBitForBit) {
  auto A = sloshing_tank();
  for (int k = 0; k < 30; ++k) A->step();
  ArchiveWriter w;
  save_state(*A, w);
  auto B = sloshing_tank();
  ArchiveReader r{w.buf};
  load_state(*B, r);
  EXPECT_EQ(r.pos, w.buf.size());
  for (int k = 0; k < 30; ++k) {
    A->step();
    B->step();
  }
  EXPECT_EQ(A->steps, B->steps);
  EXPECT_EQ(A->t, B->t);
  EXPECT_EQ(A->P.x, B->P.x);
  EXPECT_EQ(A->P.y, B->P.y);
  EXPECT_EQ(A->P.vx, B->P.vx);
  EXPECT_EQ(A->P.rho, B->P.rho);
  // a truncated state is refused, not read past
  const std::string cut = w.buf.substr(0, w.buf.size() / 3);
  ArchiveReader rt{cut};
  auto E = sloshing_tank();
  EXPECT_THROW(load_state(*E, rt), ArchiveError);
}

}  // namespace
}  // namespace boomsph

// Each integrator on a harmonic oscillator, for a fluid particle (a spring force added by a
// component's forces hook) and for a rigid body (a spring in its kick): the error at a fixed time
// falls as dt^2 (second order), and the energy of the oscillation is kept.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/passes.hpp"
#include "core/rigid_body.hpp"
#include "core/system.hpp"
#include "core_util.hpp"

namespace boomsph {
namespace {

constexpr double kOmega = 2.0 * std::numbers::pi;  // period 1 s
constexpr double kA = 0.01;                        // amplitude, m

// a = -omega^2 (x - x0) on every fluid particle
class Spring : public Component {
public:
  explicit Spring(double x0) : x0_(x0) {}
  const char* name() const override { return "spring"; }
  void forces(System& S) override {
    for (std::size_t i = 0; i < S.P.size(); ++i)
      if (S.P.is_fluid(i)) S.P.ax[i] += -kOmega * kOmega * (S.P.x[i] - x0_);
  }

private:
  double x0_;
};

// a body on a vertical spring: dv/dt = -omega^2 (yc - y0)
class SpringBody : public RigidBody {
public:
  SpringBody(int index, double y0) : RigidBody(index, "spring body"), y0_(y0) {}
  void kick(System& S, double dt) override {
    vy += dt * (-kOmega * kOmega * (yc - y0_));
    place_particles(S);
  }
  void drift(System& S, double dt) override {
    yc += dt * vy;
    place_particles(S);
  }

private:
  double y0_;
};

struct Result {
  double fluid_error, body_error;
};

// one fluid particle and one body particle, far apart, both started at +A at rest; to t = 1 s
// (one period) with steps of dt
Result oscillate(Model::Scheme scheme, double dt) {
  Model m = testing::water_model(0.01);
  m.scheme = scheme;
  m.verlet_steps = 1000000000;  // one Euler step, the first
  m.kernel_correction = false;
  m.smagorinsky_cs = 0;
  m.shepard_interval = 0;
  m.free_surface_beta = 0;
  m.dt_min = 1e-12;
  Particles P;
  const double x0 = 0.5, y0 = 0.5;
  P.add(x0 + kA, 0.5, 0, 0, 1000, 0.1, 0, Kind::Fluid);
  const std::size_t b = P.add(0.1, y0 + kA, 0, 0, 1000, 0.1, -1, Kind::Body, 0);
  P.lx[b] = 0, P.ly[b] = 0;
  for (std::size_t i = 0; i < P.size(); ++i) P.id[i] = static_cast<std::int32_t>(i);
  System S(m, std::move(P), Box{{0, 0}, {1, 1}}, 0.01);
  auto body = std::make_unique<SpringBody>(0, y0);
  body->xc = 0.1, body->yc = y0 + kA, body->mass = 1;
  SpringBody* bp = body.get();
  S.add_body(std::move(body));
  S.add(std::make_unique<Spring>(x0));
  const long n = std::lround(1.0 / dt);
  for (long k = 0; k < n; ++k) S.step(dt);
  EXPECT_NEAR(S.t, 1.0, 1e-9);
  std::size_t f = S.P.is_fluid(0) ? 0 : 1;
  // exact: x = A cos(omega t) = A at t = 1
  return {std::abs(S.P.x[f] - (x0 + kA)), std::abs(bp->yc - (y0 + kA))};
}

void expect_second_order(Model::Scheme scheme) {
  const Result coarse = oscillate(scheme, 1.0 / 200), fine = oscillate(scheme, 1.0 / 400);
  // second order: halving dt divides the error by 4 (3.5 allows for the higher-order terms)
  EXPECT_GT(coarse.fluid_error / fine.fluid_error, 3.5) << coarse.fluid_error << " " << fine.fluid_error;
  EXPECT_GT(coarse.body_error / fine.body_error, 3.5) << coarse.body_error << " " << fine.body_error;
  // and small: omega^2 dt^2 / 24 of the amplitude per period, about 4e-5 A at dt = 1/400
  EXPECT_LT(fine.fluid_error, 1e-3 * kA);
  EXPECT_LT(fine.body_error, 1e-3 * kA);
}

TEST(Integrators, PositionVerletIsSecondOrderOnAnOscillator) { expect_second_order(Model::Scheme::PositionVerlet); }

TEST(Integrators, VerletIsSecondOrderOnAnOscillator) { expect_second_order(Model::Scheme::Verlet); }

TEST(Integrators, PositionVerletKeepsTheOscillatorsEnergy) {
  // symplectic: over 20 periods the amplitude neither grows nor decays (beyond the O(dt^2) phase error)
  Model m = testing::water_model(0.01);
  m.kernel_correction = false, m.smagorinsky_cs = 0, m.shepard_interval = 0, m.free_surface_beta = 0;
  Particles P;
  P.add(0.5 + kA, 0.5, 0, 0, 1000, 0.1, 0, Kind::Fluid);
  System S(m, std::move(P), Box{{0, 0}, {1, 1}}, 0.01);
  S.add(std::make_unique<Spring>(0.5));
  double emax = 0, emin = 1e300;
  for (int k = 0; k < 20 * 100; ++k) {
    S.step(0.01);
    const double x = S.P.x[0] - 0.5, v = S.P.vx[0];
    const double e = 0.5 * v * v + 0.5 * kOmega * kOmega * x * x;
    emax = std::max(emax, e), emin = std::min(emin, e);
  }
  const double e0 = 0.5 * kOmega * kOmega * kA * kA;
  EXPECT_LT(emax / e0, 1.02);
  EXPECT_GT(emin / e0, 0.98);
}

}  // namespace
}  // namespace boomsph

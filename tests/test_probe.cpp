// The gauges' interpolation (src/io/probe.cpp) on designed particle lattices at dx = 0.04 and
// 0.02: water filling [0, 2] x [0, D], D = 0.5 m, particles at the centres of its dx cells.
//
// The discharge gauge integrates the interpolated u over the depth where the kernel sum is at
// least 1/2. On a lattice that sum crosses 1/2 within a fraction of dx of the lattice's edges
// (the outer particles' centres plus dx/2), so the integral spans D to within about dx/4 at each
// end: a uniform stream's discharge U D within 5% at dx = 0.04 (2 x 0.01 / 0.5 = 4%) and 2.5% at
// 0.02, and a shear flow's the same. The elevation gauge gives the surface within dx/2.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/kernel.hpp"
#include "io/probe.hpp"

using namespace boomsph;

namespace {

constexpr double kDepth = 0.5, kLength = 2.0;

struct Lattice {
  std::vector<double> x, y, v, u;
  std::vector<std::uint8_t> use;
};

/// u(y) given; every point used.
template <class U> Lattice lattice(double dx, U&& u) {
  Lattice L;
  for (double px = 0.5 * dx; px < kLength; px += dx)
    for (double py = 0.5 * dx; py < kDepth; py += dx) {
      L.x.push_back(px);
      L.y.push_back(py);
      L.v.push_back(dx * dx);
      L.u.push_back(u(py));
      L.use.push_back(1);
    }
  return L;
}

double tolerance(double dx) { return dx / 4 * 2 / kDepth + 0.005; }

}  // namespace

TEST(Gauges, DischargeOfAUniformStream) {
  for (double dx : {0.04, 0.02}) {
    const Lattice L = lattice(dx, [](double) { return 0.3; });
    const Interpolator I(L.x, L.y, L.v, L.use, Kernel(KernelType::NewCubic, 1.3 * dx));
    const double q = I.discharge(1.0, L.u), exact = 0.3 * kDepth;
    EXPECT_NEAR(q / exact, 1.0, tolerance(dx)) << "dx = " << dx;
  }
}

TEST(Gauges, DischargeOfAShearFlow) {
  for (double dx : {0.04, 0.02}) {
    // u = y / D m/s: the discharge is D / 2, carried mostly near the surface, where the edge lies
    const Lattice L = lattice(dx, [](double y) { return y / kDepth; });
    const Interpolator I(L.x, L.y, L.v, L.use, Kernel(KernelType::NewCubic, 1.3 * dx));
    const double q = I.discharge(1.0, L.u), exact = 0.5 * kDepth;
    EXPECT_NEAR(q / exact, 1.0, 2 * tolerance(dx)) << "dx = " << dx;
  }
}

TEST(Gauges, DischargeOfAStreamAtRestAndOutsideTheFluid) {
  const double dx = 0.04;
  const Lattice L = lattice(dx, [](double) { return 0.0; });
  const Interpolator I(L.x, L.y, L.v, L.use, Kernel(KernelType::NewCubic, 1.3 * dx));
  EXPECT_EQ(I.discharge(1.0, L.u), 0.0);
  const Lattice M = lattice(dx, [](double) { return 1.0; });
  const Interpolator J(M.x, M.y, M.v, M.use, Kernel(KernelType::NewCubic, 1.3 * dx));
  EXPECT_EQ(J.discharge(kLength + 1.0, M.u), 0.0);  // no fluid within the support there
}

TEST(Gauges, ElevationOfALattice) {
  for (double dx : {0.04, 0.02}) {
    const Lattice L = lattice(dx, [](double) { return 0.0; });
    const Interpolator I(L.x, L.y, L.v, L.use, Kernel(KernelType::NewCubic, 1.3 * dx));
    EXPECT_NEAR(I.elevation(1.0), kDepth, 0.5 * dx) << "dx = " << dx;
  }
}

// The velocity gauge interpolates the x-velocity at its point (Interpolator::at with Shepard's
// normalisation): in a shear flow u = y / D, away from the edges, within 1% (Shepard's form is exact
// for a linear field only at the lattice's points of symmetry); within one dx of the free surface,
// where the kernel's support is cut off, it reads low by less than the field's change over one dx.
TEST(Gauges, VelocityOfAShearFlow) {
  for (double dx : {0.04, 0.02}) {
    const Lattice L = lattice(dx, [](double y) { return y / kDepth; });
    const Interpolator I(L.x, L.y, L.v, L.use, Kernel(KernelType::NewCubic, 1.3 * dx));
    EXPECT_NEAR(I.at(1.0, 0.25, L.u), 0.5, 0.005) << "dx = " << dx;
    const double top = kDepth - dx, u = I.at(1.0, top, L.u);
    EXPECT_LT(u, top / kDepth) << "dx = " << dx;
    EXPECT_GT(u, (top - dx) / kDepth) << "dx = " << dx;
  }
}

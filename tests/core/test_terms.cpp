// Physics terms as units: antisymmetry (pair forces sum to zero), signs, and the closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kernel.hpp"
#include "core/terms.hpp"

using namespace boomsph;
using namespace boomsph::terms;

namespace {
struct Pair {
  double rx, ry, r2, gx, gy;
};
Pair make_pair(const Kernel& K, double rx, double ry) {
  const double r = std::hypot(rx, ry);
  const double dw = K.dWdr(r) / r;
  return {rx, ry, r * r, dw * rx, dw * ry};
}
}  // namespace

TEST(Terms, PressurePairForcesSumToZero) {
  const Kernel K(KernelType::NewCubic, 0.013);
  const double ma = 0.11, mb = 0.093, rhoa = 1003, rhob = 851, pa = 3000, pb = 2500;
  for (double cp : {0.0, 0.2}) {
    const Pair ab = make_pair(K, 0.004, -0.007), ba = make_pair(K, -0.004, 0.007);
    const V2 fa = pressure(cp, mb, pa, rhoa, pb, rhob, ab.gx, ab.gy);
    const V2 fb = pressure(cp, ma, pb, rhob, pa, rhoa, ba.gx, ba.gy);
    EXPECT_NEAR(ma * fa.x + mb * fb.x, 0.0, 1e-12);
    EXPECT_NEAR(ma * fa.y + mb * fb.y, 0.0, 1e-12);
    // repulsive for positive pressure: a is pushed away from b
    EXPECT_GT(fa.x * ab.rx + fa.y * ab.ry, 0.0);
    const Sym2 La{1.02, 0.01, 0.98}, Lb{1.05, -0.02, 1.01};
    const V2 ca = pressure_corrected(cp, mb, pa, rhoa, La, pb, rhob, Lb, ab.gx, ab.gy);
    const V2 cb = pressure_corrected(cp, ma, pb, rhob, Lb, pa, rhoa, La, ba.gx, ba.gy);
    EXPECT_NEAR(ma * ca.x + mb * cb.x, 0.0, 1e-12);
    EXPECT_NEAR(ma * ca.y + mb * cb.y, 0.0, 1e-12);
  }
}

TEST(Terms, ColagrossiPressureIsAntisymmetricAndMatchesEq13ForOneDensity) {
  const Kernel K(KernelType::NewCubic, 0.013);
  const double ma = 0.11, mb = 0.093, rhoa = 1003, rhob = 851, pa = 3000, pb = 2500;
  const Pair ab = make_pair(K, 0.004, -0.007), ba = make_pair(K, -0.004, 0.007);
  const Sym2 La{1.02, 0.01, 0.98}, Lb{1.05, -0.02, 1.01}, I{};
  for (double cp : {0.0, 0.2}) {
    const V2 ca = pressure_colagrossi(cp, mb, pa, rhoa, La, pb, rhob, Lb, ab.gx, ab.gy);
    const V2 cb = pressure_colagrossi(cp, ma, pb, rhob, Lb, pa, rhoa, La, ba.gx, ba.gy);
    EXPECT_NEAR(ma * ca.x + mb * cb.x, 0.0, 1e-12);
    EXPECT_NEAR(ma * ca.y + mb * cb.y, 0.0, 1e-12);
    EXPECT_GT(ca.x * ab.rx + ca.y * ab.ry, 0.0);  // repulsive
    // with one density (and L = I) the two forms are the same expression
    const V2 c1 = pressure_colagrossi(cp, mb, pa, rhoa, I, pb, rhoa, I, ab.gx, ab.gy);
    const V2 p1 = pressure(cp, mb, pa, rhoa, pb, rhoa, ab.gx, ab.gy);
    EXPECT_NEAR(c1.x, p1.x, 1e-12 * std::abs(p1.x));
    EXPECT_NEAR(c1.y, p1.y, 1e-12 * std::abs(p1.y));
  }
  // A uniform pressure pushes nothing, also at the interface: a water particle between an oil
  // neighbour above and a water neighbour below, on a lattice of spacing dx (m = rho dx^2).
  // Colagrossi's form cancels exactly; (13) leaves a net force from the lighter neighbour.
  const double dx = 0.01, p = 5000;
  const Pair up = make_pair(K, 0.0, -dx), down = make_pair(K, 0.0, dx);  // r_ab = r_a - r_b
  const V2 c_up = pressure_colagrossi(0, 850 * dx * dx, p, 1000, I, p, 850, I, up.gx, up.gy);
  const V2 c_dn = pressure_colagrossi(0, 1000 * dx * dx, p, 1000, I, p, 1000, I, down.gx, down.gy);
  const V2 p_up = pressure(0, 850 * dx * dx, p, 1000, p, 850, up.gx, up.gy);
  const V2 p_dn = pressure(0, 1000 * dx * dx, p, 1000, p, 1000, down.gx, down.gy);
  EXPECT_NEAR(c_up.y + c_dn.y, 0.0, 1e-12 * std::abs(c_up.y));
  EXPECT_GT(std::abs(p_up.y + p_dn.y), 0.01 * std::abs(p_up.y));
}

TEST(Terms, InterfaceCoefficient) {
  EXPECT_EQ(interface_coefficient(true, 0.2), 0.0);
  EXPECT_EQ(interface_coefficient(false, 0.2), 0.2);
}

TEST(Terms, LaminarViscosityIsAntisymmetricAndDissipative) {
  const Kernel K(KernelType::NewCubic, 0.013);
  const double ma = 0.1, mb = 0.12, rhoa = 1000, rhob = 995, mua = 1e-3, mub = 29.85, eta = 0.01 * K.h * K.h;
  const Pair ab = make_pair(K, 0.006, 0.003), ba = make_pair(K, -0.006, -0.003);
  const double uabx = 0.3, uaby = -0.1;
  const V2 fa = laminar(mb, mua, mub, rhoa, rhob, ab.rx, ab.ry, ab.r2, eta, ab.gx, ab.gy, uabx, uaby);
  const V2 fb = laminar(ma, mub, mua, rhob, rhoa, ba.rx, ba.ry, ba.r2, eta, ba.gx, ba.gy, -uabx, -uaby);
  EXPECT_NEAR(ma * fa.x + mb * fb.x, 0.0, 1e-12);
  EXPECT_NEAR(ma * fa.y + mb * fb.y, 0.0, 1e-12);
  EXPECT_LT(fa.x * uabx + fa.y * uaby, 0.0);  // slows the relative motion
}

TEST(Terms, ReynoldsStressIsAntisymmetric) {
  const Kernel K(KernelType::NewCubic, 0.02);
  const Pair ab = make_pair(K, 0.01, 0.013), ba = make_pair(K, -0.01, -0.013);
  const double ma = 0.4, mb = 0.41, rhoa = 1000, rhob = 1001;
  const V2 fa = reynolds_stress(mb, rhoa, 0.1, 0.02, 0.05, rhob, 0.12, -0.01, 0.04, ab.gx, ab.gy);
  const V2 fb = reynolds_stress(ma, rhob, 0.12, -0.01, 0.04, rhoa, 0.1, 0.02, 0.05, ba.gx, ba.gy);
  EXPECT_NEAR(ma * fa.x + mb * fb.x, 0.0, 1e-14);
  EXPECT_NEAR(ma * fa.y + mb * fb.y, 0.0, 1e-14);
}

TEST(Terms, ArtificialViscosityOnlyWhenApproaching) {
  const Kernel K(KernelType::Wendland, 0.014);
  const Pair ab = make_pair(K, 0.01, 0.0);
  const double eta = 0.01 * K.h * K.h;
  const V2 apart = artificial_viscosity(0.02, 80, K.h, 0.1, 1000, 1000, ab.rx, ab.ry, ab.r2, eta, 0.5, 0, ab.gx, ab.gy);
  EXPECT_EQ(apart.x, 0.0);
  const V2 close = artificial_viscosity(0.02, 80, K.h, 0.1, 1000, 1000, ab.rx, ab.ry, ab.r2, eta, -0.5, 0, ab.gx, ab.gy);
  EXPECT_GT(close.x, 0.0);  // a (at +x of b, moving toward it) is pushed back
}

TEST(Terms, ContinuityMixedForm) {
  // same phase: m_b u.gradW ; other phase: rho_a V_b u.gradW (eq. 12)
  EXPECT_DOUBLE_EQ(continuity(true, 1000, 0.2, 850, 1, 0, 3, 0), 0.6);
  EXPECT_DOUBLE_EQ(continuity(false, 1000, 0.17, 850, 1, 0, 3, 0), 1000 * (0.17 / 850) * 3);
  // approaching neighbours compress: u_ab along grad_a W (which points from a to b)
  const Kernel K(KernelType::NewCubic, 0.013);
  const Pair ab = make_pair(K, 0.01, 0);
  EXPECT_GT(continuity(true, 1000, 0.1, 1000, -1.0, 0, ab.gx, ab.gy), 0.0);
}

TEST(Terms, DensityDiffusionRelaxesTowardNeighbour) {
  const Kernel K(KernelType::Wendland, 0.014);
  const Pair ab = make_pair(K, 0.01, 0.004);
  const double d = density_diffusion(0.1, K.h, 80, 1000, 1010, 1e-4, ab.rx, ab.ry, ab.r2, 0.01 * K.h * K.h, ab.gx, ab.gy);
  EXPECT_GT(d, 0.0);  // a is lighter than b: its density rises
}

TEST(Terms, WallForceRepelsAndClampsTension) {
  const Kernel K(KernelType::NewCubic, 0.013);
  const Pair ab = make_pair(K, 0.0, 0.01);  // fluid a above wall particle b
  const double eta = 0.01 * K.h * K.h;
  const V2 f = wall_force(1e-4, 1000, 2000, 2100, 1e-3, false, ab.rx, ab.ry, ab.r2, eta, ab.gx, ab.gy, 0, 0, ab.gx, ab.gy);
  EXPECT_GT(f.y, 0.0);
  const V2 t = wall_force(1e-4, 1000, -500, -500, 1e-3, false, ab.rx, ab.ry, ab.r2, eta, ab.gx, ab.gy, 0, 0, ab.gx, ab.gy);
  EXPECT_EQ(t.y, 0.0);  // tension does not pull fluid into the wall
  // no-slip drag opposes the sliding
  const V2 s = wall_force(1e-4, 1000, 0, 0, 1e-3, true, ab.rx, ab.ry, ab.r2, eta, ab.gx, ab.gy, 0.2, 0, ab.gx, ab.gy);
  EXPECT_LT(s.x, 0.0);
}

TEST(Terms, EquationOfStateAndPorousDrag) {
  EXPECT_DOUBLE_EQ(pressure_eos(70, 1001, 1000), 4900);
  EXPECT_DOUBLE_EQ(pressure_eos(70, 1000, 1000), 0);
  const V2 d = porous_drag(1e-6, 0.5, 1e-6, 0.5, 0.1, 0.0);
  // nu n / Kp u + Cf n^2 / sqrt(Kp) |u| u  =  0.5*0.1 + 0.5*0.25/1e-3*0.01
  EXPECT_NEAR(d.x, -(0.05 + 1.25), 1e-12);
  EXPECT_EQ(d.y, 0.0);
}

TEST(Terms, SmagorinskyStress) {
  // simple shear du/dy = g: S_xy = g/2, 2 S:S = g^2, nu_t = l^2 |g|
  const double l = 0.12 * 0.047, g = 3.0;
  const auto s = smagorinsky(l, 0.0066, 0, g, 0, 0);
  EXPECT_NEAR(s.nut, l * l * g, 1e-15);
  EXPECT_NEAR(s.rxy, -2 * s.nut * g / 2, 1e-15);
  EXPECT_NEAR(s.rxx, 2.0 / 3.0 * 0.0066 * l * l * g * g, 1e-15);
  EXPECT_DOUBLE_EQ(s.rxx, s.ryy);
}

TEST(Terms, CorrectionMatrixFallsBackToIdentity) {
  const auto L = correction_matrix(0.1, 0.0, 0.1);  // ill-conditioned (free surface)
  EXPECT_EQ(L.xx, 1.0);
  EXPECT_EQ(L.xy, 0.0);
  const auto M = correction_matrix(0.974, 0.0, 0.974);
  EXPECT_NEAR(M.xx, 1 / 0.974, 1e-12);
}

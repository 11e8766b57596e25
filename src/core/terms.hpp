#pragma once
// The physics terms of the paper, each as a small pair function (docs/equations.md maps
// equation numbers to these names). Conventions: r_ab = r_a - r_b, u_ab = u_a - u_b,
// grad_a W_ab = dW/dr (r_ab / r), so grad = (gx, gy). Each returns the contribution of
// particle b to particle a's rate.
#include <cmath>

namespace boomsph::terms {

struct V2 {
  double x = 0, y = 0;
};

/// Continuity, mixed form (12): same-phase neighbours carry m_b, others rho_a V_b.
inline double continuity(bool same_phase, double rho_a, double m_b, double rho_b, double uabx,
                         double uaby, double gx, double gy) {
  const double ug = uabx * gx + uaby * gy;
  return same_phase ? m_b * ug : rho_a * (m_b / rho_b) * ug;
}

/// Interface coefficient C_ab (16).
inline double interface_coefficient(bool same_phase, double cp) { return same_phase ? 0.0 : cp; }

/// Pressure acceleration, minus eq. (13): -(1 + C_ab) m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab.
inline V2 pressure(double cab, double m_b, double p_a, double rho_a, double p_b, double rho_b,
                   double gx, double gy) {
  const double f = -(1.0 + cab) * m_b * (p_a / (rho_a * rho_a) + p_b / (rho_b * rho_b));
  return {f * gx, f * gy};
}

/// Pressure acceleration with the corrected kernel gradient: -(1 + C_ab) m_b (p_a/rho_a^2 L_a
/// + p_b/rho_b^2 L_b) grad_a W_ab. Antisymmetric in a, b (momentum is conserved) and exact for a
/// linear pressure field where L is uniform. L = (lxx, lxy; lxy, lyy).
struct Sym2 {
  double xx = 1, xy = 0, yy = 1;
};
inline V2 pressure_corrected(double cab, double m_b, double p_a, double rho_a, const Sym2& La, double p_b,
                             double rho_b, const Sym2& Lb, double gx, double gy) {
  const double fa = -(1.0 + cab) * m_b * p_a / (rho_a * rho_a);
  const double fb = -(1.0 + cab) * m_b * p_b / (rho_b * rho_b);
  return {fa * (La.xx * gx + La.xy * gy) + fb * (Lb.xx * gx + Lb.xy * gy),
          fa * (La.xy * gx + La.yy * gy) + fb * (Lb.xy * gx + Lb.yy * gy)};
}

/// Pressure acceleration in Colagrossi & Landrini's (2003) form: -(1 + C_ab) m_b (p_a L_a +
/// p_b L_b)/(rho_a rho_b) grad_a W_ab. For one phase it differs from (13) only at second order;
/// across a density jump it is consistent with grad p / rho_a, where (13) weights the lighter
/// neighbour's pressure by 1/rho_b^2. Antisymmetric: m_a times it is symmetric in a, b.
inline V2 pressure_colagrossi(double cab, double m_b, double p_a, double rho_a, const Sym2& La, double p_b,
                              double rho_b, const Sym2& Lb, double gx, double gy) {
  const double f = -(1.0 + cab) * m_b / (rho_a * rho_b);
  return {f * (p_a * (La.xx * gx + La.xy * gy) + p_b * (Lb.xx * gx + Lb.xy * gy)),
          f * (p_a * (La.xy * gx + La.yy * gy) + p_b * (Lb.xy * gx + Lb.yy * gy))};
}

/// The correction matrix from M = sum_b V_b r_ba (x) grad_a W_ab: L = M^-1 where M is well
/// conditioned (det >= 0.5, a particle with a full neighbourhood), the identity elsewhere.
inline Sym2 correction_matrix(double mxx, double mxy, double myy) {
  const double det = mxx * myy - mxy * mxy;
  if (!(det >= 0.5) || !(mxx > 0) || !(myy > 0)) return {};
  return {myy / det, -mxy / det, mxx / det};
}

/// Laminar viscosity (14): m_b (mu_a + mu_b) (r_ab . grad W) / (rho_a rho_b (r^2 + eta)) u_ab.
inline V2 laminar(double m_b, double mu_a, double mu_b, double rho_a, double rho_b, double rx,
                  double ry, double r2, double eta, double gx, double gy, double uabx, double uaby) {
  const double f = m_b * (mu_a + mu_b) * (rx * gx + ry * gy) / (rho_a * rho_b * (r2 + eta));
  return {f * uabx, f * uaby};
}

/// Reynolds-stress divergence, minus eq. (15): -m_b (R_a/rho_a + R_b/rho_b) . grad_a W_ab.
inline V2 reynolds_stress(double m_b, double rho_a, double rxx_a, double rxy_a, double ryy_a,
                          double rho_b, double rxx_b, double rxy_b, double ryy_b, double gx, double gy) {
  const double sxx = rxx_a / rho_a + rxx_b / rho_b;
  const double sxy = rxy_a / rho_a + rxy_b / rho_b;
  const double syy = ryy_a / rho_a + ryy_b / rho_b;
  return {-m_b * (sxx * gx + sxy * gy), -m_b * (sxy * gx + syy * gy)};
}

/// Monaghan artificial viscosity (option, off in the paper's cases):
/// -m_b Pi_ab grad W with Pi_ab = -alpha c h (u_ab.r_ab)/(rho_bar (r^2 + eta)) when approaching.
inline V2 artificial_viscosity(double alpha, double c, double h, double m_b, double rho_a,
                               double rho_b, double rx, double ry, double r2, double eta,
                               double uabx, double uaby, double gx, double gy) {
  const double ur = uabx * rx + uaby * ry;
  if (ur >= 0.0) return {};
  const double pi = -alpha * c * h * ur / (0.5 * (rho_a + rho_b) * (r2 + eta));
  return {-m_b * pi * gx, -m_b * pi * gy};
}
/// The same Pi_ab without a branch or its own division: inv = 1 / (rho_bar (r^2 + eta)).
inline double artificial_viscosity_pi(double alpha_c_h, double ur, double inv) {
  return -alpha_c_h * (ur < 0.0 ? ur : 0.0) * inv;
}

/// delta-SPH density diffusion (Molteni & Colagrossi), same phase only (option):
/// delta h c psi_ab . grad_a W V_b with psi_ab = 2 (rho_b - rho_a) r_ba / r^2.
inline double density_diffusion(double delta, double h, double c, double rho_a, double rho_b,
                                double V_b, double rx, double ry, double r2, double eta, double gx,
                                double gy) {
  return delta * h * c * 2.0 * (rho_a - rho_b) * (rx * gx + ry * gy) / (r2 + eta) * V_b;
}

/// Fluid-wall force per unit mass on fluid particle a, eq. (20), read as the acceleration the
/// wall particle b (volume V_b) gives to a. The wall particle carries a's pressure: in the
/// paper's form ("mirror") p_b = p_a, giving  -(2 V_b / rho_a) p_a grad W; with the hydrostatic
/// correction p_b = p_a + rho_a g.(r_b - r_a) the pressure the wall carries follows the fluid's
/// hydrostatic gradient, and the term reads -(V_b / rho_a)(p_a + p_b) grad W. Pressures are
/// clamped at 0: a tensile pressure does not pull fluid into a wall. The viscous part is
/// (2 V_b mu_a / rho_a) (r.gradW)/(r^2 + eta) u_ab (no-slip), where u_ab = u_a - u_ghost and the
/// ghost velocity of the wall particle mirrors the fluid about the wall's own velocity.
inline V2 wall_force(double V_b, double rho_a, double p_a, double p_b, double mu_a, bool no_slip, double rx,
                     double ry, double r2, double eta, double cgx, double cgy, double uabx, double uaby, double gx,
                     double gy) {
  // (cgx, cgy): the (possibly corrected) kernel gradient for the pressure part; (gx, gy): the plain one
  const double pa = p_a > 0.0 ? p_a : 0.0, pb = p_b > 0.0 ? p_b : 0.0;
  const double fp = -V_b / rho_a * (pa + pb);
  double fx = fp * cgx, fy = fp * cgy;
  if (no_slip) {
    const double fv = 2.0 * V_b * mu_a / rho_a * (rx * gx + ry * gy) / (r2 + eta);
    fx += fv * uabx;
    fy += fv * uaby;
  }
  return {fx, fy};
}

/// The pressure a wall particle carries for fluid particle a (see wall_force):
/// p_a, or p_a + rho_a g.(r_b - r_a) with r_ab = r_a - r_b = (rx, ry).
inline double wall_pressure(bool hydrostatic, double p_a, double rho_a, double gvx, double gvy, double rx, double ry) {
  return hydrostatic ? p_a - rho_a * (gvx * rx + gvy * ry) : p_a;
}

/// Equation of state (17).
inline double pressure_eos(double c, double rho, double rho0) { return c * c * (rho - rho0); }

/// Porous-medium resistance, the last two terms of (24), as an acceleration.
inline V2 porous_drag(double nu, double n_w, double Kp, double Cf, double ux, double uy) {
  const double speed = std::sqrt(ux * ux + uy * uy);
  const double k = nu * n_w / Kp + Cf * n_w * n_w / std::sqrt(Kp) * speed;
  return {-k * ux, -k * uy};
}

/// Smagorinsky eddy viscosity (9) and Reynolds stress (7) with Yoshizawa's k, from the
/// velocity gradient (dudx, dudy, dvdx, dvdy). l = C_s dx.
struct Stress {
  double rxx, rxy, ryy, nut;
};
inline Stress smagorinsky(double l, double ci, double dudx, double dudy, double dvdx, double dvdy) {
  const double sxx = dudx, syy = dvdy, sxy = 0.5 * (dudy + dvdx);
  const double ss2 = 2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy);  // 2 S_ij S_ij
  const double nut = l * l * std::sqrt(ss2);
  const double k = ci * l * l * ss2;
  return {2.0 / 3.0 * k - 2.0 * nut * sxx, -2.0 * nut * sxy, 2.0 / 3.0 * k - 2.0 * nut * syy, nut};
}

}  // namespace boomsph::terms

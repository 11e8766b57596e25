// The pair terms as templates over the number type (one pair: double; a vector of pairs: a
// Google Highway vector). Included by terms.hpp into boomsph::terms, and by pair_passes.cpp into
// each instruction set's namespace, so that the vector code is compiled for that instruction set:
// the same formulas either way. No include guard, on purpose; it includes nothing and uses
// IfThenElse, Min, Max and Abs of the namespace it is included into.
// NOLINTBEGIN(misc-definitions-in-headers)

template <class T>
struct V2 {
  T x, y;
};

/// A symmetric 2 x 2 matrix (the kernel correction L, the Reynolds stress).
template <class T>
struct Sym2 {
  T xx, xy, yy;
};

/// M v for a symmetric M.
template <class T>
inline V2<T> apply(const Sym2<T>& M, T vx, T vy) {
  return {M.xx * vx + M.xy * vy, M.xy * vx + M.yy * vy};
}

// ------------------------------------------------------------------------------------------
// Continuity

/// Continuity (12), mixed form: the rate particle a gets from the pair, given ug = u_ab . g:
/// m_b ug for a same-phase neighbour, rho_a V_b ug for one of another phase (or a solid, which
/// carries its own velocity). Particle b gets continuity(same, m_a, rho_b, V_a, ug), the same ug
/// (u_ba . grad_b W_ba = u_ab . g).
template <class M, class T>
inline T continuity(M same_phase, T m_b, T rho_a, T V_b, T ug) {
  return IfThenElse(same_phase, m_b, rho_a * V_b) * ug;
}

/// delta-SPH density diffusion (Molteni & Colagrossi 2009), same phase only (option):
/// psi = 2 delta h c (rho_a - rho_b) (r_ab . g) / (r^2 + eta); a gets +psi V_b, b gets -psi V_a
/// (r_ab . g < 0, so it moves density from the denser particle to the lighter one).
template <class T>
inline T density_diffusion(T two_delta_h_c, T rho_a, T rho_b, T rg, T r2_eta) {
  return two_delta_h_c * (rho_a - rho_b) * rg / r2_eta;
}

// ------------------------------------------------------------------------------------------
// Momentum

/// The interface coefficient C_ab of (16): C_p between different phases, 0 within one.
template <class M, class T>
inline T interface_coefficient(M same_phase, T cp, T zero) {
  return IfThenElse(same_phase, zero, cp);
}

/// Pressure (13) with the corrected kernel gradient: the pair vector (Q_a + Q_b) g with
/// Q = p / rho^2 L. Particle a gets -(1 + C_ab) m_b times it, particle b +(1 + C_ab) m_a times
/// it. With L = I this is (13) as printed; it is exact for a linear pressure where L is uniform.
/// In Colagrossi & Landrini's (2003) form (physics.pressure_form = "colagrossi") Q = p L and the
/// weights are V_b / rho_a and V_a / rho_b: consistent with grad p / rho across a density jump.
template <class T>
inline V2<T> pressure(const Sym2<T>& Qa, const Sym2<T>& Qb, T gx, T gy) {
  return apply(Sym2<T>{Qa.xx + Qb.xx, Qa.xy + Qb.xy, Qa.yy + Qb.yy}, gx, gy);
}

/// The interface term independent of the pressure level (physics.interface_term = "difference",
/// docs/equations.md): C_ab |p_a - p_b| / (rho_a rho_b), the factor of g that a gets times -m_b and
/// b times +m_a. It pushes two phases apart only where their pressures differ (where they press
/// into each other), whatever the depth; the paper's (1 + C_ab) scales the whole pressure.
template <class T>
inline T interface_difference(T cab, T p_a, T p_b, T rho_a, T rho_b) {
  return cab * Abs(p_a - p_b) / (rho_a * rho_b);
}

/// A fixed repulsion between two phases (physics.interface_pressure = P_I, in Pa): the pressure
/// term (13) with the constant P_I in place of both pressures, P_I (1/rho_a^2 + 1/rho_b^2), for a
/// pair of different phases and 0 within one; the factor of g that a gets times -m_b and b times
/// +m_a. Unlike the paper's (1 + C_ab), it does not grow with depth; it gives the interface a
/// numerical tension of order P_I h, which vanishes as h does at a fixed P_I (docs/model.md §2.6).
template <class M, class T>
inline T interface_repulsion(M same_phase, T p_i, T rho_a, T rho_b, T zero) {
  return IfThenElse(same_phase, zero, p_i / (rho_a * rho_a) + p_i / (rho_b * rho_b));
}

/// The pair viscosity of (14): mu_a + mu_b as printed, or, for a pair of two phases with the
/// harmonic mean (physics.interface_viscosity = "harmonic"), 4 mu_a mu_b / (mu_a + mu_b), twice
/// their harmonic mean: the stress across an interface is then carried by the less viscous side,
/// as for two fluids in series. Within one phase both give 2 mu. `four` = 4; `tiny` a positive
/// number far below any viscosity (two inviscid phases give 0).
template <class M, class T>
inline T pair_viscosity(bool harmonic, M same_phase, T mu_a, T mu_b, T four, T tiny) {
  const T s = mu_a + mu_b;
  if (!harmonic) return s;
  return IfThenElse(same_phase, s, four * mu_a * mu_b / Max(s, tiny));
}

/// Laminar viscosity (14): K = mu_ab (r_ab . g) / (rho_a rho_b (r^2 + eta)); a gets m_b K u_ab,
/// b gets -m_a K u_ab (it slows the pair's relative motion).
template <class T>
inline T laminar(T mu_ab, T rho_a, T rho_b, T rg, T r2_eta) {
  return mu_ab * rg / (rho_a * rho_b * r2_eta);
}

/// Reynolds-stress divergence, minus (15): the pair vector S g with S = R_a / rho_a + R_b / rho_b;
/// a gets -m_b times it, b +m_a times it.
template <class T>
inline V2<T> reynolds_stress(const Sym2<T>& Ra_over_rho, const Sym2<T>& Rb_over_rho, T gx, T gy) {
  return apply(Sym2<T>{Ra_over_rho.xx + Rb_over_rho.xx, Ra_over_rho.xy + Rb_over_rho.xy, Ra_over_rho.yy + Rb_over_rho.yy},
               gx, gy);
}

/// Monaghan's artificial viscosity (option, off in the paper's cases): Pi_ab = -alpha c h
/// (u_ab . r_ab) / (rho_bar (r^2 + eta)) for an approaching pair, 0 otherwise (ur = u_ab . r_ab;
/// zero = 0). a gets -m_b Pi g, b gets +m_a Pi g.
template <class T>
inline T artificial_viscosity(T alpha_c_h, T ur, T rho_bar, T r2_eta, T zero) {
  return (zero - alpha_c_h) * Min(ur, zero) / (rho_bar * r2_eta);
}

// ------------------------------------------------------------------------------------------
// Walls

/// Fluid-wall force per unit mass on fluid particle a, eq. (20), read as the acceleration the
/// wall particle b (volume V_b) gives to a; the wall particle gets the reaction (21), -m_a times
/// it. The wall particle carries a pressure p_b: in the paper's form ("mirror") p_b = p_a, giving
/// -(2 V_b / rho_a) p_a grad W; with the hydrostatic correction p_b = p_a + rho_a g.(r_b - r_a);
/// extrapolated, the fluid's Shepard average around the wall particle (wall_pressure_average).
/// The term reads -(V_b / rho_a)(p_a + p_b) grad W. Pressures are clamped at 0: a tensile
/// pressure does not pull fluid into a wall. The viscous part (when mu_a2 = 2 mu_a, 0 without
/// no-slip) is (mu_a2 V_b / rho_a) (r.gradW)/(r^2 + eta) u_ab, where u_ab = u_a - u_ghost and the
/// ghost velocity of the wall particle mirrors the fluid about the wall's own velocity. (cgx, cgy):
/// the (possibly corrected) kernel gradient for the pressure part; rg = r_ab . g with the plain one.
template <class T>
inline V2<T> wall_force(T V_b, T rho_a, T p_a, T p_b, T mu_a2, T rg, T r2_eta, T cgx, T cgy, T uabx, T uaby, T zero) {
  const T fp = (zero - V_b) / rho_a * (Max(p_a, zero) + Max(p_b, zero));
  const T fv = mu_a2 * V_b / rho_a * rg / r2_eta;
  return {fp * cgx + fv * uabx, fp * cgy + fv * uaby};
}

/// A short-range repulsion between fluid particle a and a wall or body particle b closer than r0
/// (physics.wall_repulsion = r0 / dx; Monaghan 1994's Lennard-Jones form with exponents 12 and 4):
/// a's acceleration is k r_ab with k = D ((r0/r)^12 - (r0/r)^4) / r^2 where r < r0 (`near`), 0
/// elsewhere. It stops a particle that the pressure term lets into a wall (a particle whose
/// pressure is tensile gets no push from the wall, wall_force); the wall or body particle gets
/// -m_a k r_ab. D is c0^2 / 20 (the passes), Monaghan's 5 g H for c0 = 10 sqrt(g H). `tiny`: a
/// positive r^2 far below r0^2 (coincident particles).
template <class M, class T>
inline T wall_repulsion(M near, T D, T r0sq, T r2, T tiny, T zero) {
  const T r2s = Max(r2, tiny);
  const T q = r0sq / r2s;  // (r0 / r)^2
  const T q2 = q * q;
  return IfThenElse(near, D * (q2 * q2 * q2 - q2) / r2s, zero);
}

/// The pressure a wall particle carries for fluid particle a in the mirror forms (see
/// wall_force): p_a, or p_a + rho_a g.(r_b - r_a) with r_ab = r_a - r_b = (rx, ry).
template <class T>
inline T wall_pressure(bool hydrostatic, T p_a, T rho_a, T gvx, T gvy, T rx, T ry) {
  return hydrostatic ? p_a - rho_a * (gvx * rx + gvy * ry) : p_a;
}

/// What fluid particle f adds to the extrapolated pressure of wall particle w (Adami, Hu & Adams
/// 2012): (p_f + rho_f (g - a_w) . (r_w - r_f)) W, summed over f and divided by sum W; a_w is the
/// wall particle's acceleration (zero for a fixed wall, the body's for a moving one). (rx, ry) =
/// r_f - r_w.
template <class T>
inline T wall_pressure_average(T p_f, T rho_f, T gx_rel, T gy_rel, T rx, T ry, T w) {
  return (p_f - rho_f * (gx_rel * rx + gy_rel * ry)) * w;
}

// NOLINTEND(misc-definitions-in-headers)

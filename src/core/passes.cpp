// The passes over the particles: the neighbour search, the pair passes, the per-particle
// updates between them, the time-step limits and the state check.
//
// The pair passes are in gather form over the neighbour list: every particle sums over its own
// neighbours, so no two threads write the same memory and the result does not depend on the
// thread count. Per-particle quantities that every pair would recompute (volume m/rho,
// p/rho^2 times the correction matrix) are computed once before each pass.
#include "core/passes.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/rigid_body.hpp"
#include "core/system.hpp"
#include "core/terms.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
constexpr std::uint8_t kBody = static_cast<std::uint8_t>(Kind::Body);
}  // namespace

void update_pressure(System& S) {
  const std::size_t n = S.P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (S.P.kind[i] == kFluid)
      S.P.p[i] = terms::pressure_eos(S.c0, S.P.rho[i], S.rho0[static_cast<std::size_t>(S.P.phase[i])]);
    else
      S.P.p[i] = 0.0;
  }
}

void neighbour_search(System& S) {
  const double t0 = omp_get_wtime();
  const long bad = S.grid.build(S.P, S.scratch.order);
  if (bad >= 0) {
    const auto i = static_cast<std::size_t>(bad);
    const Model& m = S.model();
    const std::string what =
        S.P.kind[i] == kFluid
            ? strprintf("fluid particle %d (phase %s)", S.P.id[i], m.phases[static_cast<std::size_t>(S.P.phase[i])].name.c_str())
            : strprintf("solid particle %d", S.P.id[i]);
    throw InstabilityError(strprintf(
        "step %ld, t = %.6g s: %s at (%.6g, %.6g) left the domain [%.4g, %.4g] x [%.4g, %.4g]. "
        "Likely cause: %s",
        S.steps, S.t, what.c_str(), S.P.x[i], S.P.y[i], S.grid.xmin, S.grid.xmax, S.grid.ymin, S.grid.ymax,
        std::isfinite(S.P.x[i]) && std::isfinite(S.P.y[i])
            ? "a splash or a leak through a wall; enlarge [domain] or add wall layers"
            : "the run blew up (NaN); lower time.cfl or raise physics.sound_speed"));
  }
  S.P.xref = S.P.x;
  S.P.yref = S.P.y;
  // the list radius is the cell size: the kernel support plus the skin
  S.nlist.build(S.grid, S.P, S.P.xref.data(), S.P.yref.data(), S.grid.cell);
  S.times.neighbour += omp_get_wtime() - t0;
}

// Verlet skin: the list (radius support + skin) still holds every pair closer than the
// support while no particle has moved more than skin/2 since it was built. The test looks
// ahead to the end of the step (the second half drift moves a particle by hdt |v| again).
void update_neighbours(System& S, double hdt) {
  const std::size_t n = S.P.size();
  bool rebuild = S.nlist.size() != n || S.grid.cell_of.size() != n;
  if (!rebuild) {
    double dmax = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax)
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = S.P.x[i] - S.P.xref[i], ey = S.P.y[i] - S.P.yref[i];
      const double d = std::sqrt(ex * ex + ey * ey) + hdt * std::sqrt(S.P.vx[i] * S.P.vx[i] + S.P.vy[i] * S.P.vy[i]);
      dmax = std::max(dmax, d);
    }
    rebuild = !(2.0 * dmax < 0.95 * (S.grid.cell - S.K.support()));
  }
  if (rebuild) {
    neighbour_search(S);
    ++S.list_builds;
  }
}

// Call f with std::integral_constant<KernelType, t>: one instantiation of a pass per kernel.
template <class F>
static auto with_kernel(KernelType t, F&& f) {
  switch (t) {
    case KernelType::CubicSpline: return f(std::integral_constant<KernelType, KernelType::CubicSpline>{});
    case KernelType::Wendland: return f(std::integral_constant<KernelType, KernelType::Wendland>{});
    case KernelType::NewCubic: break;
  }
  return f(std::integral_constant<KernelType, KernelType::NewCubic>{});
}

struct PassData {
  const Model& cs;
  const CellGrid& grid;
  const NeighbourList& nl;
  Particles& P;
  const std::vector<double>& mu;
  const std::vector<double>& nu;
  const Scratch& s;
  double c0, h;
};

// Pass 1: continuity (12) with delta-SPH, kernel sum (19), correction matrix, velocity gradient for (8).
// The inner loops run over the neighbour list in its order, so the summation order is fixed
// by the list, not by the thread count.
template <KernelType KT, bool KGC, bool SPS, bool WS>
static long density_pass(const PassData& d, std::vector<double>& gxx, std::vector<double>& gxy,
                         std::vector<double>& gyx, std::vector<double>& gyy) {
  const Kernel Kc(KT, d.h);
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const std::size_t n = P.size();
  const double sup2 = Kc.support() * Kc.support();
  const double h = d.h, eta = 0.01 * h * h;
  const double dcoef = 2.0 * d.cs.delta_sph * h * d.c0;
  const bool diffusion = dcoef != 0.0;  // without delta-SPH (the paper's cases) its division is skipped
  const double w0 = Kc.W(0.0);
  const double* X = P.x.data();
  const double* Y = P.y.data();
  const double* VX = P.vx.data();
  const double* VY = P.vy.data();
  const double* RHO = P.rho.data();
  const double* M = P.mass.data();
  const double* VOL = d.s.vol.data();
  const std::uint8_t* KIND = P.kind.data();
  const std::int16_t* PH = P.phase.data();
  long pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
  for (std::size_t a = 0; a < n; ++a) {
    if (KIND[a] != kFluid) {
      P.drho[a] = 0;
      continue;
    }
    const double xa = X[a], ya = Y[a], vxa = VX[a], vya = VY[a], rhoa = RHO[a];
    const int pha = PH[a];
    double drho_same = 0, drho_other = 0, diff = 0, ws = 0;
    double dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
    double mxx = 0, mxy = 0, myy = 0;
    long cnt = 0;
    const std::uint32_t* const jb = nl.begin(a);
    const long nf = nl.split(a) - jb, nall = nl.end(a) - jb;
    // what every neighbour, fluid or solid, adds to the correction matrix and the velocity gradient
    auto moments = [&](double Vb, double rx, double ry, double gx, double gy, double uabx, double uaby) {
      if constexpr (KGC) {
        mxx -= Vb * rx * gx;
        mxy -= Vb * rx * gy;
        myy -= Vb * ry * gy;
      }
      if constexpr (SPS) {
        dudx -= Vb * uabx * gx;
        dudy -= Vb * uabx * gy;
        dvdx -= Vb * uaby * gx;
        dvdy -= Vb * uaby * gy;
      }
    };
    // fluid neighbours: (12) with m_b for the same phase and rho_a V_b for the other
    // (terms::continuity); delta-SPH within the phase (terms::density_diffusion)
    for (long k = 0; k < nf; ++k) {
      const std::uint32_t b = jb[k];
      const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 < sup2) {
        const double r = std::sqrt(r2);
        const double dw = Kc.F(r);
        const double gx = dw * rx, gy = dw * ry;
        const double uabx = vxa - VX[b], uaby = vya - VY[b];
        const double ug = uabx * gx + uaby * gy;
        const double Vb = VOL[b];
        const bool same = pha == PH[b];
        drho_same += same ? M[b] * ug : 0.0;
        drho_other += same ? 0.0 : Vb * ug;
        if (diffusion) diff += same ? (rhoa - RHO[b]) * (rx * gx + ry * gy) / (r2 + eta) * Vb : 0.0;
        if constexpr (WS) ws += Kc.W(r) * Vb;
        moments(Vb, rx, ry, gx, gy, uabx, uaby);
        ++cnt;
      }
    }
    // wall and body neighbours count as "other phase" neighbours carrying the wall's velocity
    for (long k = nf; k < nall; ++k) {
      const std::uint32_t b = jb[k];
      const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 < sup2) {
        const double r = std::sqrt(r2);
        const double dw = Kc.F(r);
        const double gx = dw * rx, gy = dw * ry;
        const double uabx = vxa - VX[b], uaby = vya - VY[b];
        const double Vb = VOL[b];
        drho_other += Vb * (uabx * gx + uaby * gy);
        if constexpr (WS) ws += Kc.W(r) * Vb;
        moments(Vb, rx, ry, gx, gy, uabx, uaby);
        ++cnt;
      }
    }
    pairs += cnt;
    P.drho[a] = drho_same + rhoa * drho_other + dcoef * diff;
    P.wsum[a] = WS ? ws + w0 * VOL[a] : 1.0;  // the kernel sum only feeds the free-surface rule
    if constexpr (KGC) {
      const auto L = terms::correction_matrix(mxx, mxy, myy);
      P.cxx[a] = L.xx;
      P.cxy[a] = L.xy;
      P.cyy[a] = L.yy;
    }
    if constexpr (SPS) {
      gxx[a] = dudx;
      gxy[a] = dudy;
      gyx[a] = dvdx;
      gyy[a] = dvdy;
    }
  }
  return pairs;
}


// Reaction (21) on solid particle a: minus m_f times the acceleration (20) it gives each fluid
// neighbour f (with the artificial viscosity when on).
template <KernelType KT, bool KGC>
static void solid_reaction(const PassData& d, const Kernel& Kc, std::size_t a) {
  const Model& cs = d.cs;
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const std::vector<double>& mu = d.mu;
  const double sup2 = Kc.support() * Kc.support();
  const double h = d.h, eta = 0.01 * h * h, c0 = d.c0;
  const double alpha_av = cs.artificial_viscosity;
  const bool av = alpha_av > 0, no_slip = cs.wall_no_slip;
  const bool hydro_wall = cs.wall_pressure == Model::WallPressure::MirrorHydrostatic;
  const bool extrapolated = cs.wall_pressure == Model::WallPressure::Extrapolated;
  const double gvx = cs.gravity[0], gvy = cs.gravity[1];
  const double xa = P.x[a], ya = P.y[a], vxa = P.vx[a], vya = P.vy[a];
  const double Va = d.s.vol[a];
  double fx = 0, fy = 0;
  for (const std::uint32_t* j = nl.begin(a); j != nl.end(a); ++j) {
    const std::uint32_t f = *j;
    const double rx = grid.dx_image(P.x[f] - xa), ry = P.y[f] - ya;
    const double r2 = rx * rx + ry * ry;
    if (r2 >= sup2) continue;
    const double r = std::sqrt(r2);
    const double dw = Kc.F(r);
    const double gx = dw * rx, gy = dw * ry;
    const double rhof = P.rho[f];
    const double muf = mu[static_cast<std::size_t>(P.phase[f])] + (P.turbulence ? rhof * P.nut[f] : 0.0);
    const double pw = extrapolated ? P.p[a] : terms::wall_pressure(hydro_wall, P.p[f], rhof, gvx, gvy, rx, ry);
    const terms::Sym2 Lf = KGC ? terms::Sym2{P.cxx[f], P.cxy[f], P.cyy[f]} : terms::Sym2{};
    const double cgx = Lf.xx * gx + Lf.xy * gy, cgy = Lf.xy * gx + Lf.yy * gy;
    const auto acc = terms::wall_force(Va, rhof, P.p[f], pw, (KGC ? d.s.tr[f] : 1.0) * muf, no_slip, rx, ry, r2, eta,
                                       cgx, cgy, P.vx[f] - P.gvx[a], P.vy[f] - P.gvy[a], gx, gy);
    double accx = acc.x, accy = acc.y;
    if (av) {
      const auto fa = terms::artificial_viscosity(alpha_av, c0, h, rhof * Va, rhof, rhof, rx, ry, r2, eta,
                                                  P.vx[f] - vxa, P.vy[f] - vya, gx, gy);
      accx += fa.x;
      accy += fa.y;
    }
    fx -= P.mass[f] * accx;
    fy -= P.mass[f] * accy;
  }
  P.fx[a] = fx;
  P.fy[a] = fy;
  P.ax[a] = 0;
  P.ay[a] = 0;
}

// Pass 2: momentum (13)-(15), wall force (20), porous drag (24), and the reaction (21) on
// body particles (and on fixed walls when asked).
template <KernelType KT, bool KGC, bool LAM, bool SPS>
static void force_pass(const PassData& d) {
  const Kernel Kc(KT, d.h);
  const Model& cs = d.cs;
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const Scratch& S = d.s;
  const std::vector<double>& mu = d.mu;
  const std::size_t n = P.size();
  const double sup2 = Kc.support() * Kc.support();
  const double h = d.h, eta = 0.01 * h * h, c0 = d.c0;
  const double cp = cs.interface_cp;
  const bool no_slip = cs.wall_no_slip;
  const double alpha_av = cs.artificial_viscosity;
  const double gxg = cs.gravity[0] + cs.body_force[0], gyg = cs.gravity[1] + cs.body_force[1];
  const auto wp_mode = cs.wall_pressure;
  const bool hydro_wall = wp_mode == Model::WallPressure::MirrorHydrostatic;
  const bool extrapolated = wp_mode == Model::WallPressure::Extrapolated;
  const double gvx = cs.gravity[0], gvy = cs.gravity[1];
  const double* X = P.x.data();
  const double* Y = P.y.data();
  const double* VX = P.vx.data();
  const double* VY = P.vy.data();
  const double* RHO = P.rho.data();
  const double* M = P.mass.data();
  const double* PR = P.p.data();
  const double* RXX = P.rxx.data();
  const double* RXY = P.rxy.data();
  const double* RYY = P.ryy.data();
  const double* NUT = P.nut.data();
  const double* GVX = P.gvx.data();
  const double* GVY = P.gvy.data();
  const double* CXX = P.cxx.data();
  const double* CXY = P.cxy.data();
  const double* CYY = P.cyy.data();
  const double* VOL = S.vol.data();
  const double* QXX = S.qxx.data();
  // with the correction: Q = (qxx, qxy, qyy) and tr per particle; without: Q = qxx I, tr = 1
  const double* QXY = KGC ? S.qxy.data() : nullptr;
  const double* QYY = KGC ? S.qyy.data() : nullptr;
  const double* TR = S.tr.data();
  const bool colagrossi = cs.pressure_form == Model::PressureForm::Colagrossi;
  const double* WB = colagrossi ? VOL : M;  // pair weight of the pressure term
  const bool av = alpha_av > 0;
  const std::uint8_t* KIND = P.kind.data();
  const std::int16_t* PH = P.phase.data();

#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    const double xa = X[a], ya = Y[a], vxa = VX[a], vya = VY[a];
    if (KIND[a] == kFluid) {
      const int pha = PH[a];
      const double rhoa = RHO[a], pa = PR[a], mua = mu[static_cast<std::size_t>(pha)];
      const double inv_rhoa = 1.0 / rhoa;
      const double pscale = colagrossi ? inv_rhoa : 1.0;
      const double rxxa = SPS ? RXX[a] * inv_rhoa : 0.0, rxya = SPS ? RXY[a] * inv_rhoa : 0.0,
                   ryya = SPS ? RYY[a] * inv_rhoa : 0.0;
      // the wall's viscous stress carries the eddy viscosity too (Smagorinsky wall friction)
      const double mua_wall = mua + (SPS ? rhoa * NUT[a] : 0.0);
      const terms::Sym2 La = KGC ? terms::Sym2{CXX[a], CXY[a], CYY[a]} : terms::Sym2{};
      const double qxxa = QXX[a];
      const double qxya = KGC ? QXY[a] : 0.0, qyya = KGC ? QYY[a] : qxxa, tra = KGC ? TR[a] : 1.0;
      double ax = 0, ay = 0, apx = 0, apy = 0;
      const std::uint32_t* const jb = nl.begin(a);
      const std::uint32_t* const js = nl.split(a);
      const std::uint32_t* const je = nl.end(a);
      for (const std::uint32_t* j = jb; j != js; ++j) {
        const std::uint32_t b = *j;
        const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
        const double r2 = rx * rx + ry * ry;
        if (r2 >= sup2) continue;
        const double r = std::sqrt(r2);
        const double dw = Kc.F(r);
        const double gx = dw * rx, gy = dw * ry;
        const double uabx = vxa - VX[b], uaby = vya - VY[b];
        const int phb = PH[b];
        const double mb = M[b];
        // minus (13) (terms::pressure_corrected): Q = p/rho^2 L and weight m_b, or, in
        // Colagrossi's form (terms::pressure_colagrossi), Q = p L and weight V_b (times 1/rho_a below)
        const double fab = -(1.0 + terms::interface_coefficient(pha == phb, cp)) * WB[b];
        const double sxx = qxxa + QXX[b];
        const double sxy = KGC ? qxya + QXY[b] : 0.0, syy = KGC ? qyya + QYY[b] : sxx;
        apx += fab * (sxx * gx + sxy * gy);
        apy += fab * (sxy * gx + syy * gy);
        if constexpr (LAM) {
          // (14) (terms::laminar), normalised by the mean trace of the correction matrices
          const double fv = (KGC ? 0.5 * (tra + TR[b]) : 1.0) * VOL[b] * (mua + mu[static_cast<std::size_t>(phb)]) *
                            (rx * gx + ry * gy) * inv_rhoa / (r2 + eta);
          ax += fv * uabx;
          ay += fv * uaby;
        }
        if constexpr (SPS) {
          // minus (15) (terms::reynolds_stress): m_b R_b / rho_b = V_b R_b
          const double Vb = VOL[b];
          const double txx = mb * rxxa + Vb * RXX[b], txy = mb * rxya + Vb * RXY[b], tyy = mb * ryya + Vb * RYY[b];
          ax -= txx * gx + txy * gy;
          ay -= txy * gx + tyy * gy;
        }
        if (av) {
          const auto fa = terms::artificial_viscosity(alpha_av, c0, h, mb, rhoa, RHO[b], rx, ry, r2, eta, uabx, uaby, gx, gy);
          ax += fa.x;
          ay += fa.y;
        }
      }
      for (const std::uint32_t* j = js; j != je; ++j) {
        const std::uint32_t b = *j;
        const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
        const double r2 = rx * rx + ry * ry;
        if (r2 >= sup2) continue;
        const double r = std::sqrt(r2);
        const double dw = Kc.F(r);
        const double gx = dw * rx, gy = dw * ry;
        const double Vb = VOL[b];
        const double pw = extrapolated ? PR[b] : terms::wall_pressure(hydro_wall, pa, rhoa, gvx, gvy, rx, ry);
        const double cgx = La.xx * gx + La.xy * gy, cgy = La.xy * gx + La.yy * gy;
        const auto fw = terms::wall_force(Vb, rhoa, pa, pw, tra * mua_wall, no_slip, rx, ry, r2, eta, cgx, cgy,
                                          vxa - GVX[b], vya - GVY[b], gx, gy);
        ax += fw.x;
        ay += fw.y;
        if (av) {
          const auto fa = terms::artificial_viscosity(alpha_av, c0, h, rhoa * Vb, rhoa, rhoa, rx, ry, r2, eta,
                                                      vxa - VX[b], vya - VY[b], gx, gy);
          ax += fa.x;
          ay += fa.y;
        }
      }
      ax += pscale * apx + gxg;
      ay += pscale * apy + gyg;
      P.ax[a] = ax;
      P.ay[a] = ay;
      P.fx[a] = 0;
      P.fy[a] = 0;
    } else if (KIND[a] == kBody) {
      solid_reaction<KT, KGC>(d, Kc, a);
    } else {
      P.fx[a] = 0;
      P.fy[a] = 0;
      P.ax[a] = 0;
      P.ay[a] = 0;
    }
  }
}

// One loop per combination of the optional pair terms, chosen at run time.
template <KernelType KT>
static void force_pass_any(const PassData& d, bool kgc, bool lam, bool sps) {
  if (kgc) {
    if (lam && sps) return force_pass<KT, true, true, true>(d);
    if (lam) return force_pass<KT, true, true, false>(d);
    if (sps) return force_pass<KT, true, false, true>(d);
    return force_pass<KT, true, false, false>(d);
  }
  if (lam && sps) return force_pass<KT, false, true, true>(d);
  if (lam) return force_pass<KT, false, true, false>(d);
  if (sps) return force_pass<KT, false, false, true>(d);
  return force_pass<KT, false, false, false>(d);
}

// The Verlet scheme's single pass (time.scheme = "verlet", as in DualSPHysics): continuity (12)
// with delta-SPH, the kernel sum (19), momentum (13)-(14), the wall force (20) and the
// reactions (21), all at one state, so every pair is visited once a step instead of twice.
// Without the correction matrix (L = I) and the Smagorinsky stress (load_case refuses both).
template <KernelType KT, bool LAM, bool WS>
static long fused_pass(const PassData& d) {
  const Kernel Kc(KT, d.h);
  const Model& cs = d.cs;
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const Scratch& S = d.s;
  const std::vector<double>& mu = d.mu;
  const std::size_t n = P.size();
  const double sup2 = Kc.support() * Kc.support();
  const double h = d.h, eta = 0.01 * h * h, c0 = d.c0;
  const double dcoef = 2.0 * cs.delta_sph * h * c0;
  const double w0 = Kc.W(0.0);
  const double cp = cs.interface_cp;
  const bool no_slip = cs.wall_no_slip;
  const double alpha_av = cs.artificial_viscosity;
  const bool av = alpha_av > 0;
  const double ach = alpha_av * c0 * h;
  const double gxg = cs.gravity[0] + cs.body_force[0], gyg = cs.gravity[1] + cs.body_force[1];
  const bool hydro_wall = cs.wall_pressure == Model::WallPressure::MirrorHydrostatic;
  const bool extrapolated = cs.wall_pressure == Model::WallPressure::Extrapolated;
  const double gvx = cs.gravity[0], gvy = cs.gravity[1];
  const double* X = P.x.data();
  const double* Y = P.y.data();
  const double* VX = P.vx.data();
  const double* VY = P.vy.data();
  const double* RHO = P.rho.data();
  const double* M = P.mass.data();
  const double* PR = P.p.data();
  const double* GVX = P.gvx.data();
  const double* GVY = P.gvy.data();
  const double* VOL = S.vol.data();
  const double* QXX = S.qxx.data();
  const bool colagrossi = cs.pressure_form == Model::PressureForm::Colagrossi;
  const double* WB = colagrossi ? VOL : M;
  const std::uint8_t* KIND = P.kind.data();
  const std::int16_t* PH = P.phase.data();
  long pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
  for (std::size_t a = 0; a < n; ++a) {
    if (KIND[a] != kFluid) {
      P.drho[a] = 0;
      P.wsum[a] = 1.0;
      if (KIND[a] == kBody) {
        solid_reaction<KT, false>(d, Kc, a);
      } else {
        P.fx[a] = P.fy[a] = P.ax[a] = P.ay[a] = 0;
      }
      continue;
    }
    const double xa = X[a], ya = Y[a], vxa = VX[a], vya = VY[a], rhoa = RHO[a], pa = PR[a];
    const int pha = PH[a];
    const double mua = mu[static_cast<std::size_t>(pha)], inv_rhoa = 1.0 / rhoa;
    const double pscale = colagrossi ? inv_rhoa : 1.0;
    const double mua_wall = mua;  // no eddy viscosity in this scheme
    const double qxxa = QXX[a];
    // few accumulators (they live in registers): drho sums (12) and delta-SPH, (ax, ay) every force
    double drho = 0, ws = 0, ax = 0, ay = 0;
    long cnt = 0;
    const std::uint32_t* const jb = nl.begin(a);
    const std::uint32_t* const js = nl.split(a);
    const std::uint32_t* const je = nl.end(a);
    for (const std::uint32_t* j = jb; j != js; ++j) {
      const std::uint32_t b = *j;
      const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 >= sup2) continue;
      const double r = std::sqrt(r2);
      const double dw = Kc.F(r);
      const double gx = dw * rx, gy = dw * ry;
      const double uabx = vxa - VX[b], uaby = vya - VY[b];
      const double ug = uabx * gx + uaby * gy;
      const double Vb = VOL[b], mb = M[b], rhob = RHO[b];
      const int phb = PH[b];
      const bool same = pha == phb;
      // one division a pair: 1/(r^2 + eta) and, for the artificial viscosity, 1/(rho_bar (r^2 + eta))
      const double d1 = r2 + eta, rbar = 0.5 * (rhoa + rhob);
      const double inv = 1.0 / (d1 * rbar), inv_d1 = rbar * inv;
      const double rg = (rx * gx + ry * gy) * inv_d1;
      // (12): m_b for the same phase, rho_a V_b for the other; delta-SPH within the phase
      drho += same ? mb * ug + dcoef * (rhoa - rhob) * rg * Vb : rhoa * Vb * ug;
      if constexpr (WS) ws += Kc.W(r) * Vb;
      // minus (13), and the artificial viscosity: -m_b Pi_ab grad W
      double f = -(1.0 + terms::interface_coefficient(same, cp)) * WB[b] * (qxxa + QXX[b]) * pscale;
      if (av) f -= mb * terms::artificial_viscosity_pi(ach, uabx * rx + uaby * ry, inv);
      ax += f * gx;
      ay += f * gy;
      if constexpr (LAM) {
        const double fv = Vb * (mua + mu[static_cast<std::size_t>(phb)]) * rg * inv_rhoa;
        ax += fv * uabx;
        ay += fv * uaby;
      }
      ++cnt;
    }
    for (const std::uint32_t* j = js; j != je; ++j) {
      const std::uint32_t b = *j;
      const double rx = grid.dx_image(xa - X[b]), ry = ya - Y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 >= sup2) continue;
      const double r = std::sqrt(r2);
      const double dw = Kc.F(r);
      const double gx = dw * rx, gy = dw * ry;
      const double Vb = VOL[b];
      const double uabx = vxa - VX[b], uaby = vya - VY[b];
      drho += rhoa * Vb * (uabx * gx + uaby * gy);
      if constexpr (WS) ws += Kc.W(r) * Vb;
      const double pw = extrapolated ? PR[b] : terms::wall_pressure(hydro_wall, pa, rhoa, gvx, gvy, rx, ry);
      const auto fw = terms::wall_force(Vb, rhoa, pa, pw, mua_wall, no_slip, rx, ry, r2, eta, gx, gy, vxa - GVX[b],
                                        vya - GVY[b], gx, gy);
      ax += fw.x;
      ay += fw.y;
      if (av) {
        const double pi = terms::artificial_viscosity_pi(ach, uabx * rx + uaby * ry, inv_rhoa / (r2 + eta));
        ax -= rhoa * Vb * pi * gx;
        ay -= rhoa * Vb * pi * gy;
      }
      ++cnt;
    }
    pairs += cnt;
    P.drho[a] = drho;
    P.wsum[a] = WS ? ws + w0 * VOL[a] : 1.0;
    P.ax[a] = ax + gxg;
    P.ay[a] = ay + gyg;
    P.fx[a] = 0;
    P.fy[a] = 0;
  }
  return pairs;
}

// Pressure of wall and body particles (Adami, Hu & Adams 2012): the Shepard average of the
// surrounding fluid pressure plus the hydrostatic term, p_w = sum_f (p_f + rho_f (g - a_w).r_wf) W / sum_f W.
template <KernelType KT>
static void wall_pressure_pass(const PassData& d) {
  const Kernel Kc(KT, d.h);
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const std::size_t n = P.size();
  const double sup2 = Kc.support() * Kc.support();
  const double gvx = d.cs.gravity[0], gvy = d.cs.gravity[1];
  const bool extrapolate_p = d.cs.wall_pressure == Model::WallPressure::Extrapolated;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t w = 0; w < n; ++w) {
    if (P.kind[w] == kFluid) continue;
    const double xw = P.x[w], yw = P.y[w];
    double num = 0, den = 0, ux = 0, uy = 0;
    for (const std::uint32_t* j = nl.begin(w); j != nl.end(w); ++j) {
      const std::uint32_t f = *j;
      const double rx = grid.dx_image(xw - P.x[f]), ry = yw - P.y[f];
      const double r2 = rx * rx + ry * ry;
      if (r2 >= sup2) continue;
      const double wk = Kc.W(std::sqrt(r2));
      num += (P.p[f] + P.rho[f] * (gvx * rx + gvy * ry)) * wk;
      ux += P.vx[f] * wk;
      uy += P.vy[f] * wk;
      den += wk;
    }
    if (extrapolate_p) {
      const double pw = den > 0 ? num / den : 0.0;
      P.p[w] = pw > 0 ? pw : 0.0;
    }
    P.gvx[w] = den > 0 ? 2.0 * P.vx[w] - ux / den : P.vx[w];
    P.gvy[w] = den > 0 ? 2.0 * P.vy[w] - uy / den : P.vy[w];
  }
}

namespace {

void update_volumes(System& S) {
  const std::size_t n = S.P.size();
  S.scratch.vol.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) S.scratch.vol[i] = S.P.mass[i] / S.P.rho[i];
}

// Per-particle factors of the force pass: V = m/rho, Q = p/rho^2 L and tr = (L_xx + L_yy)/2.
void update_force_factors(System& S) {
  update_volumes(S);
  const Model& m = S.model();
  const Particles& P = S.P;
  const std::size_t n = P.size();
  Scratch& Q = S.scratch;
  const bool kgc = m.kernel_correction;
  Q.qxx.resize(n);
  // without the correction L = I: only qxx is needed (kept small for memory)
  Q.qxy.resize(kgc ? n : 0);
  Q.qyy.resize(kgc ? n : 0);
  Q.tr.resize(kgc ? n : 0);
  const bool colagrossi = m.pressure_form == Model::PressureForm::Colagrossi;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = P.kind[i] == kFluid;
    // Q = p/rho^2 L (eq. 13) or p L (Colagrossi: the pair weight is then V_b / rho_a, not m_b)
    const double f = !fluid ? 0.0 : colagrossi ? P.p[i] : P.p[i] / (P.rho[i] * P.rho[i]);
    const double lxx = kgc && fluid ? P.cxx[i] : 1.0, lxy = kgc && fluid ? P.cxy[i] : 0.0,
                 lyy = kgc && fluid ? P.cyy[i] : 1.0;
    Q.qxx[i] = f * lxx;
    if (kgc) {
      Q.qxy[i] = f * lxy;
      Q.qyy[i] = f * lyy;
      Q.tr[i] = 0.5 * (lxx + lyy);
    }
  }
}

PassData pass_data(System& S) { return PassData{S.model(), S.grid, S.nlist, S.P, S.mu, S.nu, S.scratch, S.c0, S.K.h}; }

}  // namespace

void wall_pressures(System& S) {
  const Model& m = S.model();
  if (m.wall_pressure != Model::WallPressure::Extrapolated && !m.wall_no_slip) return;
  const double t0 = omp_get_wtime();
  const PassData d = pass_data(S);
  with_kernel(m.kernel, [&](auto kt) { wall_pressure_pass<decltype(kt)::value>(d); });
  S.times.interaction += omp_get_wtime() - t0;
}

void density_rates(System& S) {
  const Model& m = S.model();
  const double t0 = omp_get_wtime();
  const std::size_t n = S.P.size();
  Scratch& Q = S.scratch;
  if (m.smagorinsky_cs > 0) {
    Q.gxx.resize(n);
    Q.gxy.resize(n);
    Q.gyx.resize(n);
    Q.gyy.resize(n);
  }
  update_volumes(S);
  const PassData d = pass_data(S);
  S.pairs = with_kernel(m.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    const bool kgc = m.kernel_correction, sps = m.smagorinsky_cs > 0, ws = m.free_surface_beta > 0;
    auto run = [&](auto k, auto sp) {
      return ws ? density_pass<KT, decltype(k)::value, decltype(sp)::value, true>(d, Q.gxx, Q.gxy, Q.gyx, Q.gyy)
                : density_pass<KT, decltype(k)::value, decltype(sp)::value, false>(d, Q.gxx, Q.gxy, Q.gyx, Q.gyy);
    };
    using T = std::true_type;
    using F = std::false_type;
    if (kgc && sps) return run(T{}, T{});
    if (kgc) return run(T{}, F{});
    if (sps) return run(F{}, T{});
    return run(F{}, F{});
  });
  S.times.interaction += omp_get_wtime() - t0;
}

void compute_rates(System& S) {
  const Model& m = S.model();
  const double t0 = omp_get_wtime();
  update_force_factors(S);
  const PassData d = pass_data(S);
  with_kernel(m.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    force_pass_any<KT>(d, m.kernel_correction, m.laminar_viscosity, m.smagorinsky_cs > 0);
  });
  S.forces();
  S.times.interaction += omp_get_wtime() - t0;
  const double t1 = omp_get_wtime();
  sum_body_loads(S);
  S.times.bodies += omp_get_wtime() - t1;
}

void fused_rates(System& S) {
  const Model& m = S.model();
  const double t0 = omp_get_wtime();
  update_pressure(S);
  update_force_factors(S);
  S.times.interaction += omp_get_wtime() - t0;
  wall_pressures(S);
  const double t1 = omp_get_wtime();
  const PassData d = pass_data(S);
  S.pairs = with_kernel(m.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    const bool lam = m.laminar_viscosity, ws = m.free_surface_beta > 0;
    if (lam) return ws ? fused_pass<KT, true, true>(d) : fused_pass<KT, true, false>(d);
    return ws ? fused_pass<KT, false, true>(d) : fused_pass<KT, false, false>(d);
  });
  S.forces();
  S.times.interaction += omp_get_wtime() - t1;
  const double t2 = omp_get_wtime();
  sum_body_loads(S);
  S.times.bodies += omp_get_wtime() - t2;
}

void sum_body_loads(System& S) {
  const auto& bodies = S.bodies();
  for (RigidBody* b : bodies) b->fx = b->fy = b->torque = 0;
  if (bodies.empty()) return;
  const Particles& P = S.P;
  // serial, in particle order: deterministic
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int k = P.body[i];
    if (k < 0) continue;
    RigidBody& b = *bodies[static_cast<std::size_t>(k)];
    b.fx += P.fx[i];
    b.fy += P.fy[i];
    b.torque += (P.x[i] - b.xc) * P.fy[i] - (P.y[i] - b.yc) * P.fx[i];
  }
}

void update_turbulence(System& S) {
  const Model& m = S.model();
  if (!(m.smagorinsky_cs > 0)) return;
  const double l = m.smagorinsky_cs * m.dx;
  const double ci = m.yoshizawa_ci;
  Particles& P = S.P;
  const Scratch& Q = S.scratch;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid || i >= Q.gxx.size()) {
      P.rxx[i] = P.rxy[i] = P.ryy[i] = P.nut[i] = 0;
      continue;
    }
    const auto s = terms::smagorinsky(l, ci, Q.gxx[i], Q.gxy[i], Q.gyx[i], Q.gyy[i]);
    P.rxx[i] = s.rxx;
    P.rxy[i] = s.rxy;
    P.ryy[i] = s.ryy;
    P.nut[i] = s.nut;
  }
}

// Shepard filter (18) over same-phase neighbours (and the particle itself).
void shepard_filter(System& S) {
  Particles& P = S.P;
  const std::size_t n = P.size();
  std::vector<double> out(n);
  const double sup2 = S.K.support() * S.K.support();
  const Kernel K = S.K;
  const double w0 = K.W(0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    out[a] = P.rho[a];
    if (P.kind[a] != kFluid) continue;
    const int pha = P.phase[a];
    double num = P.mass[a] * w0, den = P.mass[a] / P.rho[a] * w0;
    const double xa = P.x[a], ya = P.y[a];
    for (const std::uint32_t* j = S.nlist.begin(a); j != S.nlist.split(a); ++j) {
      const std::uint32_t b = *j;
      if (P.phase[b] != pha) continue;
      const double rx = S.grid.dx_image(xa - P.x[b]), ry = ya - P.y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 >= sup2) continue;
      const double w = K.W(std::sqrt(r2));
      num += P.mass[b] * w;
      den += P.mass[b] / P.rho[b] * w;
    }
    if (den > 0) out[a] = num / den;
  }
  for (std::size_t a = 0; a < n; ++a) P.rho[a] = out[a];
}

// Free-surface rule (19): a particle whose kernel sum is below beta gets rho = rho0.
void free_surface_rule(System& S) {
  const double beta = S.model().free_surface_beta;
  if (!(beta > 0)) return;
  Particles& P = S.P;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (P.kind[i] == kFluid && P.wsum[i] < beta) {
      P.rho[i] = S.rho0[static_cast<std::size_t>(P.phase[i])];
      if (P.two_level) P.rhom1[i] = P.rho[i];  // both time levels of the Verlet scheme
    }
}

double stable_dt(const System& S) {
  const Model& m = S.model();
  const Particles& P = S.P;
  double vmax = 0, amax = 0, numax = 0;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) reduction(max : vmax, amax, numax)
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid) continue;
    const double v = std::sqrt(P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
    vmax = std::max(vmax, v);
    amax = std::max(amax, std::sqrt(P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i]));
    numax = std::max(numax, S.nu[static_cast<std::size_t>(P.phase[i])] + (P.turbulence ? P.nut[i] : 0.0));
  }
  vmax = std::max(vmax, S.components_max_speed());
  const double h = S.K.h;
  double dt = m.cfl * h / (S.c0 + vmax);
  if (amax > 0) dt = std::min(dt, m.cfl * std::sqrt(h / amax));
  if (numax > 0 && m.laminar_viscosity) dt = std::min(dt, 0.125 * h * h / numax);
  dt = std::min(dt, S.components_dt_limit());
  dt = std::min(dt, m.dt_max);
  return dt;
}

double limited_dt(const System& S, double dt_cap) {
  const Model& m = S.model();
  double dt = stable_dt(S);
  if (dt_cap > 0 && dt_cap < dt) dt = dt_cap;
  if (dt < m.dt_min && !(dt_cap > 0 && dt_cap < m.dt_min))
    throw InstabilityError(strprintf(
        "step %ld, t = %.6g s: the time step %.3g s fell below the floor time.dt_min = %.3g s. Likely cause: "
        "a particle accelerating without bound (penetration or a blow-up); lower time.cfl or check the geometry",
        S.steps, S.t, dt, m.dt_min));
  return dt;
}

void check_state(const System& S) {
  const Particles& P = S.P;
  const std::size_t n = P.size();
  long bad = -1;
#pragma omp parallel for schedule(static) reduction(max : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid) continue;
    const double r0 = S.rho0[static_cast<std::size_t>(P.phase[i])];
    const bool finite = std::isfinite(P.x[i]) && std::isfinite(P.y[i]) && std::isfinite(P.vx[i]) &&
                        std::isfinite(P.vy[i]) && std::isfinite(P.rho[i]);
    if (!finite || P.rho[i] < 0.7 * r0 || P.rho[i] > 1.3 * r0) bad = std::max(bad, static_cast<long>(i));
  }
  if (bad < 0) return;
  const auto i = static_cast<std::size_t>(bad);
  const bool finite = std::isfinite(P.x[i]) && std::isfinite(P.y[i]) && std::isfinite(P.vx[i]) &&
                      std::isfinite(P.vy[i]) && std::isfinite(P.rho[i]);
  const double r0 = S.rho0[static_cast<std::size_t>(P.phase[i])];
  const std::string what = finite ? strprintf("density %.6g outside the band [%.6g, %.6g] kg/m^3", P.rho[i], 0.7 * r0, 1.3 * r0)
                                  : std::string("a NaN or Inf field");
  throw InstabilityError(strprintf(
      "step %ld, t = %.6g s: fluid particle %d (phase %s) at (%.6g, %.6g) with velocity (%.4g, %.4g) "
      "has %s. Likely cause: %s",
      S.steps, S.t, P.id[i], S.model().phases[static_cast<std::size_t>(P.phase[i])].name.c_str(), P.x[i], P.y[i],
      P.vx[i], P.vy[i], what.c_str(),
      "the time step is too large for the forces (lower time.cfl or raise physics.sound_speed) or particles "
      "are pressed through a wall (add wall layers)"));
}

}  // namespace boomsph

// One time step: kick-drift-kick integration around a single interaction loop.
#include "boomsph/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "boomsph/error.hpp"
#include "boomsph/physics.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
constexpr std::uint8_t kBody = static_cast<std::uint8_t>(Kind::Body);
}  // namespace

std::size_t Simulation::fluid_count() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < P_.size(); ++i) n += P_.kind[i] == kFluid;
  return n;
}

std::size_t Simulation::bytes() const {
  return P_.bytes() + grid_.cell_start.capacity() * 4 + grid_.cell_of.capacity() * 4 + order_.capacity() * 4 +
         (gxx_.capacity() + gxy_.capacity() + gyx_.capacity() + gyy_.capacity()) * 8 + nlist_.bytes() +
         (scratch_.vol.capacity() + scratch_.qxx.capacity() + scratch_.qxy.capacity() + scratch_.qyy.capacity() +
          scratch_.tr.capacity()) * 8;
}

void Simulation::update_pressure() {
  const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (P_.kind[i] == kFluid)
      P_.p[i] = terms::pressure_eos(c0_, P_.rho[i], rho0_[static_cast<std::size_t>(P_.phase[i])]);
    else
      P_.p[i] = 0.0;
  }
}

void Simulation::neighbour_search() {
  const double t0 = omp_get_wtime();
  const long bad = grid_.build(P_, order_);
  if (bad >= 0) {
    const auto i = static_cast<std::size_t>(bad);
    const std::string what = P_.kind[i] == kFluid
                                 ? fmt::format("fluid particle {} (phase {})", P_.id[i], case_.phases[static_cast<std::size_t>(P_.phase[i])].name)
                                 : fmt::format("solid particle {}", P_.id[i]);
    throw InstabilityError(fmt::format(
        "step {}, t = {:.6g} s: {} at ({:.6g}, {:.6g}) left the domain [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}]. "
        "Likely cause: {}",
        steps_, t_, what, P_.x[i], P_.y[i], grid_.xmin, grid_.xmax, grid_.ymin, grid_.ymax,
        std::isfinite(P_.x[i]) && std::isfinite(P_.y[i])
            ? "a splash or a leak through a wall; enlarge [domain] or add wall layers"
            : "the run blew up (NaN); lower time.cfl or raise physics.sound_speed"));
  }
  P_.xref = P_.x;
  P_.yref = P_.y;
  // the list radius is the cell size: the kernel support plus the skin
  nlist_.build(grid_, P_, P_.xref.data(), P_.yref.data(), grid_.cell);
  times_.neighbour += omp_get_wtime() - t0;
}

// Verlet skin: the list (radius support + skin) still holds every pair closer than the
// support while no particle has moved more than skin/2 since it was built. The test looks
// ahead to the end of the step (the second half drift moves a particle by hdt |v| again).
void Simulation::update_neighbours(double hdt) {
  const std::size_t n = P_.size();
  bool rebuild = nlist_.size() != n || grid_.cell_of.size() != n;
  if (!rebuild) {
    double dmax = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax)
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = P_.x[i] - P_.xref[i], ey = P_.y[i] - P_.yref[i];
      const double d = std::sqrt(ex * ex + ey * ey) + hdt * std::sqrt(P_.vx[i] * P_.vx[i] + P_.vy[i] * P_.vy[i]);
      dmax = std::max(dmax, d);
    }
    rebuild = !(2.0 * dmax < 0.95 * (grid_.cell - K_.support()));
  }
  if (rebuild) {
    neighbour_search();
    ++list_builds_;
  }
}

// The interaction loops are in gather form over the neighbour list: every particle sums over
// its own neighbours, so no two threads write the same memory and the result does not depend
// on the thread count. Per-particle quantities that every pair would recompute (volume m/rho,
// p/rho^2 times the correction matrix) are computed once before each loop.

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
  const Case& cs;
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
  const Case& cs = d.cs;
  const CellGrid& grid = d.grid;
  const NeighbourList& nl = d.nl;
  Particles& P = d.P;
  const std::vector<double>& mu = d.mu;
  const double sup2 = Kc.support() * Kc.support();
  const double h = d.h, eta = 0.01 * h * h, c0 = d.c0;
  const double alpha_av = cs.artificial_viscosity;
  const bool av = alpha_av > 0, no_slip = cs.wall_no_slip;
  const bool hydro_wall = cs.wall_pressure == Case::WallPressure::MirrorHydrostatic;
  const bool extrapolated = cs.wall_pressure == Case::WallPressure::Extrapolated;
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
static void force_pass(const PassData& d, bool wall_reactions) {
  const Kernel Kc(KT, d.h);
  const Case& cs = d.cs;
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
  const bool hydro_wall = wp_mode == Case::WallPressure::MirrorHydrostatic;
  const bool extrapolated = wp_mode == Case::WallPressure::Extrapolated;
  const double gvx = cs.gravity[0], gvy = cs.gravity[1];
  const bool absorber = cs.absorber.enabled;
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
  const bool colagrossi = cs.pressure_form == Case::PressureForm::Colagrossi;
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
      if (const double wab = absorber ? cs.absorber.weight(xa) : 0.0; wab > 0) {
        const auto fd = terms::porous_drag(d.nu[static_cast<std::size_t>(pha)], cs.absorber.n_w, cs.absorber.Kp,
                                           cs.absorber.Cf, vxa, vya);
        ax += wab * fd.x;
        ay += wab * fd.y;
      }
      P.ax[a] = ax;
      P.ay[a] = ay;
      P.fx[a] = 0;
      P.fy[a] = 0;
    } else if (KIND[a] == kBody || wall_reactions) {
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
static void force_pass_any(const PassData& d, bool wall_reactions, bool kgc, bool lam, bool sps) {
  if (kgc) {
    if (lam && sps) return force_pass<KT, true, true, true>(d, wall_reactions);
    if (lam) return force_pass<KT, true, true, false>(d, wall_reactions);
    if (sps) return force_pass<KT, true, false, true>(d, wall_reactions);
    return force_pass<KT, true, false, false>(d, wall_reactions);
  }
  if (lam && sps) return force_pass<KT, false, true, true>(d, wall_reactions);
  if (lam) return force_pass<KT, false, true, false>(d, wall_reactions);
  if (sps) return force_pass<KT, false, false, true>(d, wall_reactions);
  return force_pass<KT, false, false, false>(d, wall_reactions);
}

// The Verlet scheme's single pass (time.scheme = "verlet", as in DualSPHysics): continuity (12)
// with delta-SPH, the kernel sum (19), momentum (13)-(14), the wall force (20) and the
// reactions (21), all at one state, so every pair is visited once a step instead of twice.
// Without the correction matrix (L = I) and the Smagorinsky stress (load_case refuses both).
template <KernelType KT, bool LAM, bool WS>
static long fused_pass(const PassData& d, bool wall_reactions) {
  const Kernel Kc(KT, d.h);
  const Case& cs = d.cs;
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
  const bool hydro_wall = cs.wall_pressure == Case::WallPressure::MirrorHydrostatic;
  const bool extrapolated = cs.wall_pressure == Case::WallPressure::Extrapolated;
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
  const bool colagrossi = cs.pressure_form == Case::PressureForm::Colagrossi;
  const double* WB = colagrossi ? VOL : M;
  const std::uint8_t* KIND = P.kind.data();
  const std::int16_t* PH = P.phase.data();
  long pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
  for (std::size_t a = 0; a < n; ++a) {
    if (KIND[a] != kFluid) {
      P.drho[a] = 0;
      P.wsum[a] = 1.0;
      if (KIND[a] == kBody || wall_reactions) {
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
  const bool extrapolate_p = d.cs.wall_pressure == Case::WallPressure::Extrapolated;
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

void Simulation::update_volumes() {
  const std::size_t n = P_.size();
  scratch_.vol.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) scratch_.vol[i] = P_.mass[i] / P_.rho[i];
}

// Per-particle factors of the force pass: V = m/rho, Q = p/rho^2 L and tr = (L_xx + L_yy)/2.
void Simulation::update_force_factors() {
  update_volumes();
  const std::size_t n = P_.size();
  Scratch& S = scratch_;
  const bool kgc = case_.kernel_correction;
  S.qxx.resize(n);
  // without the correction L = I: only qxx is needed (kept small for memory)
  S.qxy.resize(kgc ? n : 0);
  S.qyy.resize(kgc ? n : 0);
  S.tr.resize(kgc ? n : 0);
  const bool colagrossi = case_.pressure_form == Case::PressureForm::Colagrossi;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = P_.kind[i] == kFluid;
    // Q = p/rho^2 L (eq. 13) or p L (Colagrossi: the pair weight is then V_b / rho_a, not m_b)
    const double f = !fluid ? 0.0 : colagrossi ? P_.p[i] : P_.p[i] / (P_.rho[i] * P_.rho[i]);
    const double lxx = kgc && fluid ? P_.cxx[i] : 1.0, lxy = kgc && fluid ? P_.cxy[i] : 0.0,
                 lyy = kgc && fluid ? P_.cyy[i] : 1.0;
    S.qxx[i] = f * lxx;
    if (kgc) {
      S.qxy[i] = f * lxy;
      S.qyy[i] = f * lyy;
      S.tr[i] = 0.5 * (lxx + lyy);
    }
  }
}

void Simulation::wall_pressures() {
  if (case_.wall_pressure != Case::WallPressure::Extrapolated && !case_.wall_no_slip) return;
  const double t0 = omp_get_wtime();
  const PassData d{case_, grid_, nlist_, P_, mu_, nu_, scratch_, c0_, K_.h};
  switch (case_.kernel) {
    case KernelType::NewCubic: wall_pressure_pass<KernelType::NewCubic>(d); break;
    case KernelType::CubicSpline: wall_pressure_pass<KernelType::CubicSpline>(d); break;
    case KernelType::Wendland: wall_pressure_pass<KernelType::Wendland>(d); break;
  }
  times_.interaction += omp_get_wtime() - t0;
}

void Simulation::density_rates() {
  const double t0 = omp_get_wtime();
  const std::size_t n = P_.size();
  if (case_.smagorinsky_cs > 0) {
    gxx_.resize(n);
    gxy_.resize(n);
    gyx_.resize(n);
    gyy_.resize(n);
  }
  update_volumes();
  const PassData d{case_, grid_, nlist_, P_, mu_, nu_, scratch_, c0_, K_.h};
  pairs_ = with_kernel(case_.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    const bool kgc = case_.kernel_correction, sps = case_.smagorinsky_cs > 0, ws = case_.free_surface_beta > 0;
    auto run = [&](auto k, auto sp) {
      return ws ? density_pass<KT, decltype(k)::value, decltype(sp)::value, true>(d, gxx_, gxy_, gyx_, gyy_)
                : density_pass<KT, decltype(k)::value, decltype(sp)::value, false>(d, gxx_, gxy_, gyx_, gyy_);
    };
    using T = std::true_type;
    using F = std::false_type;
    if (kgc && sps) return run(T{}, T{});
    if (kgc) return run(T{}, F{});
    if (sps) return run(F{}, T{});
    return run(F{}, F{});
  });
  times_.interaction += omp_get_wtime() - t0;
}

void Simulation::compute_rates() {
  const double t0 = omp_get_wtime();
  update_force_factors();
  const PassData d{case_, grid_, nlist_, P_, mu_, nu_, scratch_, c0_, K_.h};
  with_kernel(case_.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    force_pass_any<KT>(d, wall_reactions_, case_.kernel_correction, case_.laminar_viscosity, case_.smagorinsky_cs > 0);
  });
  times_.interaction += omp_get_wtime() - t0;
  const double t1 = omp_get_wtime();
  sum_body_forces();
  times_.bodies += omp_get_wtime() - t1;
}


void Simulation::sum_body_forces() {
  for (auto& b : bodies_) b.fx = b.fy = b.torque = 0;
  if (bodies_.empty()) return;
  // serial, in particle order: deterministic
  for (std::size_t i = 0; i < P_.size(); ++i) {
    const int k = P_.body[i];
    if (k < 0) continue;
    Body& b = bodies_[static_cast<std::size_t>(k)];
    b.fx += P_.fx[i];
    b.fy += P_.fy[i];
    b.torque += (P_.x[i] - b.xc) * P_.fy[i] - (P_.y[i] - b.yc) * P_.fx[i];
  }
}

void Simulation::update_turbulence() {
  if (!(case_.smagorinsky_cs > 0)) return;
  const double l = case_.smagorinsky_cs * case_.dx;
  const double ci = case_.yoshizawa_ci;
  const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (P_.kind[i] != kFluid || i >= gxx_.size()) {
      P_.rxx[i] = P_.rxy[i] = P_.ryy[i] = P_.nut[i] = 0;
      continue;
    }
    const auto s = terms::smagorinsky(l, ci, gxx_[i], gxy_[i], gyx_[i], gyy_[i]);
    P_.rxx[i] = s.rxx;
    P_.rxy[i] = s.rxy;
    P_.ryy[i] = s.ryy;
    P_.nut[i] = s.nut;
  }
}

// Shepard filter (18) over same-phase neighbours (and the particle itself).
void Simulation::shepard_filter() {
  const std::size_t n = P_.size();
  std::vector<double> out(n);
  const double sup2 = K_.support() * K_.support();
  const Kernel K = K_;
  const double w0 = K.W(0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < n; ++a) {
    out[a] = P_.rho[a];
    if (P_.kind[a] != kFluid) continue;
    const int pha = P_.phase[a];
    double num = P_.mass[a] * w0, den = P_.mass[a] / P_.rho[a] * w0;
    const double xa = P_.x[a], ya = P_.y[a];
    for (const std::uint32_t* j = nlist_.begin(a); j != nlist_.split(a); ++j) {
      const std::uint32_t b = *j;
      if (P_.phase[b] != pha) continue;
      const double rx = grid_.dx_image(xa - P_.x[b]), ry = ya - P_.y[b];
      const double r2 = rx * rx + ry * ry;
      if (r2 >= sup2) continue;
      const double w = K.W(std::sqrt(r2));
      num += P_.mass[b] * w;
      den += P_.mass[b] / P_.rho[b] * w;
    }
    if (den > 0) out[a] = num / den;
  }
  for (std::size_t a = 0; a < n; ++a) P_.rho[a] = out[a];
}


// Free-surface rule (19): a particle whose kernel sum is below beta gets rho = rho0.
void Simulation::free_surface_rule() {
  const double beta = case_.free_surface_beta;
  if (!(beta > 0)) return;
  const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (P_.kind[i] == kFluid && P_.wsum[i] < beta) {
      P_.rho[i] = rho0_[static_cast<std::size_t>(P_.phase[i])];
      if (P_.two_level) P_.rhom1[i] = P_.rho[i];  // both time levels of the Verlet scheme
    }
}

double Simulation::compute_dt() const {
  double vmax = 0, amax = 0, numax = 0, kmax = 0;
  const std::size_t n = P_.size();
  const bool absorber = case_.absorber.enabled;
#pragma omp parallel for schedule(static) reduction(max : vmax, amax, numax, kmax)
  for (std::size_t i = 0; i < n; ++i) {
    if (P_.kind[i] != kFluid) continue;
    const double v = std::sqrt(P_.vx[i] * P_.vx[i] + P_.vy[i] * P_.vy[i]);
    vmax = std::max(vmax, v);
    amax = std::max(amax, std::sqrt(P_.ax[i] * P_.ax[i] + P_.ay[i] * P_.ay[i]));
    numax = std::max(numax, nu_[static_cast<std::size_t>(P_.phase[i])] + (P_.turbulence ? P_.nut[i] : 0.0));
    if (const double wab = absorber ? case_.absorber.weight(P_.x[i]) : 0.0; wab > 0)
      kmax = std::max(kmax, wab * (nu_[static_cast<std::size_t>(P_.phase[i])] * case_.absorber.n_w / case_.absorber.Kp +
                                   case_.absorber.Cf * case_.absorber.n_w * case_.absorber.n_w /
                                       std::sqrt(case_.absorber.Kp) * v));
  }
  for (const auto& b : bodies_) vmax = std::max(vmax, std::hypot(b.vx, b.vy));
  const double h = K_.h;
  double dt = case_.cfl * h / (c0_ + vmax);
  if (amax > 0) dt = std::min(dt, case_.cfl * std::sqrt(h / amax));
  if (numax > 0 && case_.laminar_viscosity) dt = std::min(dt, 0.125 * h * h / numax);
  if (kmax > 0) dt = std::min(dt, 0.5 / kmax);
  dt = std::min(dt, case_.dt_max);
  // do not step past an output time by much: the runner handles exact times itself
  return dt;
}

static double ramp_position(double x0, double U, double ramp, double t) {
  if (ramp <= 0) return x0 - U * t;
  if (t < ramp) return x0 - U * t * t / (2.0 * ramp);
  return x0 - U * (0.5 * ramp + (t - ramp));
}
static double ramp_speed(double U, double ramp, double t) {
  if (ramp <= 0 || t >= ramp) return U;
  return U * t / ramp;
}

void Simulation::kick_bodies(double hdt) {
  const double g = case_.gravity[1];
  for (auto& b : bodies_) {
    if (b.type != Body::Type::Boom) continue;
    if (case_.boom.free_heave) b.vy += hdt * (b.fy / b.mass + g);
    if (case_.boom.free_rotation) b.omega += hdt * (b.torque / b.inertia);
  }
}

void Simulation::move_bodies(double dt) {
  const double t1 = t_ + dt;
  for (auto& b : bodies_) {
    if (b.type == Body::Type::Flap) {
      const WaveMakerDef& w = case_.wavemaker;
      const double A = w.amplitude_deg * std::numbers::pi / 180.0, om = 2.0 * std::numbers::pi / w.period;
      b.theta = -A * std::sin(om * t1);  // positive amplitude swings the top toward +x
      b.omega = -A * om * std::cos(om * t1);
    } else {
      const BoomDef& bd = case_.boom;
      b.xc = ramp_position(bd.x0, bd.speed, bd.ramp, t1);
      b.vx = -ramp_speed(bd.speed, bd.ramp, t1);
      if (bd.free_heave) b.yc += dt * b.vy;
      if (bd.free_rotation) b.theta += dt * b.omega;
    }
  }
  place_body_particles();
}

void Simulation::place_body_particles() {
  if (bodies_.empty()) return;
  const std::size_t n = P_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int k = P_.body[i];
    if (k < 0) continue;
    const Body& b = bodies_[static_cast<std::size_t>(k)];
    const double c = std::cos(b.theta), s = std::sin(b.theta);
    const double rx = c * P_.lx[i] - s * P_.ly[i], ry = s * P_.lx[i] + c * P_.ly[i];
    P_.x[i] = b.xc + rx;
    P_.y[i] = b.yc + ry;
    P_.vx[i] = b.vx - b.omega * ry;
    P_.vy[i] = b.vy + b.omega * rx;
  }
}

void Simulation::inlet_hold() {
  const InletDef& in = case_.inlet;
  if (!in.enabled || t_ > in.duration) return;
  const double x0 = in.x_center - 0.5 * in.width, x1 = in.x_center + 0.5 * in.width;
  const double y0 = still_level_ - 0.5 * case_.dx;
  for (std::size_t i = 0; i < P_.size(); ++i)
    if (P_.kind[i] == kFluid && P_.phase[i] == in.phase && P_.y[i] > y0 && P_.x[i] >= x0 && P_.x[i] <= x1) {
      P_.vx[i] = 0;
      P_.vy[i] = -in.speed;
    }
}

// Oil inlet (SPEC 2): rows of particles created at y_in across the inlet width, moving down at
// the inlet speed; never on top of another. The nominal release speed x width x duration is
// made of n_rows rows of nx particles, each particle carrying the area sx x sy it stands for
// (sx = width / nx, sy = speed x duration / n_rows, nx and n_rows the nearest counts of dx), so the
// released mass is rho0 x speed x width x duration exactly, whatever the rounding. A row is made
// at t = 0 and then each time the newest row has moved sy, n_rows rows in all.
void Simulation::inlet_emit() {
  const InletDef& in = case_.inlet;
  if (!in.enabled) return;
  const double dx = case_.dx;
  const double y_in = in.y >= 0 ? in.y : still_level_ + 0.5 * dx;
  const double x0 = in.x_center - 0.5 * in.width;
  const bool started = inlet_row_y_ > -1e299;
  if (started) inlet_row_y_ -= in.speed * dt_;
  const double stroke = in.speed * in.duration;
  const long n_rows = std::max(1L, std::lround(stroke / dx));
  const double sy = stroke / static_cast<double>(n_rows);
  // row k is due at t = k sy / speed; the last (k = n_rows - 1) half a row interval before the end
  if (started && t_ > in.duration - 0.5 * sy / in.speed) return;
  const long nx = std::max(1L, std::lround(in.width / dx));
  const double sx = in.width / static_cast<double>(nx);
  const std::size_t phase = static_cast<std::size_t>(in.phase);
  const double rho = rho0_[phase];
  const double clash2 = (0.8 * dx) * (0.8 * dx);
  auto emit_row = [&](double y_new) {
    for (long i = 0; i < nx; ++i) {
      const double x = x0 + (static_cast<double>(i) + 0.5) * sx;
      bool clash = false;
      const long c = grid_.cell_index(x, y_new);
      if (c >= 0 && grid_.cell_of.size() == P_.size())
        for_each_candidate(grid_, static_cast<std::uint32_t>(c), [&](std::uint32_t b) {
          const double rx = x - P_.x[b], ry = y_new - P_.y[b];
          if (rx * rx + ry * ry < clash2) clash = true;
        });
      if (clash) continue;
      const std::size_t k = P_.add(x, y_new, 0, -in.speed, rho, rho * sx * sy, in.phase, Kind::Fluid);
      P_.id[k] = static_cast<std::int32_t>(next_id_++);
      inlet_released_ += rho * sx * sy;
    }
    inlet_row_y_ = y_new;
  };
  if (!started) emit_row(y_in);
  // the cell list is stale for rows added in this loop; rows are sy apart, so no clash among them
  while (inlet_row_y_ <= y_in - sy + 1e-12) emit_row(inlet_row_y_ + sy);
}

void Simulation::check_state() {
  const std::size_t n = P_.size();
  long bad = -1;
  int why = 0;
#pragma omp parallel for schedule(static) reduction(max : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (P_.kind[i] != kFluid) continue;
    const double r0 = rho0_[static_cast<std::size_t>(P_.phase[i])];
    const bool finite = std::isfinite(P_.x[i]) && std::isfinite(P_.y[i]) && std::isfinite(P_.vx[i]) &&
                        std::isfinite(P_.vy[i]) && std::isfinite(P_.rho[i]);
    if (!finite || P_.rho[i] < 0.7 * r0 || P_.rho[i] > 1.3 * r0) bad = std::max(bad, static_cast<long>(i));
  }
  if (bad < 0) return;
  const auto i = static_cast<std::size_t>(bad);
  const bool finite = std::isfinite(P_.x[i]) && std::isfinite(P_.y[i]) && std::isfinite(P_.vx[i]) &&
                      std::isfinite(P_.vy[i]) && std::isfinite(P_.rho[i]);
  why = finite ? 1 : 2;
  const double r0 = rho0_[static_cast<std::size_t>(P_.phase[i])];
  throw InstabilityError(fmt::format(
      "step {}, t = {:.6g} s: fluid particle {} (phase {}) at ({:.6g}, {:.6g}) with velocity ({:.4g}, {:.4g}) "
      "has {}. Likely cause: {}",
      steps_, t_, P_.id[i], case_.phases[static_cast<std::size_t>(P_.phase[i])].name, P_.x[i], P_.y[i], P_.vx[i],
      P_.vy[i],
      why == 2 ? std::string("a NaN or Inf field") : fmt::format("density {:.6g} outside the band [{:.6g}, {:.6g}] kg/m^3", P_.rho[i], 0.7 * r0, 1.3 * r0),
      "the time step is too large for the forces (lower time.cfl or raise physics.sound_speed) or particles "
      "are pressed through a wall (add wall layers)"));
}

// One step of the position-Verlet scheme (Zhang, Hu & Adams 2017, as in SPHinXsys):
//   v+ = v + dt/2 a;  x' = x + dt/2 v+;  rho += dt drho(x', v+);  x += dt/2 v+ (to x'');
//   a'' = a(x'', rho, v+);  v = v+ + dt/2 a''.
// Density and velocity are staggered, so the acoustic oscillation is integrated
// symplectically (stable up to the CFL limit without artificial dissipation).
void Simulation::step(double dt_cap) {
  if (case_.scheme == Case::Scheme::Verlet) step_verlet(dt_cap);
  else step_position_verlet(dt_cap);
}

double Simulation::limited_dt(double dt_cap) {
  double dt = compute_dt();
  if (dt_cap > 0 && dt_cap < dt) dt = dt_cap;
  if (dt < case_.dt_min && !(dt_cap > 0 && dt_cap < case_.dt_min))
    throw InstabilityError(fmt::format(
        "step {}, t = {:.6g} s: the time step {:.3g} s fell below the floor time.dt_min = {:.3g} s. Likely cause: "
        "a particle accelerating without bound (penetration or a blow-up); lower time.cfl or check the geometry",
        steps_, t_, dt, case_.dt_min));
  return dt;
}

void Simulation::fused_rates() {
  const double t0 = omp_get_wtime();
  update_pressure();
  update_force_factors();
  times_.interaction += omp_get_wtime() - t0;
  wall_pressures();
  const double t1 = omp_get_wtime();
  const PassData d{case_, grid_, nlist_, P_, mu_, nu_, scratch_, c0_, K_.h};
  pairs_ = with_kernel(case_.kernel, [&](auto kt) {
    constexpr KernelType KT = decltype(kt)::value;
    const bool lam = case_.laminar_viscosity, ws = case_.free_surface_beta > 0;
    if (lam) return ws ? fused_pass<KT, true, true>(d, wall_reactions_) : fused_pass<KT, true, false>(d, wall_reactions_);
    return ws ? fused_pass<KT, false, true>(d, wall_reactions_) : fused_pass<KT, false, false>(d, wall_reactions_);
  });
  times_.interaction += omp_get_wtime() - t1;
  const double t2 = omp_get_wtime();
  sum_body_forces();
  times_.bodies += omp_get_wtime() - t2;
}

// One step of DualSPHysics' Verlet scheme (Monaghan 1989; Crespo et al. 2015), rates at step n
// from one fused pass:
//   x^{n+1} = x^n + dt v^n + dt^2/2 a^n,  v^{n+1} = v^{n-1} + 2 dt a^n,  rho^{n+1} = rho^{n-1} + 2 dt drho^n,
// and every time.verlet_steps steps (and on the first) an Euler step v^{n+1} = v^n + dt a^n,
// rho^{n+1} = rho^n + dt drho^n, which keeps the two interleaved solutions from drifting apart.
// The free-surface rule (19) uses the kernel sums of the pass at step n and sets both levels;
// the step after a Shepard filter (18) is an Euler step too.
void Simulation::step_verlet(double dt_cap) {
  if (!rates_valid_) {
    neighbour_search();
    fused_rates();
    rates_valid_ = true;
  }
  dt_ = limited_dt(dt_cap);
  const double dt = dt_, hdt2 = 0.5 * dt_ * dt_, dt2 = 2.0 * dt_;
  // Euler also right after a Shepard filter, which changed rho^n but not rho^{n-1}
  const bool euler = steps_ % case_.verlet_steps == 0 ||
                     (case_.shepard_interval > 0 && steps_ % case_.shepard_interval == 0);
  const double ti = omp_get_wtime();
  {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (P_.kind[i] != kFluid) continue;
      P_.x[i] += dt * P_.vx[i] + hdt2 * P_.ax[i];
      P_.y[i] += dt * P_.vy[i] + hdt2 * P_.ay[i];
      const double vx = P_.vx[i], vy = P_.vy[i], rho = P_.rho[i];
      if (euler) {
        P_.vx[i] = vx + dt * P_.ax[i];
        P_.vy[i] = vy + dt * P_.ay[i];
        P_.rho[i] = rho + dt * P_.drho[i];
      } else {
        P_.vx[i] = P_.vxm1[i] + dt2 * P_.ax[i];
        P_.vy[i] = P_.vym1[i] + dt2 * P_.ay[i];
        P_.rho[i] = P_.rhom1[i] + dt2 * P_.drho[i];
      }
      P_.vxm1[i] = vx;
      P_.vym1[i] = vy;
      P_.rhom1[i] = rho;
    }
  }
  t_ += dt;
  ++steps_;
  if (case_.shepard_interval > 0 && steps_ % case_.shepard_interval == 0) shepard_filter();
  free_surface_rule();
  times_.integration += omp_get_wtime() - ti;
  update_neighbours(0.0);
  fused_rates();
  check_state();
}

void Simulation::step_position_verlet(double dt_cap) {
  if (!rates_valid_) {
    neighbour_search();
    density_rates();
    free_surface_rule();
    update_pressure();
    update_turbulence();
    wall_pressures();
    compute_rates();
    rates_valid_ = true;
  }
  dt_ = limited_dt(dt_cap);
  const double dt = dt_, hdt = 0.5 * dt_;
  double ti = omp_get_wtime();
  {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (P_.kind[i] != kFluid) continue;
      P_.vx[i] += hdt * P_.ax[i];
      P_.vy[i] += hdt * P_.ay[i];
      P_.x[i] += hdt * P_.vx[i];
      P_.y[i] += hdt * P_.vy[i];
    }
  }
  times_.integration += omp_get_wtime() - ti;
  double tb = omp_get_wtime();
  kick_bodies(hdt);
  move_bodies(hdt);
  times_.bodies += omp_get_wtime() - tb;
  t_ += hdt;
  inlet_emit();
  inlet_hold();
  update_neighbours(hdt);
  density_rates();
  ti = omp_get_wtime();
  {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (P_.kind[i] == kFluid) P_.rho[i] += dt * P_.drho[i];
  }
  ++steps_;
  if (case_.shepard_interval > 0 && steps_ % case_.shepard_interval == 0) shepard_filter();
  free_surface_rule();
  update_pressure();
  update_turbulence();
  {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (P_.kind[i] != kFluid) continue;
      P_.x[i] += hdt * P_.vx[i];
      P_.y[i] += hdt * P_.vy[i];
    }
  }
  times_.integration += omp_get_wtime() - ti;
  tb = omp_get_wtime();
  move_bodies(hdt);
  times_.bodies += omp_get_wtime() - tb;
  t_ += hdt;
  wall_pressures();
  // the neighbour list of the half step stays valid to here (update_neighbours looked ahead)
  compute_rates();
  ti = omp_get_wtime();
  {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (P_.kind[i] != kFluid) continue;
      P_.vx[i] += hdt * P_.ax[i];
      P_.vy[i] += hdt * P_.ay[i];
    }
  }
  inlet_hold();
  times_.integration += omp_get_wtime() - ti;
  kick_bodies(hdt);
  place_body_particles();
  check_state();
}

void Simulation::restore(double t, long steps, double dt, long next_id, double inlet_released, double inlet_row_y,
                         const std::vector<Body>& bodies, const std::vector<double>& phase_mass0) {
  t_ = t;
  steps_ = steps;
  dt_ = dt;
  next_id_ = next_id;
  inlet_released_ = inlet_released;
  inlet_row_y_ = inlet_row_y;
  bodies_ = bodies;
  phase_mass0_ = phase_mass0;
  // The saved rates belong to this state. The particles are in the cell order of the last
  // list build, at (xref, yref): rebuild that same list without moving them.
  if (!grid_.index_sorted(P_.xref, P_.yref))
    throw std::runtime_error("checkpoint: particles are not in the cell order of their reference positions");
  nlist_.build(grid_, P_, P_.xref.data(), P_.yref.data(), grid_.cell);
  rates_valid_ = true;
}

}  // namespace boomsph

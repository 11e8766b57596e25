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
#include "core/pair_passes.hpp"
#include "core/rigid_body.hpp"
#include "core/system.hpp"
#include "core/terms.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
constexpr std::uint8_t kWall = static_cast<std::uint8_t>(Kind::Wall);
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
    const double limit = 0.95 * (S.grid.cell - S.K.support());
    // a particle whose displacement and look-ahead are each below a quarter of the limit (less a
    // margin for rounding) cannot reach it: its two square roots are skipped, and the decision is
    // the same as with every particle's
    const double q = 0.25 * limit * (1.0 - 1e-6), q2 = q * q, hdt2 = hdt * hdt;
    double dmax = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax)
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = S.P.x[i] - S.P.xref[i], ey = S.P.y[i] - S.P.yref[i];
      const double e2 = ex * ex + ey * ey, v2 = S.P.vx[i] * S.P.vx[i] + S.P.vy[i] * S.P.vy[i];
      if (e2 < q2 && hdt2 * v2 < q2) continue;
      const double d = std::sqrt(e2) + hdt * std::sqrt(v2);
      dmax = std::max(dmax, d);
    }
    rebuild = !(2.0 * dmax < limit);
  }
  if (rebuild) {
    neighbour_search(S);
    ++S.list_builds;
  }
}

// ------------------------------------------------------------------------------------------
// The pair passes (pair_passes.hpp) and the per-particle work around them.

namespace {

// Before pass 1: V = m/rho and the phase as a number; the pass's sums zeroed.
void prepare_density(System& S, const DensityFlags& f) {
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  const std::size_t n = P.size(), k = density_record_size(f);
  Q.vol.resize(n), Q.phase.resize(n), Q.acc.resize(n * k);
  double* acc = Q.acc.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Q.vol[i] = P.mass[i] / P.rho[i];
    Q.phase[i] = P.phase[i];
    for (std::size_t j = 0; j < k; ++j) acc[i * k + j] = 0;
  }
}

// Before pass 2: V = m/rho, 1/rho, Q = p/rho^2 L (or p L), tr = (L_xx + L_yy)/2, the viscosities,
// R/rho; the sums of the pass zeroed.
void prepare_forces(System& S) {
  const Model& m = S.model();
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  const std::size_t n = P.size();
  const bool kgc = m.kernel_correction, sps = P.turbulence;
  const bool colagrossi = m.pressure_form == Model::PressureForm::Colagrossi;
  for (auto* v : {&Q.vol, &Q.phase, &Q.qxx, &Q.inv_rho, &Q.mu, &Q.mu_wall}) v->resize(n);
  // without the correction L = I: only qxx is needed (kept small for memory)
  for (auto* v : {&Q.qxy, &Q.qyy, &Q.tr}) v->resize(kgc ? n : 0);
  for (auto* v : {&Q.rxx, &Q.rxy, &Q.ryy}) v->resize(sps ? n : 0);
  P.ax.resize(n), P.ay.resize(n), P.fx.resize(n), P.fy.resize(n);
  Q.axy.resize(2 * n);
  // the repulsion's range at each solid particle (terms::wall_repulsion), by its kind
  const bool rep = m.wall_repulsion > 0 || m.body_repulsion > 0;
  const double r0w = m.wall_repulsion * m.dx, r0b = m.body_repulsion * m.dx;
  Q.rep_r0sq.resize(rep ? n : 0);
  double* axy = Q.axy.data();
  const double* MU = S.mu.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = P.kind[i] == kFluid;
    const double rho = P.rho[i], inv = 1.0 / rho;
    Q.vol[i] = P.mass[i] * inv;
    Q.inv_rho[i] = inv;
    Q.phase[i] = P.phase[i];
    const double mu = fluid ? MU[P.phase[i]] : 0.0;
    Q.mu[i] = mu;
    Q.mu_wall[i] = mu + (sps && fluid ? rho * P.nut[i] : 0.0);
    // Q = p/rho^2 L (eq. 13) or p L (Colagrossi: the pair weight is then V_b / rho_a, not m_b)
    const double f = !fluid ? 0.0 : colagrossi ? P.p[i] : P.p[i] * inv * inv;
    const double lxx = kgc && fluid ? P.cxx[i] : 1.0, lxy = kgc && fluid ? P.cxy[i] : 0.0,
                 lyy = kgc && fluid ? P.cyy[i] : 1.0;
    Q.qxx[i] = f * lxx;
    if (kgc) {
      Q.qxy[i] = f * lxy;
      Q.qyy[i] = f * lyy;
      Q.tr[i] = 0.5 * (lxx + lyy);
    }
    if (sps) {
      Q.rxx[i] = fluid ? P.rxx[i] * inv : 0.0;
      Q.rxy[i] = fluid ? P.rxy[i] * inv : 0.0;
      Q.ryy[i] = fluid ? P.ryy[i] * inv : 0.0;
    }
    if (rep) Q.rep_r0sq[i] = P.kind[i] == kWall ? r0w * r0w : P.kind[i] == kBody ? r0b * r0b : 0.0;
    axy[2 * i] = axy[2 * i + 1] = P.fx[i] = P.fy[i] = 0;
  }
}

// After pass 2: P.ax, P.ay from the pass's summed pair accelerations (scratch.axy), with gravity and
// the body force added on the fluid.
void finish_forces(System& S) {
  const Model& m = S.model();
  Particles& P = S.P;
  const std::size_t n = P.size();
  const double gx = m.gravity[0] + m.body_force[0], gy = m.gravity[1] + m.body_force[1];
  const double* axy = S.scratch.axy.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = P.kind[i] == kFluid;
    P.ax[i] = axy[2 * i] + (fluid ? gx : 0.0);
    P.ay[i] = axy[2 * i + 1] + (fluid ? gy : 0.0);
  }
}

// After pass 1, from the pass's sums: drho/dt, the kernel sum with the particle's own term, the
// correction matrix from its moments (the identity for a solid or an ill-conditioned
// neighbourhood) into P.cxx, cxy, cyy, and the strain rate (S_xx, S_xy, S_yy) into the scratch.
void finish_density(System& S, const DensityFlags& f) {
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  const std::size_t n = P.size(), k = density_record_size(f);
  const double w0 = S.K.W(0.0);
  const double* V = Q.vol.data();
  const double* acc = Q.acc.data();
  P.drho.resize(n), P.wsum.resize(n);
  if (f.gradient) Q.sxx.resize(n), Q.sxy.resize(n), Q.syy.resize(n);
  // the moments feed the kernel correction, the eigenvalue free-surface test, or both
  const bool kgc = S.model().kernel_correction, lam = S.model().free_surface_lambda > 0;
  if (lam) Q.lam.assign(n, 1.0);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    const double* r = acc + a * k;
    if (P.kind[a] != kFluid) {
      P.drho[a] = 0;
      P.wsum[a] = 1.0;
      if (f.gradient) Q.sxx[a] = Q.sxy[a] = Q.syy[a] = 0;
      continue;
    }
    P.drho[a] = r[0];
    // the kernel sum only feeds the free-surface rule; its own term at the particle's h
    P.wsum[a] = f.kernel_sum ? r[1] + (P.hs.empty() ? w0 : S.K.W_at(0.0, P.hs[a])) * V[a] : 1.0;
    std::size_t j = 2;
    if (f.correction) {
      if (kgc) {
        const auto L = terms::correction_matrix(r[j], r[j + 1], r[j + 2]);
        P.cxx[a] = L.xx;
        P.cxy[a] = L.xy;
        P.cyy[a] = L.yy;
      }
      if (lam) Q.lam[a] = terms::moment_min_eigenvalue(r[j], r[j + 1], r[j + 2]);
      j += 3;
    }
    if (f.gradient) Q.sxx[a] = r[j], Q.sxy[a] = r[j + 1], Q.syy[a] = r[j + 2];
  }
}

DensityFlags density_flags(const Model& m) {
  DensityFlags f;
  f.correction = m.kernel_correction || m.free_surface_lambda > 0;  // the moments
  f.gradient = m.smagorinsky_cs > 0;
  f.kernel_sum = m.free_surface_beta > 0 || m.free_surface_lambda > 0 || m.particle_shifting > 0;
  f.diffusion = m.delta_sph != 0.0;
  return f;
}

}  // namespace

void wall_pressures(System& S) {
  const Model& m = S.model();
  if (m.wall_pressure != Model::WallPressure::Extrapolated && !m.wall_no_slip) return;
  const double t0 = omp_get_wtime();
  Particles& P = S.P;
  const std::size_t n = P.size();
  Scratch& Q = S.scratch;
  for (auto* v : {&Q.wnum, &Q.wden, &Q.wux, &Q.wuy, &Q.grx, &Q.gry}) v->resize(n);
  const auto& bodies = S.bodies();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Q.wnum[i] = Q.wden[i] = Q.wux[i] = Q.wuy[i] = 0;
    // the pressure a body's particle carries is that of g minus the particle's acceleration
    const int k = P.body[i];
    const RigidBody* b = k >= 0 ? bodies[static_cast<std::size_t>(k)] : nullptr;
    const Vec2 a = b ? b->acceleration_at(P.x[i], P.y[i]) : Vec2{0.0, 0.0};
    Q.grx[i] = m.gravity[0] - a[0];
    Q.gry[i] = m.gravity[1] - a[1];
  }
  wall_sums_pass(S);
  const bool extrapolate_p = m.wall_pressure == Model::WallPressure::Extrapolated;
#pragma omp parallel for schedule(static)
  for (std::size_t w = 0; w < n; ++w) {
    if (P.kind[w] == kFluid) continue;
    const double den = Q.wden[w];
    if (extrapolate_p) {
      const double pw = den > 0 ? Q.wnum[w] / den : 0.0;
      P.p[w] = pw > 0 ? pw : 0.0;
    }
    P.gvx[w] = den > 0 ? 2.0 * P.vx[w] - Q.wux[w] / den : P.vx[w];
    P.gvy[w] = den > 0 ? 2.0 * P.vy[w] - Q.wuy[w] / den : P.vy[w];
  }
  S.times.interaction += omp_get_wtime() - t0;
}

// Variable resolution (docs/model.md §2.7): each passive particle's density or velocity becomes
// the linear moving-least-squares interpolation, with the case's (coarse) kernel, of the active
// fluid particles of its phase and the other spacing around it (exact for a linear field, so a
// one-sided neighbourhood at the box's edge gives the hydrostatic density without the bias of a
// plain Shepard mean; the Shepard mean where the moments are too ill-conditioned), and its rate
// is zero: the integrator carries it with that velocity and keeps that density. A passive particle
// with no such neighbour keeps its own. One thread, in list order (the same bits on any thread
// count).
void couple_spacings(System& S, bool velocity) {
  Particles& P = S.P;
  if (P.hs.empty()) return;
  const std::size_t n = P.size();
  // per passive particle: the moments (1, dx, dy) x (1, dx, dy) of the weights, 6, and the
  // weighted field times (1, dx, dy), 3 a field
  const std::size_t nf = velocity ? 2 : 1, K = 6 + 3 * nf;
  std::vector<double> acc(n * K, 0.0);
  const double period = S.grid.periodic_x ? S.grid.period : 0.0, support2 = S.K.support() * S.K.support();
  for (std::size_t a = 0; a < n; ++a) {
    if (!P.is_fluid(a)) continue;
    for (const std::uint32_t* jp = S.nlist.begin(a); jp < S.nlist.split(a); ++jp) {
      const std::size_t j = *jp;
      if (P.active[a] == P.active[j] || P.hs[a] == P.hs[j] || P.phase[a] != P.phase[j]) continue;
      const std::size_t to = P.active[a] == 0.0 ? a : j, from = to == a ? j : a;
      double rx = P.x[from] - P.x[to];
      if (period > 0) rx -= period * std::round(rx / period);
      const double ry = P.y[from] - P.y[to], r2 = rx * rx + ry * ry;
      if (r2 >= support2) continue;
      const double w = S.K.W(std::sqrt(r2));
      if (w <= 0) continue;
      const double vw = P.mass[from] / P.rho[from] * w;
      double* m = acc.data() + to * K;
      m[0] += vw, m[1] += vw * rx, m[2] += vw * ry, m[3] += vw * rx * rx, m[4] += vw * rx * ry, m[5] += vw * ry * ry;
      const double f[2] = {velocity ? P.vx[from] : P.rho[from], velocity ? P.vy[from] : 0.0};
      for (std::size_t k = 0; k < nf; ++k) {
        m[6 + 3 * k] += vw * f[k], m[7 + 3 * k] += vw * f[k] * rx, m[8 + 3 * k] += vw * f[k] * ry;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_fluid(i) || P.active[i] != 0.0) continue;
    const double* m = acc.data() + i * K;
    double out[2] = {0, 0};
    const bool any = m[0] > 0;
    if (any) {
      // c0 of the 3 x 3 system M c = b by Cramer's rule; the Shepard mean b0 / M00 if M is near singular
      const double cxx = m[3] * m[5] - m[4] * m[4], cxy = m[1] * m[5] - m[4] * m[2], cyy = m[1] * m[4] - m[3] * m[2];
      const double det = m[0] * cxx - m[1] * cxy + m[2] * cyy;
      const bool linear = det > 1e-6 * m[0] * m[3] * m[5];
      for (std::size_t k = 0; k < nf; ++k) {
        const double b0 = m[6 + 3 * k], bx = m[7 + 3 * k], by = m[8 + 3 * k];
        out[k] = linear ? (b0 * cxx - m[1] * (bx * m[5] - m[4] * by) + m[2] * (bx * m[4] - m[3] * by)) / det : b0 / m[0];
      }
    }
    if (velocity) {
      if (any) P.vx[i] = out[0], P.vy[i] = out[1];
      P.ax[i] = P.ay[i] = 0.0;
    } else {
      if (any) P.rho[i] = out[0];
      P.drho[i] = 0.0;
    }
  }
}

void couple_diffusion(System& S) {
  Particles& P = S.P;
  const double delta = S.model().refine_diffusion;
  if (P.hs.empty() || !(delta > 0)) return;
  const double period = S.grid.periodic_x ? S.grid.period : 0.0;
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (!P.is_fluid(a)) continue;
    for (const std::uint32_t* jp = S.nlist.begin(a); jp < S.nlist.split(a); ++jp) {
      const std::size_t b = *jp;
      if (P.active[a] == P.active[b] || P.hs[a] != P.hs[b] || P.phase[a] != P.phase[b]) continue;
      double rx = P.x[a] - P.x[b];
      if (period > 0) rx -= period * std::round(rx / period);
      const double ry = P.y[a] - P.y[b], r2 = rx * rx + ry * ry, h = P.hs[a];
      if (r2 >= 4.0 * h * h) continue;                     // beyond the support at h
      const double rg = S.K.F_at(std::sqrt(r2), h) * r2;  // r_ab . grad_a W_ab at h
      if (rg == 0.0) continue;
      // psi of a's side; b's side is -psi (the list holds each pair once)
      const double psi = terms::density_diffusion(2.0 * delta * h * S.c0, P.rho[a], P.rho[b], rg, r2 + 0.01 * h * h);
      if (P.active[a] != 0.0) P.drho[a] += psi * P.mass[b] / P.rho[b];
      else P.drho[b] -= psi * P.mass[a] / P.rho[a];
    }
  }
}

namespace {
// A passive particle's rate of density (velocity = false) or velocity zero: the integrator keeps
// what couple_spacings interpolated for it.
void hold_passive(Particles& P, bool velocity) {
  if (P.active.empty()) return;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.active[i] == 0.0) {
      if (velocity) P.ax[i] = P.ay[i] = 0.0;
      else P.drho[i] = 0.0;
    }
}
}  // namespace

void density_rates(System& S) {
  const double t0 = omp_get_wtime();
  const DensityFlags f = density_flags(S.model());
  prepare_density(S, f);
  S.pairs = density_pass(S, f);
  finish_density(S, f);
  couple_diffusion(S);
  hold_passive(S.P, false);
  S.times.interaction += omp_get_wtime() - t0;
}

void compute_rates(System& S) {
  const double t0 = omp_get_wtime();
  prepare_forces(S);
  force_pass(S);
  finish_forces(S);
  S.forces();
  hold_passive(S.P, true);
  S.times.interaction += omp_get_wtime() - t0;
  const double t1 = omp_get_wtime();
  sum_body_loads(S);
  S.times.bodies += omp_get_wtime() - t1;
}

void fused_rates(System& S) {
  const double t0 = omp_get_wtime();
  update_pressure(S);
  S.times.interaction += omp_get_wtime() - t0;
  wall_pressures(S);
  const double t1 = omp_get_wtime();
  const DensityFlags f = density_flags(S.model());
  // the forces use the correction matrix and the Reynolds stress of the previous pass, while this
  // pass sums the moments of the next one and the velocity gradient
  prepare_density(S, f);
  prepare_forces(S);
  S.pairs = fused_pass(S, f);
  finish_density(S, f);
  finish_forces(S);
  S.forces();
  update_turbulence(S);  // the Reynolds stress the next pass uses (kept in the state, for resume)
  S.times.interaction += omp_get_wtime() - t1;
  const double t2 = omp_get_wtime();
  sum_body_loads(S);
  S.times.bodies += omp_get_wtime() - t2;
}

// Shepard filter (18) over same-phase neighbours (and the particle itself).
void shepard_filter(System& S) {
  Particles& P = S.P;
  const std::size_t n = P.size();
  Scratch& Q = S.scratch;
  Q.wnum.resize(n), Q.wden.resize(n), Q.phase.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Q.wnum[i] = Q.wden[i] = 0;
    Q.phase[i] = P.phase[i];
  }
  shepard_pass(S);
  const double w0 = S.K.W(0.0);
  const double* act = P.active.empty() ? nullptr : P.active.data();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    // a passive particle (variable resolution) keeps the density interpolated for it
    if (P.kind[a] != kFluid || (act && act[a] == 0.0)) continue;
    const double wa = P.hs.empty() ? w0 : S.K.W_at(0.0, P.hs[a]);  // its own term at its h
    const double num = P.mass[a] * wa + Q.wnum[a], den = P.mass[a] / P.rho[a] * wa + Q.wden[a];
    if (den > 0) P.rho[a] = num / den;
  }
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
    if (P.kind[i] != kFluid || i >= Q.sxx.size()) {
      P.rxx[i] = P.rxy[i] = P.ryy[i] = P.nut[i] = 0;
      continue;
    }
    // l = C_s dx with the particle's own spacing where the resolution varies
    const auto s = terms::smagorinsky(P.hs.empty() ? l : l * P.hs[i] / S.K.h, ci, Q.sxx[i], Q.sxy[i], Q.syy[i]);
    P.rxx[i] = s.rxx;
    P.rxy[i] = s.rxy;
    P.ryy[i] = s.ryy;
    P.nut[i] = s.nut;
  }
}

// Free-surface rule (19): a particle whose kernel sum is below beta gets rho = rho0; with
// free_surface_lambda, one whose moment matrix's smaller eigenvalue is below it and whose kernel
// sum is below terms::kLambdaRuleMaxKernelSum (a clump keeps its pressure, which parts it) gets
// rho0 too, or with free_surface_lambda_cap a density between rho0 and that cap's.
void free_surface_rule(System& S) {
  const double beta = S.model().free_surface_beta, lam = S.model().free_surface_lambda;
  if (!(beta > 0) && !(lam > 0)) return;
  Particles& P = S.P;
  const std::size_t n = P.size();
  // the eigenvalues of the density pass just run, as the kernel sums are (finish_density)
  const double* L = lam > 0 ? S.scratch.lam.data() : nullptr;
  // a particle flagged by the eigenvalue test alone keeps a density within [rho0, rho0 cap_rho],
  // i.e. a pressure within [0, free_surface_lambda_cap rho0 |g| dx] (terms::surface_density)
  const double g = std::hypot(S.model().gravity[0], S.model().gravity[1]);
  const double cap_rho = 1.0 + S.model().free_surface_lambda_cap * g * S.model().dx / (S.c0 * S.c0);
  const double* act = P.active.empty() ? nullptr : P.active.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    // a passive particle (variable resolution) keeps the density interpolated for it
    if (P.kind[i] != kFluid || (act && act[i] == 0.0)) continue;
    const bool by_sum = P.wsum[i] < beta;
    if (!by_sum && !(L && L[i] < lam && P.wsum[i] < terms::kLambdaRuleMaxKernelSum)) continue;
    const double r0 = S.rho0[static_cast<std::size_t>(P.phase[i])];
    P.rho[i] = by_sum ? r0 : terms::surface_density(P.rho[i], r0, cap_rho);
    if (P.two_level) P.rhom1[i] = P.rho[i];  // both time levels of the Verlet scheme
  }
}

void shift_particles(System& S) {
  const Model& m = S.model();
  if (!(m.particle_shifting > 0)) return;
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  const std::size_t n = P.size();
  double v2max = 0;
#pragma omp parallel for schedule(static) reduction(max : v2max)
  for (std::size_t i = 0; i < n; ++i)
    if (P.kind[i] == kFluid) v2max = std::max(v2max, P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
  const double D = m.particle_shifting * S.K.h * std::sqrt(v2max) * S.dt;
  if (!(D > 0)) return;
  const Kernel& K = S.K;
  const double s2 = K.support() * K.support(), inv_wdx = 1.0 / K.W(m.dx);
  Q.cgx.assign(2 * n, 0.0), Q.cgy.assign(2 * n, 0.0);
  // G_a = sum_b V_b shifting_weight grad_a W_ab at 2a, N_a = sum_b V_b grad_a W_ab at 2a + 1; a fluid
  // pair once, to both (grad_b W_ba = -grad_a W_ab)
  double *gx = Q.cgx.data(), *gy = Q.cgy.data();
  for (std::size_t a = 0; a < n; ++a) {
    if (P.kind[a] != kFluid) continue;
    const double va = P.mass[a] / P.rho[a];
    for (const std::uint32_t* it = S.nlist.begin(a), *e = S.nlist.end(a), *mid = S.nlist.split(a); it != e; ++it) {
      const std::size_t b = *it;
      const double rx = S.grid.dx_image(P.x[a] - P.x[b]), ry = P.y[a] - P.y[b], r2 = rx * rx + ry * ry;
      if (!(r2 < s2) || !(r2 > 0)) continue;
      const double r = std::sqrt(r2);
      const double F = K.dWdr(r) / r, f = F * terms::shifting_weight(K.W(r) * inv_wdx);
      const double vb = P.mass[b] / P.rho[b];
      gx[2 * a] += vb * f * rx, gy[2 * a] += vb * f * ry;
      gx[2 * a + 1] += vb * F * rx, gy[2 * a + 1] += vb * F * ry;
      if (it < mid) {
        gx[2 * b] -= va * f * rx, gy[2 * b] -= va * f * ry;
        gx[2 * b + 1] -= va * F * rx, gy[2 * b + 1] -= va * F * ry;
      }
    }
  }
  const double cap = 0.1 * m.dx;  // at most a tenth of the spacing a step
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (P.kind[a] != kFluid) continue;
    const terms::V2<double> d =
        terms::shifting_displacement(D, gx[2 * a], gy[2 * a], gx[2 * a + 1], gy[2 * a + 1], P.wsum[a], cap);
    P.x[a] += d.x, P.y[a] += d.y;
  }
}

double stable_dt(const System& S) {
  const Model& m = S.model();
  const Particles& P = S.P;
  // the largest |v|^2 and |a|^2, and one square root of each: the square root is correctly rounded
  // and monotonic, so sqrt(max) is max(sqrt), bit for bit
  double v2max = 0, a2max = 0, numax = 0;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) reduction(max : v2max, a2max, numax)
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid) continue;
    v2max = std::max(v2max, P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
    a2max = std::max(a2max, P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i]);
    numax = std::max(numax, S.nu[static_cast<std::size_t>(P.phase[i])] + (P.turbulence ? P.nut[i] : 0.0));
  }
  const double vmax = std::max(std::sqrt(v2max), S.components_max_speed()), amax = std::sqrt(a2max);
  // the smallest smoothing length (the fine one where the resolution varies): one step for all
  const double h = P.hs.empty() ? S.K.h : m.h_min();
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

// The pair driver and the pair passes, vectorised with Google Highway (pair_passes.hpp).
#include "core/pair_passes.hpp"

#include <cstddef>
#include <cstdint>

#include "core/grid.hpp"
#include "core/kernel.hpp"
#include "core/neighbours.hpp"
#include "core/terms.hpp"  // the per-particle terms, and the pair terms for one pair

// ---- what the passes read and write, by pointer (set up below, outside the target namespace);
// once, although foreach_target includes this file again for each instruction set
#ifndef BOOMSPH_PAIR_PASSES_ARGS
#define BOOMSPH_PAIR_PASSES_ARGS
namespace boomsph::detail {

struct Frame {
  const CellGrid* grid;
  const NeighbourList* nl;
  const std::uint8_t* kind;
  const double *x, *y;
  KernelType kernel;
  double h, alpha, support2, eta;  // eta = 0.01 h^2
  bool periodic;
  double period;
};

struct DensityArgs {
  Frame fr;
  const double *vx, *vy, *m, *V, *rho, *ph;
  double *drho, *ws, *mxx, *mxy, *myy, *gxx, *gxy, *gyx, *gyy;
  bool ws_on, diffusion;
  double two_dhc;  // 2 delta h c
};

struct ForceArgs {
  Frame fr;
  const double *vx, *vy, *m, *V, *rho, *inv_rho, *p, *ph, *mu, *mu_wall, *qxx, *qxy, *qyy, *tr, *rxx, *rxy, *ryy;
  const double *gvx, *gvy;     // solids: ghost velocity
  const double *cxx, *cxy, *cyy;  // the correction matrix L
  double *ax, *ay, *fx, *fy;
  double cp, ach, gvx_g, gvy_g;
  bool colagrossi, harmonic, difference, av, no_slip, hydro_wall, extrapolated;
};

struct WallArgs {
  Frame fr;
  const double *vx, *vy, *rho, *p;
  const double *grx, *gry;  // per solid particle: g minus its acceleration
  double *num, *den, *ux, *uy;
};

struct ShepardArgs {
  Frame fr;
  const double *m, *rho, *ph;
  double *num, *den;
};

}  // namespace boomsph::detail
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/pair_passes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace boomsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace boomsph::detail;

// the pair terms, compiled for this instruction set
namespace terms {
using hn::Abs;
using hn::IfThenElse;
using hn::Max;
using hn::Min;
#include "core/terms-inl.hpp"
}  // namespace terms

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

// The geometry of a vector of pairs of particle (xa, ya) with the neighbours idx[0 .. m), m <= N.
struct Geo {
  hn::Vec<hn::Rebind<int64_t, D>> vi;  // the neighbours' indices
  V rx, ry, r2, w, f, gx, gy, rg, r2eta;
  M in;                                // within the support
};

template <KernelType KT>
HWY_INLINE void kernel_wf(D d, V r, V s, double alpha, double inv_h, V& w, V& f) {
  const V one = hn::Set(d, 1.0), two = hn::Set(d, 2.0);
  const V a = hn::Set(d, alpha), ah = hn::Set(d, alpha * inv_h);
  const auto inner = hn::Lt(s, one);
  if constexpr (KT == KernelType::NewCubic) {
    // eq. (4): s < 1: alpha (s^3 - 6 s + 6), W' = alpha/h (3 s^2 - 6); 1 <= s < 2: alpha (2 - s)^3,
    // W' = -3 alpha/h (2 - s)^2
    const V t = hn::Sub(two, s), s2 = hn::Mul(s, s);
    const V w_in = hn::Mul(a, hn::Add(hn::Sub(hn::Mul(s2, s), hn::Mul(hn::Set(d, 6.0), s)), hn::Set(d, 6.0)));
    const V w_out = hn::Mul(a, hn::Mul(hn::Mul(t, t), t));
    const V g_in = hn::Mul(ah, hn::Sub(hn::Mul(hn::Set(d, 3.0), s2), hn::Set(d, 6.0)));
    const V g_out = hn::Mul(hn::Mul(hn::Set(d, -3.0), ah), hn::Mul(t, t));
    w = hn::IfThenElse(inner, w_in, w_out);
    f = hn::Div(hn::IfThenElse(inner, g_in, g_out), r);
  } else if constexpr (KT == KernelType::CubicSpline) {
    // eq. (2)
    const V t = hn::Sub(two, s), u = hn::Sub(one, s);
    const V t3 = hn::Mul(hn::Mul(t, t), t), u3 = hn::Mul(hn::Mul(u, u), u);
    const V w_in = hn::Mul(a, hn::Sub(t3, hn::Mul(hn::Set(d, 4.0), u3)));
    const V g_in = hn::Mul(ah, hn::Add(hn::Mul(hn::Set(d, -3.0), hn::Mul(t, t)), hn::Mul(hn::Set(d, 12.0), hn::Mul(u, u))));
    const V g_out = hn::Mul(hn::Mul(hn::Set(d, -3.0), ah), hn::Mul(t, t));
    w = hn::IfThenElse(inner, w_in, hn::Mul(a, t3));
    f = hn::Div(hn::IfThenElse(inner, g_in, g_out), r);
  } else {
    // Wendland C2: t = 1 - s/2; alpha t^4 (2 s + 1), F = -5 alpha/h^2 t^3 (no division)
    const V t = hn::Sub(one, hn::Mul(hn::Set(d, 0.5), s));
    const V t2 = hn::Mul(t, t);
    w = hn::Mul(a, hn::Mul(hn::Mul(t2, t2), hn::Add(hn::Mul(two, s), one)));
    f = hn::Mul(hn::Set(d, -5.0 * alpha * inv_h * inv_h), hn::Mul(t2, t));
    (void)r;
  }
}

// Fills g for the pairs (a, idx[k]), k < m; false when none is within the support. W and F are
// zero outside the support, so every term of such a lane is zero.
template <KernelType KT>
HWY_INLINE bool geometry(const Frame& fr, V xa, V ya, const std::uint32_t* idx, std::size_t m, Geo& g) {
  const D d;
  const hn::Rebind<int32_t, D> di32;
  const hn::Rebind<int64_t, D> di64;
  const std::size_t N = hn::Lanes(d);
  const auto* src = reinterpret_cast<const int32_t*>(idx);
  const auto vi32 = m < N ? hn::MaskedLoad(hn::FirstN(di32, m), di32, src) : hn::LoadU(di32, src);
  g.vi = hn::PromoteTo(di64, vi32);
  const V xb = hn::GatherIndex(d, fr.x, g.vi), yb = hn::GatherIndex(d, fr.y, g.vi);
  V rx = hn::Sub(xa, xb);
  if (fr.periodic) {
    const V period = hn::Set(d, fr.period), half = hn::Set(d, 0.5 * fr.period);
    rx = hn::IfThenElse(hn::Gt(rx, half), hn::Sub(rx, period), rx);
    rx = hn::IfThenElse(hn::Lt(rx, hn::Neg(half)), hn::Add(rx, period), rx);
  }
  const V ry = hn::Sub(ya, yb);
  const V r2 = hn::Add(hn::Mul(rx, rx), hn::Mul(ry, ry));
  M in = hn::Lt(r2, hn::Set(d, fr.support2));
  if (m < N) in = hn::And(in, hn::FirstN(d, m));
  if (hn::AllFalse(d, in)) return false;
  const V r = hn::Sqrt(r2);
  V w, f;
  kernel_wf<KT>(d, r, hn::Mul(r, hn::Set(d, 1.0 / fr.h)), fr.alpha, 1.0 / fr.h, w, f);
  g.in = in;
  g.rx = rx, g.ry = ry, g.r2 = r2;
  g.w = hn::IfThenElseZero(in, w);
  g.f = hn::IfThenElseZero(in, f);
  g.gx = hn::Mul(g.f, rx);
  g.gy = hn::Mul(g.f, ry);
  g.rg = hn::Mul(g.f, r2);  // r_ab . g
  g.r2eta = hn::Add(r2, hn::Set(d, fr.eta));
  return true;
}

HWY_INLINE V gather(const double* p, const Geo& g) { return hn::GatherIndex(D(), p, g.vi); }

// Add the lanes within the support of vals[j] to arr[j][idx[lane]], lane by lane, in lane order.
template <std::size_t K>
HWY_INLINE void scatter_add(const Geo& g, const std::uint32_t* idx, double* const (&arr)[K], const V (&vals)[K]) {
  const D d;
  alignas(64) double tmp[K][kMaxLanes];
  for (std::size_t j = 0; j < K; ++j) hn::Store(vals[j], d, tmp[j]);
  alignas(8) uint8_t bytes[8] = {};
  hn::StoreMaskBits(d, g.in, bytes);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < (hn::Lanes(d) + 7) / 8; ++i) bits |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  while (bits) {
    const unsigned lane = static_cast<unsigned>(__builtin_ctzll(bits));
    bits &= bits - 1;
    const std::uint32_t b = idx[lane];
    for (std::size_t j = 0; j < K; ++j) arr[j][b] += tmp[j][lane];
  }
}

HWY_INLINE double sum(V v) { return hn::GetLane(hn::SumOfLanes(D(), v)); }

// ------------------------------------------------------------------------------------------
// The driver: every fluid particle's listed pairs, once, in the fixed strip order.
template <KernelType KT, class Pass>
long drive(const Frame& fr, const Pass& pass) {
  const CellGrid& g = *fr.grid;
  const NeighbourList& nl = *fr.nl;
  const int ns = g.strips();
  long pairs = 0;
#pragma omp parallel reduction(+ : pairs)
  {
    const D d;
    const std::size_t N = hn::Lanes(d);
    for (int round = 0; round < 3; ++round) {
#pragma omp for schedule(dynamic, 1)
      for (int s = round; s < ns; s += 3) {
        const std::uint32_t a1 = g.strip_end(s);
        for (std::uint32_t a = g.strip_begin(s); a < a1; ++a) {
          if (fr.kind[a] != static_cast<std::uint8_t>(Kind::Fluid)) continue;
          const V xa = hn::Set(d, fr.x[a]), ya = hn::Set(d, fr.y[a]);
          auto A = pass.begin(a);
          const std::uint32_t *jb = nl.begin(a), *js = nl.split(a), *je = nl.end(a);
          Geo geo;
          if constexpr (Pass::kFluidPairs)
            for (const std::uint32_t* j = jb; j < js; j += N) {
              const std::size_t m = static_cast<std::size_t>(js - j) < N ? static_cast<std::size_t>(js - j) : N;
              if (geometry<KT>(fr, xa, ya, j, m, geo)) {
                pass.fluid(A, geo, j);
                pairs += static_cast<long>(hn::CountTrue(d, geo.in));
              }
            }
          if constexpr (Pass::kSolidPairs)
            for (const std::uint32_t* j = js; j < je; j += N) {
              const std::size_t m = static_cast<std::size_t>(je - j) < N ? static_cast<std::size_t>(je - j) : N;
              if (geometry<KT>(fr, xa, ya, j, m, geo)) {
                pass.solid(A, geo, j);
                pairs += static_cast<long>(hn::CountTrue(d, geo.in));
              }
            }
          pass.end(a, A);
        }
      }
    }
  }
  return pairs;
}

template <class Pass>
long drive_any(const Frame& fr, const Pass& pass) {
  switch (fr.kernel) {
    case KernelType::CubicSpline: return drive<KernelType::CubicSpline>(fr, pass);
    case KernelType::Wendland: return drive<KernelType::Wendland>(fr, pass);
    case KernelType::NewCubic: break;
  }
  return drive<KernelType::NewCubic>(fr, pass);
}

// ------------------------------------------------------------------------------------------
// Pass 1: continuity (12) with delta-SPH, the kernel sum (19), the correction matrix's moments
// and the velocity gradient for (8).
template <bool KGC, bool SPS>
struct DensityV {
  static constexpr bool kFluidPairs = true, kSolidPairs = true;
  const DensityArgs& q;
  struct Acc {
    V vx, vy, m, Vol, rho, ph;
    V drho, ws, mxx, mxy, myy, gxx, gxy, gyx, gyy;
  };
  Acc begin(std::uint32_t a) const {
    const D d;
    const V z = hn::Zero(d);
    return {hn::Set(d, q.vx[a]), hn::Set(d, q.vy[a]), hn::Set(d, q.m[a]), hn::Set(d, q.V[a]), hn::Set(d, q.rho[a]),
            hn::Set(d, q.ph[a]), z, z, z, z, z, z, z, z, z};
  }
  // what every neighbour, fluid or solid, adds to a's correction matrix and velocity gradient
  HWY_INLINE void moments(Acc& A, V Vb, const Geo& g, V uabx, V uaby) const {
    if constexpr (KGC) {
      A.mxx = hn::Sub(A.mxx, hn::Mul(hn::Mul(Vb, g.rx), g.gx));
      A.mxy = hn::Sub(A.mxy, hn::Mul(hn::Mul(Vb, g.rx), g.gy));
      A.myy = hn::Sub(A.myy, hn::Mul(hn::Mul(Vb, g.ry), g.gy));
    }
    if constexpr (SPS) {
      A.gxx = hn::Sub(A.gxx, hn::Mul(hn::Mul(Vb, uabx), g.gx));
      A.gxy = hn::Sub(A.gxy, hn::Mul(hn::Mul(Vb, uabx), g.gy));
      A.gyx = hn::Sub(A.gyx, hn::Mul(hn::Mul(Vb, uaby), g.gx));
      A.gyy = hn::Sub(A.gyy, hn::Mul(hn::Mul(Vb, uaby), g.gy));
    }
  }
  void fluid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    const D d;
    const V vxb = gather(q.vx, g), vyb = gather(q.vy, g), mb = gather(q.m, g), Vb = gather(q.V, g);
    const V rhob = gather(q.rho, g), phb = gather(q.ph, g);
    const V uabx = hn::Sub(A.vx, vxb), uaby = hn::Sub(A.vy, vyb);
    const V ug = hn::Add(hn::Mul(uabx, g.gx), hn::Mul(uaby, g.gy));
    const M same = hn::Eq(A.ph, phb);
    A.drho = hn::Add(A.drho, terms::continuity(same, mb, A.rho, Vb, ug));
    V b_drho = terms::continuity(same, A.m, rhob, A.Vol, ug);
    if (q.diffusion) {
      const V psi = hn::IfThenElseZero(same, terms::density_diffusion(hn::Set(d, q.two_dhc), A.rho, rhob, g.rg, g.r2eta));
      A.drho = hn::Add(A.drho, hn::Mul(psi, Vb));
      b_drho = hn::Sub(b_drho, hn::Mul(psi, A.Vol));
    }
    V b_ws = hn::Zero(d);
    if (q.ws_on) {
      A.ws = hn::Add(A.ws, hn::Mul(g.w, Vb));
      b_ws = hn::Mul(g.w, A.Vol);
    }
    moments(A, Vb, g, uabx, uaby);
    // b's moments: r_ba (x) grad_b W_ba and u_ba (x) grad_b W_ba are a's, two signs flipped
    if constexpr (KGC && SPS) {
      double* const arr[9] = {q.drho, q.ws, q.mxx, q.mxy, q.myy, q.gxx, q.gxy, q.gyx, q.gyy};
      const V vals[9] = {b_drho, b_ws, hn::Neg(hn::Mul(hn::Mul(A.Vol, g.rx), g.gx)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, g.rx), g.gy)), hn::Neg(hn::Mul(hn::Mul(A.Vol, g.ry), g.gy)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, uabx), g.gx)), hn::Neg(hn::Mul(hn::Mul(A.Vol, uabx), g.gy)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, uaby), g.gx)), hn::Neg(hn::Mul(hn::Mul(A.Vol, uaby), g.gy))};
      scatter_add(g, idx, arr, vals);
    } else if constexpr (KGC) {
      double* const arr[5] = {q.drho, q.ws, q.mxx, q.mxy, q.myy};
      const V vals[5] = {b_drho, b_ws, hn::Neg(hn::Mul(hn::Mul(A.Vol, g.rx), g.gx)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, g.rx), g.gy)), hn::Neg(hn::Mul(hn::Mul(A.Vol, g.ry), g.gy))};
      scatter_add(g, idx, arr, vals);
    } else if constexpr (SPS) {
      double* const arr[6] = {q.drho, q.ws, q.gxx, q.gxy, q.gyx, q.gyy};
      const V vals[6] = {b_drho, b_ws, hn::Neg(hn::Mul(hn::Mul(A.Vol, uabx), g.gx)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, uabx), g.gy)), hn::Neg(hn::Mul(hn::Mul(A.Vol, uaby), g.gx)),
                         hn::Neg(hn::Mul(hn::Mul(A.Vol, uaby), g.gy))};
      scatter_add(g, idx, arr, vals);
    } else {
      double* const arr[2] = {q.drho, q.ws};
      const V vals[2] = {b_drho, b_ws};
      scatter_add(g, idx, arr, vals);
    }
  }
  // a wall or body neighbour counts as an other-phase neighbour carrying the wall's velocity
  void solid(Acc& A, const Geo& g, const std::uint32_t*) const {
    const D d;
    const V vxw = gather(q.vx, g), vyw = gather(q.vy, g), mw = gather(q.m, g), Vw = gather(q.V, g);
    const V uabx = hn::Sub(A.vx, vxw), uaby = hn::Sub(A.vy, vyw);
    const V ug = hn::Add(hn::Mul(uabx, g.gx), hn::Mul(uaby, g.gy));
    A.drho = hn::Add(A.drho, terms::continuity(hn::FirstN(d, 0), mw, A.rho, Vw, ug));
    if (q.ws_on) A.ws = hn::Add(A.ws, hn::Mul(g.w, Vw));
    moments(A, Vw, g, uabx, uaby);
  }
  void end(std::uint32_t a, const Acc& A) const {
    q.drho[a] += sum(A.drho);
    q.ws[a] += sum(A.ws);
    if constexpr (KGC) {
      q.mxx[a] += sum(A.mxx);
      q.mxy[a] += sum(A.mxy);
      q.myy[a] += sum(A.myy);
    }
    if constexpr (SPS) {
      q.gxx[a] += sum(A.gxx);
      q.gxy[a] += sum(A.gxy);
      q.gyx[a] += sum(A.gyx);
      q.gyy[a] += sum(A.gyy);
    }
  }
};

// ------------------------------------------------------------------------------------------
// Pass 2: minus (13)-(15) (pressure with the interface coefficient (16), laminar viscosity,
// Reynolds stress), the artificial viscosity (an option), the wall force (20) and its reaction
// (21) on the wall or body particle.
template <bool KGC, bool LAM, bool SPS>
struct ForceV {
  static constexpr bool kFluidPairs = true, kSolidPairs = true;
  const ForceArgs& q;
  struct Acc {
    V vx, vy, m, wb, pscale, rho, p, ph, mu, mu_wall2, tr;
    terms::Sym2<V> Q, L, R;
    V ax, ay;
  };
  Acc begin(std::uint32_t a) const {
    const D d;
    const V z = hn::Zero(d), one = hn::Set(d, 1.0);
    Acc A{hn::Set(d, q.vx[a]), hn::Set(d, q.vy[a]), hn::Set(d, q.m[a]), hn::Set(d, q.colagrossi ? q.V[a] : q.m[a]),
          q.colagrossi ? hn::Set(d, q.inv_rho[a]) : one, hn::Set(d, q.rho[a]), hn::Set(d, q.p[a]), hn::Set(d, q.ph[a]),
          hn::Set(d, q.mu[a]), z, one, {}, {}, {}, z, z};
    A.Q = KGC ? terms::Sym2<V>{hn::Set(d, q.qxx[a]), hn::Set(d, q.qxy[a]), hn::Set(d, q.qyy[a])}
              : terms::Sym2<V>{hn::Set(d, q.qxx[a]), z, hn::Set(d, q.qxx[a])};
    if constexpr (KGC) {
      A.tr = hn::Set(d, q.tr[a]);
      A.L = {hn::Set(d, q.cxx[a]), hn::Set(d, q.cxy[a]), hn::Set(d, q.cyy[a])};
    }
    if constexpr (SPS) A.R = {hn::Set(d, q.rxx[a]), hn::Set(d, q.rxy[a]), hn::Set(d, q.ryy[a])};
    // the wall's viscous stress (2 mu, with the eddy viscosity and the correction's trace); 0 without no-slip
    A.mu_wall2 = q.no_slip ? hn::Set(d, 2.0 * (KGC ? q.tr[a] : 1.0) * q.mu_wall[a]) : z;
    return A;
  }
  void fluid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    const D d;
    const V z = hn::Zero(d), one = hn::Set(d, 1.0);
    const V vxb = gather(q.vx, g), vyb = gather(q.vy, g), mb = gather(q.m, g), rhob = gather(q.rho, g);
    const V phb = gather(q.ph, g);
    const V uabx = hn::Sub(A.vx, vxb), uaby = hn::Sub(A.vy, vyb);
    const M same = hn::Eq(A.ph, phb);
    const V cab = terms::interface_coefficient(same, hn::Set(d, q.cp), z);
    // minus (13)/(16): a gets -(1 + C_ab) wb_b pscale_a (Q_a + Q_b) g, b the opposite with a's weights
    const V qxxb = gather(q.qxx, g);
    const terms::Sym2<V> Qb = KGC ? terms::Sym2<V>{qxxb, gather(q.qxy, g), gather(q.qyy, g)} : terms::Sym2<V>{qxxb, z, qxxb};
    const terms::V2<V> pg = terms::pressure(A.Q, Qb, g.gx, g.gy);
    const V c1 = q.difference ? one : hn::Add(one, cab);
    const V wbb = q.colagrossi ? gather(q.V, g) : mb;
    const V fa = hn::Neg(hn::Mul(hn::Mul(c1, wbb), A.pscale));
    const V fb = hn::Mul(hn::Mul(c1, A.wb), q.colagrossi ? gather(q.inv_rho, g) : one);
    V ax = hn::Mul(fa, pg.x), ay = hn::Mul(fa, pg.y), bx = hn::Mul(fb, pg.x), by = hn::Mul(fb, pg.y);
    if (q.difference) {
      const V dd = terms::interface_difference(cab, A.p, gather(q.p, g), A.rho, rhob);
      ax = hn::Sub(ax, hn::Mul(hn::Mul(mb, dd), g.gx)), ay = hn::Sub(ay, hn::Mul(hn::Mul(mb, dd), g.gy));
      bx = hn::Add(bx, hn::Mul(hn::Mul(A.m, dd), g.gx)), by = hn::Add(by, hn::Mul(hn::Mul(A.m, dd), g.gy));
    }
    if constexpr (LAM) {
      // (14), with the mean trace of the correction matrices
      const V mu_ab = terms::pair_viscosity(q.harmonic, same, A.mu, gather(q.mu, g), hn::Set(d, 4.0), hn::Set(d, 1e-300));
      V k = terms::laminar(mu_ab, A.rho, rhob, g.rg, g.r2eta);
      if constexpr (KGC) k = hn::Mul(k, hn::Mul(hn::Set(d, 0.5), hn::Add(A.tr, gather(q.tr, g))));
      ax = hn::Add(ax, hn::Mul(hn::Mul(mb, k), uabx)), ay = hn::Add(ay, hn::Mul(hn::Mul(mb, k), uaby));
      bx = hn::Sub(bx, hn::Mul(hn::Mul(A.m, k), uabx)), by = hn::Sub(by, hn::Mul(hn::Mul(A.m, k), uaby));
    }
    if constexpr (SPS) {
      const terms::V2<V> sg = terms::reynolds_stress(A.R, terms::Sym2<V>{gather(q.rxx, g), gather(q.rxy, g), gather(q.ryy, g)}, g.gx, g.gy);
      ax = hn::Sub(ax, hn::Mul(mb, sg.x)), ay = hn::Sub(ay, hn::Mul(mb, sg.y));
      bx = hn::Add(bx, hn::Mul(A.m, sg.x)), by = hn::Add(by, hn::Mul(A.m, sg.y));
    }
    if (q.av) {
      const V ur = hn::Add(hn::Mul(uabx, g.rx), hn::Mul(uaby, g.ry));
      const V pi = terms::artificial_viscosity(hn::Set(d, q.ach), ur, hn::Mul(hn::Set(d, 0.5), hn::Add(A.rho, rhob)), g.r2eta, z);
      ax = hn::Sub(ax, hn::Mul(hn::Mul(mb, pi), g.gx)), ay = hn::Sub(ay, hn::Mul(hn::Mul(mb, pi), g.gy));
      bx = hn::Add(bx, hn::Mul(hn::Mul(A.m, pi), g.gx)), by = hn::Add(by, hn::Mul(hn::Mul(A.m, pi), g.gy));
    }
    A.ax = hn::Add(A.ax, ax), A.ay = hn::Add(A.ay, ay);
    double* const arr[2] = {q.ax, q.ay};
    const V vals[2] = {bx, by};
    scatter_add(g, idx, arr, vals);
  }
  // (20) on a, its reaction (21) on the wall or body particle
  void solid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    const D d;
    const V z = hn::Zero(d);
    const V Vw = gather(q.V, g);
    const V pw = q.extrapolated ? gather(q.p, g)
                                : terms::wall_pressure(q.hydro_wall, A.p, A.rho, hn::Set(d, q.gvx_g), hn::Set(d, q.gvy_g), g.rx, g.ry);
    V cgx = g.gx, cgy = g.gy;
    if constexpr (KGC) {
      const terms::V2<V> c = terms::apply(A.L, g.gx, g.gy);
      cgx = c.x, cgy = c.y;
    }
    terms::V2<V> acc = terms::wall_force(Vw, A.rho, A.p, pw, A.mu_wall2, g.rg, g.r2eta, cgx, cgy,
                                         hn::Sub(A.vx, gather(q.gvx, g)), hn::Sub(A.vy, gather(q.gvy, g)), z);
    if (q.av) {
      const V ur = hn::Add(hn::Mul(hn::Sub(A.vx, gather(q.vx, g)), g.rx), hn::Mul(hn::Sub(A.vy, gather(q.vy, g)), g.ry));
      const V pi = terms::artificial_viscosity(hn::Set(d, q.ach), ur, A.rho, g.r2eta, z);
      acc.x = hn::Sub(acc.x, hn::Mul(hn::Mul(hn::Mul(A.rho, Vw), pi), g.gx));
      acc.y = hn::Sub(acc.y, hn::Mul(hn::Mul(hn::Mul(A.rho, Vw), pi), g.gy));
    }
    A.ax = hn::Add(A.ax, acc.x), A.ay = hn::Add(A.ay, acc.y);
    double* const arr[2] = {q.fx, q.fy};
    const V vals[2] = {hn::Neg(hn::Mul(A.m, acc.x)), hn::Neg(hn::Mul(A.m, acc.y))};
    scatter_add(g, idx, arr, vals);
  }
  void end(std::uint32_t a, const Acc& A) const {
    q.ax[a] += sum(A.ax);
    q.ay[a] += sum(A.ay);
  }
};

// ------------------------------------------------------------------------------------------
// The Verlet scheme's pass: the density terms and the momentum terms at one state.
template <bool LAM>
struct FusedV {
  static constexpr bool kFluidPairs = true, kSolidPairs = true;
  DensityV<false, false> dp;
  ForceV<false, LAM, false> fp;
  struct Acc {
    typename DensityV<false, false>::Acc d;
    typename ForceV<false, LAM, false>::Acc f;
  };
  Acc begin(std::uint32_t a) const { return {dp.begin(a), fp.begin(a)}; }
  void fluid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    dp.fluid(A.d, g, idx);
    fp.fluid(A.f, g, idx);
  }
  void solid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    dp.solid(A.d, g, idx);
    fp.solid(A.f, g, idx);
  }
  void end(std::uint32_t a, const Acc& A) const {
    dp.end(a, A.d);
    fp.end(a, A.f);
  }
};

// ------------------------------------------------------------------------------------------
// The fluid around each wall and body particle (its extrapolated pressure and ghost velocity).
struct WallV {
  static constexpr bool kFluidPairs = false, kSolidPairs = true;
  const WallArgs& q;
  struct Acc {
    V vx, vy, rho, p;
  };
  Acc begin(std::uint32_t a) const {
    const D d;
    return {hn::Set(d, q.vx[a]), hn::Set(d, q.vy[a]), hn::Set(d, q.rho[a]), hn::Set(d, q.p[a])};
  }
  void fluid(Acc&, const Geo&, const std::uint32_t*) const {}
  void solid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    double* const arr[4] = {q.num, q.den, q.ux, q.uy};
    const V vals[4] = {terms::wall_pressure_average(A.p, A.rho, gather(q.grx, g), gather(q.gry, g), g.rx, g.ry, g.w), g.w,
                       hn::Mul(A.vx, g.w), hn::Mul(A.vy, g.w)};
    scatter_add(g, idx, arr, vals);
  }
  void end(std::uint32_t, const Acc&) const {}
};

// The Shepard filter's sums (18), same-phase neighbours: sum m_b W and sum V_b W.
struct ShepardV {
  static constexpr bool kFluidPairs = true, kSolidPairs = false;
  const ShepardArgs& q;
  struct Acc {
    V m, Vol, ph, num, den;
  };
  Acc begin(std::uint32_t a) const {
    const D d;
    const V z = hn::Zero(d);
    return {hn::Set(d, q.m[a]), hn::Set(d, q.m[a] / q.rho[a]), hn::Set(d, q.ph[a]), z, z};
  }
  void fluid(Acc& A, const Geo& g, const std::uint32_t* idx) const {
    const V mb = gather(q.m, g), rhob = gather(q.rho, g);
    const M same = hn::Eq(A.ph, gather(q.ph, g));
    const V w = hn::IfThenElseZero(same, g.w);
    A.num = hn::Add(A.num, hn::Mul(mb, w));
    A.den = hn::Add(A.den, hn::Mul(hn::Div(mb, rhob), w));
    double* const arr[2] = {q.num, q.den};
    const V vals[2] = {hn::Mul(A.m, w), hn::Mul(A.Vol, w)};
    scatter_add(g, idx, arr, vals);
  }
  void solid(Acc&, const Geo&, const std::uint32_t*) const {}
  void end(std::uint32_t a, const Acc& A) const {
    q.num[a] += sum(A.num);
    q.den[a] += sum(A.den);
  }
};

// ------------------------------------------------------------------------------------------
// Entry points (one per pass, dispatched to the best instruction set)

long Density(const DensityArgs& q, bool kgc, bool sps) {
  if (kgc && sps) return drive_any(q.fr, DensityV<true, true>{q});
  if (kgc) return drive_any(q.fr, DensityV<true, false>{q});
  if (sps) return drive_any(q.fr, DensityV<false, true>{q});
  return drive_any(q.fr, DensityV<false, false>{q});
}

void Force(const ForceArgs& q, bool kgc, bool lam, bool sps) {
  if (kgc) {
    if (lam) sps ? drive_any(q.fr, ForceV<true, true, true>{q}) : drive_any(q.fr, ForceV<true, true, false>{q});
    else sps ? drive_any(q.fr, ForceV<true, false, true>{q}) : drive_any(q.fr, ForceV<true, false, false>{q});
  } else {
    if (lam) sps ? drive_any(q.fr, ForceV<false, true, true>{q}) : drive_any(q.fr, ForceV<false, true, false>{q});
    else sps ? drive_any(q.fr, ForceV<false, false, true>{q}) : drive_any(q.fr, ForceV<false, false, false>{q});
  }
}

long Fused(const DensityArgs& dq, const ForceArgs& fq, bool lam) {
  if (lam) return drive_any(dq.fr, FusedV<true>{{dq}, {fq}});
  return drive_any(dq.fr, FusedV<false>{{dq}, {fq}});
}

void Wall(const WallArgs& q) { drive_any(q.fr, WallV{q}); }

void Shepard(const ShepardArgs& q) { drive_any(q.fr, ShepardV{q}); }

const char* Target() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace boomsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/system.hpp"

namespace boomsph {

HWY_EXPORT(Density);
HWY_EXPORT(Force);
HWY_EXPORT(Fused);
HWY_EXPORT(Wall);
HWY_EXPORT(Shepard);
HWY_EXPORT(Target);

namespace {

detail::Frame frame_of(const System& S) {
  detail::Frame fr{};
  fr.grid = &S.grid;
  fr.nl = &S.nlist;
  fr.kind = S.P.kind.data();
  fr.x = S.P.x.data();
  fr.y = S.P.y.data();
  fr.kernel = S.K.type;
  fr.h = S.K.h;
  fr.alpha = S.K.alpha;
  fr.support2 = S.K.support() * S.K.support();
  fr.eta = 0.01 * S.K.h * S.K.h;
  fr.periodic = S.grid.periodic_x;
  fr.period = S.grid.period;
  return fr;
}

detail::DensityArgs density_args(System& S, const DensityFlags& f) {
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  detail::DensityArgs q{};
  q.fr = frame_of(S);
  q.vx = P.vx.data(), q.vy = P.vy.data(), q.m = P.mass.data(), q.V = Q.vol.data(), q.rho = P.rho.data();
  q.ph = Q.phase.data();
  q.drho = P.drho.data(), q.ws = P.wsum.data();
  q.mxx = P.cxx.data(), q.mxy = P.cxy.data(), q.myy = P.cyy.data();
  q.gxx = Q.gxx.data(), q.gxy = Q.gxy.data(), q.gyx = Q.gyx.data(), q.gyy = Q.gyy.data();
  q.ws_on = f.kernel_sum;
  q.diffusion = f.diffusion;
  q.two_dhc = 2.0 * S.model().delta_sph * S.K.h * S.c0;
  return q;
}

detail::ForceArgs force_args(System& S) {
  const Model& m = S.model();
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  detail::ForceArgs q{};
  q.fr = frame_of(S);
  q.vx = P.vx.data(), q.vy = P.vy.data(), q.m = P.mass.data(), q.V = Q.vol.data(), q.rho = P.rho.data();
  q.inv_rho = Q.inv_rho.data(), q.p = P.p.data(), q.ph = Q.phase.data(), q.mu = Q.mu.data(), q.mu_wall = Q.mu_wall.data();
  q.qxx = Q.qxx.data(), q.qxy = Q.qxy.data(), q.qyy = Q.qyy.data(), q.tr = Q.tr.data();
  q.rxx = Q.rxx.data(), q.rxy = Q.rxy.data(), q.ryy = Q.ryy.data();
  q.gvx = P.gvx.data(), q.gvy = P.gvy.data();
  q.cxx = P.cxx.data(), q.cxy = P.cxy.data(), q.cyy = P.cyy.data();
  q.ax = P.ax.data(), q.ay = P.ay.data(), q.fx = P.fx.data(), q.fy = P.fy.data();
  q.cp = m.interface_cp;
  q.ach = m.artificial_viscosity * S.c0 * S.K.h;
  q.gvx_g = m.gravity[0], q.gvy_g = m.gravity[1];
  q.colagrossi = m.pressure_form == Model::PressureForm::Colagrossi;
  q.harmonic = m.interface_viscosity == Model::InterfaceViscosity::Harmonic;
  q.difference = m.interface_term == Model::InterfaceTerm::Difference;
  q.av = m.artificial_viscosity > 0;
  q.no_slip = m.wall_no_slip;
  q.hydro_wall = m.wall_pressure == Model::WallPressure::MirrorHydrostatic;
  q.extrapolated = m.wall_pressure == Model::WallPressure::Extrapolated;
  return q;
}

}  // namespace

long density_pass(System& S, const DensityFlags& f) {
  const auto q = density_args(S, f);
  return HWY_DYNAMIC_DISPATCH(Density)(q, f.correction, f.gradient);
}

void force_pass(System& S) {
  const Model& m = S.model();
  const auto q = force_args(S);
  HWY_DYNAMIC_DISPATCH(Force)(q, m.kernel_correction, m.laminar_viscosity, m.smagorinsky_cs > 0);
}

long fused_pass(System& S, const DensityFlags& f) {
  const auto dq = density_args(S, f);
  const auto fq = force_args(S);
  return HWY_DYNAMIC_DISPATCH(Fused)(dq, fq, S.model().laminar_viscosity);
}

void wall_sums_pass(System& S) {
  Particles& P = S.P;
  Scratch& Q = S.scratch;
  detail::WallArgs q{};
  q.fr = frame_of(S);
  q.vx = P.vx.data(), q.vy = P.vy.data(), q.rho = P.rho.data(), q.p = P.p.data();
  q.grx = Q.grx.data(), q.gry = Q.gry.data();
  q.num = Q.wnum.data(), q.den = Q.wden.data(), q.ux = Q.wux.data(), q.uy = Q.wuy.data();
  HWY_DYNAMIC_DISPATCH(Wall)(q);
}

void shepard_pass(System& S) {
  Scratch& Q = S.scratch;
  detail::ShepardArgs q{};
  q.fr = frame_of(S);
  q.m = S.P.mass.data(), q.rho = S.P.rho.data(), q.ph = Q.phase.data();
  q.num = Q.wnum.data(), q.den = Q.wden.data();
  HWY_DYNAMIC_DISPATCH(Shepard)(q);
}

const char* pair_simd_target() { return HWY_DYNAMIC_DISPATCH(Target)(); }

}  // namespace boomsph
#endif

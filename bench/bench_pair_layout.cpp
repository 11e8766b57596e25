// Prototype for issue 26: layouts of the pair loop, timed against each other on two passes
// (docs/pair-loop-prototype.md has the results). Self-contained: it uses no solver code but the
// kernel (core/kernel.hpp) for its double reference.
//
// The particles: a 2-D water block of 200 x 100 on a square lattice of spacing dx with a small
// random jitter, h = 1.3 dx, the paper's new cubic kernel (eq. (4), support 2h). All variants run
// the same passes, in float, over the neighbours j != i within the support of each particle i:
//   density (6 fields of j: x, y, vx, vy, m, rho):
//     drho_i = sum_j m_j (v_i - v_j) . grad_i W_ij,   ksum_i = sum_j (m_j / rho_j) W_ij;
//   force (12 fields: also p/rho^2, tau/rho^2 (3), the sound speed and the viscosity): pressure,
//     stress, artificial and laminar viscosity, the acceleration (ax, ay) (Force::terms).
// The variants:
//   A:  today's style: a Verlet half list of indices (radius support x 1.1, the solver's skin);
//       the j fields gathered with GatherIndex, the j side scattered lane by lane; strips
//       (columns) in three rounds;
//   B:  a full list of indices (same radius); one packed record a particle (8 floats for the
//       density pass, 16 for the force pass), read with one 256-bit load a neighbour and record
//       half and transposed in registers; each i sums its own side only;
//   BH: the half list, the records read as in B, and the j side added back with one 64-bit
//       read-modify-write a listed neighbour; three rounds as A;
//   C:  no list: the particles sorted by column (width = support) then by y; for i in column c
//       the candidates are three contiguous runs (columns c-1, c, c+1, y within the support),
//       found by sliding pointers, read with LoadU from SoA arrays and masked by
//       0 < r^2 < support^2; each i sums its own side only.
// All use the same particle order (C's). Every variant is checked against a double scalar
// reference once per instruction set before it is timed; a mismatch aborts the benchmark.
// Counters: pairs/s and cyc/pair count each unordered in-support pair once a pass (as the solver's
// pair count does), cycles at the nominal clock read from /proc/cpuinfo ("cpu MHz"); lane_use is
// the fraction of the lanes computed that hold an in-support pair (a pair a direction for B, C).
// Arguments: threads (OpenMP), avx2 (1: force the AVX2 target; 0: the best one).
// Run: build/release/boomsph_bench --benchmark_filter=PairLayout --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (OMP_WAIT_POLICY=passive on a shared machine)

#ifndef BOOMSPH_BENCH_PAIR_LAYOUT_ONCE
#define BOOMSPH_BENCH_PAIR_LAYOUT_ONCE
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/kernel.hpp"

namespace pairlayout {

// the lanes any target may have, and the padding at the end of every array (C and the index
// lists read whole vectors past a run's end; those lanes are masked off)
constexpr std::size_t kPad = 64;

// the fields a particle: the density pass reads the first six, the force pass all twelve
enum Field { X, Y, VX, VY, MASS, RHO, P, TXX, TXY, TYY, CS, MU, kFields };

struct Data {
  std::size_t n = 0;
  float h = 0, support = 0, support2 = 0, inv_h = 0, alpha = 0, eta = 0;
  // SoA in the sorted order (column, then y), positions relative to the block's corner
  std::vector<float> f[kFields];
  // packed records, 32-byte aligned: 8 floats (X..RHO, 0, 0) and 16 floats (X..RHO, 0, 0,
  // P..MU, 0, 0)
  std::vector<float> rec8_store, rec16_store;
  const float *rec8 = nullptr, *rec16 = nullptr;
  // columns of width `support`: particles [col[c], col[c+1])
  std::vector<std::uint32_t> col;
  int ncol = 0;
  // Verlet lists (CSR), radius 1.1 support: half (j > i) and full
  std::vector<std::uint32_t> hoff, hidx, foff, fidx;
  // the references (double): [pass][output][particle]
  std::vector<double> ref[2][2];
  long pairs_unordered = 0;  // in-support pairs, each once
};

}  // namespace pairlayout
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "../bench/bench_pair_layout.cpp"  // found through the include path src/
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace pairlayout {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using V = hn::Vec<DF>;
using M = hn::Mask<DF>;

struct Consts {
  V s2, inv_h, a, ah, one, two, three, six, m3ah, zero, h, eta, av;
  explicit Consts(const Data& D) {
    const DF d;
    s2 = hn::Set(d, D.support2);
    inv_h = hn::Set(d, D.inv_h);
    a = hn::Set(d, D.alpha);
    ah = hn::Set(d, D.alpha * D.inv_h);
    one = hn::Set(d, 1.0f);
    two = hn::Set(d, 2.0f);
    three = hn::Set(d, 3.0f);
    six = hn::Set(d, 6.0f);
    m3ah = hn::Set(d, -3.0f * D.alpha * D.inv_h);
    zero = hn::Zero(d);
    h = hn::Set(d, D.h);
    eta = hn::Set(d, D.eta);
    av = hn::Set(d, 0.1f);
  }
};

// The geometry of i with a vector of j: W and F = W'/r, zero outside `valid` and the support
// (and at r = 0 when kSelf: C's runs hold i itself).
struct Geo {
  V rx, ry, r2, w, f;
  M in;
};

template <bool kSelf>
HWY_INLINE void geometry(const Consts& c, V xi, V yi, V xj, V yj, M valid, Geo& g) {
  g.rx = hn::Sub(xi, xj), g.ry = hn::Sub(yi, yj);
  g.r2 = hn::MulAdd(g.rx, g.rx, hn::Mul(g.ry, g.ry));
  M in = hn::And(valid, hn::Lt(g.r2, c.s2));
  if constexpr (kSelf) in = hn::And(in, hn::Gt(g.r2, c.zero));
  const V r = hn::Sqrt(hn::IfThenElse(in, g.r2, c.one));
  const V s = hn::Mul(r, c.inv_h);
  // new cubic, eq. (4): s < 1: alpha (s^3 - 6 s + 6), W' = alpha/h (3 s^2 - 6);
  // 1 <= s < 2: alpha (2 - s)^3, W' = -3 alpha/h (2 - s)^2
  const M inner = hn::Lt(s, c.one);
  const V t = hn::Sub(c.two, s), s2 = hn::Mul(s, s), t2 = hn::Mul(t, t);
  const V w_in = hn::Mul(c.a, hn::Add(hn::Mul(hn::Sub(s2, c.six), s), c.six));
  const V w_out = hn::Mul(c.a, hn::Mul(t2, t));
  const V g_in = hn::Mul(c.ah, hn::MulSub(c.three, s2, c.six));
  const V g_out = hn::Mul(c.m3ah, t2);
  g.w = hn::IfThenElseZero(in, hn::IfThenElse(inner, w_in, w_out));
  g.f = hn::IfThenElseZero(in, hn::Div(hn::IfThenElse(inner, g_in, g_out), r));
  g.in = in;
}

// The density-style pass (6 fields of j): drho_i = sum m_j (v_i - v_j) . grad_i W,
// ksum_i = sum (m_j / rho_j) W; oi the i side, oj the j side of the same pair.
struct Dens {
  static constexpr int kF = 6;
  static constexpr int kR = 8;  // floats a record
  template <bool kJ>
  static HWY_INLINE void terms(const Consts&, const V (&a)[kF], const V (&b)[kF], const Geo& g, V (&oi)[2], V (&oj)[2]) {
    const V dot = hn::Mul(g.f, hn::MulAdd(hn::Sub(a[VX], b[VX]), g.rx, hn::Mul(hn::Sub(a[VY], b[VY]), g.ry)));
    oi[0] = hn::Mul(b[MASS], dot);
    oi[1] = hn::Mul(hn::Div(b[MASS], b[RHO]), g.w);
    if constexpr (kJ) {
      oj[0] = hn::Mul(a[MASS], dot);
      oj[1] = hn::Mul(hn::Div(a[MASS], a[RHO]), g.w);
    }
  }
};

// The force-style pass (12 fields of j): pressure, a stress (Smagorinsky-like), laminar and
// artificial viscosity; the acceleration (ax, ay) of i, and of j with the opposite sign.
struct Force {
  static constexpr int kF = 12;
  static constexpr int kR = 16;
  template <bool kJ>
  static HWY_INLINE void terms(const Consts& c, const V (&a)[kF], const V (&b)[kF], const Geo& g, V (&oi)[2], V (&oj)[2]) {
    const V gx = hn::Mul(g.f, g.rx), gy = hn::Mul(g.f, g.ry);
    const V dvx = hn::Sub(a[VX], b[VX]), dvy = hn::Sub(a[VY], b[VY]);
    const V vr = hn::MulAdd(dvx, g.rx, hn::Mul(dvy, g.ry));
    const V irs = hn::Div(c.one, hn::Add(a[RHO], b[RHO])), ir2e = hn::Div(c.one, hn::Add(g.r2, c.eta));
    // artificial viscosity: Pi = -0.1 (c_i + c_j) mu_ij / (rho_i + rho_j), mu_ij = h vr / (r^2 + eta), vr < 0
    const V mu = hn::Mul(hn::Mul(c.h, hn::Min(vr, c.zero)), ir2e);
    const V pi = hn::Mul(hn::Mul(hn::Mul(c.av, hn::Add(a[CS], b[CS])), mu), irs);
    // P and the stress are stored over rho^2 (as the solver's Q = p / rho^2 L)
    const V pt = hn::Sub(hn::Add(a[P], b[P]), pi);
    const V sxx = hn::Add(a[TXX], b[TXX]), sxy = hn::Add(a[TXY], b[TXY]), syy = hn::Add(a[TYY], b[TYY]);
    // laminar: 4 (mu_i + mu_j) F r^2 / ((rho_i + rho_j)^2 (r^2 + eta)) v_ij
    const V lam = hn::Mul(hn::Mul(hn::Mul(hn::Add(a[MU], b[MU]), hn::Mul(c.two, c.two)), hn::Mul(g.f, g.r2)), hn::Mul(hn::Mul(irs, irs), ir2e));
    const V bx = hn::MulAdd(lam, dvx, hn::MulAdd(sxy, gy, hn::Mul(hn::Sub(sxx, pt), gx)));
    const V by = hn::MulAdd(lam, dvy, hn::MulAdd(sxy, gx, hn::Mul(hn::Sub(syy, pt), gy)));
    oi[0] = hn::Mul(b[MASS], bx);
    oi[1] = hn::Mul(b[MASS], by);
    if constexpr (kJ) {
      oj[0] = hn::Neg(hn::Mul(a[MASS], bx));
      oj[1] = hn::Neg(hn::Mul(a[MASS], by));
    }
  }
};

HWY_INLINE float sum(V v) { return hn::GetLane(hn::SumOfLanes(DF(), v)); }

template <class PS>
HWY_INLINE void load_i(const Data& D, std::size_t i, V (&a)[PS::kF]) {
  for (int q = 0; q < PS::kF; ++q) a[q] = hn::Set(DF(), D.f[q][i]);
}

// ---- A: half list, gathers, lane-by-lane scatter of the j side; columns in three rounds
template <class PS>
void pass_a(const Data& D, float* o0, float* o1, int threads) {
  const DF d;
  const DI di;
  const std::size_t N = hn::Lanes(d);
  const Consts c(D);
  std::fill(o0, o0 + D.n, 0.0f);
  std::fill(o1, o1 + D.n, 0.0f);
  const int nc = D.ncol;
#pragma omp parallel num_threads(threads)
  for (int round = 0; round < 3; ++round) {
#pragma omp for schedule(dynamic, 1)
    for (int cc = round; cc < nc; cc += 3) {
      for (std::uint32_t i = D.col[cc]; i < D.col[cc + 1]; ++i) {
        V a[PS::kF];
        load_i<PS>(D, i, a);
        V s0 = hn::Zero(d), s1 = hn::Zero(d);
        const std::uint32_t* idx = D.hidx.data();
        for (std::uint32_t k = D.hoff[i], e = D.hoff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
          const std::size_t left = e - k;
          auto vi = hn::LoadU(di, reinterpret_cast<const int32_t*>(idx + k));
          M valid = hn::FirstN(d, N);
          if (left < N) {
            vi = hn::IfThenElseZero(hn::FirstN(di, left), vi);
            valid = hn::FirstN(d, left);
          }
          V b[PS::kF];
          for (int q = 0; q < PS::kF; ++q) b[q] = hn::GatherIndex(d, D.f[q].data(), vi);
          Geo g;
          geometry<false>(c, a[X], a[Y], b[X], b[Y], valid, g);
          if (hn::AllFalse(d, g.in)) continue;
          V oi[2], oj[2];
          PS::template terms<true>(c, a, b, g, oi, oj);
          s0 = hn::Add(s0, oi[0]);
          s1 = hn::Add(s1, oi[1]);
          // the j side, lane by lane
          alignas(64) float t0[kPad], t1[kPad];
          hn::Store(oj[0], d, t0);
          hn::Store(oj[1], d, t1);
          alignas(8) std::uint8_t bytes[8] = {};
          hn::StoreMaskBits(d, g.in, bytes);
          std::uint64_t bits = 0;
          for (std::size_t bb = 0; bb < (N + 7) / 8; ++bb) bits |= static_cast<std::uint64_t>(bytes[bb]) << (8 * bb);
          while (bits) {
            const unsigned lane = static_cast<unsigned>(__builtin_ctzll(bits));
            bits &= bits - 1;
            const std::uint32_t j = idx[k + lane];
            o0[j] += t0[lane];
            o1[j] += t1[lane];
          }
        }
        o0[i] += sum(s0);
        o1[i] += sum(s1);
      }
    }
  }
}

// ---- B: packed records, one 256-bit load a record half, transposed in registers
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
using D8 = hn::FixedTag<float, 8>;
using V8 = hn::Vec<D8>;

// the first six floats at r[0..8) + off as vectors of 8 lanes
HWY_INLINE void transpose8(const float* const* r, std::size_t off, V8* out) {
  const D8 d;
  const hn::Repartition<double, D8> dd;
  const V8 r0 = hn::Load(d, r[0] + off), r1 = hn::Load(d, r[1] + off), r2 = hn::Load(d, r[2] + off), r3 = hn::Load(d, r[3] + off);
  const V8 r4 = hn::Load(d, r[4] + off), r5 = hn::Load(d, r[5] + off), r6 = hn::Load(d, r[6] + off), r7 = hn::Load(d, r[7] + off);
  // per 128-bit block: a0 b0 a1 b1 | a4 b4 a5 b5 and a2 b2 a3 b3 | a6 b6 a7 b7
  const V8 t0 = hn::InterleaveLower(d, r0, r1), t1 = hn::InterleaveUpper(d, r0, r1);
  const V8 t2 = hn::InterleaveLower(d, r2, r3), t3 = hn::InterleaveUpper(d, r2, r3);
  const V8 t4 = hn::InterleaveLower(d, r4, r5), t5 = hn::InterleaveUpper(d, r4, r5);
  const V8 t6 = hn::InterleaveLower(d, r6, r7), t7 = hn::InterleaveUpper(d, r6, r7);
  auto lo64 = [&](V8 p, V8 q) { return hn::BitCast(d, hn::InterleaveLower(dd, hn::BitCast(dd, p), hn::BitCast(dd, q))); };
  auto hi64 = [&](V8 p, V8 q) { return hn::BitCast(d, hn::InterleaveUpper(dd, hn::BitCast(dd, p), hn::BitCast(dd, q))); };
  // field f of records 0-3 in the lower block, f + 4 in the upper
  const V8 u0 = lo64(t0, t2), u1 = hi64(t0, t2), u2 = lo64(t1, t3), u3 = hi64(t1, t3);
  const V8 u4 = lo64(t4, t6), u5 = hi64(t4, t6), u6 = lo64(t5, t7), u7 = hi64(t5, t7);
  out[0] = hn::ConcatLowerLower(d, u4, u0);
  out[1] = hn::ConcatLowerLower(d, u5, u1);
  out[2] = hn::ConcatLowerLower(d, u6, u2);
  out[3] = hn::ConcatLowerLower(d, u7, u3);
  out[4] = hn::ConcatUpperUpper(d, u4, u0);
  out[5] = hn::ConcatUpperUpper(d, u5, u1);
}

// the fields of the N records r[0..N) as vectors of N lanes: one or two transposes a record
// half of 8 floats
template <class PS, class DV, class VV>
HWY_INLINE void fields(DV d, const float* const* r, VV (&f)[PS::kF]) {
  constexpr int kH = PS::kR / 8;  // record halves
  if constexpr (hn::MaxLanes(DV()) == 8) {
    V8 g[6 * kH];
    for (int hh = 0; hh < kH; ++hh) transpose8(r, 8 * static_cast<std::size_t>(hh), g + 6 * hh);
    for (int q = 0; q < PS::kF; ++q) f[q] = g[q];
  } else {
    V8 lo[6 * kH], hi[6 * kH];
    for (int hh = 0; hh < kH; ++hh) {
      transpose8(r, 8 * static_cast<std::size_t>(hh), lo + 6 * hh);
      transpose8(r + 8, 8 * static_cast<std::size_t>(hh), hi + 6 * hh);
    }
    for (int q = 0; q < PS::kF; ++q) f[q] = hn::Combine(d, hi[q], lo[q]);
  }
}

template <class PS>
HWY_INLINE const float* records(const Data& D) {
  return PS::kR == 8 ? D.rec8 : D.rec16;
}

// B: the full list; each i sums its own side only
template <class PS>
void pass_b(const Data& D, float* o0, float* o1, int threads) {
  const DF d;
  constexpr std::size_t N = hn::MaxLanes(DF());
  static_assert(N == 8 || N == 16, "B is written for 8 or 16 float lanes");
  const Consts c(D);
  const float* rec = records<PS>(D);
  const std::int64_t n = static_cast<std::int64_t>(D.n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    V a[PS::kF];
    load_i<PS>(D, i, a);
    V s0 = hn::Zero(d), s1 = hn::Zero(d);
    const std::uint32_t* idx = D.fidx.data();
    for (std::uint32_t k = D.foff[i], e = D.foff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
      const std::size_t left = e - k < N ? e - k : N;
      const float* r[N];
      for (std::size_t l = 0; l < N; ++l) r[l] = rec + PS::kR * static_cast<std::size_t>(l < left ? idx[k + l] : i);
      V b[PS::kF];
      fields<PS>(d, r, b);
      Geo g;
      geometry<false>(c, a[X], a[Y], b[X], b[Y], hn::FirstN(d, left), g);
      V oi[2], oj[2];
      PS::template terms<false>(c, a, b, g, oi, oj);
      s0 = hn::Add(s0, oi[0]);
      s1 = hn::Add(s1, oi[1]);
    }
    o0[i] = sum(s0);
    o1[i] = sum(s1);
  }
}

// B half: the half list, the j records loaded and transposed as in B, and the j side added
// back with one 64-bit read-modify-write a listed neighbour (zero outside the support: no mask
// walk) into records (o0, o1); columns in three rounds, as A
template <class PS>
void pass_bh(const Data& D, float* o0, float* o1, int threads) {
  const DF d;
  const hn::FixedTag<float, 2> d2;
  constexpr std::size_t N = hn::MaxLanes(DF());
  const Consts c(D);
  const float* rec = records<PS>(D);
  static std::vector<float> acc;  // (o0, o1) a particle
  acc.assign(2 * D.n + 2 * kPad, 0.0f);
  float* out = acc.data();
  const int nc = D.ncol;
  const std::int64_t n = static_cast<std::int64_t>(D.n);
#pragma omp parallel num_threads(threads)
  {
    for (int round = 0; round < 3; ++round) {
#pragma omp for schedule(dynamic, 1)
      for (int cc = round; cc < nc; cc += 3) {
        for (std::uint32_t i = D.col[cc]; i < D.col[cc + 1]; ++i) {
          V a[PS::kF];
          load_i<PS>(D, i, a);
          V s0 = hn::Zero(d), s1 = hn::Zero(d);
          const std::uint32_t* idx = D.hidx.data();
          for (std::uint32_t k = D.hoff[i], e = D.hoff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
            const std::size_t left = e - k < N ? e - k : N;
            const float* r[N];
            for (std::size_t l = 0; l < N; ++l) r[l] = rec + PS::kR * static_cast<std::size_t>(l < left ? idx[k + l] : i);
            V b[PS::kF];
            fields<PS>(d, r, b);
            Geo g;
            geometry<false>(c, a[X], a[Y], b[X], b[Y], hn::FirstN(d, left), g);
            if (hn::AllFalse(d, g.in)) continue;
            V oi[2], oj[2];
            PS::template terms<true>(c, a, b, g, oi, oj);
            s0 = hn::Add(s0, oi[0]);
            s1 = hn::Add(s1, oi[1]);
            alignas(64) float t[2 * kPad];
            hn::StoreInterleaved2(hn::IfThenElseZero(g.in, oj[0]), hn::IfThenElseZero(g.in, oj[1]), d, t);
            for (std::size_t l = 0; l < left; ++l) {
              float* o = out + 2 * static_cast<std::size_t>(idx[k + l]);
              hn::StoreU(hn::Add(hn::LoadU(d2, o), hn::LoadU(d2, t + 2 * l)), d2, o);
            }
          }
          out[2 * i] += sum(s0);
          out[2 * i + 1] += sum(s1);
        }
      }
    }
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      o0[ii] = out[2 * ii];
      o1[ii] = out[2 * ii + 1];
    }
  }
}
#else
template <class PS>
void pass_b(const Data&, float*, float*, int) {
  std::fprintf(stderr, "bench_pair_layout: the record variants need AVX2 or better\n");
  std::abort();
}
template <class PS>
void pass_bh(const Data& D, float* o0, float* o1, int t) {
  pass_b<PS>(D, o0, o1, t);
}
#endif

// ---- C: contiguous runs in the column-sorted order, LoadU, masked by r^2
template <class PS, bool kCount>
HWY_INLINE void pass_c(const Data& D, float* o0, float* o1, int threads, long* lanes) {
  const DF d;
  const std::size_t N = hn::Lanes(d);
  const Consts c(D);
  const int nc = D.ncol;
  const float s = D.support;
  const float* y = D.f[Y].data();
  long loaded = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(+ : loaded)
  for (int cc = 0; cc < nc; ++cc) {
    const int q0 = cc > 0 ? cc - 1 : cc, q1 = cc + 1 < nc ? cc + 1 : cc;
    std::uint32_t lo[3] = {}, hi[3] = {}, end[3] = {};
    int nq = 0;
    for (int q = q0; q <= q1; ++q, ++nq) lo[nq] = hi[nq] = D.col[q], end[nq] = D.col[q + 1];
    for (std::uint32_t i = D.col[cc]; i < D.col[cc + 1]; ++i) {
      const float yl = y[i] - s, yh = y[i] + s;
      V a[PS::kF];
      load_i<PS>(D, i, a);
      V s0 = hn::Zero(d), s1 = hn::Zero(d);
      for (int q = 0; q < nq; ++q) {
        while (lo[q] < end[q] && y[lo[q]] < yl) ++lo[q];
        if (hi[q] < lo[q]) hi[q] = lo[q];
        while (hi[q] < end[q] && y[hi[q]] < yh) ++hi[q];
        for (std::uint32_t k = lo[q]; k < hi[q]; k += static_cast<std::uint32_t>(N)) {
          const std::size_t left = hi[q] - k;
          V b[PS::kF];
          for (int f = 0; f < PS::kF; ++f) b[f] = hn::LoadU(d, D.f[f].data() + k);
          Geo g;
          geometry<true>(c, a[X], a[Y], b[X], b[Y], hn::FirstN(d, left < N ? left : N), g);
          V oi[2], oj[2];
          PS::template terms<false>(c, a, b, g, oi, oj);
          s0 = hn::Add(s0, oi[0]);
          s1 = hn::Add(s1, oi[1]);
          if constexpr (kCount) loaded += static_cast<long>(N);
        }
      }
      o0[i] = sum(s0);
      o1[i] = sum(s1);
    }
  }
  if (lanes) *lanes = loaded;
}

// the exported passes: [variant][pass]
void DensA(const Data& D, float* a, float* b, int t) { pass_a<Dens>(D, a, b, t); }
void ForceA(const Data& D, float* a, float* b, int t) { pass_a<Force>(D, a, b, t); }
void DensB(const Data& D, float* a, float* b, int t) { pass_b<Dens>(D, a, b, t); }
void ForceB(const Data& D, float* a, float* b, int t) { pass_b<Force>(D, a, b, t); }
void DensBH(const Data& D, float* a, float* b, int t) { pass_bh<Dens>(D, a, b, t); }
void ForceBH(const Data& D, float* a, float* b, int t) { pass_bh<Force>(D, a, b, t); }
void DensC(const Data& D, float* a, float* b, int t) { pass_c<Dens, false>(D, a, b, t, nullptr); }
void ForceC(const Data& D, float* a, float* b, int t) { pass_c<Force, false>(D, a, b, t, nullptr); }
long CountC(const Data& D, float* a, float* b) {
  long lanes = 0;
  pass_c<Dens, true>(D, a, b, 1, &lanes);
  return lanes;
}
long LanesOf() { return static_cast<long>(hn::Lanes(DF())); }
const char* Target() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace pairlayout
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <benchmark/benchmark.h>

namespace pairlayout {
HWY_EXPORT(DensA);
HWY_EXPORT(ForceA);
HWY_EXPORT(DensB);
HWY_EXPORT(ForceB);
HWY_EXPORT(DensBH);
HWY_EXPORT(ForceBH);
HWY_EXPORT(DensC);
HWY_EXPORT(ForceC);
HWY_EXPORT(CountC);
HWY_EXPORT(LanesOf);
HWY_EXPORT(Target);

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "bench_pair_layout: %s\n", what.c_str());
  std::abort();
}

// the clock from /proc/cpuinfo's first "cpu MHz" line, in Hz (the nominal clock on this machine:
// its model name carries no frequency; BogoMIPS / 2 agrees)
double cpu_hz() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("cpu MHz", 0) == 0) return 1e6 * std::stod(line.substr(line.find(':') + 1));
  fail("no \"cpu MHz\" in /proc/cpuinfo");
}

void build_list(const Data& D, double radius, bool half, std::vector<std::uint32_t>& off, std::vector<std::uint32_t>& idx) {
  const double r2max = radius * radius;
  const float *x = D.f[X].data(), *y = D.f[Y].data();
  off.assign(D.n + 1, 0);
  idx.clear();
  const int reach = static_cast<int>(std::ceil(radius / D.support));
  for (int c = 0; c < D.ncol; ++c)
    for (std::uint32_t i = D.col[c]; i < D.col[c + 1]; ++i) {
      for (int q = std::max(0, c - reach); q <= std::min(D.ncol - 1, c + reach); ++q)
        for (std::uint32_t j = D.col[q]; j < D.col[q + 1]; ++j) {
          if (j == i || (half && j < i)) continue;
          const double rx = double(x[i]) - x[j], ry = double(y[i]) - y[j];
          if (rx * rx + ry * ry < r2max) idx.push_back(j);
        }
      off[i + 1] = static_cast<std::uint32_t>(idx.size());
    }
  idx.resize(idx.size() + kPad, 0);
}

float* aligned32(std::vector<float>& v, std::size_t floats) {
  v.assign(floats + 8, 0.0f);
  float* p = v.data();
  while (reinterpret_cast<std::uintptr_t>(p) % 32 != 0) ++p;
  return p;
}

// The reference, in double, with the solver's kernel (core/kernel.hpp): the same terms as the
// vector passes (Dens::terms, Force::terms), for every pair within the support.
void reference(Data& D, const boomsph::Kernel& K) {
  for (auto& pass : D.ref)
    for (auto& o : pass) o.assign(D.n, 0.0);
  const double s2 = K.support() * K.support(), eta = D.eta, h = K.h;
  auto F = [&](std::size_t q, std::uint32_t i) { return double(D.f[q][i]); };
  for (int c = 0; c < D.ncol; ++c)
    for (std::uint32_t i = D.col[c]; i < D.col[c + 1]; ++i)
      for (int q = std::max(0, c - 1); q <= std::min(D.ncol - 1, c + 1); ++q)
        for (std::uint32_t j = D.col[q]; j < D.col[q + 1]; ++j) {
          const double rx = F(X, i) - F(X, j), ry = F(Y, i) - F(Y, j), r2 = rx * rx + ry * ry;
          if (j == i || r2 >= s2) continue;
          const double r = std::sqrt(r2), f = K.F(r), w = K.W(r);
          const double dvx = F(VX, i) - F(VX, j), dvy = F(VY, i) - F(VY, j), vr = dvx * rx + dvy * ry;
          D.ref[0][0][i] += F(MASS, j) * f * vr;
          D.ref[0][1][i] += F(MASS, j) / F(RHO, j) * w;
          const double rs = F(RHO, i) + F(RHO, j), r2e = r2 + eta;
          const double mu = h * std::min(vr, 0.0) / r2e;
          const double pi = 0.1 * (F(CS, i) + F(CS, j)) * mu / rs;
          const double pt = F(P, i) + F(P, j) - pi;
          const double sxx = F(TXX, i) + F(TXX, j), sxy = F(TXY, i) + F(TXY, j), syy = F(TYY, i) + F(TYY, j);
          const double lam = 4.0 * (F(MU, i) + F(MU, j)) * f * r2 / (rs * rs * r2e);
          const double gx = f * rx, gy = f * ry;
          D.ref[1][0][i] += F(MASS, j) * (lam * dvx + sxy * gy + (sxx - pt) * gx);
          D.ref[1][1][i] += F(MASS, j) * (lam * dvy + sxy * gx + (syy - pt) * gy);
          if (j > i) ++D.pairs_unordered;
        }
}

Data make_data() {
  Data D;
  const int nx = 200, ny = 100;
  const double dx = 0.01, h = 1.3 * dx;
  const boomsph::Kernel K(boomsph::KernelType::NewCubic, h);
  D.h = float(h), D.support = float(K.support());
  D.support2 = D.support * D.support, D.inv_h = float(1.0 / h), D.alpha = float(K.alpha), D.eta = float(0.01 * h * h);
  D.n = static_cast<std::size_t>(nx) * ny;
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> jit(-0.1 * dx, 0.1 * dx), u(-1.0, 1.0);
  struct Pt { float v[kFields]; };
  std::vector<Pt> p;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b) {
      const double x = (a + 0.5) * dx + jit(rng), y = (b + 0.5) * dx + jit(rng);
      // smooth fields (a velocity with divergence, a hydrostatic pressure), plus noise
      const double rho = 1000.0 * (1.0 + 0.001 * (ny * dx - y)) * (1.0 + 0.001 * u(rng));
      Pt q{};
      q.v[X] = float(x), q.v[Y] = float(y);
      q.v[VX] = float(0.3 * x + 0.05 * std::sin(7.0 * y) + 0.01 * u(rng));
      q.v[VY] = float(-0.2 * y + 0.05 * std::cos(5.0 * x) + 0.01 * u(rng));
      q.v[MASS] = float(1000.0 * dx * dx * (1.0 + 0.01 * u(rng)));
      q.v[RHO] = float(rho);
      // the pressure and the stress over rho^2
      q.v[P] = float(400.0 * (rho - 1000.0) / (rho * rho));
      q.v[TXX] = float(0.1 * u(rng) / (rho * rho)), q.v[TXY] = float(0.1 * u(rng) / (rho * rho));
      q.v[TYY] = float(0.1 * u(rng) / (rho * rho));
      q.v[CS] = float(20.0 * (1.0 + 0.01 * u(rng)));
      q.v[MU] = float(1e-3 * (1.0 + 0.5 * u(rng)));
      p.push_back(q);
    }
  // columns of width support, then y within a column
  D.ncol = static_cast<int>(std::ceil(nx * dx / D.support)) + 1;
  auto colof = [&](const Pt& q) { return std::min(D.ncol - 1, static_cast<int>(q.v[X] / D.support)); };
  std::sort(p.begin(), p.end(), [&](const Pt& a, const Pt& b) {
    const int ca = colof(a), cb = colof(b);
    return ca != cb ? ca < cb : a.v[Y] < b.v[Y];
  });
  D.col.assign(static_cast<std::size_t>(D.ncol) + 1, 0);
  for (const Pt& q : p) ++D.col[static_cast<std::size_t>(colof(q)) + 1];
  std::partial_sum(D.col.begin(), D.col.end(), D.col.begin());
  // padding past the end: far away, so never within the support, and finite in every term
  for (int q = 0; q < kFields; ++q) D.f[q].assign(D.n + kPad, q == X || q == Y ? 1e6f : 1.0f);
  float* r8 = aligned32(D.rec8_store, 8 * (D.n + kPad));
  float* r16 = aligned32(D.rec16_store, 16 * (D.n + kPad));
  D.rec8 = r8, D.rec16 = r16;
  for (std::size_t i = 0; i < D.n; ++i)
    for (int q = 0; q < kFields; ++q) {
      D.f[q][i] = p[i].v[q];
      if (q < 6) r8[8 * i + static_cast<std::size_t>(q)] = p[i].v[q];
      r16[16 * i + static_cast<std::size_t>(q < 6 ? q : q + 2)] = p[i].v[q];
    }
  build_list(D, 1.1 * K.support(), true, D.hoff, D.hidx);
  build_list(D, 1.1 * K.support(), false, D.foff, D.fidx);
  reference(D, K);
  std::fprintf(stderr,
               "bench_pair_layout: %zu particles, %d columns, %ld pairs within the support (each once), list entries "
               "a particle: half %.2f, full %.2f\n",
               D.n, D.ncol, D.pairs_unordered, double(D.hoff[D.n]) / double(D.n), double(D.foff[D.n]) / double(D.n));
  return D;
}

const Data& data() {
  static const Data D = make_data();
  return D;
}

// |got - ref| <= 1e-4 max(|ref|, rms(ref)) for every particle (the rms floor for sums near zero)
void check(const std::string& name, const std::vector<float>& got, const std::vector<double>& ref) {
  double rms = 0;
  for (double r : ref) rms += r * r;
  rms = std::sqrt(rms / double(ref.size()));
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double e = std::abs(double(got[i]) - ref[i]) / std::max(std::abs(ref[i]), rms);
    if (!(e <= 1e-4))
      fail(name + ": particle " + std::to_string(i) + " got " + std::to_string(got[i]) + ", the reference " + std::to_string(ref[i]));
    worst = std::max(worst, e);
  }
  static std::vector<std::string> told;
  if (std::find(told.begin(), told.end(), name) == told.end()) {
    told.push_back(name);
    std::fprintf(stderr, "%s: largest error %.2e of max(|ref|, rms ref)\n", name.c_str(), worst);
  }
}

using PassFn = void (*)(const Data&, float*, float*, int);
void dens_a(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(DensA)(D, a, b, t); }
void force_a(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(ForceA)(D, a, b, t); }
void dens_b(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(DensB)(D, a, b, t); }
void force_b(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(ForceB)(D, a, b, t); }
void dens_bh(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(DensBH)(D, a, b, t); }
void force_bh(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(ForceBH)(D, a, b, t); }
void dens_c(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(DensC)(D, a, b, t); }
void force_c(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(ForceC)(D, a, b, t); }

// variant: A, B, H (B half), C; pass: 0 density, 1 force
void run(benchmark::State& st, char variant, int pass) {
  const Data& D = data();
  const int threads = static_cast<int>(st.range(0));
  hwy::SetSupportedTargetsForTest(st.range(1) ? HWY_AVX2 : 0);
  const PassFn fns[4][2] = {{dens_a, force_a}, {dens_b, force_b}, {dens_bh, force_bh}, {dens_c, force_c}};
  const int v = variant == 'A' ? 0 : variant == 'B' ? 1 : variant == 'H' ? 2 : 3;
  const PassFn fn = fns[v][pass];
  std::vector<float> o0(D.n), o1(D.n);
  // checked first, with the threads it is timed with
  fn(D, o0.data(), o1.data(), threads);
  const std::string name = std::string(pass ? "force" : "density") + " variant " + variant + " (" + HWY_DYNAMIC_DISPATCH(Target)() + ")";
  check(name + (pass ? " ax" : " drho"), o0, D.ref[pass][0]);
  check(name + (pass ? " ay" : " ksum"), o1, D.ref[pass][1]);
  for (auto _ : st) {
    fn(D, o0.data(), o1.data(), threads);
    benchmark::DoNotOptimize(o0.data());
    benchmark::ClobberMemory();
  }
  const double pairs = double(D.pairs_unordered) * double(st.iterations());
  st.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
  st.counters["cyc/pair"] = benchmark::Counter(pairs / cpu_hz(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // lanes computed: A and B half the half list (padded to whole vectors), B the full list, C the runs
  const long N = HWY_DYNAMIC_DISPATCH(LanesOf)();
  double lanes = 0;
  if (variant == 'C') {
    lanes = double(HWY_DYNAMIC_DISPATCH(CountC)(D, o0.data(), o1.data()));
  } else {
    const auto& off = variant == 'B' ? D.foff : D.hoff;
    for (std::size_t i = 0; i < D.n; ++i) lanes += double((off[i + 1] - off[i] + N - 1) / N * N);
  }
  const double used = variant == 'A' || variant == 'H' ? double(D.pairs_unordered) : 2.0 * double(D.pairs_unordered);
  st.counters["lane_use"] = used / lanes;
  st.counters["lanes"] = double(N);
  st.SetLabel(HWY_DYNAMIC_DISPATCH(Target)());
  hwy::SetSupportedTargetsForTest(0);
}

void BM_PairLayout_Density_A_HalfListGather(benchmark::State& st) { run(st, 'A', 0); }
void BM_PairLayout_Density_B_FullListRecords(benchmark::State& st) { run(st, 'B', 0); }
void BM_PairLayout_Density_BH_HalfListRecordsRMW(benchmark::State& st) { run(st, 'H', 0); }
void BM_PairLayout_Density_C_ContiguousRuns(benchmark::State& st) { run(st, 'C', 0); }
void BM_PairLayout_Force_A_HalfListGather(benchmark::State& st) { run(st, 'A', 1); }
void BM_PairLayout_Force_B_FullListRecords(benchmark::State& st) { run(st, 'B', 1); }
void BM_PairLayout_Force_BH_HalfListRecordsRMW(benchmark::State& st) { run(st, 'H', 1); }
void BM_PairLayout_Force_C_ContiguousRuns(benchmark::State& st) { run(st, 'C', 1); }

// one thread: timed by its CPU time (the machine is shared: time the process lost to others is
// left out); two threads: by the wall clock
#define PAIR_LAYOUT(fn)                                                       \
  BENCHMARK(fn)->ArgNames({"threads", "avx2"})->Args({1, 0})->Args({1, 1}); \
  BENCHMARK(fn)->ArgNames({"threads", "avx2"})->Args({2, 0})->Args({2, 1})->UseRealTime()
PAIR_LAYOUT(BM_PairLayout_Density_A_HalfListGather);
PAIR_LAYOUT(BM_PairLayout_Density_B_FullListRecords);
PAIR_LAYOUT(BM_PairLayout_Density_BH_HalfListRecordsRMW);
PAIR_LAYOUT(BM_PairLayout_Density_C_ContiguousRuns);
PAIR_LAYOUT(BM_PairLayout_Force_A_HalfListGather);
PAIR_LAYOUT(BM_PairLayout_Force_B_FullListRecords);
PAIR_LAYOUT(BM_PairLayout_Force_BH_HalfListRecordsRMW);
PAIR_LAYOUT(BM_PairLayout_Force_C_ContiguousRuns);

}  // namespace
}  // namespace pairlayout
#endif  // HWY_ONCE

// Prototype for issue 26: three layouts of one density-style pair pass, timed against each other
// (docs/pair-loop-prototype.md has the results). Self-contained: it uses no solver code but the
// kernel (core/kernel.hpp) for its double reference.
//
// The particles: a 2-D water block of 200 x 100 on a square lattice of spacing dx with a small
// random jitter, h = 1.3 dx, the paper's new cubic kernel (eq. (4), support 2h). All variants run
// the same pass, in float: for each particle i, over its neighbours j != i within the support,
//   drho_i = sum_j m_j (v_i - v_j) . grad_i W_ij,   ksum_i = sum_j (m_j / rho_j) W_ij
// (it reads x, y, vx, vy, m, rho of j). The variants:
//   A: today's style: a Verlet half list of indices (radius support x 1.1, the solver's skin);
//      the j fields gathered with GatherIndex, the j side scattered lane by lane; strips (columns)
//      in three rounds when threaded;
//   B: a full list of indices (same radius); one packed record of 8 floats a particle
//      (x, y, vx, vy, m, rho, 0, 0), read with one 256-bit load a neighbour and transposed in
//      registers; each i sums its own side only;
//   C: no list: the particles sorted by column (width = support) then by y; for i in column c the
//      candidates are three contiguous runs (columns c-1, c, c+1, y within the support), found by
//      sliding pointers, read with LoadU from SoA arrays and masked by 0 < r^2 < support^2; each i
//      sums its own side only.
// All three use the same particle order (C's). Every variant is checked against a double scalar
// reference once per instruction set before it is timed; a mismatch aborts the benchmark.
// Counters: pairs/s and cyc/pair count each unordered in-support pair once a pass (as the solver's
// pair count does), cycles at the nominal clock read from /proc/cpuinfo ("cpu MHz");
// lane_use is the fraction of the lanes computed that hold an in-support pair.
// Arguments: threads (OpenMP), avx2 (1: force the AVX2 target; 0: the best one).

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

struct Data {
  std::size_t n = 0;
  float dx = 0, h = 0, support = 0, support2 = 0, inv_h = 0, alpha = 0;
  // SoA in the sorted order (column, then y), positions relative to the block's corner
  std::vector<float> x, y, vx, vy, m, rho;
  std::vector<float, std::allocator<float>> rec;  // 8 floats a particle, 32-byte aligned (see rec_ptr)
  const float* rec_ptr = nullptr;
  // columns of width `support`: particles [col[c], col[c+1])
  std::vector<std::uint32_t> col;
  int ncol = 0;
  // Verlet lists (CSR), radius 1.1 support: half (j > i) and full
  std::vector<std::uint32_t> hoff, hidx, foff, fidx;
  // the reference (double) and the pair counts
  std::vector<double> ref_drho, ref_ksum;
  long pairs_unordered = 0;  // in-support pairs, each once
  double lane_use_A = 0, lane_use_B = 0, lane_use_C = 0;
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
  V s2, inv_h, a, ah, one, two, three, six, m3ah, zero;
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
  }
};

// The pair terms of i with a vector of j: dot = (v_i - v_j) . grad_i W and W, zero outside
// `valid` and the support (and at r = 0 when kSelf: C's runs hold i itself).
template <bool kSelf>
HWY_INLINE M pair_terms(const Consts& c, V xi, V yi, V vxi, V vyi, V xj, V yj, V vxj, V vyj, M valid, V& dot, V& w) {
  const V rx = hn::Sub(xi, xj), ry = hn::Sub(yi, yj);
  const V r2 = hn::MulAdd(rx, rx, hn::Mul(ry, ry));
  M in = hn::And(valid, hn::Lt(r2, c.s2));
  if constexpr (kSelf) in = hn::And(in, hn::Gt(r2, c.zero));
  const V r = hn::Sqrt(hn::IfThenElse(in, r2, c.one));
  const V s = hn::Mul(r, c.inv_h);
  // new cubic, eq. (4): s < 1: alpha (s^3 - 6 s + 6), W' = alpha/h (3 s^2 - 6);
  // 1 <= s < 2: alpha (2 - s)^3, W' = -3 alpha/h (2 - s)^2
  const M inner = hn::Lt(s, c.one);
  const V t = hn::Sub(c.two, s), s2 = hn::Mul(s, s), t2 = hn::Mul(t, t);
  const V w_in = hn::Mul(c.a, hn::Add(hn::Mul(hn::Sub(s2, c.six), s), c.six));
  const V w_out = hn::Mul(c.a, hn::Mul(t2, t));
  const V g_in = hn::Mul(c.ah, hn::MulSub(c.three, s2, c.six));
  const V g_out = hn::Mul(c.m3ah, t2);
  w = hn::IfThenElseZero(in, hn::IfThenElse(inner, w_in, w_out));
  const V f = hn::IfThenElseZero(in, hn::Div(hn::IfThenElse(inner, g_in, g_out), r));
  dot = hn::Mul(f, hn::MulAdd(hn::Sub(vxi, vxj), rx, hn::Mul(hn::Sub(vyi, vyj), ry)));
  return in;
}

HWY_INLINE float sum(V v) { return hn::GetLane(hn::SumOfLanes(DF(), v)); }

// ---- A: half list, gathers, lane-by-lane scatter of the j side; columns in three rounds
void PassA(const Data& D, float* drho, float* ksum, int threads) {
  const DF d;
  const DI di;
  const std::size_t N = hn::Lanes(d);
  const Consts c(D);
  std::fill(drho, drho + D.n, 0.0f);
  std::fill(ksum, ksum + D.n, 0.0f);
  const int nc = D.ncol;
#pragma omp parallel num_threads(threads)
  for (int round = 0; round < 3; ++round) {
#pragma omp for schedule(dynamic, 1)
    for (int cc = round; cc < nc; cc += 3) {
      for (std::uint32_t i = D.col[cc]; i < D.col[cc + 1]; ++i) {
        const V xi = hn::Set(d, D.x[i]), yi = hn::Set(d, D.y[i]), vxi = hn::Set(d, D.vx[i]), vyi = hn::Set(d, D.vy[i]);
        const V mi = hn::Set(d, D.m[i]), Vi = hn::Set(d, D.m[i] / D.rho[i]);
        V ad = hn::Zero(d), ak = hn::Zero(d);
        const std::uint32_t* idx = D.hidx.data();
        for (std::uint32_t k = D.hoff[i], e = D.hoff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
          const std::size_t left = e - k;
          auto vi = hn::LoadU(di, reinterpret_cast<const int32_t*>(idx + k));
          M valid = hn::FirstN(d, N);
          if (left < N) {
            vi = hn::IfThenElseZero(hn::FirstN(di, left), vi);
            valid = hn::FirstN(d, left);
          }
          const V xj = hn::GatherIndex(d, D.x.data(), vi), yj = hn::GatherIndex(d, D.y.data(), vi);
          const V vxj = hn::GatherIndex(d, D.vx.data(), vi), vyj = hn::GatherIndex(d, D.vy.data(), vi);
          const V mj = hn::GatherIndex(d, D.m.data(), vi), rhoj = hn::GatherIndex(d, D.rho.data(), vi);
          V dot, w;
          const M in = pair_terms<false>(c, xi, yi, vxi, vyi, xj, yj, vxj, vyj, valid, dot, w);
          if (hn::AllFalse(d, in)) continue;
          ad = hn::MulAdd(mj, dot, ad);
          ak = hn::MulAdd(hn::Div(mj, rhoj), w, ak);
          // the j side: m_i (v_j - v_i) . grad_j W = m_i dot; (m_i / rho_i) W
          alignas(64) float td[kPad], tk[kPad];
          hn::Store(hn::Mul(mi, dot), d, td);
          hn::Store(hn::Mul(Vi, w), d, tk);
          alignas(8) std::uint8_t bytes[8] = {};
          hn::StoreMaskBits(d, in, bytes);
          std::uint64_t bits = 0;
          for (std::size_t b = 0; b < (N + 7) / 8; ++b) bits |= static_cast<std::uint64_t>(bytes[b]) << (8 * b);
          while (bits) {
            const unsigned lane = static_cast<unsigned>(__builtin_ctzll(bits));
            bits &= bits - 1;
            const std::uint32_t j = idx[k + lane];
            drho[j] += td[lane];
            ksum[j] += tk[lane];
          }
        }
        drho[i] += sum(ad);
        ksum[i] += sum(ak);
      }
    }
  }
}

// ---- B: full list, one 256-bit record load a neighbour, transposed in registers
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
using D8 = hn::FixedTag<float, 8>;
using V8 = hn::Vec<D8>;

// the first six fields of the records r[0..8) as vectors of 8 lanes
HWY_INLINE void transpose8(const float* const* r, V8 (&out)[6]) {
  const D8 d;
  const hn::Repartition<double, D8> dd;
  const V8 r0 = hn::Load(d, r[0]), r1 = hn::Load(d, r[1]), r2 = hn::Load(d, r[2]), r3 = hn::Load(d, r[3]);
  const V8 r4 = hn::Load(d, r[4]), r5 = hn::Load(d, r[5]), r6 = hn::Load(d, r[6]), r7 = hn::Load(d, r[7]);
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

// the six fields of the N records r[0..N) as vectors of N lanes: one or two transposes
template <class DV, class VV>
HWY_INLINE void fields(DV d, const float* const* r, VV (&f)[6]) {
  if constexpr (hn::MaxLanes(DV()) == 8) {
    V8 g[6];
    transpose8(r, g);
    for (int q = 0; q < 6; ++q) f[q] = g[q];
  } else {
    V8 lo[6], hi[6];
    transpose8(r, lo);
    transpose8(r + 8, hi);
    for (int q = 0; q < 6; ++q) f[q] = hn::Combine(d, hi[q], lo[q]);
  }
}

void PassB(const Data& D, float* drho, float* ksum, int threads) {
  const DF d;
  constexpr std::size_t N = hn::MaxLanes(DF());
  static_assert(N == 8 || N == 16, "B is written for 8 or 16 float lanes");
  const Consts c(D);
  const std::int64_t n = static_cast<std::int64_t>(D.n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    const V xi = hn::Set(d, D.x[i]), yi = hn::Set(d, D.y[i]), vxi = hn::Set(d, D.vx[i]), vyi = hn::Set(d, D.vy[i]);
    V ad = hn::Zero(d), ak = hn::Zero(d);
    const std::uint32_t* idx = D.fidx.data();
    for (std::uint32_t k = D.foff[i], e = D.foff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
      const std::size_t left = e - k;
      const float* r[N];
      for (std::size_t l = 0; l < N; ++l) r[l] = D.rec_ptr + 8 * static_cast<std::size_t>(l < left ? idx[k + l] : i);
      V f[6];
      fields(d, r, f);
      const M valid = hn::FirstN(d, left < N ? left : N);
      V dot, w;
      pair_terms<false>(c, xi, yi, vxi, vyi, f[0], f[1], f[2], f[3], valid, dot, w);
      ad = hn::MulAdd(f[4], dot, ad);
      ak = hn::MulAdd(hn::Div(f[4], f[5]), w, ak);
    }
    drho[i] = sum(ad);
    ksum[i] = sum(ak);
  }
}

// B half: the half list, the j records loaded and transposed as in B, and the j side added
// back with one 64-bit read-modify-write a listed neighbour (zero outside the support: no mask
// walk) into records (drho, ksum); columns in three rounds, as A
void PassBH(const Data& D, float* drho, float* ksum, int threads) {
  const DF d;
  const hn::FixedTag<float, 2> d2;
  constexpr std::size_t N = hn::MaxLanes(DF());
  const Consts c(D);
  static std::vector<float> acc;  // (drho, ksum) a particle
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
          const V xi = hn::Set(d, D.x[i]), yi = hn::Set(d, D.y[i]), vxi = hn::Set(d, D.vx[i]), vyi = hn::Set(d, D.vy[i]);
          const V mi = hn::Set(d, D.m[i]), Vi = hn::Set(d, D.m[i] / D.rho[i]);
          V ad = hn::Zero(d), ak = hn::Zero(d);
          const std::uint32_t* idx = D.hidx.data();
          for (std::uint32_t k = D.hoff[i], e = D.hoff[i + 1]; k < e; k += static_cast<std::uint32_t>(N)) {
            const std::size_t left = e - k < N ? e - k : N;
            const float* r[N];
            for (std::size_t l = 0; l < N; ++l) r[l] = D.rec_ptr + 8 * static_cast<std::size_t>(l < left ? idx[k + l] : i);
            V f[6];
            fields(d, r, f);
            V dot, w;
            const M in = pair_terms<false>(c, xi, yi, vxi, vyi, f[0], f[1], f[2], f[3], hn::FirstN(d, left), dot, w);
            if (hn::AllFalse(d, in)) continue;
            ad = hn::MulAdd(f[4], dot, ad);
            ak = hn::MulAdd(hn::Div(f[4], f[5]), w, ak);
            alignas(64) float t[2 * kPad];
            hn::StoreInterleaved2(hn::Mul(mi, dot), hn::Mul(Vi, w), d, t);
            for (std::size_t l = 0; l < left; ++l) {
              float* o = out + 2 * static_cast<std::size_t>(idx[k + l]);
              hn::StoreU(hn::Add(hn::LoadU(d2, o), hn::LoadU(d2, t + 2 * l)), d2, o);
            }
          }
          out[2 * i] += sum(ad);
          out[2 * i + 1] += sum(ak);
        }
      }
    }
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      drho[ii] = out[2 * ii];
      ksum[ii] = out[2 * ii + 1];
    }
  }
}
#else
void PassBH(const Data&, float*, float*, int) {
  std::fprintf(stderr, "bench_pair_layout: variant B half needs AVX2 or better\n");
  std::abort();
}
void PassB(const Data&, float*, float*, int) {
  std::fprintf(stderr, "bench_pair_layout: variant B needs AVX2 or better\n");
  std::abort();
}
#endif

// ---- C: contiguous runs in the column-sorted order, LoadU, masked by r^2
template <bool kCount>
HWY_INLINE void pass_c(const Data& D, float* drho, float* ksum, int threads, long* lanes) {
  const DF d;
  const std::size_t N = hn::Lanes(d);
  const Consts c(D);
  const int nc = D.ncol;
  const float s = D.support;
  long loaded = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(+ : loaded)
  for (int cc = 0; cc < nc; ++cc) {
    const int q0 = cc > 0 ? cc - 1 : cc, q1 = cc + 1 < nc ? cc + 1 : cc;
    std::uint32_t lo[3], hi[3], end[3];
    int nq = 0;
    for (int q = q0; q <= q1; ++q, ++nq) lo[nq] = hi[nq] = D.col[q], end[nq] = D.col[q + 1];
    for (std::uint32_t i = D.col[cc]; i < D.col[cc + 1]; ++i) {
      const float yl = D.y[i] - s, yh = D.y[i] + s;
      const V xi = hn::Set(d, D.x[i]), yi = hn::Set(d, D.y[i]), vxi = hn::Set(d, D.vx[i]), vyi = hn::Set(d, D.vy[i]);
      V ad = hn::Zero(d), ak = hn::Zero(d);
      for (int q = 0; q < nq; ++q) {
        while (lo[q] < end[q] && D.y[lo[q]] < yl) ++lo[q];
        if (hi[q] < lo[q]) hi[q] = lo[q];
        while (hi[q] < end[q] && D.y[hi[q]] < yh) ++hi[q];
        for (std::uint32_t k = lo[q]; k < hi[q]; k += static_cast<std::uint32_t>(N)) {
          const std::size_t left = hi[q] - k;
          const M valid = hn::FirstN(d, left < N ? left : N);
          const V xj = hn::LoadU(d, D.x.data() + k), yj = hn::LoadU(d, D.y.data() + k);
          const V vxj = hn::LoadU(d, D.vx.data() + k), vyj = hn::LoadU(d, D.vy.data() + k);
          const V mj = hn::LoadU(d, D.m.data() + k), rhoj = hn::LoadU(d, D.rho.data() + k);
          V dot, w;
          pair_terms<true>(c, xi, yi, vxi, vyi, xj, yj, vxj, vyj, valid, dot, w);
          ad = hn::MulAdd(mj, dot, ad);
          ak = hn::MulAdd(hn::Div(mj, rhoj), w, ak);
          if constexpr (kCount) loaded += static_cast<long>(N);
        }
      }
      drho[i] = sum(ad);
      ksum[i] = sum(ak);
    }
  }
  if (lanes) *lanes = loaded;
}

void PassC(const Data& D, float* drho, float* ksum, int threads) { pass_c<false>(D, drho, ksum, threads, nullptr); }
long CountC(const Data& D, float* drho, float* ksum) {
  long lanes = 0;
  pass_c<true>(D, drho, ksum, 1, &lanes);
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
HWY_EXPORT(PassA);
HWY_EXPORT(PassB);
HWY_EXPORT(PassBH);
HWY_EXPORT(PassC);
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
  off.assign(D.n + 1, 0);
  idx.clear();
  const int reach = static_cast<int>(std::ceil(radius / D.support));
  for (int c = 0; c < D.ncol; ++c)
    for (std::uint32_t i = D.col[c]; i < D.col[c + 1]; ++i) {
      for (int q = std::max(0, c - reach); q <= std::min(D.ncol - 1, c + reach); ++q)
        for (std::uint32_t j = D.col[q]; j < D.col[q + 1]; ++j) {
          if (j == i || (half && j < i)) continue;
          const double rx = double(D.x[i]) - D.x[j], ry = double(D.y[i]) - D.y[j];
          if (rx * rx + ry * ry < r2max) idx.push_back(j);
        }
      off[i + 1] = static_cast<std::uint32_t>(idx.size());
    }
  idx.resize(idx.size() + kPad, 0);
}

Data make_data() {
  Data D;
  const int nx = 200, ny = 100;
  const double dx = 0.01, h = 1.3 * dx;
  const boomsph::Kernel K(boomsph::KernelType::NewCubic, h);
  D.dx = float(dx), D.h = float(h), D.support = float(K.support());
  D.support2 = D.support * D.support, D.inv_h = float(1.0 / h), D.alpha = float(K.alpha);
  D.n = static_cast<std::size_t>(nx) * ny;
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> jit(-0.1 * dx, 0.1 * dx), u(-1.0, 1.0);
  struct P { float x, y, vx, vy, m, rho; };
  std::vector<P> p;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b) {
      const double x = (a + 0.5) * dx + jit(rng), y = (b + 0.5) * dx + jit(rng);
      // a smooth field with divergence, plus noise
      const double vx = 0.3 * x + 0.05 * std::sin(7.0 * y) + 0.01 * u(rng);
      const double vy = -0.2 * y + 0.05 * std::cos(5.0 * x) + 0.01 * u(rng);
      const double rho = 1000.0 * (1.0 + 0.01 * u(rng));
      p.push_back({float(x), float(y), float(vx), float(vy), float(1000.0 * dx * dx * (1.0 + 0.01 * u(rng))), float(rho)});
    }
  // columns of width support, then y within a column
  D.ncol = static_cast<int>(std::ceil(nx * dx / D.support)) + 1;
  auto colof = [&](const P& q) { return std::min(D.ncol - 1, static_cast<int>(q.x / D.support)); };
  std::sort(p.begin(), p.end(), [&](const P& a, const P& b) {
    const int ca = colof(a), cb = colof(b);
    return ca != cb ? ca < cb : a.y < b.y;
  });
  D.col.assign(static_cast<std::size_t>(D.ncol) + 1, 0);
  for (const P& q : p) ++D.col[static_cast<std::size_t>(colof(q)) + 1];
  std::partial_sum(D.col.begin(), D.col.end(), D.col.begin());
  for (auto* v : {&D.x, &D.y, &D.vx, &D.vy, &D.m, &D.rho}) v->assign(D.n + kPad, 0.0f);
  D.rec.assign(8 * (D.n + kPad) + 16, 0.0f);
  float* rec = D.rec.data();
  while (reinterpret_cast<std::uintptr_t>(rec) % 32 != 0) ++rec;
  D.rec_ptr = rec;
  for (std::size_t i = 0; i < D.n; ++i) {
    D.x[i] = p[i].x, D.y[i] = p[i].y, D.vx[i] = p[i].vx, D.vy[i] = p[i].vy, D.m[i] = p[i].m, D.rho[i] = p[i].rho;
    const float r[8] = {p[i].x, p[i].y, p[i].vx, p[i].vy, p[i].m, p[i].rho, 0.0f, 0.0f};
    std::copy(r, r + 8, rec + 8 * i);
  }
  // padding past the end: far away, so never within the support
  for (std::size_t i = D.n; i < D.n + kPad; ++i) D.x[i] = D.y[i] = 1e6f, D.m[i] = D.rho[i] = 1.0f;
  build_list(D, 1.1 * K.support(), true, D.hoff, D.hidx);
  build_list(D, 1.1 * K.support(), false, D.foff, D.fidx);

  // the reference: every pair within the support, in double, with the solver's kernel
  D.ref_drho.assign(D.n, 0.0);
  D.ref_ksum.assign(D.n, 0.0);
  const double s2 = K.support() * K.support();
  for (int c = 0; c < D.ncol; ++c)
    for (std::uint32_t i = D.col[c]; i < D.col[c + 1]; ++i)
      for (int q = std::max(0, c - 1); q <= std::min(D.ncol - 1, c + 1); ++q)
        for (std::uint32_t j = D.col[q]; j < D.col[q + 1]; ++j) {
          const double rx = double(D.x[i]) - D.x[j], ry = double(D.y[i]) - D.y[j], r2 = rx * rx + ry * ry;
          if (j == i || r2 >= s2) continue;
          const double r = std::sqrt(r2), f = K.F(r);
          D.ref_drho[i] += double(D.m[j]) * f * ((double(D.vx[i]) - D.vx[j]) * rx + (double(D.vy[i]) - D.vy[j]) * ry);
          D.ref_ksum[i] += double(D.m[j]) / D.rho[j] * K.W(r);
          if (j > i) ++D.pairs_unordered;
        }
  return D;
}

const Data& data() {
  static const Data D = make_data();
  return D;
}

// |got - ref| <= 1e-4 max(|ref|, rms(ref)) for every particle (the rms floor for sums near zero)
void check(const char* name, const std::vector<float>& got, const std::vector<double>& ref) {
  double rms = 0;
  for (double r : ref) rms += r * r;
  rms = std::sqrt(rms / double(ref.size()));
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double e = std::abs(double(got[i]) - ref[i]) / std::max(std::abs(ref[i]), rms);
    if (!(e <= 1e-4)) fail(std::string(name) + ": particle " + std::to_string(i) + " got " + std::to_string(got[i]) +
                           ", the reference " + std::to_string(ref[i]));
    worst = std::max(worst, e);
  }
  static std::vector<std::string> told;
  if (std::find(told.begin(), told.end(), name) == told.end()) {
    told.push_back(name);
    std::fprintf(stderr, "%s: largest error %.2e of max(|ref|, rms ref)\n", name, worst);
  }
}

using PassFn = void (*)(const Data&, float*, float*, int);
void call_a(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(PassA)(D, a, b, t); }
void call_b(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(PassB)(D, a, b, t); }
void call_h(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(PassBH)(D, a, b, t); }
void call_c(const Data& D, float* a, float* b, int t) { HWY_DYNAMIC_DISPATCH(PassC)(D, a, b, t); }

void run(benchmark::State& st, char variant) {
  const Data& D = data();
  const int threads = static_cast<int>(st.range(0));
  hwy::SetSupportedTargetsForTest(st.range(1) ? HWY_AVX2 : 0);
  PassFn fn = variant == 'A' ? call_a : variant == 'B' ? call_b : variant == 'H' ? call_h : call_c;
  std::vector<float> drho(D.n), ksum(D.n);
  // checked first, with the threads it is timed with
  fn(D, drho.data(), ksum.data(), threads);
  const std::string name = std::string("variant ") + variant + " (" + HWY_DYNAMIC_DISPATCH(Target)() + ")";
  check((name + " drho").c_str(), drho, D.ref_drho);
  check((name + " ksum").c_str(), ksum, D.ref_ksum);
  for (auto _ : st) {
    fn(D, drho.data(), ksum.data(), threads);
    benchmark::DoNotOptimize(drho.data());
    benchmark::ClobberMemory();
  }
  const double pairs = double(D.pairs_unordered) * double(st.iterations());
  st.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
  st.counters["cyc/pair"] = benchmark::Counter(pairs / cpu_hz(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // lanes computed: A the half list (padded to whole vectors), B the full list, C the runs
  const long N = HWY_DYNAMIC_DISPATCH(LanesOf)();
  double lanes = 0;
  if (variant == 'C') {
    lanes = double(HWY_DYNAMIC_DISPATCH(CountC)(D, drho.data(), ksum.data()));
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

void BM_PairLayout_A_HalfListGather(benchmark::State& st) { run(st, 'A'); }
void BM_PairLayout_B_FullListRecords(benchmark::State& st) { run(st, 'B'); }
void BM_PairLayout_BH_HalfListRecordsRMW(benchmark::State& st) { run(st, 'H'); }
void BM_PairLayout_C_ContiguousRuns(benchmark::State& st) { run(st, 'C'); }

// one thread: timed by its CPU time (the machine is shared: time the process lost to others is
// left out); two threads: by the wall clock
#define PAIR_LAYOUT(fn)                                                       \
  BENCHMARK(fn)->ArgNames({"threads", "avx2"})->Args({1, 0})->Args({1, 1}); \
  BENCHMARK(fn)->ArgNames({"threads", "avx2"})->Args({2, 0})->Args({2, 1})->UseRealTime()
PAIR_LAYOUT(BM_PairLayout_A_HalfListGather);
PAIR_LAYOUT(BM_PairLayout_B_FullListRecords);
PAIR_LAYOUT(BM_PairLayout_BH_HalfListRecordsRMW);
PAIR_LAYOUT(BM_PairLayout_C_ContiguousRuns);

}  // namespace
}  // namespace pairlayout
#endif  // HWY_ONCE

// Oil loss as a flux (docs/model.md §4.8): the plane's weight, the meter on designed flows at
// dx = 0.04 and 0.02 against the known flux, the windowed rate, the rule on it, and the state
// that names the mode of the loss.
//
// Designed flows: a slab of oil particles on the lattice (i + 1/2) dx, 0.2 m thick, whose every
// particle moves with the slab (no dynamics: the meter alone is under test, fed as the run feeds
// it, once a step of 2 ms). Its known flux across a plane is the thickness times the speed
// relative to the plane; the volume that crossed, the slab's volume. Tolerance 5% (the issue's);
// the weight's lattice sum at r = 2.6 dx is within 1% of 1 (a cubic spline's partition of unity
// on a lattice of spacing 0.77 of its smoothing length), so the meter should be well inside it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/kernel.hpp"
#include "core/particles.hpp"
#include "flume/oil.hpp"
#include "flume/oil_fields.hpp"
#include "flume/oil_loss.hpp"

using namespace boomsph;

namespace {

constexpr double kOilRho = 850.0;
constexpr double kThick = 0.2;
constexpr double kDt = 0.002;
constexpr double kSplit = 0.08;  // a lattice line at both spacings: 40% of the slab lies below it
const std::vector<double> kRho0{1000.0, kOilRho};

// Oil (phase 1) on the lattice over [x0, x1] x [0, kThick]; one water particle (phase 0), which
// the meter must leave out, inside the slab's path.
Particles slab(double dx, double x0, double x1) {
  Particles P;
  const int nx = static_cast<int>(std::lround((x1 - x0) / dx)), ny = static_cast<int>(std::lround(kThick / dx));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) P.add(x0 + (i + 0.5) * dx, (j + 0.5) * dx, 0, 0, kOilRho, kOilRho * dx * dx, 1, Kind::Fluid);
  P.add(x1 + 1.0, 0.5 * dx, 0, 0, 1000.0, 1000.0 * dx * dx, 0, Kind::Fluid);
  return P;
}

// Move every particle to x_start + X(t) with speed U(t); feed the meter with the plane at
// x_plane(t), moving at u_plane, split at y = kSplit.
template <class Pos, class Speed, class Plane>
void drive(Particles& P, LossMeter& m, double dx, double t_end, Pos X, Speed U, Plane xp, double u_plane,
           const std::function<void(double)>& each = {}) {
  const std::vector<double> x_start = P.x;
  const double r = 2.0 * 1.3 * dx;
  const long n = std::lround(t_end / kDt);
  for (long k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * kDt;
    for (std::size_t i = 0; i < P.size(); ++i) {
      P.x[i] = x_start[i] + X(t);
      P.vx[i] = U(t);
    }
    m.add(t, kDt, oil_flux_across_plane(P, 0, kRho0, xp(t), u_plane, kSplit, r));
    if (each) each(t);
  }
}

class LossMeterOnDesignedFlows : public ::testing::TestWithParam<double> {};

}  // namespace

TEST(PlaneWeight, IntegratesToOneAndSumsToOneOnALattice) {
  const double r = 0.13;
  double s = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) s += plane_weight(-r + (k + 0.5) * 2 * r / n, r) * 2 * r / n;
  EXPECT_NEAR(s, 1.0, 1e-6);
  EXPECT_EQ(plane_weight(r, r), 0.0);
  EXPECT_EQ(plane_weight(-1.01 * r, r), 0.0);
  EXPECT_DOUBLE_EQ(plane_weight(0.3 * r, r), plane_weight(-0.3 * r, r));
  // particles at spacing dx = r / 2.6, any offset: the sum times dx is the integral
  for (double off : {0.0, 0.17, 0.5, 0.83}) {
    const double dx = r / 2.6;
    double sum = 0;
    for (int k = -5; k <= 5; ++k) sum += plane_weight((k + off) * dx, r) * dx;
    EXPECT_NEAR(sum, 1.0, 0.01) << "offset " << off;
  }
}

TEST_P(LossMeterOnDesignedFlows, SlabPastAFixedPlaneAtItsKnownRate) {
  const double dx = GetParam(), U = 0.5, len = 2.0;
  Particles P = slab(dx, 0.0, len);
  LossMeter m(1.0);
  double mid_rate = 0, mid_under = 0, mid_over = 0;
  // the slab's front reaches x = 3 at t = 2 s, its back leaves at t = 6 s: at t = 4.5 the window
  // [3.5, 4.5] lies inside the passage
  drive(P, m, dx, 8.0, [&](double t) { return U * t; }, [&](double) { return U; }, [](double) { return 3.0; }, 0.0,
        [&](double t) {
          if (std::abs(t - 4.5) < 0.5 * kDt) mid_rate = m.rate().net(), mid_under = m.rate().under, mid_over = m.rate().over;
        });
  EXPECT_NEAR(mid_rate, U * kThick, 0.05 * U * kThick);
  EXPECT_NEAR(mid_under, 0.4 * U * kThick, 0.05 * 0.4 * U * kThick);
  EXPECT_NEAR(mid_over, 0.6 * U * kThick, 0.05 * 0.6 * U * kThick);
  EXPECT_NEAR(m.lost(), len * kThick, 0.05 * len * kThick);  // all of it crossed
  EXPECT_NEAR(m.rate().net(), 0.0, 1e-12);                    // and nothing crosses now
}

TEST_P(LossMeterOnDesignedFlows, SlabPastAMovingPlaneAtItsRelativeRate) {
  // the plane moves toward the slab at 0.3 m/s, as a towed boom's trailing plane does
  const double dx = GetParam(), U = 0.5, up = -0.3, len = 2.0;
  Particles P = slab(dx, 0.0, len);
  LossMeter m(1.0);
  double mid_rate = 0;
  // the plane x = 4 - 0.3 t meets the front (x = 2 + 0.5 t) at t = 2.5 s, the back at t = 5 s
  drive(P, m, dx, 7.0, [&](double t) { return U * t; }, [&](double) { return U; },
        [&](double t) { return 4.0 + up * t; }, up, [&](double t) {
          if (std::abs(t - 4.0) < 0.5 * kDt) mid_rate = m.rate().net();
        });
  EXPECT_NEAR(mid_rate, (U - up) * kThick, 0.05 * (U - up) * kThick);
  EXPECT_NEAR(m.lost(), len * kThick, 0.05 * len * kThick);
}

TEST_P(LossMeterOnDesignedFlows, SlabOscillatingAcrossThePlaneHasNoNetFlux) {
  // the slab [2, 4] swings +-0.3 m about the plane x = 3 with a 2 s period: 0.12 m^2 crosses each
  // way each period (2 A thickness); over whole periods the net is zero
  const double dx = GetParam(), A = 0.3, T = 2.0, w = 2.0 * std::numbers::pi / T;
  Particles P = slab(dx, 2.0, 4.0);
  LossMeter m(T);
  const double one_way = 2.0 * A * kThick;
  double worst_rate = 0, peak_lost = 0;
  drive(P, m, dx, 5.0 * T, [&](double t) { return A * std::sin(w * t); }, [&](double t) { return A * w * std::cos(w * t); },
        [](double) { return 3.0; }, 0.0, [&](double t) {
          peak_lost = std::max(peak_lost, m.lost());
          if (t >= T - 1e-9) worst_rate = std::max(worst_rate, std::abs(m.rate().net()));
        });
  EXPECT_NEAR(peak_lost, 0.5 * one_way, 0.05 * 0.5 * one_way);  // a quarter period carries A thickness across
  EXPECT_LT(std::abs(m.lost()), 0.05 * one_way);
  EXPECT_LT(worst_rate * T, 0.05 * one_way);  // the mean over any whole period
}

INSTANTIATE_TEST_SUITE_P(Spacing, LossMeterOnDesignedFlows, ::testing::Values(0.04, 0.02));

TEST(LossMeter, WindowedRateCountsFromZeroBeforeTheStartAndKeepsOnlyItsWindow) {
  LossMeter m(1.0);
  m.add(0.5, 0.5, {0.2, 0.0});  // 0.1 m^2 in the first half second
  EXPECT_DOUBLE_EQ(m.rate().net(), 0.1);  // over the window [-0.5, 0.5]: from zero at the start
  for (int k = 1; k <= 20; ++k) m.add(0.5 + 0.1 * k, 0.1, {0.0, 0.3});
  EXPECT_NEAR(m.rate().over, 0.3, 1e-12);
  EXPECT_NEAR(m.rate().under, 0.0, 1e-12);
  EXPECT_NEAR(m.lost(), 0.1 + 0.6, 1e-12);
  // interpolated between samples: a window ending half way through a step's record
  LossMeter n(0.25);
  n.add(0.1, 0.1, {1.0, 0});
  n.add(0.2, 0.1, {0.0, 0});
  n.add(0.3, 0.1, {0.0, 0});
  // the cumulative volume is 0 at 0, 0.1 from 0.1 on: over [0.05, 0.3] it rose by 0.05
  EXPECT_NEAR(n.rate().under, 0.05 / 0.25, 1e-12);
}

TEST(LossMeter, SaveAndLoadKeepTheWindow) {
  LossMeter m(1.0), back(1.0);
  for (int k = 1; k <= 30; ++k) m.add(0.1 * k, 0.1, {0.01 * k, 0.001});
  ArchiveWriter w;
  m.save(w);
  ArchiveReader r{w.buf};
  back.load(r);
  m.add(3.1, 0.1, {0.5, 0});
  back.add(3.1, 0.1, {0.5, 0});
  EXPECT_EQ(m.rate().net(), back.rate().net());
  EXPECT_EQ(m.lost(), back.lost());
}

TEST(RateAbove, HoldsOnlyAfterAWholeWindowAbove) {
  RateAbove a(0.01, 1.0);
  EXPECT_FALSE(a.update(0.0, 0.02));
  EXPECT_FALSE(a.update(0.9, 0.02));
  EXPECT_FALSE(a.update(1.0, 0.005));  // dropped below before the window was whole: starts again
  EXPECT_FALSE(a.update(1.5, 0.02));
  EXPECT_FALSE(a.update(2.4, 0.02));
  EXPECT_TRUE(a.update(2.5, 0.02));
  EXPECT_DOUBLE_EQ(a.time(), 2.5);
  EXPECT_TRUE(a.update(3.0, 0.0));  // once held, it stays held
  EXPECT_DOUBLE_EQ(a.time(), 2.5);
  RateAbove at_limit(0.01, 1.0);
  for (int k = 0; k <= 30; ++k) at_limit.update(0.1 * k, 0.01);  // at the limit is not above it
  EXPECT_LT(at_limit.time(), 0);
}

TEST(UnderLossMode, PlaningThenCriticalAccumulationThenDrainageThenEntrainment) {
  // design draft 1 m: the tip 0.74 m deep has risen by more than 25%
  EXPECT_EQ(under_loss_mode(0.74, 1.0, 2.0, true), FailureMode::Planing);
  EXPECT_EQ(under_loss_mode(0.76, 1.0, 0.80, true), FailureMode::CriticalAccumulation);
  EXPECT_EQ(under_loss_mode(0.90, 1.0, 0.50, true), FailureMode::Drainage);
  EXPECT_EQ(under_loss_mode(0.90, 1.0, 0.50, false), FailureMode::Entrainment);
}

namespace {

// A field of cells 0.01 m over [0, 1] x [0, 1], alpha 1 where `oil` says.
template <class F> OilField field_of(F oil) {
  OilField f;
  f.cell = 0.01, f.x0 = 0, f.y0 = 0, f.nx = 100, f.ny = 100;
  f.alpha.assign(100 * 100, 0.0);
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) f.alpha[static_cast<std::size_t>(i * 100 + j)] = oil(f.xc(i), f.yc(j)) ? 1.0 : 0.0;
  return f;
}

}  // namespace

TEST(OilLayerReachesTip, AConnectedLayerDownTheFaceDoesAndDetachedDropletsDoNot) {
  // the face at x = 0.8, the tip at y = 0.2; a slick 0.1 m thick at the top (y in [0.8, 0.9])
  const double face = 0.8, tip = 0.2, support = 0.05;
  auto slick = [](double x, double y) { return x < 0.8 && y > 0.8 && y < 0.9; };
  // a layer 0.06 m thick down the face to the tip
  EXPECT_TRUE(oil_layer_reaches_tip(field_of([&](double x, double y) { return slick(x, y) || (x > 0.74 && x < 0.8 && y > 0.2); }),
                                    face, tip, support));
  // the layer stops 0.2 m above the tip
  EXPECT_FALSE(oil_layer_reaches_tip(field_of([&](double x, double y) { return slick(x, y) || (x > 0.74 && x < 0.8 && y > 0.4); }),
                                     face, tip, support));
  // droplets near the tip, not connected to the slick
  EXPECT_FALSE(oil_layer_reaches_tip(
      field_of([&](double x, double y) { return slick(x, y) || (std::hypot(x - 0.77, y - 0.25) < 0.02); }), face, tip, support));
  // a layer that reaches the tip's depth away from the face but connected to the slick along it
  EXPECT_TRUE(oil_layer_reaches_tip(field_of([&](double x, double y) { return slick(x, y) || (x > 0.5 && x < 0.56 && y > 0.1); }),
                                    face, tip, support));
}

// The state that names a loss under the skirt, on designed particle sets at dx = 0.02: water on
// the lattice over [0, 4] x [0, 1] (the still waterline at 1 m), no particles where the boom is
// (the float [1.85, 2.15] x [0.9, 1.2], a skirt 0.04 m thick hanging from its centre to the tip
// at y = 0.5: the design draft 0.5 m), and oil in designed regions. Each set is built so that one
// mode's definition (docs/model.md §4.8) holds and the earlier ones in the order do not; the
// expected mode is that definition's, not a reading of the code's output.
namespace {

struct Region {
  double x0, x1, y0, y1;
  bool has(double x, double y) const { return x > x0 && x < x1 && y > y0 && y < y1; }
};

const BoomSection kBoom{1.85, 2.15, 0.5, 1.0, 0.5};

Particles around_the_boom(double dx, const std::vector<Region>& oil) {
  Particles P;
  const Region float_{1.85, 2.15, 0.9, 1.2}, skirt{1.98, 2.02, 0.5, 0.9};
  const int nx = static_cast<int>(std::lround(4.0 / dx)), ny = static_cast<int>(std::lround(1.0 / dx));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (float_.has(x, y) || skirt.has(x, y)) continue;
      bool is_oil = false;
      for (const Region& r : oil) is_oil = is_oil || r.has(x, y);
      if (is_oil) P.add(x, y, 0, 0, kOilRho, kOilRho * dx * dx, 1, Kind::Fluid);
      else P.add(x, y, 0, 0, 1000.0, 1000.0 * dx * dx, 0, Kind::Fluid);
    }
  return P;
}

FailureMode state_of(const std::vector<Region>& oil, const BoomSection& b = kBoom) {
  const double dx = 0.02;
  return under_loss_state(around_the_boom(dx, oil), 0, Kernel(KernelType::NewCubic, 1.3 * dx), 0.01, dx, b);
}

// a slick 0.08 m thick (four particles) in front of the face
const Region kSlick{0.85, 1.85, 0.92, 1.0};

}  // namespace

TEST(UnderLossState, DropletsDetachedFromTheSlickAreEntrainment) {
  // two blobs of four particles near the tip, apart from the slick
  EXPECT_EQ(state_of({kSlick, {1.88, 1.92, 0.58, 0.62}, {1.92, 1.96, 0.52, 0.56}}), FailureMode::Entrainment);
}

TEST(UnderLossState, ALayerFromTheSlickDownTheSkirtIsDrainage) {
  // the slick runs down the float's face, under the float and down the skirt's upstream side to
  // the tip, 0.08 m thick: the face's thickness stays 0.18 m, less than the tip's 0.5 m depth
  EXPECT_EQ(state_of({kSlick, {1.80, 1.98, 0.82, 0.92}, {1.90, 1.98, 0.5, 0.9}}), FailureMode::Drainage);
  // the same layer stopping 0.2 m above the tip is not
  EXPECT_EQ(state_of({kSlick, {1.80, 1.98, 0.82, 0.92}, {1.90, 1.98, 0.7, 0.9}}), FailureMode::Entrainment);
}

TEST(UnderLossState, ASlickAsThickAsTheDraftAtTheFaceIsCriticalAccumulation) {
  // the oil against the face reaches 0.55 m down: deeper than the tip
  EXPECT_EQ(state_of({{1.0, 1.85, 0.45, 1.0}}), FailureMode::CriticalAccumulation);
}

TEST(UnderLossState, ATipRisenByMoreThanAQuarterOfTheDraftIsPlaning) {
  // the same thick slick, the tip risen to 0.36 m deep (more than 25% above its 0.5 m design depth)
  BoomSection risen = kBoom;
  risen.y_tip = 0.64;
  EXPECT_EQ(state_of({{1.0, 1.85, 0.45, 1.0}}, risen), FailureMode::Planing);
  risen.y_tip = 0.6;  // 0.4 m deep: within the tolerance
  EXPECT_NE(state_of({kSlick}, risen), FailureMode::Planing);
}

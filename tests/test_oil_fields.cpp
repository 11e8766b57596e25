// Oil as fields on the measurement grid (docs/model.md §4.7): on designed particle sets at
// dx = 0.04 and 0.02 (a lattice of water with boxes of oil), the fraction, the thickness profile,
// the headwave's measures and the oil below a depth against the designed geometry.
//
// Tolerances: the field's free surface is where the fluid's kernel sum crosses 1/2, which on a
// lattice lies within a fraction of dx of the designed surface (the top particles' centres plus
// dx/2), and each edge of a column is sampled at cell/2: a thickness within 5% of one 0.32 m thick
// (0.016 m, 0.4 dx at 0.04) holds at both spacings (on these lattices the layer's h(x) came out
// within 1e-4 m, the submerged box's volume within 1%). A nose or a head is a position or a
// height read off h(x), which the kernel smooths over its support: within one cell and one dx.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/kernel.hpp"
#include "core/particles.hpp"
#include "flume/oil_fields.hpp"
#include "flume/simulation.hpp"
#include "io/case_file.hpp"

#include "test_util.hpp"

using namespace boomsph;

namespace {

constexpr double kWaterRho = 1000.0, kOilRho = 850.0;
constexpr double kSurface = 1.0;  // the still water's surface
constexpr double kCell = 0.01;

struct OilBox {
  double x0, x1, y0, y1;
  bool has(double x, double y) const { return x > x0 && x < x1 && y > y0 && y < y1; }
};

// Water (phase 0) on the lattice (i + 1/2) dx over [0, 4] x [0, kSurface], the cells inside an
// oil box taken by oil (phase 1); oil boxes above the surface are oil on the water. Every box's
// edges lie on lattice lines at dx = 0.04 and 0.02 (multiples of 0.04), so its particles fill it
// exactly and its designed volume is theirs.
Particles designed(double dx, const std::vector<OilBox>& oil) {
  Particles P;
  const int nx = static_cast<int>(std::lround(4.0 / dx));
  const int ny = static_cast<int>(std::lround(1.6 / dx));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      bool is_oil = false;
      for (const OilBox& b : oil) is_oil = is_oil || b.has(x, y);
      if (is_oil) P.add(x, y, 0, 0, kOilRho, kOilRho * dx * dx, 1, Kind::Fluid);
      else if (y < kSurface) P.add(x, y, 0, 0, kWaterRho, kWaterRho * dx * dx, 0, Kind::Fluid);
    }
  return P;
}

Kernel kernel_at(double dx) { return Kernel(KernelType::NewCubic, 1.3 * dx); }

OilField field(const Particles& P, const Kernel& K) { return oil_fraction_field(P, 0, K, kCell, 0.0, 4.0, 0.0, 1.6); }

// The column whose centre is nearest x.
int column(const OilField& f, double x) { return static_cast<int>(std::floor((x - f.x0) / f.cell)); }
int row(const OilField& f, double y) { return static_cast<int>(std::floor((y - f.y0) / f.cell)); }

class OilFieldsAt : public ::testing::TestWithParam<double> {};

}  // namespace

TEST_P(OilFieldsAt, FlatLayerHasItsThicknessAndAlphaIsOneInOilZeroInWater) {
  const double dx = GetParam(), h0 = 0.32;
  const Kernel K = kernel_at(dx);
  const OilBox layer{1.0, 3.0, kSurface, kSurface + h0};
  const OilField f = field(designed(dx, {layer}), K);
  const std::vector<double> h = f.thickness();
  // away from its ends: one kernel support in from each end
  for (double x = layer.x0 + K.support(); x <= layer.x1 - K.support(); x += 0.05)
    EXPECT_NEAR(h[static_cast<std::size_t>(column(f, x))], h0, 0.05 * h0) << "x = " << x << ", dx = " << dx;
  // no oil beyond the layer's ends, by more than a support
  EXPECT_EQ(h[static_cast<std::size_t>(column(f, layer.x0 - K.support() - kCell))], 0.0);
  EXPECT_EQ(h[static_cast<std::size_t>(column(f, layer.x1 + K.support() + kCell))], 0.0);
  // inside the oil (more than a support from the water and the air), deep in the water, and above the oil
  const int c = column(f, 2.0);
  for (double y = kSurface + K.support() + kCell; y < kSurface + h0 - K.support() - kCell; y += kCell)
    EXPECT_NEAR(f.at(c, row(f, y)), 1.0, 1e-12) << "y = " << y;
  for (double y = 0.2; y < kSurface - K.support() - kCell; y += 0.05) EXPECT_EQ(f.at(c, row(f, y)), 0.0) << "y = " << y;
  EXPECT_EQ(f.at(c, row(f, kSurface + h0 + K.support() + kCell)), 0.0);  // outside the fluid
  // the fraction crosses 1/2 at the oil-water interface, within a cell and dx/2
  double y_half = -1;
  for (int j = row(f, 0.5); j < f.ny; ++j)
    if (f.at(c, j) >= 0.5) {
      y_half = f.yc(j);
      break;
    }
  EXPECT_NEAR(y_half, kSurface, kCell + 0.5 * dx);
}

TEST_P(OilFieldsAt, ThickerHeadGivesItsThicknessAndNose) {
  const double dx = GetParam();
  const Kernel K = kernel_at(dx);
  // a head 0.32 m thick over 0.4 m from x = 1.0, then a layer 0.12 m thick to the face at x = 3.0
  const OilBox head{1.0, 1.4, kSurface, kSurface + 0.32}, tail{1.4, 3.0, kSurface, kSurface + 0.12};
  const double x_face = 3.0;
  const SlickMeasures m = measure_slick(field(designed(dx, {head, tail}), K), x_face, 0.0, dx, K.support());
  const double tol = kCell + dx;
  EXPECT_NEAR(m.head_x, 1.0, tol);
  EXPECT_NEAR(m.head_thickness, 0.32, tol);
  EXPECT_NEAR(m.length, x_face - 1.0, tol);
  EXPECT_NEAR(m.face_thickness, 0.12, tol);
  EXPECT_TRUE(m.head_resolved);  // 0.32 m >= 2h = 0.104 m (dx = 0.04) and 0.052 m (0.02)
  EXPECT_EQ(m.below_tip, 0.0);   // nothing below y = 0
  // the head found is the head, not the layer behind it: its thickness is well above 0.12 m
  EXPECT_GT(m.head_thickness, 0.25);
}

TEST_P(OilFieldsAt, OilBelowTipCountsABoxBelowADepth) {
  const double dx = GetParam();
  const Kernel K = kernel_at(dx);
  // a submerged box of oil 0.6 m x 0.24 m (0.144 m^2) from y = 0.48 to 0.72, under the water's surface
  const OilBox drop{1.0, 1.6, 0.48, 0.72};
  const OilField f = field(designed(dx, {drop}), K);
  EXPECT_NEAR(f.volume_below(0.75), 0.144, 0.05 * 0.144);
  EXPECT_NEAR(f.volume_below(0.6), 0.072, 0.05 * 0.072);  // the lower half
  EXPECT_EQ(f.volume_below(0.48 - K.support() - kCell), 0.0);
  // measure_slick reports it as oil_below_tip, with the tip at y = 0.75
  EXPECT_NEAR(measure_slick(f, 3.0, 0.75, dx, K.support()).below_tip, 0.144, 0.05 * 0.144);
}

INSTANTIATE_TEST_SUITE_P(Spacings, OilFieldsAt, ::testing::Values(0.04, 0.02));

// Through a flume case: a [[slick]] 0.1 m thick from x = 0.5 m to 1.5 m on the water, the boom's
// face at x = 1.85 m. 0.1 m is less than the kernel's support (2h = 0.13 m at dx = 0.05), so the
// head is flagged unresolved; the face, 0.35 m beyond the slick's end, has no oil within 2h.
TEST(OilFields, FlumeSlickMeasuresAndUnresolvedHead) {
  const Case c = parse_case(R"toml(
[case]
name = "fields"
[resolution]
dx = 0.05
)toml" + tu::kWaterAndLightOil + R"toml(
[time]
end = 1.0
[flume]
length = 3.0
depth = 0.6
wall_height = 1.0
[boom]
x0 = 2.0
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
[[slick]]
phase = "oil"
min = [0.5, 0.6]
max = [1.5, 0.7]
)toml",
                            "fields.toml");
  const Simulation sim(c);
  const SlickMeasures m = slick_measures(sim);
  const double tol = c.measure.cell + c.dx;
  EXPECT_NEAR(m.head_x, 0.5, tol);
  EXPECT_NEAR(m.length, 1.85 - 0.5, tol);
  EXPECT_NEAR(m.head_thickness, 0.1, tol);
  EXPECT_FALSE(m.head_resolved);
  EXPECT_EQ(m.face_thickness, 0.0);
  EXPECT_EQ(m.below_tip, 0.0);  // the tip is 0.2 m + the float's draft below the surface
}

TEST(OilFields, MeasureCellIsReadAndChecked) {
  const std::string base = R"toml(
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
[time]
end = 1.0
[[fluid]]
phase = "water"
min = [0.0, 0.0]
max = [1.0, 1.0]
)toml";
  EXPECT_EQ(parse_case(base, "m.toml").measure.cell, 0.01);
  EXPECT_EQ(parse_case(base + "[measure]\ncell = 0.02\n", "m.toml").measure.cell, 0.02);
  EXPECT_EQ(parse_case(base, "m.toml").failure.window, 1.0);
  EXPECT_EQ(parse_case(base + "[failure]\nwindow = 2.5\n", "m.toml").failure.window, 2.5);
  EXPECT_THROW(parse_case(base + "[measure]\ncell = 0\n", "m.toml"), std::exception);
  EXPECT_THROW(parse_case(base + "[failure]\nwindow = -1\n", "m.toml"), std::exception);
}

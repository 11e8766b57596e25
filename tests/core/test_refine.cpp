// Variable resolution (core/refine.hpp, docs/model.md §2.7): a split keeps mass and momentum, and
// the pair passes with each particle's own h give what the same lattice at uniform resolution
// gives, scaled (a 2-D kernel sum, the correction matrix and d rho/dt of a linear flow do not
// depend on the lattice's scale when h scales with it).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/passes.hpp"
#include "core/refine.hpp"
#include "core/system.hpp"
#include "core_util.hpp"

namespace boomsph {
namespace {

// The same 30 x 30 lattice at dx with h = 1.3 dx (uniform, A) and at dx / 2 with every particle's
// own h = 1.3 dx / 2 (variable resolution, the case's h still 1.3 dx; B), and each system's index
// of the particle with id k (the cell sort orders each its own way).
struct TwoLattices {
  std::unique_ptr<System> A, B;
  std::vector<std::size_t> ia, ib;
  void index() {
    ia.assign(A->P.size(), 0), ib.assign(B->P.size(), 0);
    for (std::size_t i = 0; i < A->P.size(); ++i) ia[static_cast<std::size_t>(A->P.id[i])] = i;
    for (std::size_t i = 0; i < B->P.size(); ++i) ib[static_cast<std::size_t>(B->P.id[i])] = i;
  }
};
TwoLattices two_lattices(double dx) {
  Model m = testing::water_model(dx);
  TwoLattices t;
  t.A = testing::make_system(m, testing::lattice(30, 30, dx, false), 0.5, 20.0);
  Particles fine = testing::lattice(30, 30, 0.5 * dx, false);
  fine.enable_variable_h(m.h());
  for (auto& h : fine.hs) h = 0.5 * m.h();
  m.refine_ratio = 2;
  t.B = testing::make_system(m, std::move(fine), 0.5, 20.0);
  return t;
}

TEST(Refine, SplitKeepsMassMomentumAndCentre) {
  Particles P;
  P.add(0.3, 0.7, 0.25, -0.5, 1003.0, 1003.0 * 0.02 * 0.02, 1, Kind::Fluid);
  P.add(0.9, 0.1, 0, 0, 1000.0, 0.4, 0, Kind::Fluid);
  P.enable_variable_h(0.026);
  const double m0 = P.mass[0], x0 = P.x[0], y0 = P.y[0];
  split_particle(P, 0, 0.02);
  ASSERT_EQ(P.size(), 5u);
  double m = 0, px = 0, py = 0, mx = 0, my = 0;
  for (std::size_t i : {0u, 2u, 3u, 4u}) {
    m += P.mass[i], px += P.mass[i] * P.vx[i], py += P.mass[i] * P.vy[i];
    mx += P.mass[i] * P.x[i], my += P.mass[i] * P.y[i];
    EXPECT_EQ(P.hs[i], 0.013);
    EXPECT_EQ(P.rho[i], 1003.0);
    EXPECT_EQ(P.phase[i], 1);
    EXPECT_NEAR(std::abs(P.x[i] - x0), 0.005, 1e-15);
    EXPECT_NEAR(std::abs(P.y[i] - y0), 0.005, 1e-15);
  }
  EXPECT_NEAR(m, m0, 1e-16 * m0);
  EXPECT_NEAR(px, 0.25 * m0, 1e-16);
  EXPECT_NEAR(py, -0.5 * m0, 1e-16);
  EXPECT_NEAR(mx / m, x0, 1e-15);
  EXPECT_NEAR(my / m, y0, 1e-15);
  EXPECT_EQ(P.hs[1], 0.026) << "the other particle keeps its h";
  EXPECT_EQ(P.mass[1], 0.4);
}

// The same 30 x 30 lattice with u = (0.7 x, -0.4 y) at dx and h = 1.3 dx (uniform), and at dx / 2
// with every particle's own h = 1.3 dx / 2 (variable resolution, the case's h still 1.3 dx): the
// kernel sums and the correction matrices are the same, d rho/dt too (the velocity gradient is).
TEST(Refine, PassesWithOwnSmoothingLengthsScaleWithTheLattice) {
  TwoLattices t = two_lattices(0.02);
  ASSERT_GT(t.A->model().free_surface_beta, 0.0) << "the kernel sum is computed";
  auto &A = t.A, &B = t.B;
  for (System* S : {A.get(), B.get()}) {
    for (std::size_t i = 0; i < S->P.size(); ++i) S->P.vx[i] = 0.7 * S->P.x[i], S->P.vy[i] = -0.4 * S->P.y[i];
    neighbour_search(*S);
    density_rates(*S);
  }
  t.index();
  const auto &ia = t.ia, &ib = t.ib;
  ASSERT_EQ(ia.size(), ib.size());
  for (std::size_t k = 0; k < ia.size(); ++k) {
    const std::size_t a = ia[k], b = ib[k];
    EXPECT_NEAR(B->P.wsum[b], A->P.wsum[a], 1e-12) << k;
    EXPECT_NEAR(B->P.cxx[b], A->P.cxx[a], 1e-10) << k;
    EXPECT_NEAR(B->P.cxy[b], A->P.cxy[a], 1e-10) << k;
    EXPECT_NEAR(B->P.drho[b], A->P.drho[a], 1e-9 * std::abs(A->P.drho[a]) + 1e-9) << k;
  }
}

// The force pass on the same two lattices at rest with the same density field rho(y) at matching
// particles (so the same pressures): the pressure gradient is twice as steep on the lattice of half
// the spacing, and so is every particle's pair acceleration.
TEST(Refine, ForcePassWithOwnSmoothingLengthsScalesWithTheLattice) {
  TwoLattices t = two_lattices(0.02);
  auto &A = t.A, &B = t.B;
  for (System* S : {A.get(), B.get()}) {
    const double scale = S == A.get() ? 1.0 : 2.0;  // y of the same particle is y_A / scale
    for (std::size_t i = 0; i < S->P.size(); ++i) S->P.rho[i] = 1000.0 + 2.0 * (0.6 - scale * S->P.y[i]);
    neighbour_search(*S);
    density_rates(*S);
    update_pressure(*S);
    compute_rates(*S);
  }
  t.index();
  const auto &ia = t.ia, &ib = t.ib;
  double amax = 0;
  for (std::size_t k = 0; k < ia.size(); ++k) amax = std::max(amax, std::abs(A->P.ay[ia[k]]));
  ASSERT_GT(amax, 1.0);
  for (std::size_t k = 0; k < ia.size(); ++k) {
    EXPECT_NEAR(B->P.ax[ib[k]], 2.0 * A->P.ax[ia[k]], 1e-9 * amax) << k;
    EXPECT_NEAR(B->P.ay[ib[k]], 2.0 * A->P.ay[ia[k]], 1e-9 * amax) << k;
  }
}

TEST(Refine, EdgeDistanceIsNegativeInsideAndEuclideanPastACorner) {
  const std::vector<RefineBox> boxes{{0.0, 0.0, 1.0, 1.0}, {3.0, 0.0, 4.0, 1.0}};
  EXPECT_DOUBLE_EQ(refine_edge_distance(boxes, 0.5, 0.9), -0.1);
  EXPECT_DOUBLE_EQ(refine_edge_distance(boxes, 1.2, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(refine_edge_distance(boxes, 1.3, 1.4), 0.5) << "past the corner (1, 1): a 0.3-0.4-0.5 triangle";
  EXPECT_DOUBLE_EQ(refine_edge_distance(boxes, 2.6, 0.5), 0.4) << "the nearer box's edge";
}

// A particle's role follows where it is: each particle below is placed on one side of one band
// of RoleBands::of(h, dx) (docs/model.md §2.7) and given the wrong role or the right one.
TEST(Refine, RolesFollowThePositionAndParticlesPastTheirLayerAreTakenOut) {
  const double dx = 0.02, h = 0.026;
  const RoleBands b = RoleBands::of(h, dx);
  const std::vector<RefineBox> box{{0.0, 0.0, 1.0, 1.0}};
  Particles P;
  auto add = [&](double x, double fine, double active) {
    P.add(x, 0.5, 0, 0, 1000.0, fine ? 0.1 : 0.4, 0, Kind::Fluid);
    P.hs.back() = fine ? 0.5 * h : h;
    P.active.back() = active;
  };
  P.enable_variable_h(h);
  add(0.99, true, 0.0);                     // 0: fine, passive, inside: turns active
  add(1.01, true, 1.0);                     // 1: fine, active, outside: turns passive
  add(1.0 + b.fine_drop - 1e-3, true, 0.0);  // 2: fine, passive, just inside its drop distance: stays
  add(1.0 + b.fine_drop + 1e-3, true, 0.0);  // 3: fine, past it: taken out
  add(1.01, false, 0.0);                    // 4: coarse, passive, outside: turns active
  add(0.99, false, 1.0);                    // 5: coarse, active, inside: turns passive
  add(1.0 - b.coarse_drop + 1e-3, false, 0.0);  // 6: coarse, passive, just short of its drop depth: stays
  add(1.0 - b.coarse_drop - 1e-3, false, 0.0);  // 7: coarse, deeper: taken out
  P.add(0.5, 0.5, 0, 0, 1000.0, 0.4, 0, Kind::Wall);  // 8: a wall particle inside: untouched
  ASSERT_EQ(P.hs.size(), P.size());
  std::vector<std::uint8_t> drop;
  const RoleChanges c = assign_roles(P, box, h, dx, drop);
  const std::vector<double> role{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::uint8_t> out{0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!out[i]) {
      EXPECT_EQ(P.active[i], role[i]) << "particle " << i;
    }
    EXPECT_EQ(drop[i], out[i]) << "particle " << i;
  }
  EXPECT_EQ(c.activated, 2);
  EXPECT_EQ(c.deactivated, 2);
  EXPECT_EQ(c.removed, 2);
  EXPECT_DOUBLE_EQ(c.removed_mass, 0.5);
  // a second call changes nothing but takes out the same two again (they are still there)
  const RoleChanges again = assign_roles(P, box, h, dx, drop);
  EXPECT_EQ(again.activated + again.deactivated, 0);
  EXPECT_EQ(again.removed, 2);
}

// The coupling's density diffusion (couple_diffusion) is the delta-SPH term of the pair pass,
// restricted to an active particle's passive neighbours of its spacing, at their own h: on the
// lattice of half the spacing at rest, the left half active at 1000 kg/m^3 and the right half
// passive at 1002 (so the only density differences are across the edge), d rho/dt with
// refine_diffusion = 0.1 and no delta-SPH equals d rho/dt with delta_sph = 0.1 and no coupling
// term, particle by particle; it is positive within a support of the edge (density flows from
// the denser passive side) and zero beyond, and the passive particles' rates stay zero.
TEST(Refine, CouplingDiffusionIsTheDeltaTermOfThePassiveNeighbours) {
  const double dx = 0.02;
  Model m = testing::water_model(dx);
  m.refine_ratio = 2;
  auto build = [&](double delta_sph, double refine_diffusion) {
    Model mm = m;
    mm.delta_sph = delta_sph;
    mm.refine_diffusion = refine_diffusion;
    Particles fine = testing::lattice(30, 30, 0.5 * dx, false);
    fine.enable_variable_h(m.h());
    for (std::size_t i = 0; i < fine.size(); ++i) {
      fine.hs[i] = 0.5 * m.h();
      const bool passive = fine.x[i] > 0.15;
      fine.active[i] = passive ? 0.0 : 1.0;
      fine.rho[i] = passive ? 1002.0 : 1000.0;
    }
    auto S = testing::make_system(mm, std::move(fine), 0.5, 20.0);
    neighbour_search(*S);
    density_rates(*S);
    std::vector<double> out(S->P.size());
    for (std::size_t i = 0; i < S->P.size(); ++i) out[static_cast<std::size_t>(S->P.id[i])] = S->P.drho[i];
    std::vector<double> x(S->P.size());
    for (std::size_t i = 0; i < S->P.size(); ++i) x[static_cast<std::size_t>(S->P.id[i])] = S->P.x[i];
    return std::make_pair(out, x);
  };
  const auto [pair_term, x] = build(0.1, 0.0);
  const auto [coupling, x2] = build(0.0, 0.1);
  const auto [none, x3] = build(0.0, 0.0);
  const double h = 0.5 * m.h();
  double largest = 0;
  int near = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(none[k], 0.0) << "at rest with neither term, particle " << k;
    if (x[k] > 0.15) {
      EXPECT_EQ(coupling[k], 0.0) << "a passive particle's rate, particle " << k;
      continue;
    }
    EXPECT_NEAR(coupling[k], pair_term[k], 1e-12 * std::abs(pair_term[k]) + 1e-15) << k;
    if (0.15 - x[k] < 2 * h - 0.25 * dx) {
      EXPECT_GT(coupling[k], 0.0) << "within a support of the passive side, particle " << k;
      ++near;
    }
    if (0.15 - x[k] > 2 * h) {
      EXPECT_EQ(coupling[k], 0.0) << "beyond a support, particle " << k;
    }
    largest = std::max(largest, coupling[k]);
  }
  EXPECT_GT(near, 30);
  EXPECT_GT(largest, 1.0) << "kg/m^3/s";
}

}  // namespace
}  // namespace boomsph

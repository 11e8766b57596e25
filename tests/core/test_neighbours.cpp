// The cell grid and the neighbour list against a brute-force search: random and lattice
// particles, walls among them, with and without a periodic x.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "core/grid.hpp"
#include "core/neighbours.hpp"
#include "core/particles.hpp"

namespace boomsph {
namespace {

Particles random_particles(std::size_t n, double w, double h, unsigned seed, double wall_fraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, w), uy(0.0, h), u01(0.0, 1.0);
  Particles P;
  for (std::size_t i = 0; i < n; ++i) {
    const bool wall = u01(rng) < wall_fraction;
    P.add(ux(rng), uy(rng), 0, 0, 1000, 1, wall ? -1 : 0, wall ? Kind::Wall : Kind::Fluid);
  }
  for (std::size_t i = 0; i < P.size(); ++i) P.id[i] = static_cast<std::int32_t>(i);
  return P;
}

// The lists hold exactly the pairs a brute-force search finds within the radius (minimum image
// when periodic): every fluid-fluid pair once, under the particle in the lower column (the
// column after it is the other's), or, in one column, the lower index; for each fluid particle
// all its solid neighbours; nothing for a solid particle; never a particle itself.
void expect_list_is_brute_force(const CellGrid& g, const Particles& P, const NeighbourList& nl, double radius) {
  ASSERT_EQ(nl.size(), P.size());
  const double r2 = radius * radius;
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;  // (under, other)
  for (std::size_t a = 0; a < P.size(); ++a) {
    if (!P.is_fluid(a)) {
      EXPECT_EQ(nl.end(a), nl.begin(a)) << "a solid particle's list";
      continue;
    }
    for (const std::uint32_t* j = nl.begin(a); j != nl.split(a); ++j) {
      ASSERT_TRUE(P.is_fluid(*j));
      ASSERT_TRUE(listed.insert({static_cast<std::uint32_t>(a), *j}).second) << "listed twice";
    }
    std::set<std::uint32_t> solids;
    for (const std::uint32_t* j = nl.split(a); j != nl.end(a); ++j) {
      ASSERT_FALSE(P.is_fluid(*j));
      solids.insert(*j);
    }
    std::set<std::uint32_t> want;
    for (std::size_t b = 0; b < P.size(); ++b) {
      if (P.is_fluid(b)) continue;
      const double dx = g.dx_image(P.x[a] - P.x[b]), dy = P.y[a] - P.y[b];
      if (dx * dx + dy * dy < r2) want.insert(static_cast<std::uint32_t>(b));
    }
    EXPECT_EQ(solids, want) << "solid neighbours of " << a;
  }
  std::size_t pairs = 0;
  for (std::size_t a = 0; a < P.size(); ++a)
    for (std::size_t b = a + 1; b < P.size(); ++b) {
      if (!P.is_fluid(a) || !P.is_fluid(b)) continue;
      const double dx = g.dx_image(P.x[a] - P.x[b]), dy = P.y[a] - P.y[b];
      if (dx * dx + dy * dy >= r2) continue;
      ++pairs;
      const int ca = g.column_of_cell(g.cell_of[a]), cb = g.column_of_cell(g.cell_of[b]);
      // under a when b is in a's column (b has the higher index) or in the column after a's
      const bool under_a = ca == cb || g.next_column(ca) == cb;
      const auto key = under_a ? std::pair{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)}
                               : std::pair{static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(a)};
      EXPECT_EQ(listed.count(key), 1u) << "pair " << a << ", " << b << " (columns " << ca << ", " << cb << ")";
    }
  EXPECT_EQ(listed.size(), pairs) << "a listed pair beyond the radius";
  EXPECT_GT(pairs, P.size());  // the test saw pairs
}

TEST(CellGrid, SortsByCellAndFindsEveryNeighbour) {
  for (bool periodic : {false, true}) {
    Particles P = random_particles(3000, 2.0, 1.0, periodic ? 7u : 3u, 0.2);
    const double support = 0.06;
    CellGrid g;
    g.init(0.0, 0.0, 2.0, 1.0, support, periodic);
    std::vector<std::uint32_t> order;
    ASSERT_EQ(g.build(P, order), -1);
    // sorted: cell indices do not decrease, and cell_start brackets each cell's particles
    for (std::size_t i = 1; i < P.size(); ++i) ASSERT_LE(g.cell_of[i - 1], g.cell_of[i]);
    for (std::size_t i = 0; i < P.size(); ++i) {
      ASSERT_EQ(g.cell_of[i], static_cast<std::uint32_t>(g.cell_index(P.x[i], P.y[i])));
      ASSERT_GE(i, g.cell_start[g.cell_of[i]]);
      ASSERT_LT(i, g.cell_start[g.cell_of[i] + 1]);
    }
    EXPECT_TRUE(g.index_sorted(P.x, P.y));
    NeighbourList nl;
    nl.build(g, P, P.x.data(), P.y.data(), g.cell);
    expect_list_is_brute_force(g, P, nl, g.cell);
    // a smaller radius than the cell is honoured too
    nl.build(g, P, P.x.data(), P.y.data(), 0.7 * g.cell);
    expect_list_is_brute_force(g, P, nl, 0.7 * g.cell);
  }
}

TEST(CellGrid, LatticeNeighboursAcrossThePeriodicSeam) {
  // a lattice filling a periodic strip: every particle has the same number of neighbours,
  // including those at the seam x = 0 / x = L
  const double dx = 0.1, L = 2.0;
  Particles P;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 20; ++i) P.add((i + 0.5) * dx, (j + 0.5) * dx + 1.0, 0, 0, 1000, 1, 0, Kind::Fluid);
  CellGrid g;
  g.init(0.0, 0.0, L, 2.0, 0.25, true);
  std::vector<std::uint32_t> order;
  ASSERT_EQ(g.build(P, order), -1);
  NeighbourList nl;
  nl.build(g, P, P.x.data(), P.y.data(), 0.15);
  expect_list_is_brute_force(g, P, nl, 0.15);
  // in the middle row (j = 2) each particle has 4 lattice and 4 diagonal neighbours, each pair
  // listed under it or under the other, at the seam as everywhere
  std::vector<int> seen(P.size(), 0);
  for (std::size_t a = 0; a < P.size(); ++a)
    for (const std::uint32_t* j = nl.begin(a); j != nl.split(a); ++j) ++seen[a], ++seen[*j];
  for (std::size_t a = 0; a < P.size(); ++a)
    if (std::abs(P.y[a] - 1.25) < 1e-9) {
      EXPECT_EQ(seen[a], 8) << "x = " << P.x[a];
    }
}

TEST(CellGrid, NamesAParticleOutsideTheDomainAndLeavesTheOrder) {
  Particles P = random_particles(50, 1.0, 1.0, 11u, 0.0);
  P.x[17] = 5.0;  // outside
  const std::vector<double> x_before = P.x;
  CellGrid g;
  g.init(0.0, 0.0, 1.0, 1.0, 0.1, false);
  std::vector<std::uint32_t> order;
  EXPECT_EQ(g.build(P, order), 17);
  EXPECT_EQ(P.x, x_before);  // nothing was reordered
  EXPECT_EQ(g.cell_index(-0.1, 0.5), -1);
  EXPECT_EQ(g.cell_index(0.5, std::nan("")), -1);
}

TEST(CellGrid, IndexSortedRefusesParticlesOutOfCellOrder) {
  Particles P = random_particles(200, 1.0, 1.0, 5u, 0.0);
  CellGrid g;
  g.init(0.0, 0.0, 1.0, 1.0, 0.1, false);
  std::vector<std::uint32_t> order;
  ASSERT_EQ(g.build(P, order), -1);
  ASSERT_TRUE(g.index_sorted(P.x, P.y));
  // swap the first and the last particle: no longer in cell order
  std::swap(P.x.front(), P.x.back());
  std::swap(P.y.front(), P.y.back());
  EXPECT_FALSE(g.index_sorted(P.x, P.y));
}

TEST(NeighbourList, SameListWithAnyNumberOfThreads) {
  Particles P = random_particles(5000, 2.0, 1.0, 13u, 0.1);
  CellGrid g;
  g.init(0.0, 0.0, 2.0, 1.0, 0.05, false);
  std::vector<std::uint32_t> order;
  ASSERT_EQ(g.build(P, order), -1);
  auto flat = [&](int threads) {
    omp_set_num_threads(threads);
    NeighbourList nl;
    nl.build(g, P, P.x.data(), P.y.data(), g.cell);
    std::vector<std::uint32_t> v;
    for (std::size_t a = 0; a < P.size(); ++a) {
      v.push_back(static_cast<std::uint32_t>(nl.split(a) - nl.begin(a)));
      v.insert(v.end(), nl.begin(a), nl.end(a));
    }
    return v;
  };
  const auto one = flat(1), two = flat(2), three = flat(3);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
}

}  // namespace
}  // namespace boomsph

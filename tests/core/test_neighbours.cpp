// The cell grid and the neighbour list against a brute-force search: random and lattice
// particles, walls among them, with and without a periodic x; and the point grid (points near a
// point, over points left in place) against one.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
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

// The strips follow the particles: a block of particles in the first quarter of a long domain
// (as a dam break's column) is cut into strips of about equal counts, each at least one column,
// where strips of equal width would leave three quarters of them empty; the strips cover the
// columns in order; a periodic grid has a multiple of 3 of them; and index_sorted cuts the same.
TEST(CellGrid, StripsHoldAboutEqualParticleCounts) {
  for (bool periodic : {false, true}) {
    Particles P = random_particles(20000, 1.0, 1.0, 21u, 0.0);
    for (std::size_t i = 0; i < 500; ++i) P.add(1.0 + 3.0 * (i + 0.5) / 500.0, 0.01, 0, 0, 1000, 1, -1, Kind::Wall);
    CellGrid g;
    g.init(0.0, 0.0, 4.0, 1.0, 0.02, periodic);  // 200 columns, 50 of them holding the block
    std::vector<std::uint32_t> order;
    ASSERT_EQ(g.build(P, order), -1);
    const int ns = g.strips();
    ASSERT_GE(ns, CellGrid::kStripsTarget * 2 / 3) << (periodic ? "periodic" : "walled");
    ASSERT_LE(ns, CellGrid::kStripsTarget);
    if (periodic) {
      EXPECT_EQ(ns % 3, 0);
    }
    EXPECT_EQ(g.strip_column.front(), 0);
    EXPECT_EQ(g.strip_column.back(), g.ncx);
    std::uint32_t most = 0;
    for (int s = 0; s < ns; ++s) {
      EXPECT_GT(g.strip_column[static_cast<std::size_t>(s) + 1], g.strip_column[static_cast<std::size_t>(s)]);
      most = std::max(most, g.strip_end(s) - g.strip_begin(s));
    }
    EXPECT_EQ(g.strip_end(ns - 1), P.size());
    // a column holds about 400 particles; no strip more than the mean share plus two columns
    EXPECT_LT(most, P.size() / static_cast<std::uint32_t>(ns) + 800u) << (periodic ? "periodic" : "walled");
    const std::vector<int> cut = g.strip_column;
    ASSERT_TRUE(g.index_sorted(P.x, P.y));
    EXPECT_EQ(g.strip_column, cut);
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

TEST(CountingSort, IsAStableSortByKey) {
  std::mt19937 rng(21u);
  std::uniform_int_distribution<std::uint32_t> key(0, 9);
  std::vector<std::uint32_t> keys(500);
  for (auto& k : keys) k = key(rng);
  std::vector<std::uint32_t> start, order;
  counting_sort(keys, 12, start, order);
  std::vector<std::uint32_t> want(keys.size());
  for (std::size_t i = 0; i < want.size(); ++i) want[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(want.begin(), want.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  EXPECT_EQ(order, want);
  ASSERT_EQ(start.size(), 13u);
  for (std::uint32_t k = 0; k < 12; ++k)
    for (std::uint32_t p = start[k]; p < start[k + 1]; ++p) EXPECT_EQ(keys[order[p]], k);
  EXPECT_EQ(start[10], keys.size());  // keys 10 and 11 hold nothing
  EXPECT_EQ(start[12], keys.size());
}

// The points a PointGrid query visits, in its order, and what brute force finds: every marked
// point within the radius.
std::vector<std::uint32_t> within(const PointGrid& g, double px, double py, double radius) {
  std::vector<std::uint32_t> v;
  g.for_each_within(px, py, radius, [&](std::uint32_t i, double r2) {
    EXPECT_GE(r2, 0.0);
    v.push_back(i);
  });
  return v;
}
std::set<std::uint32_t> brute_within(const std::vector<double>& x, const std::vector<double>& y,
                                     const std::vector<std::uint8_t>& use, double px, double py, double radius) {
  std::set<std::uint32_t> s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double rx = px - x[i], ry = py - y[i];
    if ((use.empty() || use[i]) && rx * rx + ry * ry < radius * radius) s.insert(static_cast<std::uint32_t>(i));
  }
  return s;
}

TEST(PointGrid, FindsThePointsABruteForceSearchFinds) {
  std::mt19937 rng(17u);
  std::uniform_real_distribution<double> ux(-1.0, 3.0), uy(0.5, 1.5), u01(0.0, 1.0);
  std::vector<double> x(4000), y(4000);
  std::vector<std::uint8_t> use(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = ux(rng), y[i] = uy(rng), use[i] = u01(rng) < 0.7;
  const double cell = 0.05;
  for (const bool all : {false, true}) {
    const std::vector<std::uint8_t> mask = all ? std::vector<std::uint8_t>{} : use;
    const std::vector<std::uint8_t> mask_full = all ? std::vector<std::uint8_t>(x.size(), 1) : use;
    const PointGrid g(x, y, cell, mask);
    const PointGrid coarse(x, y, cell, mask, 500);  // far fewer cells than the box needs at 0.05
    ASSERT_FALSE(g.empty());
    EXPECT_EQ(g.cell(), cell);
    EXPECT_GT(coarse.cell(), cell);
    std::size_t found = 0;
    // the points themselves, random points in and around the box, and points beyond it
    std::vector<std::pair<double, double>> queries;
    for (std::size_t i = 0; i < x.size(); i += 7) queries.emplace_back(x[i], y[i]);
    for (int k = 0; k < 400; ++k) queries.emplace_back(ux(rng) * 1.2 - 0.3, uy(rng) * 1.4 - 0.4);
    for (const auto& q : std::vector<std::pair<double, double>>{{-1.04, 1.0}, {3.04, 0.47}, {-50, 1}, {50, 1}, {1, -1e9}, {1, 1e9}})
      queries.push_back(q);
    for (const auto& [px, py] : queries)
      for (const double radius : {cell, 0.6 * cell}) {
        const auto got = within(g, px, py, radius);
        const std::set<std::uint32_t> got_set(got.begin(), got.end());
        ASSERT_EQ(got_set.size(), got.size()) << "a point visited twice";
        ASSERT_EQ(got_set, brute_within(x, y, mask_full, px, py, radius)) << "at (" << px << ", " << py << ")";
        const auto got_coarse = within(coarse, px, py, radius);
        ASSERT_EQ(std::set<std::uint32_t>(got_coarse.begin(), got_coarse.end()), got_set);
        // the order: rows of cells bottom to top, a row left to right, a cell by index
        auto key = [&](std::uint32_t i) {
          return std::tuple{std::floor((y[i] - g.y0()) / g.cell()), std::floor((x[i] - g.x0()) / g.cell()), i};
        };
        for (std::size_t k = 1; k < got.size(); ++k) ASSERT_LT(key(got[k - 1]), key(got[k]));
        found += got.size();
      }
    EXPECT_GT(found, queries.size());  // the queries found points
    // the corner and the top: a cell below and left of the lowest point, the highest point
    double xa = 1e300, ya = 1e300, yb = -1e300;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (mask_full[i]) xa = std::min(xa, x[i]), ya = std::min(ya, y[i]), yb = std::max(yb, y[i]);
    EXPECT_EQ(g.x0(), xa - cell);
    EXPECT_EQ(g.y0(), ya - cell);
    EXPECT_EQ(g.y_top(), yb);
  }
}

TEST(PointGrid, CandidatesAreThe3x3BlockOfCells) {
  // points on a lattice of spacing 0.1 in cells of 0.25: around a point, the candidates are the
  // points of the 3x3 block of cells, a superset of those within 0.25
  std::vector<double> x, y;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) x.push_back(0.05 + 0.1 * i), y.push_back(0.05 + 0.1 * j);
  const PointGrid g(x, y, 0.25);
  std::set<std::uint32_t> cand;
  g.for_each_candidate(1.0, 1.0, [&](std::uint32_t i) { cand.insert(i); });
  const auto near = brute_within(x, y, {}, 1.0, 1.0, 0.25);
  EXPECT_TRUE(std::includes(cand.begin(), cand.end(), near.begin(), near.end()));
  EXPECT_GT(cand.size(), near.size());
  for (std::uint32_t i : cand) {
    EXPECT_LT(std::abs(x[i] - 1.0), 3 * 0.25);
    EXPECT_LT(std::abs(y[i] - 1.0), 3 * 0.25);
  }
}

TEST(PointGrid, NoPointsAndPointsThatAreNotNumbers) {
  const std::vector<double> x{0.1, 0.2}, y{0.3, 0.4};
  const PointGrid none(x, y, 0.1, {0, 0});
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(within(none, 0.1, 0.3, 0.1).empty());
  const PointGrid g(x, y, 0.1);
  EXPECT_EQ(within(g, 0.1, 0.3, 0.1), (std::vector<std::uint32_t>{0}));
  EXPECT_TRUE(within(g, std::nan(""), 0.3, 0.1).empty());
  EXPECT_TRUE(within(g, 0.1, std::numeric_limits<double>::infinity(), 0.1).empty());
  const std::vector<double> bad{0.1, std::nan("")};
  EXPECT_THROW(PointGrid(bad, y, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(PointGrid(bad, y, 0.1, {1, 0}));  // the point left out is not looked at
  EXPECT_THROW(PointGrid(x, y, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace boomsph

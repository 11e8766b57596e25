#pragma once
// Verlet neighbour list of half pairs, built from the cell grid and kept while no particle has
// moved more than half the skin. Each fluid-fluid pair is listed once, with the particle it is
// listed under: the one in the lower column, in one column the lower index (grid.hpp); a pass
// computes the pair once and applies it to both. Then, for each fluid particle, all its wall
// and body neighbours (a fluid-solid pair is listed once, under the fluid particle). A solid
// particle's list is empty. Radius: the cell size, i.e. the kernel support plus a skin.
//
// The list is kept per block of particles: each block is filled by one thread, in particle
// order, so its content does not depend on the number of threads.
#include <cstdint>
#include <vector>

#include "core/grid.hpp"
#include "core/particles.hpp"

namespace boomsph {

class NeighbourList {
public:
  static constexpr std::size_t kBlock = 512;

  /// Rebuild for the cell-sorted particles at positions (x, y) (the grid's); `radius` no
  /// larger than the grid's cell.
  void build(const CellGrid& g, const Particles& P, const double* x, const double* y, double radius);
  std::size_t size() const { return start_.size(); }

  /// Neighbours of fluid particle a: its half of the fluid pairs in [begin(a), split(a)), all its
  /// solid neighbours in [split(a), end(a)).
  const std::uint32_t* begin(std::size_t a) const { return blocks_[a / kBlock].data() + start_[a]; }
  const std::uint32_t* split(std::size_t a) const { return blocks_[a / kBlock].data() + mid_[a]; }
  const std::uint32_t* end(std::size_t a) const {
    const std::size_t k = a / kBlock;
    return blocks_[k].data() + ((a + 1) % kBlock == 0 || a + 1 == start_.size() ? blocks_[k].size() : start_[a + 1]);
  }

  std::size_t entries() const;
  std::size_t bytes() const;

private:
  std::vector<std::vector<std::uint32_t>> blocks_;
  std::vector<std::uint32_t> start_, mid_;  // offsets in the block; a particle's list ends where the next one's starts
};

}  // namespace boomsph

#pragma once
// Verlet neighbour list built from the cell grid once per step. For a fluid particle the list
// holds its fluid neighbours first, then its wall and body neighbours; for a solid particle
// only its fluid neighbours. The particle itself is not listed. Radius: the cell size, i.e.
// the kernel support plus a skin for the motion of half a step, so that one list serves the
// density pass (at the half step) and the force pass (at the end of the step).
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

  /// Neighbours of particle a: fluid ones in [begin(a), split(a)), solid ones in [split(a), end(a)).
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

#pragma once
// Cell-linked-list neighbour search. Particles are sorted by cell (counting sort, stable),
// so that the particles of one cell, and of a row of cells, are contiguous in memory.
#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace boomsph {

struct CellGrid {
  double xmin = 0, ymin = 0, xmax = 1, ymax = 1;
  double cell = 1;     // cell size in x and y (>= kernel support)
  double cell_x = 1;   // cell width in x (adjusted so periodic length is a whole number of cells)
  int ncx = 1, ncy = 1;
  bool periodic_x = false;
  double period = 0;   // xmax - xmin when periodic
  std::vector<std::uint32_t> cell_start;  // size ncx*ncy+1
  std::vector<std::uint32_t> cell_of;     // cell index of each particle (after sort)

  /// Set up the grid for a domain box and a kernel support radius.
  void init(double xmin_, double ymin_, double xmax_, double ymax_, double support, bool periodic);

  /// Index of the cell holding (x,y), or -1 if outside the domain.
  long cell_index(double x, double y) const;

  /// Sort particles by cell and fill cell_start. Returns the index of a particle that lies
  /// outside the domain, or -1 if all are inside (then nothing is reordered).
  long build(Particles& P, std::vector<std::uint32_t>& order_scratch);

  /// Fill cell_of and cell_start for particles at (x, y) that are already in cell order,
  /// without moving them (used on resume). Returns false if they are not in cell order or
  /// one lies outside the domain.
  bool index_sorted(const std::vector<double>& x, const std::vector<double>& y);

  /// The (up to 3) x cell indices neighbouring cx, taking periodicity into account.
  int neighbour_columns(int cx, int out[3]) const;

  /// Minimum-image x displacement.
  double dx_image(double d) const {
    if (periodic_x) {
      if (d > 0.5 * period) d -= period;
      else if (d < -0.5 * period) d += period;
    }
    return d;
  }
};

/// Call f(j) for every particle j in the 3x3 block of cells around particle i's cell
/// (including i itself). The caller checks the distance.
template <class F>
inline void for_each_candidate(const CellGrid& g, std::uint32_t cell, F&& f) {
  const int cx = static_cast<int>(cell % static_cast<std::uint32_t>(g.ncx));
  const int cy = static_cast<int>(cell / static_cast<std::uint32_t>(g.ncx));
  int cols[3];
  const int nc = g.neighbour_columns(cx, cols);
  const int y0 = cy > 0 ? cy - 1 : 0;
  const int y1 = cy < g.ncy - 1 ? cy + 1 : g.ncy - 1;
  for (int yy = y0; yy <= y1; ++yy) {
    const std::uint32_t row = static_cast<std::uint32_t>(yy) * static_cast<std::uint32_t>(g.ncx);
    if (nc == 3 && cols[0] + 1 == cols[1] && cols[1] + 1 == cols[2]) {
      // contiguous run of three cells: one loop
      const std::uint32_t b = g.cell_start[row + cols[0]], e = g.cell_start[row + cols[2] + 1];
      for (std::uint32_t j = b; j < e; ++j) f(j);
    } else {
      for (int k = 0; k < nc; ++k) {
        const std::uint32_t c = row + static_cast<std::uint32_t>(cols[k]);
        const std::uint32_t b = g.cell_start[c], e = g.cell_start[c + 1];
        for (std::uint32_t j = b; j < e; ++j) f(j);
      }
    }
  }
}

}  // namespace boomsph

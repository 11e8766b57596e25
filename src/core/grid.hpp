#pragma once
// Cell-linked-list neighbour search. Particles are sorted by cell (counting sort, stable), the
// cells numbered column by column (cell = cx * ncy + cy), so that the particles of one cell, of a
// column of cells and of a strip of columns are contiguous in memory.
//
// The columns are grouped into strips (a fixed number for a grid, whatever the thread count).
// A pair pass visits each pair once, from the particle in the lower column (or, in one column,
// the lower cell; in one cell, the lower index), so a strip's pairs write into that strip and the
// next one; the fluid's pairs with walls reach one column either way. Strips s and s + 3 never
// share a particle that either writes, so the pair passes run the strips in three rounds
// (s mod 3 = 0, 1, 2), the strips of a round in parallel. The result is the same with any number
// of threads. Strips are also the unit a domain split along the flume would cut at.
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
  std::vector<int> strip_column;          // first column of each strip, and ncx at the end

  /// Set up the grid for a domain box and a kernel support radius.
  void init(double xmin_, double ymin_, double xmax_, double ymax_, double support, bool periodic);

  /// Index of the cell holding (x,y), or -1 if outside the domain.
  long cell_index(double x, double y) const;
  int column_of_cell(std::uint32_t c) const { return static_cast<int>(c / static_cast<std::uint32_t>(ncy)); }
  int row_of_cell(std::uint32_t c) const { return static_cast<int>(c % static_cast<std::uint32_t>(ncy)); }

  /// Sort particles by cell and fill cell_start. Returns the index of a particle that lies
  /// outside the domain, or -1 if all are inside (then nothing is reordered).
  long build(Particles& P, std::vector<std::uint32_t>& order_scratch);

  /// Fill cell_of and cell_start for particles at (x, y) that are already in cell order,
  /// without moving them (used on resume). Returns false if they are not in cell order or
  /// one lies outside the domain.
  bool index_sorted(const std::vector<double>& x, const std::vector<double>& y);

  /// The (up to 3) x cell indices neighbouring cx, taking periodicity into account.
  int neighbour_columns(int cx, int out[3]) const;
  /// The column after cx (cx + 1, wrapping when periodic), or -1 at the right end.
  int next_column(int cx) const { return cx + 1 < ncx ? cx + 1 : periodic_x ? 0 : -1; }

  /// Strips: their number and the particle range of strip s (valid after build/index_sorted).
  int strips() const { return static_cast<int>(strip_column.size()) - 1; }
  std::uint32_t strip_begin(int s) const {
    return cell_start[static_cast<std::size_t>(strip_column[static_cast<std::size_t>(s)]) * static_cast<std::size_t>(ncy)];
  }
  std::uint32_t strip_end(int s) const { return strip_begin(s + 1); }

  /// Minimum-image x displacement.
  double dx_image(double d) const {
    if (periodic_x) {
      if (d > 0.5 * period) d -= period;
      else if (d < -0.5 * period) d += period;
    }
    return d;
  }
};

/// Call f(j) for every particle j in the 3x3 block of cells around `cell` (including its own
/// particles). The caller checks the distance.
template <class F>
inline void for_each_candidate(const CellGrid& g, std::uint32_t cell, F&& f) {
  const int cx = g.column_of_cell(cell), cy = g.row_of_cell(cell);
  int cols[3];
  const int nc = g.neighbour_columns(cx, cols);
  const int y0 = cy > 0 ? cy - 1 : 0;
  const int y1 = cy < g.ncy - 1 ? cy + 1 : g.ncy - 1;
  for (int k = 0; k < nc; ++k) {
    // rows y0..y1 of one column are contiguous
    const std::uint32_t base = static_cast<std::uint32_t>(cols[k]) * static_cast<std::uint32_t>(g.ncy);
    const std::uint32_t b = g.cell_start[base + static_cast<std::uint32_t>(y0)];
    const std::uint32_t e = g.cell_start[base + static_cast<std::uint32_t>(y1) + 1];
    for (std::uint32_t j = b; j < e; ++j) f(j);
  }
}

}  // namespace boomsph

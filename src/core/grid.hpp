#pragma once
// Cell-linked-list neighbour search. Particles are sorted by cell (counting sort, stable), the
// cells numbered column by column (cell = cx * ncy + cy), so that the particles of one cell, of a
// column of cells and of a strip of columns are contiguous in memory.
//
// The columns are grouped into strips of about equal particle counts, cut afresh at each sort from
// the particles' positions alone (so the same whatever the thread count; balance_strips).
// A pair pass visits each pair once, from the particle in the lower column (or, in one column,
// the lower cell; in one cell, the lower index), so a strip's pairs write into that strip and the
// next one; the fluid's pairs with walls reach one column either way. Strips s and s + 3 never
// share a particle that either writes, so the pair passes run the strips in three rounds
// (s mod 3 = 0, 1, 2), the strips of a round in parallel. The result is the same with any number
// of threads. Strips are also the unit a domain split along the flume would cut at.
#include <algorithm>
#include <cmath>
#include <cstddef>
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

  /// Cut the columns into strips of about equal particle counts (kStripsTarget of them, each at
  /// least one column), from cell_start: called by build and index_sorted, so the strips follow
  /// the particles and depend on their positions alone, not on the thread count.
  void balance_strips();
  // 48: a round of 16 strips to share between threads (the dam break ran 7% faster on two threads
  // than with strips of equal width; 96 gave no more)
  static constexpr int kStripsTarget = 48;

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

/// Stable counting sort of `keys` (each < ncells): fills start (size ncells + 1; the entries of
/// key k are order[start[k]] .. order[start[k+1] - 1]) and order (the indices 0..keys.size()-1,
/// by key, in index order within a key). CellGrid::build and PointGrid::build use it.
void counting_sort(const std::vector<std::uint32_t>& keys, std::size_t ncells, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& order);

/// Points near a point, for the searches beside the system's grid (the oil account, gauges,
/// placing particles): some of the points (x[i], y[i]) indexed, without moving them, into square
/// cells of side `cell()` over their bounding box with a margin of one cell, the cells numbered row
/// by row (cell = cy * nx + cx). A query visits the rows of its 3x3 block of cells bottom to top,
/// a row left to right, a cell's points by index: a fixed order, so sums over the points found
/// are the same bits whatever else changes. x and y must outlive the grid and stay unchanged.
class PointGrid {
public:
  PointGrid() = default;
  /// Index the points i with use[i] != 0 (every point when use is empty) into cells of side
  /// `cell` (> 0). With max_cells > 0, the cells grow where the bounding box would need more than
  /// max_cells of them (sparse points): the queries find the same points, in another order.
  PointGrid(const std::vector<double>& x, const std::vector<double>& y, double cell,
            const std::vector<std::uint8_t>& use = {}, std::size_t max_cells = 0);

  /// The cap on cells the searches beside the system's grid use for n indexed points: four cells a
  /// point, and a million at least (a few MB), so that a few points spread over a long flume do not
  /// make a grid of its whole area.
  static std::size_t cell_cap(std::size_t n) { return 4 * n + (std::size_t{1} << 20); }

  bool empty() const { return idx_.empty(); }
  double cell() const { return cell_; }
  /// The lower left corner of the cells (one cell below and left of the lowest point) and the
  /// highest point's y; meaningless when empty.
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double y_top() const { return ytop_; }

  /// Call f(i) for every indexed point in the 3x3 block of cells around (px, py), in the order
  /// above: every point within cell() of (px, py) among others; the caller checks the distance.
  template <class F> void for_each_candidate(double px, double py, F&& f) const {
    if (idx_.empty() || !std::isfinite(px) || !std::isfinite(py)) return;
    const double fx = std::floor((px - x0_) / cell_), fy = std::floor((py - y0_) / cell_);
    // a point beyond the cells (by more than one) has nothing near it
    if (fx < -1.0 || fy < -1.0 || fx > static_cast<double>(nx_) || fy > static_cast<double>(ny_)) return;
    const long cx = static_cast<long>(fx), cy = static_cast<long>(fy);
    for (long yy = std::max(0L, cy - 1); yy <= std::min(ny_ - 1, cy + 1); ++yy)
      for (long xx = std::max(0L, cx - 1); xx <= std::min(nx_ - 1, cx + 1); ++xx) {
        const std::size_t c = static_cast<std::size_t>(yy * nx_ + xx);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(idx_[k]);
      }
  }
  /// Call f(i, r2) for every indexed point with r2 = (px - x[i])^2 + (py - y[i])^2 < radius^2,
  /// in the order above; radius <= cell().
  template <class F> void for_each_within(double px, double py, double radius, F&& f) const {
    const double r2max = radius * radius;
    for_each_candidate(px, py, [&](std::uint32_t i) {
      const double rx = px - (*x_)[i], ry = py - (*y_)[i];
      const double r2 = rx * rx + ry * ry;
      if (r2 < r2max) f(i, r2);
    });
  }

private:
  const std::vector<double>* x_ = nullptr;
  const std::vector<double>* y_ = nullptr;
  double x0_ = 0, y0_ = 0, ytop_ = 0, cell_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, idx_;
};

}  // namespace boomsph

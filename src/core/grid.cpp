#include "core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace boomsph {

void CellGrid::init(double xmin_, double ymin_, double xmax_, double ymax_, double support,
                    bool periodic) {
  if (!(support > 0) || !(xmax_ > xmin_) || !(ymax_ > ymin_))
    throw std::invalid_argument("CellGrid::init: empty domain or non-positive support");
  xmin = xmin_;
  ymin = ymin_;
  xmax = xmax_;
  ymax = ymax_;
  cell = support;
  periodic_x = periodic;
  period = xmax - xmin;
  const double nx = std::floor((xmax - xmin) / support);
  const double ny = std::ceil((ymax - ymin) / support);
  if (nx * ny > 2.0e8) throw std::invalid_argument("CellGrid::init: too many cells");
  if (periodic) {
    ncx = std::max(1, static_cast<int>(nx));
    if (ncx < 3) throw std::invalid_argument("periodic domain must be at least 3 kernel supports long");
    cell_x = (xmax - xmin) / ncx;  // >= support
  } else {
    ncx = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / support)));
    cell_x = support;
  }
  ncy = std::max(1, static_cast<int>(ny));
  cell_start.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
  // Strips of about ncx / 48 columns (at least four, so that a strip's neighbours are mostly its own
  // and stay in cache): enough strips for the threads of one
  // machine to share a round, and a fixed partition, so the sums are the same on any thread
  // count. When periodic, the strip after the last is the first: their number must be 1, 2 or a
  // multiple of 3 for the three rounds to stay apart.
  const int width = std::max(4, ncx / 48);
  int n = std::max(1, ncx / width);
  if (periodic && n >= 3) n -= n % 3;
  strip_column.resize(static_cast<std::size_t>(n) + 1);
  for (int s = 0; s <= n; ++s)
    strip_column[static_cast<std::size_t>(s)] =
        static_cast<int>(static_cast<long long>(ncx) * s / n);  // columns as evenly as they go
}

long CellGrid::cell_index(double x, double y) const {
  if (!(x >= xmin && x <= xmax && y >= ymin && y <= ymax)) return -1;  // also catches NaN
  int cx = static_cast<int>((x - xmin) / cell_x);
  int cy = static_cast<int>((y - ymin) / cell);
  cx = std::min(cx, ncx - 1);
  cy = std::min(cy, ncy - 1);
  return static_cast<long>(cx) * ncy + cy;
}

bool CellGrid::index_sorted(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  const std::size_t nc = static_cast<std::size_t>(ncx) * ncy;
  cell_of.resize(n);
  std::fill(cell_start.begin(), cell_start.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_index(x[i], y[i]);
    if (c < 0 || (i > 0 && static_cast<std::uint32_t>(c) < cell_of[i - 1])) return false;
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_start[c + 1] += cell_start[c];
  return true;
}

int CellGrid::neighbour_columns(int cx, int out[3]) const {
  int n = 0;
  if (periodic_x) {
    out[n++] = (cx - 1 + ncx) % ncx;
    out[n++] = cx;
    out[n++] = (cx + 1) % ncx;
    // sort so that contiguous runs are detected
    std::sort(out, out + 3);
    return n;
  }
  for (int k = cx - 1; k <= cx + 1; ++k)
    if (k >= 0 && k < ncx) out[n++] = k;
  return n;
}

long CellGrid::build(Particles& P, std::vector<std::uint32_t>& order) {
  const std::size_t n = P.size();
  const std::size_t nc = static_cast<std::size_t>(ncx) * ncy;
  cell_of.resize(n);
  long bad = -1;
  if (periodic_x) {
    for (std::size_t i = 0; i < n; ++i) {
      double& x = P.x[i];
      if (x < xmin) x += period;
      else if (x >= xmax) x -= period;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_index(P.x[i], P.y[i]);
    if (c < 0) {
      bad = static_cast<long>(i);
      break;
    }
    cell_of[i] = static_cast<std::uint32_t>(c);
  }
  if (bad >= 0) return bad;
  // counting sort (stable)
  std::fill(cell_start.begin(), cell_start.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) cell_start[c + 1] += cell_start[c];
  order.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  bool identity = true;
  for (std::size_t i = 0; i < n && identity; ++i) identity = order[i] == i;
  if (!identity) {
    P.permute(order);
    std::vector<std::uint32_t> tmp(n);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = cell_of[order[i]];
    cell_of.swap(tmp);
  }
  return -1;
}

}  // namespace boomsph

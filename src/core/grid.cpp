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
  // Strips of equal width until the particles are sorted (balance_strips then cuts them by
  // count). When periodic, the strip after the last is the first: their number must be 1, 2 or a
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
  balance_strips();
  return true;
}

void CellGrid::balance_strips() {
  const std::uint32_t n = cell_start.back();
  if (n == 0) return;
  const auto col_end = [&](int cx) { return cell_start[static_cast<std::size_t>(cx + 1) * static_cast<std::size_t>(ncy)]; };
  const int target = std::min(ncx, kStripsTarget);
  strip_column.assign(1, 0);
  int k = 1;  // the strip being filled ends where the particles before it reach k n / target
  for (int cx = 0; cx < ncx - 1; ++cx)
    if (static_cast<double>(col_end(cx)) * target >= static_cast<double>(k) * n) {
      strip_column.push_back(cx + 1);
      while (static_cast<double>(col_end(cx)) * target >= static_cast<double>(k) * n) ++k;
    }
  strip_column.push_back(ncx);
  // periodic: 1, 2 or a multiple of 3 strips, so that the rounds stay apart across the seam
  if (periodic_x && strips() >= 3)
    while (strips() % 3 != 0) strip_column.erase(strip_column.end() - 2);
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
  counting_sort(cell_of, nc, cell_start, order);
  balance_strips();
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

void counting_sort(const std::vector<std::uint32_t>& keys, std::size_t ncells, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& order) {
  const std::size_t n = keys.size();
  start.assign(ncells + 1, 0u);
  for (std::size_t i = 0; i < n; ++i) ++start[keys[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  order.resize(n);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[keys[i]]++] = static_cast<std::uint32_t>(i);
}

PointGrid::PointGrid(const std::vector<double>& x, const std::vector<double>& y, double cell,
                     const std::vector<std::uint8_t>& use, std::size_t max_cells)
    : x_(&x), y_(&y), cell_(cell) {
  if (!(cell > 0)) throw std::invalid_argument("PointGrid: non-positive cell size");
  std::vector<std::uint32_t> ids;  // the indexed points, by index
  double xa = 1e300, xb = -1e300, ya = 1e300, yb = -1e300;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use.empty() || use[i]) {
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) throw std::invalid_argument("PointGrid: a point is not finite");
      ids.push_back(static_cast<std::uint32_t>(i));
      xa = std::min(xa, x[i]);
      xb = std::max(xb, x[i]);
      ya = std::min(ya, y[i]);
      yb = std::max(yb, y[i]);
    }
  if (ids.empty()) {
    start_.assign(2, 0);
    return;
  }
  auto layout = [&] {
    x0_ = xa - cell_;
    y0_ = ya - cell_;
    nx_ = static_cast<long>((xb - x0_) / cell_) + 2;
    ny_ = static_cast<long>((yb - y0_) / cell_) + 2;
  };
  layout();
  while (max_cells > 0 && static_cast<double>(nx_) * static_cast<double>(ny_) > static_cast<double>(max_cells)) {
    cell_ *= 2.0;
    layout();
  }
  if (static_cast<double>(nx_) * static_cast<double>(ny_) > 4.0e9) throw std::invalid_argument("PointGrid: too many cells");
  ytop_ = yb;
  std::vector<std::uint32_t> keys(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::size_t i = ids[k];
    const long cx = static_cast<long>((x[i] - x0_) / cell_), cy = static_cast<long>((y[i] - y0_) / cell_);
    keys[k] = static_cast<std::uint32_t>(cy * nx_ + cx);
  }
  std::vector<std::uint32_t> order;
  counting_sort(keys, static_cast<std::size_t>(nx_ * ny_), start_, order);
  idx_.resize(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) idx_[k] = ids[order[k]];
}

}  // namespace boomsph

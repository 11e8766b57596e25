#include "flume/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace boomsph {

void fill_region(const FluidRegion& r, double dx, std::vector<Vec2>& out) {
  Vec2 lo = r.min, hi = r.max;
  if (!r.is_box) {
    lo = {1e300, 1e300};
    hi = {-1e300, -1e300};
    for (const auto& q : r.polygon) {
      lo = {std::min(lo[0], q[0]), std::min(lo[1], q[1])};
      hi = {std::max(hi[0], q[0]), std::max(hi[1], q[1])};
    }
  }
  // as many rows and columns as the extent holds to the nearest whole cell: the filled region
  // then ends within dx/2 of its side, a flume's water within dx/2 of flume.depth (truncating
  // instead left the water up to a whole dx shallow, and a floating boom sank by as much), and
  // every cell centre still lies inside the extent
  const double nxd = cells_along(hi[0] - lo[0], dx), nyd = cells_along(hi[1] - lo[1], dx);
  if (nxd * nyd > 2.0e8)
    throw CaseError(fmt::format("{}: the region holds {:.3g} particles at dx = {}: more than this machine can "
                                "hold (limit 2e8); raise resolution.dx", r.where, nxd * nyd, dx));
  if (!(nxd >= 1 && nyd >= 1)) return;
  const long nx = static_cast<long>(nxd), ny = static_cast<long>(nyd);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const Vec2 q{lo[0] + (static_cast<double>(i) + 0.5) * dx, lo[1] + (static_cast<double>(j) + 0.5) * dx};
      if (r.is_box || point_in_polygon(r.polygon, q)) out.push_back(q);
    }
}

void fill_polygon(const Polygon& poly, double dx, const std::string& where, std::vector<Vec2>& out) {
  FluidRegion r;
  r.is_box = false;
  r.polygon = poly;
  r.where = where;
  fill_region(r, dx, out);
}

}  // namespace boomsph

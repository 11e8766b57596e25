#pragma once
// Geometry of a case: which points lie in a polygon, and the lattice of particles that fills a
// region.
#include <string>
#include <vector>

#include "flume/case.hpp"

namespace boomsph {

/// Even-odd rule; points on an edge may fall either way.
inline bool point_in_polygon(const Polygon& poly, const Vec2& q) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if (((a[1] > q[1]) != (b[1] > q[1])) && (q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])) in = !in;
  }
  return in;
}

/// The centres of the dx x dx lattice cells inside a region (box or polygon), appended to out:
/// round(extent / dx) cells along each side of its bounding box, from its lower corner.
/// Throws CaseError (naming r.where) when the region would hold more than 2e8 particles.
void fill_region(const FluidRegion& r, double dx, std::vector<Vec2>& out);

/// The same for a polygon; `where` names it in messages.
void fill_polygon(const Polygon& poly, double dx, const std::string& where, std::vector<Vec2>& out);

}  // namespace boomsph

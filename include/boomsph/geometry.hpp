#pragma once
#include "boomsph/case.hpp"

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
}  // namespace boomsph

#include "flume/tow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace boomsph {

SpeedRamp tow_ramp(const BoomDef& b) {
  SpeedRamp r;
  r.base = b.speed;
  r.startup = b.ramp;
  r.rate = b.speed_ramp;
  r.max = b.speed_max;
  return r;
}

std::pair<double, double> boom_x_extent(const BoomDef& b) {
  double lo = -0.5 * b.float_width, hi = 0.5 * b.float_width;
  if (!b.shapes.empty()) {
    lo = 1e300, hi = -1e300;
    for (const auto& poly : b.shapes)
      for (const auto& p : poly) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
    return {lo, hi};
  }
  // the skirt hangs from the float's bottom centre; a positive angle trails toward +x
  const double tip = std::max(0.0, b.skirt_length) * std::sin(b.skirt_angle_deg * std::numbers::pi / 180.0);
  const double half = 0.5 * b.skirt_thickness;
  return {std::min(lo, tip - half), std::max(hi, tip + half)};
}

double boom_meets_pouring_inlet(const Case& c) {
  if (!c.boom.enabled || !c.inlet.enabled) return -1;
  const BoomDef& b = c.boom;
  const SpeedRamp ramp = tow_ramp(b);
  const auto [lo, hi] = boom_x_extent(b);
  const double in_lo = c.inlet.x_center - 0.5 * c.inlet.width, in_hi = c.inlet.x_center + 0.5 * c.inlet.width;
  // the tow moves the centre from x0 toward x_end and stops there
  const double x_stop = b.x_end;
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double t = c.inlet.duration * k / n;
    double x = b.x0 - ramp.base_distance(t);
    x = b.x0 >= x_stop ? std::max(x, x_stop) : std::min(x, x_stop);
    if (x + hi + c.dx >= in_lo && x + lo - c.dx <= in_hi) return t;
  }
  return -1;
}

}  // namespace boomsph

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
  // the run ends once the centre has reached x_end, as boom_reached_end (flume/oil.hpp) says: at or
  // below it for a tow toward -x (a rising one too), at or above it for one toward +x; a held
  // boom stays at x0
  const bool toward_minus = b.speed > 0 || b.speed_ramp > 0, toward_plus = b.speed < 0;
  // up to the inlet's last pour or the run's end, whichever comes first
  const double t_last = std::min(c.inlet.duration, c.t_end);
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double t = t_last * k / n;
    const double x = b.x0 - ramp.base_distance(t);
    if (x + hi + c.dx >= in_lo && x + lo - c.dx <= in_hi) return t;
    if ((toward_minus && x <= b.x_end) || (toward_plus && x >= b.x_end)) break;
  }
  return -1;
}

}  // namespace boomsph

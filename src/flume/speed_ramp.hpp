#pragma once
// A speed that starts as the tow (or a current) does: it rises linearly from 0 to `base` over
// `startup` seconds; and, from a time `t_rise` on (when the boom has met the oil), it rises
// further at `rate` m/s^2, up to `max`. The tow of a boom (boom.speed, boom.ramp,
// boom.speed_ramp, boom.speed_max) and the target speed of a current (current.*) are each one.
#include <limits>

namespace boomsph {

struct SpeedRamp {
  double base = 0;     // m/s, >= 0 when rate > 0
  double startup = 0;  // s; 0: base from the start
  double rate = 0;     // m/s^2; 0: no rise
  double max = std::numeric_limits<double>::infinity();  // m/s, the rise stops there

  /// The speed at time t, the rise having started at t_rise (negative: not started).
  double speed(double t, double t_rise) const;
  /// The rate of change of speed() at t (m/s^2; from the right at a kink).
  double slope(double t, double t_rise) const;
  /// The distance covered from time 0 to t: the integral of speed(), exact.
  double distance(double t, double t_rise) const;
  /// The speed of the start-up alone: base t / startup during it, base after it.
  double base_speed(double t) const;
  /// The distance of the start-up alone.
  double base_distance(double t) const;
  /// The rise has reached `max` (only for a rise that has started).
  bool at_max(double t, double t_rise) const;
};

}  // namespace boomsph

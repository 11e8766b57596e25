#pragma once
// A speed that starts as the tow (or a current) does: it rises linearly from 0 to `base` over
// `startup` seconds; and, from a time `t_rise` on (when the boom has met the oil), it rises
// further at `rate` m/s^2, up to `max`. The tow of a boom (boom.speed, boom.ramp,
// boom.speed_ramp, boom.speed_max) and the target speed of a current (current.*) are each one.
//
// Or, with `step` > 0 (and rate 0), from t_rise on it rises as a staircase (the stepped-speed
// test of ASTM F2084; current.speed_step, current.step_hold, current.step_settle): the speed
// holds `base` for `settle` + `hold` seconds after t_rise (the slick settles, then the first
// hold), then steps up by `step` and holds each speed for `hold` seconds, the last stair at `max`
// (which need not be on the grid of steps); at_max() is true once the last stair's hold has ended.
#include <limits>

namespace boomsph {

struct SpeedRamp {
  double base = 0;     // m/s, >= 0 when rate > 0
  double startup = 0;  // s; 0: base from the start
  double rate = 0;     // m/s^2; 0: no rise
  double max = std::numeric_limits<double>::infinity();  // m/s, the rise stops there
  double step = 0;    // m/s: > 0: the staircase instead of the linear rise (rate 0)
  double hold = 0;    // s: each stair's hold (> 0 with step > 0)
  double settle = 0;  // s: added to the first stair's hold, from t_rise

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
  /// The rise has reached `max` (only for a rise that has started); for the staircase, the hold
  /// at `max` has ended.
  bool at_max(double t, double t_rise) const;

  // ---- the staircase (step > 0) ----
  /// How many stairs: base, base + step, ... up to max (the last one max itself); 0 when max is
  /// not finite (the staircase does not end).
  int stairs() const;
  /// The stair at time t: -1 before t_rise (or when the rise has not started), else 0, 1, ...
  /// (the last one, stairs() - 1, also after its hold has ended).
  int stair(double t, double t_rise) const;
  /// The speed of stair k (before the start-up's end: the start-up's speed stepped up).
  double stair_speed(int k) const;
  /// The time at which stair k's hold ends.
  double stair_end(int k, double t_rise) const;
};

}  // namespace boomsph

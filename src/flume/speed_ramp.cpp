#include "flume/speed_ramp.hpp"

#include <algorithm>
#include <cmath>

namespace boomsph {

namespace {

/// The integral over [a, b] of min(f, g), f and g linear there (their values at a and b).
double integral_of_min(double a, double b, double fa, double fb, double ga, double gb) {
  const double da = fa - ga, db = fb - gb;
  if (da <= 0 && db <= 0) return 0.5 * (fa + fb) * (b - a);
  if (da >= 0 && db >= 0) return 0.5 * (ga + gb) * (b - a);
  // they cross once, at c
  const double c = a + da / (da - db) * (b - a);
  const double vc = fa + (fb - fa) * (c - a) / (b - a);
  return da < 0 ? 0.5 * (fa + vc) * (c - a) + 0.5 * (vc + gb) * (b - c)
                : 0.5 * (ga + vc) * (c - a) + 0.5 * (vc + fb) * (b - c);
}

}  // namespace

double SpeedRamp::base_speed(double t) const {
  if (startup <= 0 || t >= startup) return base;
  return base * t / startup;
}

double SpeedRamp::base_distance(double t) const {
  if (startup <= 0) return base * t;
  if (t < startup) return base * t * t / (2.0 * startup);
  return base * (0.5 * startup + (t - startup));
}

int SpeedRamp::stairs() const {
  if (!(step > 0) || !std::isfinite(max)) return 0;
  // the grid's last stair below max, then max; a stair within 1e-9 step of max is max
  const double n = std::ceil((max - base) / step - 1e-9);
  return 1 + static_cast<int>(std::max(0.0, n));
}

int SpeedRamp::stair(double t, double t_rise) const {
  if (!(step > 0) || t_rise < 0 || t < t_rise) return -1;
  const double k = std::floor((t - t_rise - settle) / hold);
  const int n = stairs();
  if (k <= 0) return 0;
  if (n > 0 && k >= n - 1) return n - 1;
  return static_cast<int>(k);
}

double SpeedRamp::stair_speed(int k) const { return std::min(max, base + k * step); }

double SpeedRamp::stair_end(int k, double t_rise) const { return t_rise + settle + (k + 1) * hold; }

double SpeedRamp::speed(double t, double t_rise) const {
  const double v = base_speed(t);
  if (step > 0) {
    const int k = stair(t, t_rise);
    return k <= 0 ? v : std::min(max, v + k * step);
  }
  if (!(rate > 0) || t_rise < 0 || t <= t_rise) return v;
  return std::min(max, v + rate * (t - t_rise));
}

double SpeedRamp::slope(double t, double t_rise) const {
  // the staircase's steps are jumps: only the start-up has a slope
  if (step > 0) return startup > 0 && t < startup ? base / startup : 0.0;
  const bool rising = rate > 0 && t_rise >= 0 && t >= t_rise;
  const double v = base_speed(t) + (rising ? rate * (t - t_rise) : 0.0);
  if (rising && v >= max) return 0.0;
  return (startup > 0 && t < startup ? base / startup : 0.0) + (rising ? rate : 0.0);
}

double SpeedRamp::distance(double t, double t_rise) const {
  const double d = base_distance(t);
  if (step > 0) {
    // the steps: the integral over [t_rise, t] of min(k step, max - base_speed(s)), k the stair,
    // in pieces on which k is constant and base_speed linear
    if (stair(t, t_rise) <= 0) return d;
    double extra = 0;
    for (int k = 1; k <= stair(t, t_rise); ++k) {
      const double a0 = stair_end(k - 1, t_rise);
      const double b0 = k == stairs() - 1 ? t : std::min(t, stair_end(k, t_rise));
      const double f = k * step;
      double a = a0;
      for (const double b : {std::clamp(startup, a0, b0), b0}) {
        if (b <= a) continue;
        if (std::isinf(max)) extra += f * (b - a);
        else extra += integral_of_min(a, b, f, f, max - base_speed(a), max - base_speed(b));
        a = b;
      }
    }
    return d + extra;
  }
  if (!(rate > 0) || t_rise < 0 || t <= t_rise) return d;
  // the rise: the integral over [t_rise, t] of min(rate (s - t_rise), max - base_speed(s)), in
  // pieces on which both are linear (the start-up ends at `startup`)
  double extra = 0;
  double a = t_rise;
  for (const double b : {std::clamp(startup, t_rise, t), t}) {
    if (b <= a) continue;
    const double ra = rate * (a - t_rise), rb = rate * (b - t_rise);
    if (std::isinf(max)) extra += 0.5 * (ra + rb) * (b - a);
    else extra += integral_of_min(a, b, ra, rb, max - base_speed(a), max - base_speed(b));
    a = b;
  }
  return d + extra;
}

bool SpeedRamp::at_max(double t, double t_rise) const {
  if (step > 0) return stairs() > 0 && t_rise >= 0 && t >= stair_end(stairs() - 1, t_rise);
  return rate > 0 && t_rise >= 0 && std::isfinite(max) && t > t_rise && speed(t, t_rise) >= max;
}

}  // namespace boomsph

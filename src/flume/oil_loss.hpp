#pragma once
// Oil loss as a flux (docs/model.md §4.8): the net oil volume that crosses the boom's trailing
// plane per second, relative to the moving boom, under the float and over it; its mean over a
// window; and the first-loss and gross-loss rule on that mean. Nothing here counts particles:
// the flux is an SPH sum with a 1-D weight across the plane, whose time integral is the volume
// that crossed (each particle's volume once, as it passes through the weight's support).
#include <deque>
#include <vector>

#include "core/archive.hpp"
#include "core/particles.hpp"

namespace boomsph {

/// The weight of a particle at signed distance xi from a plane, for the plane's flux: the 1-D
/// cubic B-spline whose support is |xi| < r, normalised so that its integral over xi is 1.
double plane_weight(double xi, double r);

/// The oil's volume flux across a plane (m^2/s per metre), positive in +x: under the split
/// height, and over it.
struct PlaneFlux {
  double under = 0, over = 0;
  double net() const { return under + over; }
};

/// The oil's net volume flux across the vertical plane x = x_p that moves along x at u_p:
/// sum_j V_j (vx_j - u_p) plane_weight(x_j - x_p, r) over the oil particles (fluid, phase not
/// `carrier`), V_j = m_j / rho0[phase_j]; `under` holds the particles below y_split, `over` the
/// rest.
PlaneFlux oil_flux_across_plane(const Particles& P, int carrier, const std::vector<double>& rho0, double x_p, double u_p,
                                double y_split, double r);

/// The cumulative volume that crossed the plane, integrated step by step, and its mean rate over
/// a window ending now.
class LossMeter {
public:
  /// window: the mean rate's window (s), failure.window.
  explicit LossMeter(double window = 1.0);
  /// After a step of length dt ending at time t, with the flux f at its end (the first call's
  /// step starts the record: nothing had crossed before it).
  void add(double t, double dt, const PlaneFlux& f);
  /// The net volume that crossed since the start (m^2 per metre): under, over, and both.
  double lost_under() const { return under_; }
  double lost_over() const { return over_; }
  double lost() const { return under_ + over_; }
  /// The mean rates over the window ending at the last step (m^2/s): the change of the
  /// cumulative volumes over the window, divided by the window. A window that reaches back
  /// before the start counts from zero there, so that a start never reads as a burst.
  PlaneFlux rate() const;
  double window() const { return window_; }
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

private:
  struct Sample {
    double t, under, over;
  };
  double window_;
  std::deque<Sample> history_;  // the last window and the sample before it, oldest first
  double under_ = 0, over_ = 0;
};

/// The rule on a rate: it has stayed above a limit for a whole window. Fed once a step.
class RateAbove {
public:
  RateAbove() = default;
  RateAbove(double limit, double window) : limit_(limit), window_(window) {}
  /// After the step ending at t with the windowed rate `rate`; true once the rule has held.
  bool update(double t, double rate);
  /// When the rule first held (the rate had been above the limit since time() - window); -1 before.
  double time() const { return time_; }
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

private:
  double limit_ = 0, window_ = 1;
  double since_ = -1;  // the rate has been above the limit since then; -1: it is not
  double time_ = -1;
};

}  // namespace boomsph

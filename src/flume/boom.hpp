#pragma once
// The towed boom (paper §3.1; docs/model.md §3.5): a float with a skirt hanging from it, towed
// toward -x at a prescribed speed (after a linear ramp; with boom.speed_ramp, rising further once
// it has met the oil) and free to heave (and, as an option, to rotate) under its weight and the
// fluid's force (22)-(23).
#include "core/rigid_body.hpp"
#include "flume/case.hpp"
#include "flume/speed_ramp.hpp"

namespace boomsph {

struct Particles;

class Boom : public RigidBody {
public:
  Boom(int index, const BoomDef& def, Vec2 gravity);
  /// Append the boom's particles (kind Body, body-frame coordinates in lx, ly, origin at the
  /// float's centre): the float a filled rectangle, the skirt a plate of `layers` particles
  /// hanging from the float's bottom at the skirt angle; or the custom shapes. Returns how many.
  std::size_t add_particles(Particles& P, double dx, double rho_wall, const std::string& where) const;
  /// Its mass, inertia and geometry from its particles (first: the index of its first one);
  /// mass: boom.mass if set, else rho_water times the particle volume below the design
  /// waterline (the float's mid-height).
  void set_mass_and_geometry(const Particles& P, std::size_t first, double dx, double rho_water);

  void kick(System& S, double dt) override;
  void drift(System& S, double dt) override;
  /// With boom.speed_ramp, the rise's start (the time the boom met the oil) as well as the pose.
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// The tow at constant speed U after a start-up ramp: position and speed of the centre along x
  /// at time t.
  static double tow_position(double x0, double U, double ramp, double t);
  static double tow_speed(double U, double ramp, double t);

  /// With boom.speed_ramp > 0: the tow speed starts to rise at time t (the first call counts).
  void begin_speed_rise(double t);
  /// When the rise started; negative before it has (or without boom.speed_ramp).
  double speed_rise_start() const { return t_rise_; }
  /// The tow speed (toward -x) at time t, with the rise as it stands.
  double speed_at(double t) const { return ramp_.speed(t, t_rise_); }
  /// The rise has reached boom.speed_max.
  bool at_speed_max(double t) const { return ramp_.at_max(t, t_rise_); }

  const BoomDef& def() const { return def_; }
  double y_design = 0;       // the design (rest) position of the centre
  double draft = 0;          // depth of the lowest point below the design waterline
  double x_trail_local = 0;  // largest body-frame x (trailing edge)
  double y_skirt_local = 0;  // body-frame y of the skirt's lowest point
  double y_top_local = 0;    // body-frame y of the boom's highest point (its freeboard at rest)

private:
  BoomDef def_;
  double g_;  // vertical gravity (m/s^2, negative down)
  SpeedRamp ramp_;
  double t_rise_ = -1;
};

}  // namespace boomsph

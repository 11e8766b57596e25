#pragma once
// The towed boom (paper §3.1; docs/model.md §3.5): a float with a skirt hanging from it, towed
// toward -x at a prescribed speed (after a linear ramp) and free to heave (and, as an option, to
// rotate) under its weight and the fluid's force (22)-(23).
#include "core/rigid_body.hpp"
#include "flume/case.hpp"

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

  /// The tow: position and speed of the centre along x at time t.
  static double tow_position(double x0, double U, double ramp, double t);
  static double tow_speed(double U, double ramp, double t);

  const BoomDef& def() const { return def_; }
  double y_design = 0;       // the design (rest) position of the centre
  double draft = 0;          // depth of the lowest point below the design waterline
  double x_trail_local = 0;  // largest body-frame x (trailing edge)
  double y_skirt_local = 0;  // body-frame y of the skirt's lowest point
  double y_top_local = 0;    // body-frame y of the boom's highest point (its freeboard at rest)

private:
  BoomDef def_;
  double g_;  // vertical gravity (m/s^2, negative down)
};

}  // namespace boomsph

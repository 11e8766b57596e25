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

/// The boom as designed, in physical units, the same at every resolution (docs/model.md §3.7):
/// its mass from the buoyancy-to-weight ratio B/W (the float's full displacement over the boom's
/// weight in water, the skirt counted as neutrally buoyant, as a ballasted fabric skirt nearly
/// is), or boom.mass as given; the float then draws H / (B/W) at rest. The skirt's particles
/// are at least two layers thick (the kernel resolves no thinner plate), so they displace more
/// water than the physical skirt: the boom carries that difference as a constant downward force,
/// and its buoyancy, waterline and mass stay those of the physical boom at every dx. Under the
/// earlier rule (boom.mass_rule = "mid_float", and for a custom shape without boom.mass) the mass
/// comes from the particles instead and the float's centre sits at the waterline.
struct BoomDesign {
  double mass = 0;              // kg per metre (0 when from_particles)
  double skirt_volume = 0;      // m^2 per metre: skirt_length x skirt_thickness
  double float_draft = 0;       // the float's bottom below the still waterline at rest, m
  double y_centre = 0;          // the float centre's height at rest
  double draft = 0;             // the lowest point (the skirt's tip) below the still waterline at rest
  double freeboard = 0;         // the top above the still waterline at rest
  double buoyancy_ratio = 0;    // B/W of the boom as designed
  double reserve_buoyancy = 0;  // N per metre: what more the float can carry before it goes under
  int skirt_layers = 2;         // the skirt's particle layers at this dx (at least two)
  double skirt_particle_volume = 0;  // m^2 per metre the skirt's particles displace
  double buoyancy_correction = 0;    // N per metre, down: the water the particles displace beyond the skirt
  double y_start = 0;           // the float centre's height at the start: y_centre + boom.heave_offset, for a
                                // free physical boom moved (by under dx/2) to put the float's bottom on a
                                // lattice line of the fluid
  double x0 = 0;                // where the tow starts: boom.x0, for the physical boom moved to the fluid's
                                // lattice (by under dx/2) so that a vertical skirt's layers stand on its columns
  bool legacy = false;          // the earlier rule: the float's centre at the waterline
  bool from_particles = false;  // ... and the mass from the particles
};

/// The design of a case's boom (its gravity, water density and dx).
BoomDesign boom_design(const Case& c);

class Boom : public RigidBody {
public:
  Boom(int index, const BoomDef& def, const BoomDesign& design, Vec2 gravity);
  /// Append the boom's particles (kind Body, body-frame coordinates in lx, ly, origin at the
  /// float's centre): the float a filled rectangle, the skirt a plate of design.skirt_layers
  /// particles hanging from the float's bottom at the skirt angle; or the custom shapes. Returns
  /// how many.
  std::size_t add_particles(Particles& P, double dx, double rho_wall, const std::string& where) const;

  /// Its mass, inertia and extents (first: the index of its first particle): from the design, or,
  /// under the earlier rule, rho_water times the particle volume below the float's mid-height.
  void set_mass_and_geometry(const Particles& P, std::size_t first, double dx, double rho_water);
  const BoomDesign& design() const { return design_; }
  /// The fluid's vertical force on the boom as designed: on its particles, less the buoyancy of
  /// the water the skirt's particles displace beyond the physical skirt.
  double fluid_fy() const { return fy - design_.buoyancy_correction; }

  void kick(System& S, double dt) override;
  void drift(System& S, double dt) override;
  /// The body's pose, the impulses since take_mean_force and, with boom.speed_ramp, the rise's
  /// start (the time the boom met the oil).
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// The fluid's force on the boom as designed (fx, fluid_fy()), averaged over time since the
  /// last call (over every half step, not sampled at one); NaN when no time has passed. Resets.
  Vec2 take_mean_force();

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
  double y_top_local = 0;    // body-frame y of the boom's highest point
  double freeboard = 0;      // the top above the still waterline at rest

private:
  BoomDef def_;
  BoomDesign design_;
  double impulse_x_ = 0, impulse_y_ = 0, impulse_t_ = 0;  // since take_mean_force
  double g_;  // vertical gravity (m/s^2, negative down)
  SpeedRamp ramp_;
  double t_rise_ = -1;
};

}  // namespace boomsph

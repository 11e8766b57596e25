#pragma once
// The simulation state and one time step: neighbour search, the interaction loop of
// physics.hpp, the kick-drift-kick integrator, bodies, inlet and absorber.
#include <cstdint>
#include <string>
#include <vector>

#include "boomsph/case.hpp"
#include "boomsph/grid.hpp"
#include "boomsph/kernel.hpp"
#include "boomsph/neighbours.hpp"
#include "boomsph/particles.hpp"

namespace boomsph {

/// A rigid body made of particles (kind Body): the flap wave maker or the boom.
struct Body {
  enum class Type { Flap, Boom } type = Type::Boom;
  std::string name;
  double xc = 0, yc = 0, theta = 0;  // reference point (hinge or centre of mass) and angle
  double vx = 0, vy = 0, omega = 0;
  double mass = 0, inertia = 0;
  double fx = 0, fy = 0, torque = 0;  // fluid force on the body, eq. (22)
  std::size_t particles = 0;
  // boom only
  double y_design = 0;       // the design (rest) position of the centre
  double draft = 0;          // depth of the lowest point below the design waterline
  double x_trail_local = 0;  // largest body-frame x (trailing edge)
  double y_skirt_local = 0;  // body-frame y of the skirt's lowest point
  double y_top_local = 0;    // body-frame y of the boom's highest point (its freeboard at rest)
};

/// Per-particle factors recomputed before each interaction loop (not part of the state).
struct Scratch {
  std::vector<double> vol;            // m / rho
  std::vector<double> qxx, qxy, qyy;  // p / rho^2 times the correction matrix L
  std::vector<double> tr;             // (L_xx + L_yy) / 2
};

struct StepTimes {
  double neighbour = 0, interaction = 0, integration = 0, bodies = 0, output = 0;
};

class Simulation {
public:
  explicit Simulation(const Case& c);

  /// Advance one time step, no longer than dt_cap (if > 0). Throws InstabilityError when the
  /// run goes unstable.
  void step(double dt_cap = 0);

  const Case& config() const { return case_; }
  Particles& particles() { return P_; }
  const Particles& particles() const { return P_; }
  const CellGrid& grid() const { return grid_; }
  const NeighbourList& neighbours() const { return nlist_; }
  const Kernel& kernel() const { return K_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double dt() const { return dt_; }
  double sound_speed() const { return c0_; }
  double still_level() const { return still_level_; }
  const std::vector<Body>& bodies() const { return bodies_; }
  std::vector<Body>& bodies() { return bodies_; }
  std::size_t fluid_count() const;
  long pairs_last_step() const { return pairs_; }
  const StepTimes& times() const { return times_; }
  /// Oil created so far by the inlet (mass, kg per metre) and what it will create in all.
  double inlet_mass_released() const { return inlet_released_; }
  double inlet_mass_planned() const { return inlet_planned_; }
  double initial_phase_mass(int phase) const { return phase_mass0_[static_cast<std::size_t>(phase)]; }
  const std::vector<double>& rho0() const { return rho0_; }
  const std::vector<double>& mu() const { return mu_; }
  std::size_t bytes() const;

  /// Restore state from a checkpoint (particles already replaced); rebuilds derived data.
  void restore(double t, long steps, double dt, long next_id, double inlet_released, double inlet_row_y,
               const std::vector<Body>& bodies, const std::vector<double>& phase_mass0);
  /// Compute reactions (21) on fixed wall particles too (normally only on bodies).
  void set_wall_reactions(bool on) { wall_reactions_ = on; }
  long next_id() const { return next_id_; }
  double inlet_row_y() const { return inlet_row_y_; }

  /// Sort particles by cell and rebuild the cell list and the neighbour list (throws
  /// InstabilityError if one left the domain).
  void neighbour_search();
  /// Rebuild the neighbour list if a particle may move more than half the skin by the end of
  /// the step (hdt: the half step still to drift).
  void update_neighbours(double hdt);
  long list_builds() const { return list_builds_; }
  /// Pass 1: drho, kernel sums and velocity gradients at the current state.
  void density_rates();
  /// Pressure carried by wall and body particles (extrapolated wall pressure).
  void wall_pressures();
  /// Pass 2: accelerations and wall reactions at the current state.
  void compute_rates();
  /// The Verlet scheme's one pass: drho, kernel sums, accelerations and wall reactions at the
  /// current state (pressure and per-particle factors first).
  void fused_rates();

private:
  void setup_particles();
  void setup_bodies();
  void hydrostatic_init();
  void shepard_filter();
  void free_surface_rule();
  void update_pressure();
  void update_turbulence();
  void update_volumes();
  void update_force_factors();
  void sum_body_forces();
  void move_bodies(double dt);
  void kick_bodies(double half_dt);
  void place_body_particles();
  void inlet_emit();
  void inlet_hold();
  void check_state();
  void step_position_verlet(double dt_cap);
  void step_verlet(double dt_cap);
  double limited_dt(double dt_cap);
  double compute_dt() const;

  Case case_;
  Particles P_;
  CellGrid grid_;
  NeighbourList nlist_;
  Scratch scratch_;
  Kernel K_;
  std::vector<std::uint32_t> order_;
  std::vector<double> rho_half_;
  // velocity gradient per particle (for Smagorinsky): du/dx, du/dy, dv/dx, dv/dy
  std::vector<double> gxx_, gxy_, gyx_, gyy_;
  std::vector<double> rho0_, mu_, nu_;
  std::vector<double> phase_mass0_;
  std::vector<Body> bodies_;
  double c0_ = 0;
  double t_ = 0, dt_ = 0;
  long steps_ = 0;
  long pairs_ = 0;
  long list_builds_ = 0;
  long next_id_ = 0;
  double still_level_ = 0;
  double inlet_released_ = 0, inlet_planned_ = 0, inlet_row_y_ = -1e300;
  bool rates_valid_ = false;
  bool wall_reactions_ = false;
  StepTimes times_;
};

}  // namespace boomsph

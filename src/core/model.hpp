#pragma once
// What the solver computes: the phases and every physics and numerics setting of the core
// (docs/model.md §2 gives each with its default and reason). A case (flume/case.hpp) is a Model
// plus the geometry and outputs around it; the core sees only this part.
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "core/vec.hpp"

namespace boomsph {

/// What a phase is for: the carrier fluid (the water the flume is filled with, the medium the
/// boom floats in) or an oil (what the boom is to hold, and what the oil account counts).
enum class PhaseRole { Carrier, Oil };

struct PhaseDef {
  std::string name;
  double rho0 = 1000.0;
  double nu = 1e-6;
  PhaseRole role = PhaseRole::Oil;
};

struct Model {
  double dx = 0.01;
  double h_over_dx = 1.3;
  KernelType kernel = KernelType::NewCubic;
  std::vector<PhaseDef> phases;

  // physics
  Vec2 gravity{0.0, -9.81};
  double sound_speed = 0.0;  // 0: automatic
  int shepard_interval = 30; // 0: off
  double free_surface_beta = 0.9;  // 0: off
  // a second free-surface test (0: off; free_surface_rule): a particle whose moment matrix
  // sum_b V_b r_ba (x) grad W (the kernel correction's, about the identity in a full
  // neighbourhood) has its smaller eigenvalue below this, and whose kernel sum is below
  // terms::kLambdaRuleMaxKernelSum, is flagged too: a one-sided neighbourhood, however squeezed
  double free_surface_lambda = 0.0;
  // what a particle flagged by that test alone keeps (terms::surface_density): a pressure of at
  // most this times rho0 |g| dx (0: none, the density set to rho0 as the kernel-sum rule does)
  double free_surface_lambda_cap = 0.0;
  double interface_cp = 0.2;
  double smagorinsky_cs = 0.12;    // 0: off
  double yoshizawa_ci = 0.0066;
  double delta_sph = 0.0;          // 0: off
  double artificial_viscosity = 0.0;
  bool laminar_viscosity = true;
  bool wall_no_slip = true;
  // pressure a wall particle carries: "extrapolated" (Shepard average of the fluid around it plus
  // the hydrostatic term, Adami et al. 2012), "mirror" (the paper's (20): p_b = p_a), or
  // "mirror_hydrostatic" (p_b = p_a + rho_a g.(r_b - r_a))
  enum class WallPressure { Extrapolated, Mirror, MirrorHydrostatic } wall_pressure = WallPressure::Extrapolated;
  // pressure term of the momentum equation: eq. (13)'s (p_a/rho_a^2 + p_b/rho_b^2) m_b, or
  // Colagrossi & Landrini's (p_a + p_b)/(rho_a rho_b) m_b, consistent across a density jump
  enum class PressureForm { Paper, Colagrossi } pressure_form = PressureForm::Paper;
  // viscosity of a pair of two phases in (14): mu_a + mu_b as printed ("sum"), or twice their
  // harmonic mean ("harmonic"); same-phase pairs are the same either way
  enum class InterfaceViscosity { Sum, Harmonic } interface_viscosity = InterfaceViscosity::Sum;
  // the interface term of (13)/(16): (1 + C_ab) on the whole pressure ("paper"), or C_ab on the
  // pressure difference of the pair ("difference"), independent of the pressure level
  enum class InterfaceTerm { Paper, Difference } interface_term = InterfaceTerm::Paper;
  // a fixed repulsion between two phases, in Pa (0: off): the pressure term with this constant in
  // place of the pair's pressures, across an interface only (terms::interface_repulsion)
  double interface_pressure = 0.0;
  // the fluid-solid repulsion's range r0 in units of dx (0: off; terms::wall_repulsion): from the
  // walls' particles (Kind::Wall: the flume's walls, the flap, the inlet's walls), and apart from
  // it from the floating bodies' particles (Kind::Body)
  double wall_repulsion = 0.0;
  double body_repulsion = 0.0;
  // particle shifting's coefficient A (0: off; shift_particles): each step a fluid particle moves by
  // -A h U_max dt grad C, its normal part left out near the free surface
  double particle_shifting = 0.0;
  bool hydrostatic_init = true;
  bool kernel_correction = true;   // corrected kernel gradient in the pressure term (Bonet & Lok)
  Vec2 body_force{0.0, 0.0};       // extra uniform acceleration (Poiseuille driving force)

  // time stepping
  double cfl = 0.2;
  double dt_min = 1e-9;
  double dt_max = 1e-2;
  // time integrator: "position_verlet" (two neighbour passes a step, the default) or "verlet"
  // (DualSPHysics' Verlet: one fused pass, v and rho from two levels back, an Euler step every
  // verlet_steps steps; no kernel correction or Smagorinsky stress)
  enum class Scheme { PositionVerlet, Verlet } scheme = Scheme::PositionVerlet;
  long verlet_steps = 40;

  bool periodic_x = false;

  // the pair arithmetic in double, or in single precision ("mixed": twice the vector lanes; the
  // separations are taken and every sum and the state are kept in double)
  enum class Precision { Double, Mixed } precision = Precision::Double;

  // variable resolution ([[refine]]): the finest spacing is dx / refine_ratio (1: one spacing).
  // dx and h() are the coarse spacing's; the time step is the finest spacing's.
  int refine_ratio = 1;
  // the coupling's density diffusion ([[refine]] diffusion; passes.hpp couple_diffusion): delta of
  // the Molteni-Colagrossi term between an active particle and the passive ones of its spacing
  double refine_diffusion = 0.1;

  double h() const { return h_over_dx * dx; }
  double h_min() const { return h() / refine_ratio; }
  /// Index of the phase called `name`, -1 if none.
  int phase_index(const std::string& name) const {
    for (std::size_t i = 0; i < phases.size(); ++i)
      if (phases[i].name == name) return static_cast<int>(i);
    return -1;
  }
  /// Index of the carrier phase (the water), -1 if the model has none.
  int carrier_phase() const {
    for (std::size_t i = 0; i < phases.size(); ++i)
      if (phases[i].role == PhaseRole::Carrier) return static_cast<int>(i);
    return -1;
  }
  bool is_oil(int phase) const {
    return phase >= 0 && static_cast<std::size_t>(phase) < phases.size() &&
           phases[static_cast<std::size_t>(phase)].role == PhaseRole::Oil;
  }
};

}  // namespace boomsph

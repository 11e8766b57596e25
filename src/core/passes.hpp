#pragma once
// The passes over the particles of a System: the neighbour search, the pair passes that
// evaluate the physics terms of terms.hpp, and the per-particle updates between them. An
// integrator (integrators.hpp) is a sequence of these and of the components' hooks.
namespace boomsph {

class System;

/// Sort particles by cell and rebuild the cell list and the neighbour list (throws
/// InstabilityError if one left the domain).
void neighbour_search(System& S);
/// Rebuild the neighbour list if a particle may move more than half the skin by the end of the
/// step (hdt: the drift still to come before the list is used last).
void update_neighbours(System& S, double hdt);

/// Equation of state (17) for every fluid particle; 0 for solids.
void update_pressure(System& S);
/// Pass 1 at the current state: drho/dt (12), kernel sums (19), the correction matrix and the
/// strain rate.
void density_rates(System& S);
/// Pressure and ghost velocity carried by wall and body particles.
void wall_pressures(System& S);
/// Pass 2 at the current state: accelerations (13)-(15), the wall force (20) and the reactions
/// (21) on body particles; then the components' forces and the bodies' loads (22).
void compute_rates(System& S);
/// The Verlet scheme's one pass: drho/dt, kernel sums, accelerations and reactions at the
/// current state (pressure and per-particle factors first), then the components' forces.
void fused_rates(System& S);
/// Shepard filter (18) of the density, same-phase neighbours.
/// Variable resolution (docs/model.md §2.7): every passive particle's density (velocity = false)
/// or velocity (true) interpolated from the active particles of the other spacing, and its rate of
/// it zero. Nothing without [[refine]].
void couple_spacings(System& S, bool velocity);
/// Variable resolution (docs/model.md §2.7): the coupling's density diffusion. To each active
/// fluid particle's d rho/dt, the delta-SPH term (terms::density_diffusion, delta =
/// Model::refine_diffusion, at the particle's own h) of each passive neighbour of its spacing and
/// phase: it damps the jump between the density an active particle's continuity gives and the one
/// interpolated for the passive particles beside it (without it the still tank's motion grows from
/// about 2 s). Pairs of two actives or of two spacings get nothing here. Nothing without
/// [[refine]] or with refine_diffusion = 0. One thread, in list order.
void couple_diffusion(System& S);
void shepard_filter(System& S);
/// Free-surface rule (19): rho = rho0 where the kernel sum is below beta.
void free_surface_rule(System& S);
/// Particle shifting (physics.particle_shifting = A; off at 0): each fluid particle a moves by
/// terms::shifting_displacement of -A h U_max dt G_a, G_a = sum_b V_b (1 + 0.2 (W_ab/W(dx))^4)
/// grad_a W_ab over all its neighbours (fluid and solid; without the weight, the surface's normal),
/// U_max the fluid's largest speed and dt the step's (S.dt). Velocities and densities are not
/// corrected. Serial over the neighbour list, so the same bits on any thread count; the list must
/// be valid at the positions (the step's start).
void shift_particles(System& S);
/// Smagorinsky eddy viscosity and Reynolds stress (7)-(9) from the strain rate of pass 1.
void update_turbulence(System& S);
/// Sum the reactions of each body's particles into its force and torque (22).
void sum_body_loads(System& S);
/// The step the CFL, force and viscous limits and the components allow (no cap).
double stable_dt(const System& S);
/// stable_dt capped at dt_cap (if > 0); throws InstabilityError below the model's dt_min.
double limited_dt(const System& S, double dt_cap);
/// Throw InstabilityError naming the particle if a fluid particle's state is not finite or its
/// density left [0.7, 1.3] rho0.
void check_state(const System& S);

}  // namespace boomsph

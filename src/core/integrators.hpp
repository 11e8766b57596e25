#pragma once
// The time integrators. Each is one time step written as the sequence of passes (passes.hpp)
// and component hooks (component.hpp) it calls; neither knows what the components are, so each
// scheme runs every case.
namespace boomsph {

class System;

/// Position Verlet (Zhang, Hu & Adams 2017, as in SPHinXsys), the default:
///   v+ = v + dt/2 a;  x' = x + dt/2 v+;  rho += dt drho(x', v+);  x'' = x' + dt/2 v+;
///   a'' = a(x'', rho, v+);  v = v+ + dt/2 a''.
/// Density and velocity are staggered, so the acoustic oscillation is integrated symplectically.
void step_position_verlet(System& S, double dt_cap);

/// DualSPHysics' Verlet scheme (Monaghan 1989; Crespo et al. 2015), rates at step n from one
/// fused pass:
///   x^{n+1} = x^n + dt v^n + dt^2/2 a^n,  v^{n+1} = v^{n-1} + 2 dt a^n,  rho^{n+1} = rho^{n-1} + 2 dt drho^n,
/// and every model.verlet_steps steps (and on the first) an Euler step v^{n+1} = v^n + dt a^n,
/// rho^{n+1} = rho^n + dt drho^n. Bodies move by velocity Verlet around the same pass.
void step_verlet(System& S, double dt_cap);

}  // namespace boomsph

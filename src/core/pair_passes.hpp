#pragma once
// The pair passes: the one neighbour loop of the solver and the terms each pass applies to a
// pair. The loop (the "pair driver") visits every fluid particle's listed pairs once, in the
// fixed strip order of the cell grid (three rounds, the strips of a round in parallel; grid.hpp),
// a vector of neighbours at a time: the minimum-image separation, the support test and the
// kernel value and gradient are computed once a pair, and the pass applies the terms
// (terms.hpp) to both particles: particle a's share summed in vector registers, each neighbour's
// share added to its own sums lane by lane. A strip's pairs write only into that strip and its
// two neighbours, and no round runs neighbouring strips at once, so no two threads write one
// particle and every sum is added in one fixed order, whatever the number of threads.
//
// A vector of neighbours is read from packed records built once a pass (8 doubles a particle:
// position, velocity, mass, volume, density and phase; the force pass adds a second record of its
// stresses and viscosity): one aligned load a neighbour and an in-register transpose, instead of a
// gather a field. The wall-pressure pass, whose pairs are few (the fluid next to walls), builds no
// record: it gathers the positions. On AVX-512 the neighbours' share of the density pass is
// transposed back and added with one vector read-modify-write a neighbour; the force pass adds a
// neighbour's (ax, ay) with one 128-bit read-modify-write (SSE4 and up).
//
// It is vectorised with Google Highway, compiled for several instruction sets (AVX-512, AVX2,
// SSE4 and the one-lane scalar target) and chosen at run time (pair_simd_target names it); a
// one-pair path is the scalar target. Results are the same with any number of threads; between
// instruction sets the order of a's sum over its vector lanes differs, so the last bits may too.
#include <cstddef>
#include <cstdint>

namespace boomsph {

class System;

/// What each pass needs besides the system: the flags of the model.
struct DensityFlags {
  bool correction = false;  // the correction matrix's moments (kernel_correction)
  bool gradient = false;    // the strain rate (Smagorinsky)
  bool kernel_sum = false;  // sum W V (free-surface rule)
  bool diffusion = false;   // delta-SPH
};

/// The sums of pass 1 a particle: drho/dt and the kernel sum, then, as the flags ask, the
/// moments M (xx, xy, yy) and the strain rate, the velocity gradient's symmetric part (du/dx,
/// (du/dy + dv/dx)/2, dv/dy): 8 with both, one AVX-512 vector.
inline std::size_t density_record_size(const DensityFlags& f) { return 2 + (f.correction ? 3 : 0) + (f.gradient ? 3 : 0); }

/// Pass 1 into the records scratch.acc (density_record_size(f) sums a particle, zero before).
/// Returns the pairs within the support.
long density_pass(System& S, const DensityFlags& f);
/// Pass 2 into scratch.axy ((ax, ay) a particle: the pair forces only, no gravity) and P.fx, P.fy
/// (the reaction on solids); those arrays must be zero, and the scratch factors (vol, Q, tr, R/rho,
/// mu) up to date.
void force_pass(System& S);
/// The Verlet scheme's pass: pass 1 (into scratch.acc) and pass 2 at once, the forces with the
/// correction matrix and Reynolds stress of the previous pass.
long fused_pass(System& S, const DensityFlags& f);
/// The fluid around each solid particle, into scratch wnum, wden, wux, wuy (zero before):
/// sum (p_f + rho_f (g - a_w).(r_w - r_f)) W, sum W, sum u_f W.
void wall_sums_pass(System& S);
/// The Shepard filter's sums over same-phase pairs, into scratch wnum (sum m W) and wden (sum V W).
void shepard_pass(System& S);

/// The instruction set the pair passes run (e.g. "AVX3", "AVX2", "SSE4", "EMU128").
const char* pair_simd_target();

}  // namespace boomsph

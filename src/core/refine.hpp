#pragma once
// Variable resolution (docs/model.md §2.7): a fluid particle split into four of half its spacing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace boomsph {

/// Split fluid particle i, of spacing dx_i and smoothing length P.hs[i], into four of spacing
/// dx_i / 2 and smoothing length P.hs[i] / 2, at its position +-dx_i / 4 in x and in y: each with a
/// quarter of its mass and its velocity, density and phase, so that mass and momentum are kept to
/// round-off. The first daughter (-x, -y) takes index i, the other three are appended in the order
/// (+x, -y), (-x, +y), (+x, +y), each a copy of every array of particle i but position, mass and h.
/// Needs P.variable_h().
void split_particle(Particles& P, std::size_t i, double dx_i);

/// Append a copy of particle i (every array); returns its index.
std::size_t copy_particle(Particles& P, std::size_t i);

/// A fixed [[refine]] box.
struct RefineBox {
  double x0, y0, x1, y1;
};

/// The distance from (x, y) to the nearest box's edge: positive outside every box, negative
/// inside one (minus the distance to its nearest side).
double refine_edge_distance(const std::vector<RefineBox>& boxes, double x, double y);

/// How far the passive layers reach for a coarse spacing dx with smoothing length h: the fine
/// particles within fine_band outside a box and the coarse ones within coarse_band inside it
/// (two supports of each spacing; the fine layer is laid from the coarse particles' centres, so
/// dx / 2 more). A particle past its layer by more than dx / 2 is taken out (fine_drop,
/// coarse_drop).
struct RoleBands {
  double fine_band, fine_drop, coarse_band, coarse_drop;
  static RoleBands of(double h, double dx) { return {2 * h + 0.5 * dx, 2 * h + dx, 4 * h, 4 * h + 0.5 * dx}; }
};

/// Role changes and removals of one call of assign_roles, or summed over a run.
struct RoleChanges {
  long activated = 0, deactivated = 0, removed = 0;
  double removed_mass = 0;  // kg per metre
  RoleChanges& operator+=(const RoleChanges& o) {
    activated += o.activated, deactivated += o.deactivated, removed += o.removed, removed_mass += o.removed_mass;
    return *this;
  }
};

/// Each fluid particle's role from where it is now (docs/model.md §2.7), h and dx the coarse
/// spacing's: a fine particle (P.hs < h) is active inside a box and passive outside, and marked
/// in drop (sized to P) past bands.fine_drop; a coarse one is active outside every box and
/// passive inside, and marked in drop deeper than bands.coarse_drop. A particle that turns
/// passive keeps its state until couple_spacings interpolates it; one that turns active goes on
/// from the state interpolated for it. Needs P.variable_h().
RoleChanges assign_roles(Particles& P, const std::vector<RefineBox>& boxes, double h, double dx,
                         std::vector<std::uint8_t>& drop);

}  // namespace boomsph

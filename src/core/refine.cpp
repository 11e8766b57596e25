#include "core/refine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace boomsph {

std::size_t copy_particle(Particles& P, std::size_t i) {
  P.for_each_double_array([i](std::vector<double>& a) { a.push_back(a[i]); });
  P.for_each_optional_array([i](std::vector<double>& a) {
    if (!a.empty()) a.push_back(a[i]);
  });
  P.id.push_back(P.id[i]);
  P.phase.push_back(P.phase[i]);
  P.kind.push_back(P.kind[i]);
  P.body.push_back(P.body[i]);
  return P.size() - 1;
}

void split_particle(Particles& P, std::size_t i, double dx_i) {
  if (P.hs.size() != P.size()) throw std::logic_error("split_particle: the particles have no smoothing lengths");
  const double q = 0.25 * dx_i, x = P.x[i], y = P.y[i], m = 0.25 * P.mass[i], h = 0.5 * P.hs[i];
  const double off[4][2] = {{-q, -q}, {q, -q}, {-q, q}, {q, q}};
  for (int k = 1; k < 4; ++k) {
    // a copy of particle i, then its own position, mass and h
    const std::size_t j = copy_particle(P, i);
    P.x[j] = x + off[k][0];
    P.y[j] = y + off[k][1];
    P.mass[j] = m;
    P.hs[j] = h;
  }
  P.x[i] = x + off[0][0];
  P.y[i] = y + off[0][1];
  P.mass[i] = m;
  P.hs[i] = h;
}

double refine_edge_distance(const std::vector<RefineBox>& boxes, double x, double y) {
  double best = HUGE_VAL;
  for (const RefineBox& r : boxes) {
    const double ex = std::max(r.x0 - x, x - r.x1), ey = std::max(r.y0 - y, y - r.y1);
    const double d = (ex < 0 && ey < 0) ? std::max(ex, ey) : std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
    best = std::min(best, d);
  }
  return best;
}

RoleChanges assign_roles(Particles& P, const std::vector<RefineBox>& boxes, double h, double dx,
                         std::vector<std::uint8_t>& drop) {
  if (!P.variable_h()) throw std::logic_error("assign_roles: the particles have no smoothing lengths");
  const RoleBands b = RoleBands::of(h, dx);
  RoleChanges c;
  drop.assign(P.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.is_fluid(i)) continue;
    const double d = refine_edge_distance(boxes, P.x[i], P.y[i]);
    const bool fine = P.hs[i] < h;
    if (fine ? d > b.fine_drop : -d > b.coarse_drop) {
      drop[i] = 1;
      ++c.removed;
      c.removed_mass += P.mass[i];
      continue;
    }
    const double role = (fine ? d < 0 : d >= 0) ? 1.0 : 0.0;
    if (role == P.active[i]) continue;
    ++(role == 1.0 ? c.activated : c.deactivated);
    P.active[i] = role;
  }
  return c;
}

}  // namespace boomsph

#pragma once
// Small systems built by hand for the core's tests (no case file, no flume).
#include <memory>
#include <random>

#include "core/particles.hpp"
#include "core/system.hpp"

namespace boomsph::testing {

/// One water phase, the paper's numerics, no gravity unless asked.
inline Model water_model(double dx) {
  Model m;
  m.dx = dx;
  m.phases = {{"water", 1000.0, 1e-6, PhaseRole::Carrier}};
  m.gravity = {0.0, 0.0};
  return m;
}

/// A block of nx x ny fluid particles on a lattice of spacing dx (lower left corner at the
/// origin), and, when `walls`, three layers of wall particles below, left and right of it.
inline Particles lattice(int nx, int ny, double dx, bool walls, double rho0 = 1000.0) {
  Particles P;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      P.add((i + 0.5) * dx, (j + 0.5) * dx, 0, 0, rho0, rho0 * dx * dx, 0, Kind::Fluid);
  if (walls)
    for (int k = 0; k < 3; ++k) {
      const double off = (k + 0.5) * dx;
      for (int i = -3; i < nx + 3; ++i) P.add((i + 0.5) * dx, -off, 0, 0, rho0, rho0 * dx * dx, -1, Kind::Wall);
      for (int j = 0; j < ny + 3; ++j) {
        P.add(-off, (j + 0.5) * dx, 0, 0, rho0, rho0 * dx * dx, -1, Kind::Wall);
        P.add(nx * dx + off, (j + 0.5) * dx, 0, 0, rho0, rho0 * dx * dx, -1, Kind::Wall);
      }
    }
  for (std::size_t i = 0; i < P.size(); ++i) P.id[i] = static_cast<std::int32_t>(i);
  return P;
}

/// A system over P with a domain around it (margin m) and sound speed c0.
inline std::unique_ptr<System> make_system(const Model& m, Particles P, double margin, double c0) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i < P.size(); ++i) {
    x0 = std::min(x0, P.x[i]), x1 = std::max(x1, P.x[i]);
    y0 = std::min(y0, P.y[i]), y1 = std::max(y1, P.y[i]);
  }
  return std::make_unique<System>(m, std::move(P), Box{{x0 - margin, y0 - margin}, {x1 + margin, y1 + margin}}, c0);
}

}  // namespace boomsph::testing

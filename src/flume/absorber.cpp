#include "flume/absorber.hpp"

#include <algorithm>
#include <cmath>

#include "core/system.hpp"
#include "core/terms.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
}

void Absorber::forces(System& S) {
  Particles& P = S.P;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (P.kind[a] != kFluid) continue;
    if (const double wab = def_.weight(P.x[a]); wab > 0) {
      const auto fd = terms::porous_drag(S.nu[static_cast<std::size_t>(P.phase[a])], def_.n_w, def_.Kp, def_.Cf,
                                         P.vx[a], P.vy[a]);
      P.ax[a] += wab * fd.x;
      P.ay[a] += wab * fd.y;
    }
  }
}

double Absorber::dt_limit(const System& S) const {
  const Particles& P = S.P;
  double kmax = 0;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) reduction(max : kmax)
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid) continue;
    if (const double wab = def_.weight(P.x[i]); wab > 0) {
      const double v = std::sqrt(P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
      kmax = std::max(kmax, wab * (S.nu[static_cast<std::size_t>(P.phase[i])] * def_.n_w / def_.Kp +
                                   def_.Cf * def_.n_w * def_.n_w / std::sqrt(def_.Kp) * v));
    }
  }
  return kmax > 0 ? 0.5 / kmax : std::numeric_limits<double>::infinity();
}

}  // namespace boomsph

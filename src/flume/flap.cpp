#include "flume/flap.hpp"

#include <cmath>
#include <numbers>

#include "core/particles.hpp"
#include "core/system.hpp"

namespace boomsph {

Flap::Flap(int index, const WaveMakerDef& def) : RigidBody(index, "flap"), def_(def) {
  xc = def.hinge_x;
  yc = def.hinge_y;
}

void Flap::add_particles(Particles& P, double dx, double rho_wall) const {
  const long ny = std::lround(def_.height / dx);
  for (int k = 0; k < def_.layers; ++k)
    for (long j = 0; j < ny; ++j) {
      const double lx = -(k + 0.5) * dx, ly = (static_cast<double>(j) + 0.5) * dx;
      const std::size_t i =
          P.add(def_.hinge_x + lx, def_.hinge_y + ly, 0, 0, rho_wall, rho_wall * dx * dx, -1, Kind::Body, index());
      P.lx[i] = lx;
      P.ly[i] = ly;
    }
}

void Flap::motion(const WaveMakerDef& w, double t, double& th, double& om_t) {
  const double A = w.amplitude_deg * std::numbers::pi / 180.0, om = 2.0 * std::numbers::pi / w.period;
  th = -A * std::sin(om * t);  // positive amplitude swings the top toward +x
  om_t = -A * om * std::cos(om * t);
}

void Flap::drift(System& S, double dt) {
  const double t1 = S.t + dt;
  motion(def_, t1, theta, omega);
  // theta'' of theta = -A sin(omega t)
  const double A = def_.amplitude_deg * std::numbers::pi / 180.0, om = 2.0 * std::numbers::pi / def_.period;
  acc_theta = A * om * om * std::sin(om * t1);
  place_particles(S);
}

}  // namespace boomsph

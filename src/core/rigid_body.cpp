#include "core/rigid_body.hpp"

#include <cmath>

#include "core/system.hpp"

namespace boomsph {

void RigidBody::place_particles(System& S) const {
  Particles& P = S.P;
  const double c = std::cos(theta), s = std::sin(theta);
  const std::size_t n = P.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (P.body[i] != index_) continue;
    const double rx = c * P.lx[i] - s * P.ly[i], ry = s * P.lx[i] + c * P.ly[i];
    P.x[i] = xc + rx;
    P.y[i] = yc + ry;
    P.vx[i] = vx - omega * ry;
    P.vy[i] = vy + omega * rx;
  }
}

double RigidBody::max_speed(const System&) const { return std::hypot(vx, vy); }

void RigidBody::save(ArchiveWriter& w) const {
  for (double v : {xc, yc, theta, vx, vy, omega, fx, fy, torque, acc_x, acc_y, acc_theta}) w.pod(v);
}

void RigidBody::load(ArchiveReader& r) {
  for (double* v : {&xc, &yc, &theta, &vx, &vy, &omega, &fx, &fy, &torque, &acc_x, &acc_y, &acc_theta})
    *v = r.pod<double>();
}

}  // namespace boomsph

#include "flume/boom.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/particles.hpp"
#include "core/system.hpp"
#include "flume/geometry.hpp"

namespace boomsph {

Boom::Boom(int index, const BoomDef& def, Vec2 gravity) : RigidBody(index, "boom"), def_(def), g_(gravity[1]) {
  ramp_.base = def.speed;
  ramp_.startup = def.ramp;
  ramp_.rate = def.speed_ramp;
  ramp_.max = def.speed_max;
  xc = def.x0;
  yc = def.waterline;
  y_design = def.waterline;
}

std::size_t Boom::add_particles(Particles& P, double dx, double rho_wall, const std::string& where) const {
  const BoomDef& bd = def_;
  const std::size_t start = P.size();
  auto add_local = [&](double lx, double ly) {
    const std::size_t i = P.add(bd.x0 + lx, yc + ly, 0, 0, rho_wall, rho_wall * dx * dx, -1, Kind::Body, index());
    P.lx[i] = lx;
    P.ly[i] = ly;
  };
  if (bd.shapes.empty()) {
    // float: a filled rectangle centred on the reference point
    const long nx = std::max(1L, std::lround(bd.float_width / dx)), ny = std::max(1L, std::lround(bd.float_height / dx));
    const double sx = bd.float_width / static_cast<double>(nx), sy = bd.float_height / static_cast<double>(ny);
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i)
        add_local(-0.5 * bd.float_width + (static_cast<double>(i) + 0.5) * sx,
                  -0.5 * bd.float_height + (static_cast<double>(j) + 0.5) * sy);
    // skirt: a plate hanging from the float's bottom; positive angle trails toward +x
    if (bd.skirt_length > 0) {
      const double a = bd.skirt_angle_deg * std::numbers::pi / 180.0;
      const double tx = std::sin(a), ty = -std::cos(a);
      const double nx_ = std::cos(a), ny_ = std::sin(a);
      const long n = std::max(1L, std::lround(bd.skirt_length / dx));
      const double step = bd.skirt_length / static_cast<double>(n);
      for (int k = 0; k < bd.layers; ++k) {
        const double off = (k - 0.5 * (bd.layers - 1)) * dx;
        for (long i = 0; i < n; ++i) {
          const double s = (static_cast<double>(i) + 0.5) * step;
          add_local(tx * s + nx_ * off, -0.5 * bd.float_height + ty * s + ny_ * off);
        }
      }
    }
  } else {
    std::vector<Vec2> pts;
    for (const auto& poly : bd.shapes) {
      pts.clear();
      fill_polygon(poly, dx, where, pts);
      for (const auto& q : pts) add_local(q[0], q[1]);
    }
  }
  return P.size() - start;
}

void Boom::set_mass_and_geometry(const Particles& P, std::size_t start, double dx, double rho_water) {
  double vol = 0, lymin = 1e300, lymax = -1e300, lxmax = -1e300;
  for (std::size_t i = start; i < P.size(); ++i) {
    const double frac = std::clamp((0.0 - (P.ly[i] - 0.5 * dx)) / dx, 0.0, 1.0);
    vol += frac * dx * dx;
    lymin = std::min(lymin, P.ly[i]);
    lymax = std::max(lymax, P.ly[i]);
    lxmax = std::max(lxmax, P.lx[i]);
  }
  mass = def_.mass > 0 ? def_.mass : rho_water * vol;
  draft = -(lymin - 0.5 * dx);
  x_trail_local = lxmax + 0.5 * dx;
  y_skirt_local = lymin - 0.5 * dx;
  y_top_local = lymax + 0.5 * dx;
  double I = 0;
  for (std::size_t i = start; i < P.size(); ++i) I += (P.lx[i] * P.lx[i] + P.ly[i] * P.ly[i]);
  inertia = I * mass / static_cast<double>(P.size() - start);
}

double Boom::tow_position(double x0, double U, double ramp, double t) {
  if (ramp <= 0) return x0 - U * t;
  if (t < ramp) return x0 - U * t * t / (2.0 * ramp);
  return x0 - U * (0.5 * ramp + (t - ramp));
}

double Boom::tow_speed(double U, double ramp, double t) {
  if (ramp <= 0 || t >= ramp) return U;
  return U * t / ramp;
}

void Boom::kick(System& S, double dt) {
  if (def_.free_heave) vy += dt * (fy / mass + g_);
  if (def_.free_rotation) omega += dt * (torque / inertia);
  place_particles(S);
}

void Boom::drift(System& S, double dt) {
  const double t1 = S.t + dt;
  if (t_rise_ < 0) {
    xc = tow_position(def_.x0, def_.speed, def_.ramp, t1);
    vx = -tow_speed(def_.speed, def_.ramp, t1);
  } else {
    // a speed that rises: the position is the exact integral of the speed since t = 0
    xc = def_.x0 - ramp_.distance(t1, t_rise_);
    vx = -ramp_.speed(t1, t_rise_);
  }
  if (def_.free_heave) yc += dt * vy;
  if (def_.free_rotation) theta += dt * omega;
  place_particles(S);
}

void Boom::begin_speed_rise(double t) {
  if (def_.speed_ramp > 0 && t_rise_ < 0) t_rise_ = t;
}

void Boom::save(ArchiveWriter& w) const {
  RigidBody::save(w);
  // only a boom whose speed rises has this state: other cases keep their checkpoint layout
  if (def_.speed_ramp > 0) w.pod(t_rise_);
}

void Boom::load(ArchiveReader& r) {
  RigidBody::load(r);
  if (def_.speed_ramp > 0) t_rise_ = r.pod<double>();
}

}  // namespace boomsph

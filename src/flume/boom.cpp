#include "flume/boom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/archive.hpp"
#include "core/particles.hpp"
#include "core/system.hpp"
#include "flume/geometry.hpp"
#include "flume/tow.hpp"

namespace boomsph {

BoomDesign boom_design(const Case& c) {
  const BoomDef& b = c.boom;
  BoomDesign d;
  const int w = c.carrier_phase();
  const double rho = w >= 0 ? c.phases[static_cast<std::size_t>(w)].rho0 : 1000.0;
  const double g = std::hypot(c.gravity[0], c.gravity[1]);
  const double a = b.skirt_angle_deg * std::numbers::pi / 180.0;
  const double H = b.float_height, W = b.float_width;
  // the earlier rule (also for a custom shape, which has no float to size): the float's centre at
  // the still waterline, the mass boom.mass or from the particles
  d.legacy = b.mass_rule == BoomDef::MassRule::MidFloat || !b.shapes.empty();
  d.from_particles = d.legacy && !(b.mass > 0);
  d.skirt_layers = b.layers > 0 ? b.layers
                   : b.mass_rule == BoomDef::MassRule::MidFloat
                       ? 2
                       : std::max(2, static_cast<int>(std::lround(b.skirt_thickness / c.dx)));
  d.skirt_volume = b.skirt_length * b.skirt_thickness;
  d.skirt_particle_volume = b.skirt_length * d.skirt_layers * c.dx;
  // the lowest point below the float's centre
  double lowest = 0.5 * H + std::max(0.0, b.skirt_length) * std::cos(a);
  if (!b.shapes.empty()) {
    lowest = 0;
    for (const auto& poly : b.shapes)
      for (const auto& p : poly) lowest = std::max(lowest, -p[1]);
  }
  if (d.legacy) {
    d.mass = d.from_particles ? 0.0 : b.mass;
    d.float_draft = 0.5 * H;
    d.y_centre = b.waterline;
  } else {
    // the mass floats the float at the draft its part of the weight asks (the skirt neutrally buoyant)
    d.mass = b.mass > 0 ? b.mass : rho * (W * H / b.buoyancy_ratio + d.skirt_volume);
    // a boom heavier than its float fully submerged cannot float: it starts with its top at the
    // waterline (and sinks); its reserve buoyancy is then negative
    d.float_draft = std::min(H, (d.mass - rho * d.skirt_volume) / (rho * W));
    d.y_centre = b.waterline + 0.5 * H - d.float_draft;
    d.buoyancy_ratio = rho * W * H / (d.mass - rho * d.skirt_volume);
    d.reserve_buoyancy = g * (rho * W * H - (d.mass - rho * d.skirt_volume));
    if (b.skirt_length > 0) d.buoyancy_correction = rho * g * (d.skirt_particle_volume - d.skirt_volume);
  }
  // the physical boom starts on the fluid's lattice: the layers of a skirt hanging from x0 then
  // stand on the lattice's columns (x = (i + 1/2) dx), and the water beside the skirt is filled
  // to dx/2 of its particles' faces on both sides. Off the lattice the fill leaves a gap of up
  // to dx beside the skirt, whose extra buoyancy held the boom up (docs/validation.md)
  d.x0 = b.x0;
  d.y_start = d.y_centre + b.heave_offset;
  if (!d.legacy && c.dx > 0) {
    const double shift = d.skirt_layers % 2 == 0 ? 0.0 : 0.5;
    d.x0 = (std::round(b.x0 / c.dx - shift) + shift) * c.dx;
    // likewise the float's bottom, for a boom free to heave, which then settles where its
    // buoyancy says (a held boom stays where it is designed to be)
    if (b.free_heave) {
      const double bottom = d.y_start - 0.5 * H;
      d.y_start += std::round(bottom / c.dx) * c.dx - bottom;
    }
  }
  d.draft = lowest - (d.y_centre - b.waterline);
  d.freeboard = (d.y_centre + 0.5 * H) - b.waterline;
  return d;
}

Boom::Boom(int index, const BoomDef& def, const BoomDesign& design, Vec2 gravity)
    : RigidBody(index, "boom"), def_(def), design_(design), g_(gravity[1]) {
  ramp_ = tow_ramp(def);
  def_.x0 = design.x0;
  xc = def_.x0;
  yc = design.y_start;
  y_design = design.y_centre;
  freeboard = design.freeboard;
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
      {
        const int layers = design_.skirt_layers;
        for (int k = 0; k < layers; ++k) {
          const double off = (k - 0.5 * (layers - 1)) * dx;
          for (long i = 0; i < n; ++i) {
            const double s = (static_cast<double>(i) + 0.5) * step;
            add_local(tx * s + nx_ * off, -0.5 * bd.float_height + ty * s + ny_ * off);
          }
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
  mass = design_.from_particles ? rho_water * vol : design_.mass;
  if (design_.legacy) {
    // the extents of the particles
    draft = -(lymin - 0.5 * dx);
    x_trail_local = lxmax + 0.5 * dx;
    y_skirt_local = lymin - 0.5 * dx;
    y_top_local = lymax + 0.5 * dx;
  } else {
    // the extents of the boom as designed, the same at every dx
    const double a = def_.skirt_angle_deg * std::numbers::pi / 180.0, L = std::max(0.0, def_.skirt_length);
    draft = design_.draft;
    x_trail_local = std::max(0.5 * def_.float_width, L * std::sin(a) + 0.5 * def_.skirt_thickness);
    y_skirt_local = -0.5 * def_.float_height - L * std::cos(a);
    y_top_local = 0.5 * def_.float_height;
  }
  double I = 0;
  for (std::size_t i = start; i < P.size(); ++i) I += (P.lx[i] * P.lx[i] + P.ly[i] * P.ly[i]);
  inertia = I * mass / static_cast<double>(P.size() - start);
  if (design_.legacy) freeboard = y_top_local;  // the float's centre at the waterline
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
  // each kick applies the force of its instant over dt: the same weights give the mean force
  impulse_x_ += fx * dt;
  impulse_y_ += fluid_fy() * dt;
  impulse_t_ += dt;
  if (def_.free_heave) {
    acc_y = fluid_fy() / mass + g_;
    vy += dt * acc_y;
  }
  if (def_.free_rotation) {
    acc_theta = torque / inertia;
    omega += dt * acc_theta;
  }
  place_particles(S);
}

void Boom::drift(System& S, double dt) {
  const double t1 = S.t + dt;
  if (t_rise_ < 0) {
    xc = tow_position(def_.x0, def_.speed, def_.ramp, t1);
    vx = -tow_speed(def_.speed, def_.ramp, t1);
    acc_x = def_.ramp > 0 && t1 < def_.ramp ? -def_.speed / def_.ramp : 0.0;  // the tow's ramp
  } else {
    // a speed that rises: the position is the exact integral of the speed since t = 0, and the
    // acceleration that of the start-up and the rise (none once it has reached speed_max)
    xc = def_.x0 - ramp_.distance(t1, t_rise_);
    vx = -ramp_.speed(t1, t_rise_);
    acc_x = -ramp_.slope(t1, t_rise_);
  }
  if (def_.free_heave) yc += dt * vy;
  if (def_.free_rotation) theta += dt * omega;
  place_particles(S);
}

Vec2 Boom::take_mean_force() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec2 f = impulse_t_ > 0 ? Vec2{impulse_x_ / impulse_t_, impulse_y_ / impulse_t_} : Vec2{nan, nan};
  impulse_x_ = impulse_y_ = impulse_t_ = 0;
  return f;
}

void Boom::begin_speed_rise(double t) {
  if (def_.speed_ramp > 0 && t_rise_ < 0) t_rise_ = t;
}

void Boom::save(ArchiveWriter& w) const {
  RigidBody::save(w);
  // after the body's pose, in this order: the impulses since take_mean_force, then the start of
  // the speed's rise (negative when it has not started or the case has no boom.speed_ramp)
  for (double v : {impulse_x_, impulse_y_, impulse_t_, t_rise_}) w.pod(v);
}

void Boom::load(ArchiveReader& r) {
  RigidBody::load(r);
  for (double* v : {&impulse_x_, &impulse_y_, &impulse_t_, &t_rise_}) *v = r.pod<double>();
}

}  // namespace boomsph

// Building the initial particles of a case: fluid regions, walls, the flume, the flap,
// the boom, hydrostatic initial density, sound speed and domain.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <unordered_map>

#include "boomsph/error.hpp"
#include "boomsph/geometry.hpp"
#include "boomsph/simulation.hpp"

namespace boomsph {

namespace {

struct Seeder {
  Particles& P;
  double dx;
  double rho_wall;
  void fluid(double x, double y, double vx, double vy, int phase, double rho0) {
    P.add(x, y, vx, vy, rho0, rho0 * dx * dx, phase, Kind::Fluid);
  }
  void wall(double x, double y, Kind k = Kind::Wall, int body = -1) {
    P.add(x, y, 0, 0, rho_wall, rho_wall * dx * dx, -1, k, body);
  }
};

void fill_region(const FluidRegion& r, double dx, std::vector<Vec2>& out) {
  Vec2 lo = r.min, hi = r.max;
  if (!r.is_box) {
    lo = {1e300, 1e300};
    hi = {-1e300, -1e300};
    for (const auto& q : r.polygon) {
      lo = {std::min(lo[0], q[0]), std::min(lo[1], q[1])};
      hi = {std::max(hi[0], q[0]), std::max(hi[1], q[1])};
    }
  }
  const double nxd = std::floor((hi[0] - lo[0]) / dx + 1e-9), nyd = std::floor((hi[1] - lo[1]) / dx + 1e-9);
  if (nxd * nyd > 2.0e8)
    throw CaseError(fmt::format("{}: the region holds {:.3g} particles at dx = {}: more than this machine can "
                                "hold (limit 2e8); raise resolution.dx", r.where, nxd * nyd, dx));
  if (!(nxd >= 1 && nyd >= 1)) return;
  const long nx = static_cast<long>(nxd), ny = static_cast<long>(nyd);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const Vec2 q{lo[0] + (static_cast<double>(i) + 0.5) * dx, lo[1] + (static_cast<double>(j) + 0.5) * dx};
      if (r.is_box || point_in_polygon(r.polygon, q)) out.push_back(q);
    }
}

/// An upper bound on the particles a case creates, from its geometry alone (nothing allocated),
/// and on the work of placing them (point-in-polygon tests, one per polygon edge).
struct Estimate {
  double total = 0;
  double largest = 0;        // the biggest contributor ...
  std::string largest_part;  // ... and what it is, for the message
  double work = 0;
  double largest_work = 0;
  std::string work_part;
  void add(double n, const std::string& part) {
    total += n;
    if (n > largest) largest = n, largest_part = part;
  }
  void add_work(double w, const std::string& part) {
    work += w;
    if (w > largest_work) largest_work = w, work_part = part;
  }
};

Estimate estimate_particles(const Case& c) {
  const double dx = c.dx;
  Estimate e;
  auto bbox_cells = [&](const Polygon& poly) {
    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto& q : poly) {
      lo = {std::min(lo[0], q[0]), std::min(lo[1], q[1])};
      hi = {std::max(hi[0], q[0]), std::max(hi[1], q[1])};
    }
    return poly.empty() ? 0.0 : (std::floor((hi[0] - lo[0]) / dx) + 1) * (std::floor((hi[1] - lo[1]) / dx) + 1);
  };
  auto region_cells = [&](const FluidRegion& r) {
    if (!r.is_box) return bbox_cells(r.polygon);
    return (std::floor((r.max[0] - r.min[0]) / dx) + 1) * (std::floor((r.max[1] - r.min[1]) / dx) + 1);
  };
  auto line_cells = [&](const Polygon& pts) {
    double n = 0;
    for (std::size_t s = 0; s + 1 < pts.size(); ++s)
      n += std::hypot(pts[s + 1][0] - pts[s][0], pts[s + 1][1] - pts[s][1]) / dx + 1;
    return n;
  };
  double fluid = 0;  // fluid particles placed so far: each region tests them all (it replaces them)
  if (c.flume.enabled) {
    const FlumeDef& f = c.flume;
    fluid = (f.length / dx + 1) * (f.depth / dx + 1);
    e.add(fluid + f.layers * (f.length / dx + 3.0 * f.layers + 2.0 * (f.wall_height / dx + 1)), "[flume]");
  }
  auto region = [&](const FluidRegion& r, const char* section) {
    const double n = region_cells(r);
    const std::string part = fmt::format("{} {}", section, r.where);
    e.add(n, part);
    e.add_work((fluid + n) * (r.is_box ? 1.0 : static_cast<double>(r.polygon.size())), part);
    fluid += n;
  };
  for (const auto& r : c.fluids) region(r, "[[fluid]]");
  for (const auto& r : c.slicks) region(r, "[[slick]]");
  for (const auto& w : c.walls) {
    double n = 0;
    switch (w.type) {
      case WallDef::Type::Box:
        n = w.layers * (2.0 * ((w.max[0] - w.min[0]) / dx + 2.0 * w.layers + 1) + 2.0 * ((w.max[1] - w.min[1]) / dx + 1));
        break;
      case WallDef::Type::Polyline: n = w.layers * line_cells(w.points); break;
      case WallDef::Type::Polygon:
        n = bbox_cells(w.points);
        e.add_work(n * static_cast<double>(w.points.size()), fmt::format("[[walls]] {}", w.where));
        break;
    }
    e.add(n, fmt::format("[[walls]] {}", w.where));
  }
  if (c.wavemaker.enabled) e.add(c.wavemaker.layers * (c.wavemaker.height / dx + 1), "[wavemaker]");
  if (c.boom.enabled) {
    const BoomDef& b = c.boom;
    double n = 0;
    if (b.shapes.empty())
      n = (b.float_width / dx + 1) * (b.float_height / dx + 1) + b.layers * (b.skirt_length / dx + 1);
    else
      for (const auto& poly : b.shapes) {
        n += bbox_cells(poly);
        e.add_work(bbox_cells(poly) * static_cast<double>(poly.size()), "[[boom.shape]]");
      }
    e.add(n, "[boom]");
  }
  return e;
}

/// The memory a run may plan for: 16 GB, or 80% of this machine's memory if that is less.
double memory_limit_bytes() {
  double limit = 16.0e9;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) limit = std::min(limit, 0.8 * static_cast<double>(pages) * static_cast<double>(page));
  return limit;
}

}  // namespace

Simulation::Simulation(const Case& c) : case_(c) {
  for (const auto& ph : case_.phases) {
    rho0_.push_back(ph.rho0);
    nu_.push_back(ph.nu);
    mu_.push_back(ph.rho0 * ph.nu);
  }
  K_ = Kernel(case_.kernel, case_.h());
  setup_particles();
  setup_bodies();
  next_id_ = static_cast<long>(P_.size());
  if (case_.inlet.enabled)
    inlet_planned_ = rho0_[static_cast<std::size_t>(case_.inlet.phase)] * case_.inlet.width * case_.inlet.speed *
                     case_.inlet.duration;

  // sound speed: c = 10 max(sqrt(2 g H), largest imposed speed) unless set
  double ymin = 1e300, ymax = -1e300;
  for (std::size_t i = 0; i < P_.size(); ++i)
    if (P_.is_fluid(i)) {
      ymin = std::min(ymin, P_.y[i]);
      ymax = std::max(ymax, P_.y[i]);
    }
  if (case_.flume.enabled) ymax = std::max(ymax, case_.flume.depth), ymin = std::min(ymin, 0.0);
  const double H = (ymax > ymin) ? (ymax - ymin + case_.dx) : case_.dx;
  const double g = std::hypot(case_.gravity[0], case_.gravity[1]);
  double umax = std::sqrt(2.0 * g * H);
  for (const auto& f : case_.fluids) umax = std::max(umax, std::hypot(f.velocity[0], f.velocity[1]));
  if (case_.boom.enabled) umax = std::max(umax, std::abs(case_.boom.speed));
  if (case_.inlet.enabled) umax = std::max(umax, case_.inlet.speed);
  if (case_.wavemaker.enabled)
    umax = std::max(umax, std::abs(case_.wavemaker.amplitude_deg) * std::numbers::pi / 180.0 * 2.0 *
                              std::numbers::pi / case_.wavemaker.period * case_.wavemaker.height);
  c0_ = case_.sound_speed > 0 ? case_.sound_speed : 10.0 * umax;
  if (!(c0_ > 0))
    throw CaseError(fmt::format("{}: key 'physics.sound_speed': cannot be chosen automatically without gravity "
                                "or imposed speeds; set it", case_.file));
  still_level_ = case_.flume.enabled ? case_.flume.depth : ymax + 0.5 * case_.dx;

  hydrostatic_init();
  if (case_.scheme == Case::Scheme::Verlet) P_.enable_two_level();
  if (case_.smagorinsky_cs > 0) P_.enable_turbulence();
  phase_mass0_.assign(case_.phases.size(), 0.0);
  for (std::size_t i = 0; i < P_.size(); ++i)
    if (P_.is_fluid(i)) phase_mass0_[static_cast<std::size_t>(P_.phase[i])] += P_.mass[i];

  // domain
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i < P_.size(); ++i) {
    x0 = std::min(x0, P_.x[i]);
    x1 = std::max(x1, P_.x[i]);
    y0 = std::min(y0, P_.y[i]);
    y1 = std::max(y1, P_.y[i]);
  }
  Vec2 dmin, dmax;
  if (case_.domain_auto) {
    const double m = 2.0 * K_.support();
    double top = y1 + std::max(0.5 * (y1 - y0), m);
    if (case_.boom.enabled) top += case_.boom.float_height;
    dmin = {x0 - m, y0 - m};
    dmax = {x1 + m, top};
  } else {
    dmin = case_.domain_min;
    dmax = case_.domain_max;
    for (std::size_t i = 0; i < P_.size(); ++i)
      if (!(P_.x[i] >= dmin[0] && P_.x[i] <= dmax[0] && P_.y[i] >= dmin[1] && P_.y[i] <= dmax[1]))
        throw CaseError(fmt::format("{}: key '{}': a particle at ({:.4g}, {:.4g}) lies outside the domain "
                                    "[{}, {}] x [{}, {}]", case_.file,
                                    (P_.x[i] < dmin[0] || P_.y[i] < dmin[1]) ? "domain.min" : "domain.max", P_.x[i],
                                    P_.y[i], dmin[0], dmax[0], dmin[1], dmax[1]));
  }
  try {
    // cells (and the neighbour-list radius) the support plus a skin: the list stays valid over
    // several steps (Simulation::update_neighbours), and at least for the rest of a step after
    // a rebuild at the half step (no particle moves more than cfl*h/2 in half a step)
    grid_.init(dmin[0], dmin[1], dmax[0], dmax[1], K_.support() * (1.0 + std::max(0.1, 0.5 * case_.cfl)),
               case_.periodic_x);
  } catch (const std::invalid_argument& e) {
    throw CaseError(fmt::format("{}: key 'domain': {}", case_.file, e.what()));
  }
  update_pressure();
}

void Simulation::setup_particles() {
  const double dx = case_.dx;
  const double rho_wall = case_.phases.front().rho0;
  Seeder S{P_, dx, rho_wall};

  // Estimate the particle count before allocating anything big.
  const Estimate est = estimate_particles(case_);
  const double estimate = est.total;
  const double bytes_per_particle = 400;
  const double limit_bytes = memory_limit_bytes();
  if (estimate * bytes_per_particle > limit_bytes)
    throw CaseError(fmt::format("{}: key 'resolution.dx': dx = {} gives about {:.3g} particles ({:.3g} of them in {}), "
                                "which would need about {:.3g} GB of memory (limit {:.3g} GB); raise dx",
                                case_.file, dx, estimate, est.largest, est.largest_part,
                                estimate * bytes_per_particle / 1e9, limit_bytes / 1e9));
  // about 1e10 point-in-polygon tests take some ten seconds or more: refuse rather than hang
  if (est.work > 1.0e10)
    throw CaseError(fmt::format("{}: key 'resolution.dx': placing the particles would take about {:.3g} "
                                "point-in-polygon tests (most in {}; limit 1e10): use polygons with fewer points, "
                                "fewer regions, or a larger dx", case_.file, est.work, est.work_part));
  P_.reserve(static_cast<std::size_t>(estimate * 1.2) + 1024);

  std::vector<Vec2> pts;
  // A later region replaces the fluid of earlier ones inside its shape.
  auto add_fluid_region = [&](const FluidRegion& r) {
    std::vector<std::uint8_t> drop(P_.size(), 0);
    bool any = false;
    for (std::size_t i = 0; i < P_.size(); ++i) {
      const Vec2 q{P_.x[i], P_.y[i]};
      const bool inside = r.is_box ? (q[0] > r.min[0] && q[0] < r.max[0] && q[1] > r.min[1] && q[1] < r.max[1])
                                   : point_in_polygon(r.polygon, q);
      if (inside) drop[i] = 1, any = true;
    }
    if (any) P_.remove_if(drop);
    pts.clear();
    fill_region(r, dx, pts);
    for (const auto& q : pts)
      S.fluid(q[0], q[1], r.velocity[0], r.velocity[1], r.phase, rho0_[static_cast<std::size_t>(r.phase)]);
  };

  if (case_.flume.enabled) {
    FluidRegion water;
    water.phase = case_.phase_index("water");
    water.min = {0.0, 0.0};
    water.max = {case_.flume.length, case_.flume.depth};
    water.where = case_.file + " [flume]";
    add_fluid_region(water);
  }
  for (const auto& f : case_.fluids) add_fluid_region(f);
  for (const auto& s : case_.slicks) add_fluid_region(s);

  // walls
  auto wall_box = [&](const WallDef& w) {
    const int L = w.layers;
    const long nx = std::lround((w.max[0] - w.min[0]) / dx), ny = std::lround((w.max[1] - w.min[1]) / dx);
    for (int k = 0; k < L; ++k) {
      const double off = (k + 0.5) * dx;
      for (long i = -L; i < nx + L; ++i) {
        const double x = w.min[0] + (static_cast<double>(i) + 0.5) * dx;
        S.wall(x, w.min[1] - off);
        if (!w.open_top) S.wall(x, w.max[1] + off);
      }
      for (long j = 0; j < ny; ++j) {
        const double y = w.min[1] + (static_cast<double>(j) + 0.5) * dx;
        S.wall(w.min[0] - off, y);
        S.wall(w.max[0] + off, y);
      }
    }
  };
  auto wall_polyline = [&](const Polygon& pts_, int layers, bool right, Kind kind, int body) {
    for (std::size_t s = 0; s + 1 < pts_.size(); ++s) {
      const Vec2 a = pts_[s], b = pts_[s + 1];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      if (len <= 0) continue;
      const double tx = (b[0] - a[0]) / len, ty = (b[1] - a[1]) / len;
      // normal to the right of the walking direction
      const double nx_ = right ? ty : -ty, ny_ = right ? -tx : tx;
      const long n = std::max(1L, std::lround(len / dx));
      const double step = len / static_cast<double>(n);
      for (int k = 0; k < layers; ++k)
        for (long i = 0; i < n; ++i) {
          const double sx = (static_cast<double>(i) + 0.5) * step;
          S.wall(a[0] + tx * sx + nx_ * (k + 0.5) * dx, a[1] + ty * sx + ny_ * (k + 0.5) * dx, kind, body);
        }
    }
  };
  auto wall_polygon = [&](const Polygon& poly, Kind kind, int body, const std::string& where) {
    FluidRegion r;
    r.is_box = false;
    r.polygon = poly;
    r.where = where;
    pts.clear();
    fill_region(r, dx, pts);
    for (const auto& q : pts) S.wall(q[0], q[1], kind, body);
  };

  const std::size_t first_solid = P_.size();
  if (case_.flume.enabled) {
    const FlumeDef& f = case_.flume;
    const int L = f.layers;
    const long nx = std::lround(f.length / dx), ny = std::lround(f.wall_height / dx);
    for (int k = 0; k < L; ++k) {
      const double off = (k + 0.5) * dx;
      for (long i = -2 * L; i < nx + L; ++i) S.wall((static_cast<double>(i) + 0.5) * dx, -off);
      for (long j = 0; j < ny; ++j) {
        const double y = (static_cast<double>(j) + 0.5) * dx;
        S.wall(f.length + off, y);
        if (!case_.wavemaker.enabled) S.wall(-off, y);
      }
    }
  }
  for (const auto& w : case_.walls) {
    switch (w.type) {
      case WallDef::Type::Box: wall_box(w); break;
      case WallDef::Type::Polyline: wall_polyline(w.points, w.layers, w.side == "right", Kind::Wall, -1); break;
      case WallDef::Type::Polygon: wall_polygon(w.points, Kind::Wall, -1, w.where); break;
    }
  }

  // bodies: the flap and the boom (body-frame coordinates in lx, ly)
  if (case_.wavemaker.enabled) {
    const WaveMakerDef& w = case_.wavemaker;
    const long ny = std::lround(w.height / dx);
    for (int k = 0; k < w.layers; ++k)
      for (long j = 0; j < ny; ++j) {
        const double lx = -(k + 0.5) * dx, ly = (static_cast<double>(j) + 0.5) * dx;
        const std::size_t i = P_.add(w.hinge_x + lx, w.hinge_y + ly, 0, 0, rho_wall, rho_wall * dx * dx, -1,
                                     Kind::Body, static_cast<int>(bodies_.size()));
        P_.lx[i] = lx;
        P_.ly[i] = ly;
      }
    Body b;
    b.type = Body::Type::Flap;
    b.name = "flap";
    b.xc = w.hinge_x;
    b.yc = w.hinge_y;
    bodies_.push_back(b);
  }
  if (case_.boom.enabled) {
    const BoomDef& bd = case_.boom;
    const int bi = static_cast<int>(bodies_.size());
    const std::size_t start = P_.size();
    const double yc = bd.waterline;
    auto add_local = [&](double lx, double ly) {
      const std::size_t i = P_.add(bd.x0 + lx, yc + ly, 0, 0, rho_wall, rho_wall * dx * dx, -1, Kind::Body, bi);
      P_.lx[i] = lx;
      P_.ly[i] = ly;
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
      for (const auto& poly : bd.shapes) {
        FluidRegion r;
        r.is_box = false;
        r.polygon = poly;
        r.where = case_.file + ": key 'boom.shape'";
        pts.clear();
        fill_region(r, dx, pts);
        for (const auto& q : pts) add_local(q[0], q[1]);
      }
    }
    if (P_.size() == start)
      throw CaseError(fmt::format("{}: key '{}': the boom shape holds no particle at dx = {}", case_.file,
                                  bd.shapes.empty() ? "boom.float_width" : "boom.shape", dx));
    Body b;
    b.type = Body::Type::Boom;
    b.name = "boom";
    b.xc = bd.x0;
    b.yc = yc;
    b.y_design = yc;
    double vol = 0, lymin = 1e300, lymax = -1e300, lxmax = -1e300;
    for (std::size_t i = start; i < P_.size(); ++i) {
      const double frac = std::clamp((0.0 - (P_.ly[i] - 0.5 * dx)) / dx, 0.0, 1.0);
      vol += frac * dx * dx;
      lymin = std::min(lymin, P_.ly[i]);
      lymax = std::max(lymax, P_.ly[i]);
      lxmax = std::max(lxmax, P_.lx[i]);
    }
    b.mass = bd.mass > 0 ? bd.mass : case_.phases[static_cast<std::size_t>(case_.phase_index("water"))].rho0 * vol;
    b.draft = -(lymin - 0.5 * dx);
    b.x_trail_local = lxmax + 0.5 * dx;
    b.y_skirt_local = lymin - 0.5 * dx;
    b.y_top_local = lymax + 0.5 * dx;
    double I = 0;
    for (std::size_t i = start; i < P_.size(); ++i) I += (P_.lx[i] * P_.lx[i] + P_.ly[i] * P_.ly[i]);
    b.inertia = I * b.mass / static_cast<double>(P_.size() - start);
    bodies_.push_back(b);
    // the boom must sit inside the flume
    for (std::size_t i = start; i < P_.size(); ++i)
      if (P_.x[i] < 0 || P_.x[i] > case_.flume.length || P_.y[i] < 0)
        throw CaseError(fmt::format("{}: key '{}': the boom reaches outside the flume (a particle at "
                                    "({:.3f}, {:.3f})); move boom.x0 or shorten the skirt", case_.file,
                                    P_.y[i] < 0 ? "boom.skirt_length" : "boom.x0", P_.x[i], P_.y[i]));
  }
  for (auto& b : bodies_) b.particles = 0;
  for (std::size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] >= 0) ++bodies_[static_cast<std::size_t>(P_.body[i])].particles;

  // Remove fluid particles that overlap solids (closer than 0.9 dx).
  {
    const std::size_t n = P_.size();
    std::unordered_map<long long, std::vector<std::size_t>> cells;
    auto key = [&](long long a, long long b) { return (a << 32) ^ (b + 1000000000LL); };
    for (std::size_t i = first_solid; i < n; ++i)
      cells[key(static_cast<long long>(std::floor(P_.x[i] / dx)), static_cast<long long>(std::floor(P_.y[i] / dx)))].push_back(i);
    std::vector<std::uint8_t> drop(n, 0);
    for (std::size_t i = 0; i < first_solid; ++i) {
      const long long cx = static_cast<long long>(std::floor(P_.x[i] / dx)), cy = static_cast<long long>(std::floor(P_.y[i] / dx));
      for (long long a = -1; a <= 1 && !drop[i]; ++a)
        for (long long b = -1; b <= 1 && !drop[i]; ++b) {
          auto it = cells.find(key(cx + a, cy + b));
          if (it == cells.end()) continue;
          for (std::size_t j : it->second)
            if (std::hypot(P_.x[i] - P_.x[j], P_.y[i] - P_.y[j]) < 0.9 * dx) {
              drop[i] = 1;
              break;
            }
        }
    }
    P_.remove_if(drop);
  }
  for (std::size_t i = 0; i < P_.size(); ++i) P_.id[i] = static_cast<std::int32_t>(i);

  if (fluid_count() == 0)
    throw CaseError(fmt::format("{}: the geometry yields no fluid particles at resolution.dx = {} (the {} smaller "
                                "than dx, or inside walls)",
                                case_.fluids.empty() ? case_.file + ": key 'flume.depth'" : case_.fluids.front().where,
                                dx, case_.fluids.empty() ? "water is" : "[[fluid]] regions are"));
}

void Simulation::setup_bodies() {
  place_body_particles();
}

void Simulation::hydrostatic_init() {
  const double g = -case_.gravity[1];
  if (!case_.hydrostatic_init || g <= 0) {
    for (std::size_t i = 0; i < P_.size(); ++i)
      if (P_.is_fluid(i)) P_.mass[i] = P_.rho[i] * case_.dx * case_.dx;
    return;
  }
  const double dx = case_.dx;
  // columns of width dx; pressure from the weight of the particles above in the column
  std::map<long, std::vector<std::size_t>> cols;
  for (std::size_t i = 0; i < P_.size(); ++i)
    if (P_.is_fluid(i)) cols[std::lround(std::floor(P_.x[i] / dx))].push_back(i);
  const double c2 = c0_ * c0_;
  for (auto& [k, v] : cols) {
    std::sort(v.begin(), v.end(), [&](std::size_t a, std::size_t b) { return P_.y[a] > P_.y[b]; });
    double p_above = 0;
    for (std::size_t i : v) {
      const double r0 = rho0_[static_cast<std::size_t>(P_.phase[i])];
      const double p = p_above + 0.5 * r0 * g * dx;
      P_.rho[i] = r0 + p / c2;
      P_.mass[i] = P_.rho[i] * dx * dx;
      p_above = p + 0.5 * r0 * g * dx;
    }
  }
}

}  // namespace boomsph

// Building a case's particles and components: fluid regions, walls, the flume, the flap and the
// boom; the initial (hydrostatic) density, the sound speed and the domain.
#include "flume/simulation.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "core/errors.hpp"
#include "core/grid.hpp"
#include "core/passes.hpp"
#include "core/refine.hpp"
#include "flume/absorber.hpp"
#include "flume/boom.hpp"
#include "flume/current.hpp"
#include "flume/flap.hpp"
#include "flume/geometry.hpp"
#include "flume/inlet.hpp"
#include "flume/oil.hpp"
#include "flume/refine_roles.hpp"
#include "flume/spray_outlet.hpp"

namespace boomsph {

namespace {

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

/// The fluid of the flume, the [[fluid]] regions and the slicks; a later region replaces the
/// fluid of earlier ones inside its shape.
void place_fluid(const Case& c, Seeder& S) {
  std::vector<Vec2> pts;
  auto add_fluid_region = [&](const FluidRegion& r) {
    Particles& P = S.P;
    std::vector<std::uint8_t> drop(P.size(), 0);
    bool any = false;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec2 q{P.x[i], P.y[i]};
      const bool inside = r.is_box ? (q[0] > r.min[0] && q[0] < r.max[0] && q[1] > r.min[1] && q[1] < r.max[1])
                                   : point_in_polygon(r.polygon, q);
      if (inside) drop[i] = 1, any = true;
    }
    if (any) P.remove_if(drop);
    pts.clear();
    fill_region(r, S.dx, pts);
    for (const auto& q : pts)
      S.fluid(q[0], q[1], r.velocity[0], r.velocity[1], r.phase, c.phases[static_cast<std::size_t>(r.phase)].rho0);
  };
  if (c.flume.enabled) {
    FluidRegion water;
    water.phase = c.carrier_phase();
    water.min = {0.0, 0.0};
    water.max = {c.flume_length(), c.flume.depth};
    water.where = c.file + " [flume]";
    add_fluid_region(water);
  }
  for (const auto& f : c.fluids) add_fluid_region(f);
  for (const auto& s : c.slicks) add_fluid_region(s);
}

/// The fixed walls: the flume's bottom and end walls (the left one only without a flap) and the
/// [[walls]] entries.
void place_walls(const Case& c, Seeder& S) {
  const double dx = S.dx;
  std::vector<Vec2> pts;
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
  auto wall_polyline = [&](const Polygon& pts_, int layers, bool right) {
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
          S.wall(a[0] + tx * sx + nx_ * (k + 0.5) * dx, a[1] + ty * sx + ny_ * (k + 0.5) * dx);
        }
    }
  };
  if (c.flume.enabled && c.current.enabled) {
    // periodic: the bottom alone, one row a spacing across exactly the flume's length
    const long nx = std::lround(c.flume_length() / dx);
    for (int k = 0; k < c.flume.layers; ++k)
      for (long i = 0; i < nx; ++i) S.wall((static_cast<double>(i) + 0.5) * dx, -(k + 0.5) * dx);
  } else if (c.flume.enabled) {
    const FlumeDef& f = c.flume;
    const int L = f.layers;
    const double length = c.flume_length();
    const long nx = std::lround(length / dx), ny = std::lround(f.wall_height / dx);
    for (int k = 0; k < L; ++k) {
      const double off = (k + 0.5) * dx;
      for (long i = -2 * L; i < nx + L; ++i) S.wall((static_cast<double>(i) + 0.5) * dx, -off);
      for (long j = 0; j < ny; ++j) {
        const double y = (static_cast<double>(j) + 0.5) * dx;
        S.wall(length + off, y);
        if (!c.wavemaker.enabled) S.wall(-off, y);
      }
    }
  }
  for (const auto& w : c.walls) {
    switch (w.type) {
      case WallDef::Type::Box: wall_box(w); break;
      case WallDef::Type::Polyline: wall_polyline(w.points, w.layers, w.side == "right"); break;
      case WallDef::Type::Polygon:
        pts.clear();
        fill_polygon(w.points, dx, w.where, pts);
        for (const auto& q : pts) S.wall(q[0], q[1]);
        break;
    }
  }
}

/// Remove the fluid particles (those before first_solid) closer than 0.9 dx to a solid one.
void remove_overlaps(Particles& P, std::size_t first_solid, double dx) {
  const std::size_t n = P.size();
  std::vector<std::uint8_t> solid(n, 0);
  std::fill(solid.begin() + static_cast<std::ptrdiff_t>(first_solid), solid.end(), std::uint8_t{1});
  // cells of dx, fewer where the walls are sparse in their box (the same particles are found)
  const PointGrid cells(P.x, P.y, dx, solid, PointGrid::cell_cap(n - first_solid));
  std::vector<std::uint8_t> drop(n, 0);
  for (std::size_t i = 0; i < first_solid; ++i)
    cells.for_each_candidate(P.x[i], P.y[i], [&](std::uint32_t j) {
      if (!drop[i] && std::hypot(P.x[i] - P.x[j], P.y[i] - P.y[j]) < 0.9 * dx) drop[i] = 1;
    });
  P.remove_if(drop);
}

/// resolution.jitter (docs/case-format.md): every fluid particle moved from its lattice site by
/// up to `amplitude` in x and in y, each offset uniform and drawn from (seed, the particle's index)
/// alone, so that a perturbed start is the same on any machine and thread count, and a different
/// seed is another member of an ensemble of runs.
void jitter_fluid(Particles& P, double amplitude, std::int64_t seed) {
  if (!(amplitude > 0)) return;
  // splitmix64: a well-mixed 64-bit value from a counter
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  auto uniform = [&](std::uint64_t k) {  // in [-1, 1)
    return static_cast<double>(mix(k) >> 11) * 0x1.0p-52 - 1.0;
  };
  const std::uint64_t base = mix(static_cast<std::uint64_t>(seed));
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i)) {
      P.x[i] += amplitude * uniform(base ^ (2 * static_cast<std::uint64_t>(i)));
      P.y[i] += amplitude * uniform(base ^ (2 * static_cast<std::uint64_t>(i) + 1));
    }
}

/// c = 10 max(sqrt(2 g H), largest imposed speed) unless physics.sound_speed is set
/// (docs/model.md §2).
double choose_sound_speed(const Case& c, const Particles& P) {
  double ymin = 1e300, ymax = -1e300;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i)) {
      ymin = std::min(ymin, P.y[i]);
      ymax = std::max(ymax, P.y[i]);
    }
  if (c.flume.enabled) ymax = std::max(ymax, c.flume.depth), ymin = std::min(ymin, 0.0);
  const double H = (ymax > ymin) ? (ymax - ymin + c.dx) : c.dx;
  const double g = std::hypot(c.gravity[0], c.gravity[1]);
  double umax = std::sqrt(2.0 * g * H);
  for (const auto& f : c.fluids) umax = std::max(umax, std::hypot(f.velocity[0], f.velocity[1]));
  if (c.boom.enabled) umax = std::max(umax, std::abs(c.boom.speed));
  if (c.inlet.enabled) umax = std::max(umax, c.inlet.speed);
  if (c.boom.enabled && c.boom.speed_ramp > 0 && std::isfinite(c.boom.speed_max))
    umax = std::max(umax, c.boom.speed_max);
  if (c.current.enabled) {
    umax = std::max(umax, c.current.speed);
    if ((c.current.speed_ramp > 0 || c.current.speed_step > 0) && std::isfinite(c.current.speed_max))
      umax = std::max(umax, c.current.speed_max);
  }
  if (c.wavemaker.enabled)
    umax = std::max(umax, std::abs(c.wavemaker.amplitude_deg) * std::numbers::pi / 180.0 * 2.0 * std::numbers::pi /
                              c.wavemaker.period * c.wavemaker.height);
  const double c0 = c.sound_speed > 0 ? c.sound_speed : 10.0 * umax;
  if (!(c0 > 0))
    throw CaseError(fmt::format("{}: key 'physics.sound_speed': cannot be chosen automatically without gravity "
                                "or imposed speeds; set it", c.file));
  return c0;
}

/// Hydrostatic initial density: in columns of width dx, the pressure of the particles above,
/// rho = rho0 + p / c^2, and the mass rho dx^2. A column whose top lies below the still-water
/// level (under a floating body, or below a skirt) starts with the pressure of the water that body
/// displaces, rho_w g (still level - top): a body at rest at its design waterline is in equilibrium
/// with the water around it.
void hydrostatic_init(const Case& c, Particles& P, double c0, double still_level) {
  const double g = -c.gravity[1];
  if (!c.hydrostatic_init || g <= 0) {
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) P.mass[i] = P.rho[i] * c.dx * c.dx;
    return;
  }
  const double dx = c.dx;
  std::map<long, std::vector<std::size_t>> cols;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.is_fluid(i)) cols[std::lround(std::floor(P.x[i] / dx))].push_back(i);
  const double c2 = c0 * c0;
  const int w = c.carrier_phase();
  const double rho_w = c.phases[static_cast<std::size_t>(w >= 0 ? w : 0)].rho0;
  for (auto& [k, v] : cols) {
    std::sort(v.begin(), v.end(), [&](std::size_t a, std::size_t b) { return P.y[a] > P.y[b]; });
    double p_above = std::max(0.0, rho_w * g * (still_level - (P.y[v.front()] + 0.5 * dx)));
    for (std::size_t i : v) {
      const double r0 = c.phases[static_cast<std::size_t>(P.phase[i])].rho0;
      const double p = p_above + 0.5 * r0 * g * dx;
      P.rho[i] = r0 + p / c2;
      P.mass[i] = P.rho[i] * dx * dx;
      p_above = p + 0.5 * r0 * g * dx;
    }
  }
}

/// [[refine]] (docs/model.md §2.7). Each spacing is a lattice of its own, and the two interact
/// only through passive particles, whose density and velocity are interpolated from the other
/// spacing's active particles (core/passes couple_spacings):
/// - a fluid particle inside a box is split into four of spacing dx / 2 (core/refine.hpp), active;
///   it stays as a passive coarse particle where it lies within 4h of the box's edge, and is
///   removed deeper inside;
/// - a fluid particle outside a box, within 4h_fine + dx / 2 of it, stays active and is split into
///   four passive fine ones.
/// Two supports each: the active particles of a spacing have their neighbours within one support
/// of the edge, and those passive neighbours a whole neighbourhood of their own (a correction
/// matrix and a kernel sum as in the bulk; with one support they were one-sided, and the still
/// tank's motion grew).
/// During the run the roles follow the particles (RefineRoles, core/refine.hpp assign_roles).
/// With the hydrostatic start each fine particle takes the density of its own depth,
/// rho_parent - rho0 g (y - y_parent) / c^2, and the mass rho (dx / 2)^2 (the four together keep the
/// parent's mass). Stage 1 keeps the walls and bodies at one spacing: a solid particle within 2h of
/// a box is refused.
/// The case's [[refine]] boxes as core/refine.hpp has them.
std::vector<RefineBox> refine_boxes(const Case& c) {
  std::vector<RefineBox> boxes;
  for (const auto& r : c.refines) boxes.push_back({r.min[0], r.min[1], r.max[0], r.max[1]});
  return boxes;
}

void refine_fluid(const Case& c, Particles& P, double c0) {
  if (c.refines.empty()) return;
  const double h = c.h(), dx = c.dx;
  for (const auto& r : c.refines)
    for (std::size_t i = 0; i < P.size(); ++i)
      if (!P.is_fluid(i) && P.x[i] > r.min[0] - 2 * h && P.x[i] < r.max[0] + 2 * h && P.y[i] > r.min[1] - 2 * h &&
          P.y[i] < r.max[1] + 2 * h)
        throw CaseError(fmt::format("{}: the box comes within 2h = {:.4g} m of a wall or body particle at ({:.4f}, "
                                    "{:.4f}): the walls and bodies have one spacing, so keep the box at least 2h "
                                    "from them (refine.min, refine.max)",
                                    r.where, 2 * h, P.x[i], P.y[i]));
  P.enable_variable_h(h);
  const double g = -c.gravity[1];
  const bool hydro = c.hydrostatic_init && g > 0;
  const std::vector<RefineBox> boxes = refine_boxes(c);
  const RoleBands bands = RoleBands::of(h, dx);
  auto split_into_fine = [&](std::size_t i, bool active) {
    const double yp = P.y[i], rp = P.rho[i];
    const double r0 = c.phases[static_cast<std::size_t>(P.phase[i])].rho0;
    const std::size_t k = copy_particle(P, i), first = P.size();
    split_particle(P, k, dx);
    for (std::size_t j : {k, first, first + 1, first + 2}) {
      P.active[j] = active ? 1.0 : 0.0;
      if (hydro) {
        P.rho[j] = rp - r0 * g * (P.y[j] - yp) / (c0 * c0);
        P.mass[j] = P.rho[j] * (0.25 * dx * dx);
      }
    }
  };
  const std::size_t n = P.size();
  std::vector<std::uint8_t> drop(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!P.is_fluid(i)) continue;
    const double d = refine_edge_distance(boxes, P.x[i], P.y[i]);
    if (d < 0) {
      split_into_fine(i, true);
      if (-d < bands.coarse_band) P.active[i] = 0.0;
      else drop[i] = 1;
    } else if (d < bands.fine_band) {
      split_into_fine(i, false);
    }
  }
  drop.resize(P.size(), 0);
  P.remove_if(drop);
  for (std::size_t i = 0; i < P.size(); ++i) P.id[i] = static_cast<std::int32_t>(i);
}

/// The box the grid covers: every particle with a margin (and room above for splashes and the
/// boom), or [domain] as given.
Box domain_of(const Case& c, const Particles& P, double support) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i < P.size(); ++i) {
    x0 = std::min(x0, P.x[i]);
    x1 = std::max(x1, P.x[i]);
    y0 = std::min(y0, P.y[i]);
    y1 = std::max(y1, P.y[i]);
  }
  if (c.domain_auto) {
    const double m = 2.0 * support;
    double top = y1 + std::max(0.5 * (y1 - y0), m);
    if (c.boom.enabled) top += c.boom.float_height;
    // a current flume is periodic: its domain is the flume's length exactly
    if (c.current.enabled) return {{0.0, y0 - m}, {c.flume_length(), top}};
    return {{x0 - m, y0 - m}, {x1 + m, top}};
  }
  const Vec2 dmin = c.domain_min, dmax = c.domain_max;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!(P.x[i] >= dmin[0] && P.x[i] <= dmax[0] && P.y[i] >= dmin[1] && P.y[i] <= dmax[1]))
      throw CaseError(fmt::format("{}: key '{}': a particle at ({:.4g}, {:.4g}) lies outside the domain "
                                  "[{}, {}] x [{}, {}]", c.file,
                                  (P.x[i] < dmin[0] || P.y[i] < dmin[1]) ? "domain.min" : "domain.max", P.x[i],
                                  P.y[i], dmin[0], dmax[0], dmin[1], dmax[1]));
  return {dmin, dmax};
}

}  // namespace

Simulation::Simulation(const Case& c) : case_(c), oil_x_source_min_(oil_source_x_min(c)) {
  const double dx = case_.dx;
  const double rho_wall = case_.phases.front().rho0;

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
  Particles P;
  P.reserve(static_cast<std::size_t>(estimate * 1.2) + 1024);
  Seeder seed{P, dx, rho_wall};
  place_fluid(case_, seed);
  const std::size_t first_solid = P.size();
  place_walls(case_, seed);

  // the bodies: the flap and the boom (body-frame coordinates in lx, ly)
  std::unique_ptr<Flap> flap;
  std::unique_ptr<Boom> boom;
  int nbodies = 0;
  if (case_.wavemaker.enabled) {
    flap = std::make_unique<Flap>(nbodies++, case_.wavemaker);
    flap->add_particles(P, dx, rho_wall);
  }
  if (case_.boom.enabled) {
    const BoomDef& bd = case_.boom;
    boom = std::make_unique<Boom>(nbodies++, bd, boom_design(case_), case_.gravity);
    const std::size_t start = P.size();
    if (boom->add_particles(P, dx, rho_wall, case_.file + ": key 'boom.shape'") == 0)
      throw CaseError(fmt::format("{}: key '{}': the boom shape holds no particle at dx = {}", case_.file,
                                  bd.shapes.empty() ? "boom.float_width" : "boom.shape", dx));
    boom->set_mass_and_geometry(P, start, dx, case_.phases[static_cast<std::size_t>(case_.carrier_phase())].rho0);
    // the boom must sit inside the flume
    for (std::size_t i = start; i < P.size(); ++i)
      if (P.x[i] < 0 || P.x[i] > case_.flume_length() || P.y[i] < 0)
        throw CaseError(fmt::format("{}: key '{}': the boom reaches outside the flume (a particle at "
                                    "({:.3f}, {:.3f})); move boom.x0 or shorten the skirt", case_.file,
                                    P.y[i] < 0 ? "boom.skirt_length" : "boom.x0", P.x[i], P.y[i]));
  }
  remove_overlaps(P, first_solid, dx);
  for (std::size_t i = 0; i < P.size(); ++i) P.id[i] = static_cast<std::int32_t>(i);
  std::size_t nfluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i) nfluid += P.is_fluid(i);
  if (nfluid == 0)
    throw CaseError(fmt::format("{}: the geometry yields no fluid particles at resolution.dx = {} (the {} smaller "
                                "than dx, or inside walls)",
                                case_.fluids.empty() ? case_.file + ": key 'flume.depth'" : case_.fluids.front().where,
                                dx, case_.fluids.empty() ? "water is" : "[[fluid]] regions are"));
  for (RigidBody* b : {static_cast<RigidBody*>(flap.get()), static_cast<RigidBody*>(boom.get())})
    if (b)
      for (std::size_t i = 0; i < P.size(); ++i) b->particles += P.body[i] == b->index();

  const double c0 = choose_sound_speed(case_, P);
  still_level_ = [&] {
    // the water's surface as filled: within dx/2 of flume.depth (docs/model.md §3.1)
    if (case_.flume.enabled) return cells_along(case_.flume.depth, dx) * dx;
    double ymax = -1e300;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.is_fluid(i)) ymax = std::max(ymax, P.y[i]);
    return ymax + 0.5 * dx;
  }();
  jitter_fluid(P, case_.jitter * dx, case_.jitter_seed);
  hydrostatic_init(case_, P, c0, still_level_);
  refine_fluid(case_, P, c0);
  const Box domain = domain_of(case_, P, 2.0 * case_.h());
  try {
    sys_ = std::make_unique<System>(static_cast<const Model&>(case_), std::move(P), domain, c0);
  } catch (const std::invalid_argument& e) {
    throw CaseError(fmt::format("{}: key 'domain': {}", case_.file, e.what()));
  }
  // the components, in the order their hooks run
  if (flap) {
    flap_ = flap.get();
    sys_->add_body(std::move(flap));
  }
  if (boom) {
    boom_ = boom.get();
    sys_->add_body(std::move(boom));
  }
  for (RigidBody* b : sys_->bodies()) b->place_particles(*sys_);
  if (case_.inlet.enabled) {
    // the inlet's rows start half a spacing above the fluid under it: the still level, or the top
    // of the fluid's lattice where that lies higher (flume.depth is filled to the nearest whole
    // cell, up to dx/2 above it); a row any lower would overlap the top row and never be made
    double surface = still_level_;
    {
      const Particles& Q = sys_->P;
      const double x0 = case_.inlet.x_center - 0.5 * case_.inlet.width, x1 = case_.inlet.x_center + 0.5 * case_.inlet.width;
      for (std::size_t i = 0; i < Q.size(); ++i)
        if (Q.is_fluid(i) && Q.x[i] >= x0 && Q.x[i] <= x1) surface = std::max(surface, Q.y[i] + 0.5 * dx);
    }
    auto in = std::make_unique<Inlet>(case_.inlet, dx, surface,
                                      case_.phases[static_cast<std::size_t>(case_.inlet.phase)].rho0);
    inlet_ = in.get();
    sys_->add(std::move(in));
  }
  if (case_.absorber.enabled) sys_->add(std::make_unique<Absorber>(case_.absorber));
  if (!case_.refines.empty()) {
    auto roles = std::make_unique<RefineRoles>(refine_boxes(case_), case_.h(), dx);
    refine_roles_ = roles.get();
    sys_->add(std::move(roles));
  }
  if (case_.current.enabled) {
    auto cur = std::make_unique<Current>(case_.current, case_.carrier_phase(), boom_);
    current_ = cur.get();
    sys_->add(std::move(cur));
    if (case_.current.sink_x >= 0) {
      // the sink must lie behind the boom, far enough that the oil account sees every oil
      // particle pass the trailing edge (OilTracker::update, once a step) before it is taken out
      const double L = case_.flume_length();
      if (case_.current.sink_x >= L)
        throw CaseError(fmt::format("{}: key 'current.sink_x': {} m is not inside the flume (its length is {} m)",
                                    case_.file, case_.current.sink_x, L));
      if (boom_) {
        const double x_trail = boom_->xc + boom_->x_trail_local;
        if (case_.current.sink_x < x_trail + 1.0)
          throw CaseError(fmt::format("{}: key 'current.sink_x': {} m is less than 1 m behind the boom's trailing "
                                      "edge (x = {:.3f} m); put the sink further downstream",
                                      case_.file, case_.current.sink_x, x_trail));
      }
      auto sk = std::make_unique<OilSink>(case_.current.sink_x, case_.carrier_phase(), sys_->rho0);
      sink_ = sk.get();
      sys_->add(std::move(sk));
    }
  }
  const Flap* behind = case_.wavemaker.back_open ? flap_ : nullptr;  // flap_: null without [wavemaker]
  if (case_.domain_top_open || behind) {
    const auto n0 = static_cast<double>(sys_->fluid_count());
    auto out = std::make_unique<SprayOutlet>(case_.domain_top_open, behind, case_.wavemaker.layers,
                                             case_.wavemaker.height, dx,
                                             case_.carrier_phase(), sys_->rho0,
                                             static_cast<long>(std::ceil(case_.top_out_max * n0)));
    spray_ = out.get();
    sys_->add(std::move(out));
  }
}

double Simulation::oil_removed_mass() const { return sink_ ? sink_->mass() : 0.0; }
double Simulation::oil_removed_volume() const { return sink_ ? sink_->volume() : 0.0; }

void Simulation::step(double dt_cap) {
  sys_->step(dt_cap);
  if (speed_rise_pending() && oil_meets_boom(*this, oil_x_source_min_)) begin_speed_rise(time());
}

bool Simulation::speed_rise_pending() const {
  return (boom_ && case_.boom.speed_ramp > 0 && boom_->speed_rise_start() < 0) ||
         (current_ && (case_.current.speed_ramp > 0 || case_.current.speed_step > 0) &&
          current_->speed_rise_start() < 0);
}

void Simulation::begin_speed_rise(double t) {
  if (boom_) boom_->begin_speed_rise(t);
  if (current_) current_->begin_speed_rise(t);
}

double Simulation::imposed_speed(double t) const {
  return (boom_ ? boom_->speed_at(t) : 0.0) + (current_ ? current_->target(t) : 0.0);
}

bool Simulation::speed_max_reached() const {
  const double t = time();
  return (boom_ && boom_->at_speed_max(t)) || (current_ && current_->at_speed_max(t));
}

double Simulation::inlet_mass_released() const { return inlet_ ? inlet_->released() : 0.0; }
double Simulation::inlet_mass_planned() const { return inlet_ ? inlet_->planned() : 0.0; }

void Simulation::save(ArchiveWriter& w) const { save_state(*sys_, w); }

void Simulation::load(ArchiveReader& r) { load_state(*sys_, r); }

}  // namespace boomsph

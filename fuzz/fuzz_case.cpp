// libFuzzer target for case files: parse_case (the loader and every check of the case) on
// arbitrary bytes and, when the case loads, the fill of its fluid and slick regions, polygon
// walls and boom shapes (flume/geometry), so the geometry code is fuzzed too. It links what
// loading and checking a case needs (src/io/case_file, src/io/files, src/flume/geometry and tow, and
// src/core/kernel for the kernel's names) and none of the solver's passes, so its instrumented
// build takes seconds.
// A CaseError is the expected answer to bad input; anything else that escapes (another
// exception, a crash, a sanitizer report, a hang) is a finding.
// Build and run: scripts/fuzz.sh [SECONDS]
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.hpp"
#include "flume/geometry.hpp"
#include "io/case_file.hpp"

namespace {

// Keep one input fast (well under the fuzzer's timeout) and small in memory: cases that would
// build more particles, or a neighbour grid with more cells, are parsed but not built.
constexpr double kMaxParticles = 2.0e4;
constexpr double kMaxCells = 1.0e6;
constexpr double kMaxWork = 2.0e7;  // point-in-polygon edge tests

struct Box {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  void add(const boomsph::Polygon& p, double ox = 0, double oy = 0) {
    for (const auto& q : p) add(q[0] + ox, q[1] + oy);
  }
};

double span_cells(double a, double b, double dx) { return std::max(0.0, b - a) / dx + 1.0; }

/// An upper bound on the particles the case creates and on the size of the region they cover.
bool small_enough(const boomsph::Case& c) {
  const double dx = c.dx;
  double n = 0, work = 0;
  Box all;
  auto poly_cells = [&](const boomsph::Polygon& p) {
    Box b;
    b.add(p);
    return p.empty() ? 0.0 : span_cells(b.x0, b.x1, dx) * span_cells(b.y0, b.y1, dx);
  };
  auto region = [&](const boomsph::FluidRegion& r) {
    if (r.is_box) {
      n += span_cells(r.min[0], r.max[0], dx) * span_cells(r.min[1], r.max[1], dx);
      all.add(r.min[0], r.min[1]), all.add(r.max[0], r.max[1]);
    } else {
      const double k = poly_cells(r.polygon);
      work += (n + k) * static_cast<double>(r.polygon.size());
      n += k;
      all.add(r.polygon);
    }
  };
  if (c.flume.enabled) {
    n += span_cells(0, c.flume.length, dx) * span_cells(0, c.flume.depth, dx) +
         c.flume.layers * (span_cells(0, c.flume.length, dx) + 3.0 * c.flume.layers +
                           2.0 * span_cells(0, c.flume.wall_height, dx));
    all.add(0, 0), all.add(c.flume.length, c.flume.wall_height);
  }
  for (const auto& r : c.fluids) region(r);
  for (const auto& r : c.slicks) region(r);
  for (const auto& w : c.walls) {
    if (w.type == boomsph::WallDef::Type::Box) {
      n += w.layers * 2.0 * (span_cells(w.min[0], w.max[0], dx) + 2.0 * w.layers + span_cells(w.min[1], w.max[1], dx));
      all.add(w.min[0], w.min[1]), all.add(w.max[0], w.max[1]);
    } else if (w.type == boomsph::WallDef::Type::Polygon) {
      n += poly_cells(w.points);
      work += poly_cells(w.points) * static_cast<double>(w.points.size());
      all.add(w.points);
    } else {
      for (std::size_t s = 0; s + 1 < w.points.size(); ++s)
        n += w.layers * (std::hypot(w.points[s + 1][0] - w.points[s][0], w.points[s + 1][1] - w.points[s][1]) / dx + 1);
      all.add(w.points);
    }
  }
  if (c.wavemaker.enabled) {
    n += c.wavemaker.layers * span_cells(0, c.wavemaker.height, dx);
    all.add(c.wavemaker.hinge_x, c.wavemaker.hinge_y);
    all.add(c.wavemaker.hinge_x, c.wavemaker.hinge_y + c.wavemaker.height);
  }
  if (c.boom.enabled) {
    const auto& b = c.boom;
    if (b.shapes.empty()) {
      n += span_cells(0, b.float_width, dx) * span_cells(0, b.float_height, dx) + b.layers * span_cells(0, b.skirt_length, dx);
      const double r = b.float_width + b.float_height + b.skirt_length;
      all.add(b.x0 - r, b.waterline - r), all.add(b.x0 + r, b.waterline + r);
    } else {
      for (const auto& p : b.shapes) {
        n += poly_cells(p);
        work += poly_cells(p) * static_cast<double>(p.size());
        all.add(p, b.x0, b.waterline);
      }
    }
  }
  if (!(n <= kMaxParticles) || !(work <= kMaxWork)) return false;
  // the neighbour grid covers the particles (or the explicit domain) in cells of about 2h
  const double cell = 2.0 * c.h();
  if (!c.domain_auto) all.add(c.domain_min[0], c.domain_min[1]), all.add(c.domain_max[0], c.domain_max[1]);
  if (all.x1 < all.x0) return true;
  const double cells = ((all.x1 - all.x0) / cell + 8) * ((all.y1 - all.y0) * 1.5 / cell + 8);
  return cells <= kMaxCells;
}

}  // namespace

/// The regions and polygons a case fills with particles, filled as the set-up fills them.
void fill_all(const boomsph::Case& c) {
  std::vector<boomsph::Vec2> pts;
  for (const auto& r : c.fluids) boomsph::fill_region(r, c.dx, pts);
  for (const auto& r : c.slicks) boomsph::fill_region(r, c.dx, pts);
  for (const auto& w : c.walls)
    if (w.type == boomsph::WallDef::Type::Polygon) boomsph::fill_polygon(w.points, c.dx, w.where, pts);
  if (c.boom.enabled)
    for (const auto& p : c.boom.shapes) boomsph::fill_polygon(p, c.dx, "boom", pts);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const boomsph::Case c = boomsph::parse_case(text, "fuzz.toml");
    if (!small_enough(c)) return 0;
    fill_all(c);
  } catch (const boomsph::CaseError&) {
    // bad input, reported as such: fine
  }
  return 0;
}

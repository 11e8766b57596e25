#include "flume/inlet.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/system.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
}

Inlet::Inlet(const InletDef& def, double dx, double still_level, double rho)
    : def_(def), dx_(dx), still_level_(still_level), rho_(rho) {
  planned_ = rho * def.width * def.speed * def.duration;
}

void Inlet::constrain(System& S) {
  if (S.t > def_.duration) return;
  Particles& P = S.P;
  const double x0 = def_.x_center - 0.5 * def_.width, x1 = def_.x_center + 0.5 * def_.width;
  const double y0 = still_level_ - 0.5 * dx_;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == kFluid && P.phase[i] == def_.phase && P.y[i] > y0 && P.x[i] >= x0 && P.x[i] <= x1) {
      P.vx[i] = 0;
      P.vy[i] = -def_.speed;
    }
}

// Rows of particles created at y_in across the inlet width, moving down at the inlet speed;
// never on top of another. The nominal release speed x width x duration is made of n_rows rows
// of nx particles, each particle carrying the area sx x sy it stands for (sx = width / nx, sy =
// speed x duration / n_rows, nx and n_rows the nearest counts of dx), so the released mass is
// rho0 x speed x width x duration exactly, whatever the rounding. A row is made at t = 0 and
// then each time the newest row has moved sy, n_rows rows in all. A slot that would put its
// particle within 0.8 dx of one already there (oil spread beside the zone and risen to y_in) is
// skipped and its mass owed: the row's other particles carry it, each at most kMaxExtra of its
// own mass more, and what they cannot carry passes to the next row, so the release stays nominal.
void Inlet::emit(System& S) {
  constexpr double kMaxExtra = 0.25;
  const double dx = dx_;
  Particles& P = S.P;
  const double y_in = def_.y >= 0 ? def_.y : still_level_ + 0.5 * dx;
  const double x0 = def_.x_center - 0.5 * def_.width;
  const bool started = row_y_ > -1e299;
  if (started) row_y_ -= def_.speed * S.dt;
  const double stroke = def_.speed * def_.duration;
  const long n_rows = std::max(1L, std::lround(stroke / dx));
  const double sy = stroke / static_cast<double>(n_rows);
  // row k is due at t = k sy / speed; the last (k = n_rows - 1) half a row interval before the end
  if (started && S.t > def_.duration - 0.5 * sy / def_.speed) return;
  const long nx = std::max(1L, std::lround(def_.width / dx));
  const double sx = def_.width / static_cast<double>(nx);
  const double m = rho_ * sx * sy;
  const double clash2 = (0.8 * dx) * (0.8 * dx);
  std::vector<double> free_x;
  auto emit_row = [&](double y_new) {
    free_x.clear();
    for (long i = 0; i < nx; ++i) {
      const double x = x0 + (static_cast<double>(i) + 0.5) * sx;
      bool clash = false;
      const long c = S.grid.cell_index(x, y_new);
      if (c >= 0 && S.grid.cell_of.size() == P.size())
        for_each_candidate(S.grid, static_cast<std::uint32_t>(c), [&](std::uint32_t b) {
          const double rx = x - P.x[b], ry = y_new - P.y[b];
          if (rx * rx + ry * ry < clash2) clash = true;
        });
      if (clash)
        owed_ += m;
      else
        free_x.push_back(x);
    }
    const double n_free = static_cast<double>(free_x.size());
    const double extra = std::min(owed_ / std::max(n_free, 1.0), kMaxExtra * m);  // 0 when nothing is owed
    owed_ -= extra * n_free;
    if (owed_ < 1e-12 * m) owed_ = 0;
    for (const double x : free_x) {
      const std::size_t k = P.add(x, y_new, 0, -def_.speed, rho_, m + extra, def_.phase, Kind::Fluid);
      P.id[k] = static_cast<std::int32_t>(S.next_id++);
      released_ += m + extra;
    }
    row_y_ = y_new;
  };
  if (!started) emit_row(y_in);
  // the cell list is stale for rows added in this loop; rows are sy apart, so no clash among them
  while (row_y_ <= y_in - sy + 1e-12) emit_row(row_y_ + sy);
}

void Inlet::save(ArchiveWriter& w) const {
  w.pod(released_);
  w.pod(row_y_);
  w.pod(owed_);
}

void Inlet::load(ArchiveReader& r) {
  released_ = r.pod<double>();
  row_y_ = r.pod<double>();
  owed_ = r.pod<double>();
}

}  // namespace boomsph

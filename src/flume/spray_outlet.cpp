#include "flume/spray_outlet.hpp"

#include <cmath>
#include <utility>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/system.hpp"
#include "flume/flap.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
}  // namespace

SprayOutlet::SprayOutlet(bool top, const Flap* flap, int layers, double height, double dx, int carrier,
                         std::vector<double> rho0, long max_out)
    : top_(top), flap_(flap), back_(-(static_cast<double>(layers) + 0.5) * dx), height_(height), carrier_(carrier),
      rho0_(std::move(rho0)), max_out_(max_out) {}

void SprayOutlet::emit(System& S) {
  Particles& P = S.P;
  const std::size_t n = P.size();
  // the cell grid refuses a particle above its top (CellGrid::build): take it out before the next
  // list is built, which comes after this hook in either scheme
  const double top = top_ ? S.grid.ymax : HUGE_VAL;
  // behind the flap: the particle's x in the flap's frame (x = xc + R(theta) l) below the back face,
  // under the flap's top, or over it and moving away
  const double c = flap_ ? std::cos(flap_->theta) : 1.0, s = flap_ ? std::sin(flap_->theta) : 0.0;
  const double hx = flap_ ? flap_->xc : 0.0, hy = flap_ ? flap_->yc : 0.0;
  auto way = [&](std::size_t i) -> int {
    if (P.y[i] > top) return kTop;
    if (flap_ && c * (P.x[i] - hx) + s * (P.y[i] - hy) < back_ &&
        (-s * (P.x[i] - hx) + c * (P.y[i] - hy) < height_ || c * P.vx[i] + s * P.vy[i] < 0))
      return kBehindFlap;
    return -1;
  };
  bool any = false;
  for (std::size_t i = 0; i < n && !any; ++i) any = P.kind[i] == kFluid && way(i) >= 0;
  if (!any) return;
  drop_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid) continue;
    const int w = way(i);
    if (w < 0) continue;
    drop_[i] = 1;
    Count& k = counts_[w];
    if (P.phase[i] == carrier_) {
      ++k.water;
    } else {
      ++k.oil;
      k.oil_mass += P.mass[i];
      k.oil_volume += P.mass[i] / rho0_[static_cast<std::size_t>(P.phase[i])];
    }
    last_ = {P.id[i], S.t, P.x[i], P.y[i], P.vx[i], P.vy[i], P.phase[i], w};
  }
  if (total() > max_out_)
    throw InstabilityError(strprintf(
        "step %ld, t = %.6g s: %ld fluid particles have left through the domain's top or over the wave maker (at "
        "most %ld may, domain.top_out_max); the last, particle %ld at (%.6g, %.6g) with velocity (%.4g, %.4g). "
        "Likely cause: a run gone unstable, or a splash too large for the domain: raise domain.max's y or "
        "wavemaker.height",
        S.steps, S.t, total(), max_out_, last_.id, last_.x, last_.y, last_.vx, last_.vy));
  P.remove_if(drop_);
  // the particles after the first removed one have moved: the lists are stale (as OilSink)
  S.grid.cell_of.clear();
}

void SprayOutlet::save(ArchiveWriter& w) const {
  for (const Count& k : counts_) w.pod(k.water), w.pod(k.oil), w.pod(k.oil_volume), w.pod(k.oil_mass);
  w.pod(last_.id), w.pod(last_.t), w.pod(last_.x), w.pod(last_.y), w.pod(last_.vx), w.pod(last_.vy);
  w.pod(last_.phase), w.pod(last_.way);
}

void SprayOutlet::load(ArchiveReader& r) {
  for (Count& k : counts_)
    k.water = r.pod<long>(), k.oil = r.pod<long>(), k.oil_volume = r.pod<double>(), k.oil_mass = r.pod<double>();
  last_.id = r.pod<long>(), last_.t = r.pod<double>(), last_.x = r.pod<double>(), last_.y = r.pod<double>();
  last_.vx = r.pod<double>(), last_.vy = r.pod<double>(), last_.phase = r.pod<int>(), last_.way = r.pod<int>();
}

}  // namespace boomsph

#include "flume/top_outlet.hpp"

#include <utility>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/system.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
}  // namespace

TopOutlet::TopOutlet(int carrier, std::vector<double> rho0, long max_out)
    : carrier_(carrier), rho0_(std::move(rho0)), max_out_(max_out) {}

void TopOutlet::emit(System& S) {
  Particles& P = S.P;
  const std::size_t n = P.size();
  // the cell grid refuses a particle above its top (CellGrid::build): take it out before the next
  // list is built, which comes after this hook in either scheme
  const double top = S.grid.ymax;
  bool any = false;
  for (std::size_t i = 0; i < n && !any; ++i) any = P.kind[i] == kFluid && P.y[i] > top;
  if (!any) return;
  drop_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (P.kind[i] != kFluid || !(P.y[i] > top)) continue;
    drop_[i] = 1;
    if (P.phase[i] == carrier_) {
      ++water_;
    } else {
      ++oil_;
      oil_mass_ += P.mass[i];
      oil_volume_ += P.mass[i] / rho0_[static_cast<std::size_t>(P.phase[i])];
    }
    last_ = {P.id[i], S.t, P.x[i], P.y[i], P.vx[i], P.vy[i], P.phase[i]};
  }
  if (water_ + oil_ > max_out_)
    throw InstabilityError(strprintf(
        "step %ld, t = %.6g s: %ld fluid particles have left through the domain's top (at most %ld may, "
        "domain.top_out_max); the last, particle %ld at (%.6g, %.6g) with velocity (%.4g, %.4g). Likely cause: "
        "a run gone unstable, or a splash too large for the domain: raise domain.max's y",
        S.steps, S.t, water_ + oil_, max_out_, last_.id, last_.x, last_.y, last_.vx, last_.vy));
  P.remove_if(drop_);
  // the particles after the first removed one have moved: the lists are stale (as OilSink)
  S.grid.cell_of.clear();
}

void TopOutlet::save(ArchiveWriter& w) const {
  w.pod(water_), w.pod(oil_), w.pod(oil_mass_), w.pod(oil_volume_);
  w.pod(last_.id), w.pod(last_.t), w.pod(last_.x), w.pod(last_.y), w.pod(last_.vx), w.pod(last_.vy), w.pod(last_.phase);
}

void TopOutlet::load(ArchiveReader& r) {
  water_ = r.pod<long>(), oil_ = r.pod<long>(), oil_mass_ = r.pod<double>(), oil_volume_ = r.pod<double>();
  last_.id = r.pod<long>(), last_.t = r.pod<double>(), last_.x = r.pod<double>(), last_.y = r.pod<double>();
  last_.vx = r.pod<double>(), last_.vy = r.pod<double>(), last_.phase = r.pod<int>();
}

}  // namespace boomsph

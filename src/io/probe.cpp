#include "io/probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace boomsph {

Interpolator::Interpolator(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& volume,
                           const std::vector<std::uint8_t>& use, const Kernel& K)
    : x_(x), y_(y), v_(volume), K_(K) {
  cell_ = K.support();
  double xa = 1e300, xb = -1e300, ya = 1e300, yb = -1e300;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) {
      xa = std::min(xa, x[i]);
      xb = std::max(xb, x[i]);
      ya = std::min(ya, y[i]);
      yb = std::max(yb, y[i]);
    }
  if (xa > xb) {
    start_.assign(2, 0);
    return;
  }
  x0_ = xa - cell_;
  y0_ = ya - cell_;
  ymax_ = yb;
  nx_ = static_cast<long>((xb - x0_) / cell_) + 2;
  ny_ = static_cast<long>((yb - y0_) / cell_) + 2;
  start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  std::vector<std::uint32_t> c(x.size(), 0);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) {
      const long cx = static_cast<long>((x[i] - x0_) / cell_), cy = static_cast<long>((y[i] - y0_) / cell_);
      c[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
      ++start_[c[i] + 1];
    }
  for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
  idx_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (use[i]) idx_[fill[c[i]]++] = static_cast<std::uint32_t>(i);
}

template <class F>
void Interpolator::near(double px, double py, F&& f) const {
  if (idx_.empty()) return;
  const long cx = static_cast<long>(std::floor((px - x0_) / cell_)), cy = static_cast<long>(std::floor((py - y0_) / cell_));
  const double s2 = K_.support() * K_.support();
  for (long yy = std::max(0L, cy - 1); yy <= std::min(ny_ - 1, cy + 1); ++yy)
    for (long xx = std::max(0L, cx - 1); xx <= std::min(nx_ - 1, cx + 1); ++xx) {
      const std::size_t c = static_cast<std::size_t>(yy * nx_ + xx);
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const std::uint32_t b = idx_[k];
        const double rx = px - x_[b], ry = py - y_[b];
        const double r2 = rx * rx + ry * ry;
        if (r2 < s2) f(b, K_.W(std::sqrt(r2)));
      }
    }
}

double Interpolator::at(double px, double py, const std::vector<double>& f) const {
  double num = 0, den = 0;
  near(px, py, [&](std::uint32_t b, double w) {
    num += f[b] * v_[b] * w;
    den += v_[b] * w;
  });
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

double Interpolator::kernel_sum(double px, double py) const {
  double s = 0;
  near(px, py, [&](std::uint32_t b, double w) { s += v_[b] * w; });
  return s;
}

double Interpolator::elevation(double px) const {
  // scan down from above the highest particle in steps of h/8; refine the crossing linearly
  const double step = K_.h / 8.0;
  double y = ymax_ + K_.support();
  double prev = kernel_sum(px, y);
  const double ybot = y0_;
  while (y > ybot) {
    const double yn = y - step;
    const double s = kernel_sum(px, yn);
    if (s >= 0.5) {
      const double f = (prev < 0.5 && s > prev) ? (0.5 - prev) / (s - prev) : 0.0;
      return y - f * step;
    }
    prev = s;
    y = yn;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace boomsph

#pragma once
// A small fixed-size vector for geometry and per-body quantities. The particle fields are
// structure-of-arrays (particles.hpp); Vec is for the handful of vectors outside them, so that
// nothing outside the kernels and the geometry needs to assume two dimensions.
#include <cmath>
#include <cstddef>

namespace boomsph {

template <int D>
struct Vec {
  double c[D] = {};

  static constexpr int dim = D;
  constexpr double& operator[](std::size_t i) { return c[i]; }
  constexpr const double& operator[](std::size_t i) const { return c[i]; }
  constexpr double* begin() { return c; }
  constexpr double* end() { return c + D; }
  constexpr const double* begin() const { return c; }
  constexpr const double* end() const { return c + D; }
  constexpr std::size_t size() const { return D; }

  constexpr Vec& operator+=(const Vec& o) {
    for (int i = 0; i < D; ++i) c[i] += o.c[i];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int i = 0; i < D; ++i) c[i] -= o.c[i];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int i = 0; i < D; ++i) c[i] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr bool operator==(const Vec& a, const Vec& b) {
    for (int i = 0; i < D; ++i)
      if (a.c[i] != b.c[i]) return false;
    return true;
  }
};

template <int D>
constexpr double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0;
  for (int i = 0; i < D; ++i) s += a[i] * b[i];
  return s;
}
template <int D>
inline double norm(const Vec<D>& a) {
  return std::sqrt(dot(a, a));
}

using Vec2 = Vec<2>;

}  // namespace boomsph

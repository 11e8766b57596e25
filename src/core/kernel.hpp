#pragma once
// Smoothing kernels in two dimensions (paper eqs. (2) and (4), and Wendland C2).
// All take r >= 0 and the smoothing length h; the support is 2h for every kernel.
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

namespace boomsph {

enum class KernelType { NewCubic, CubicSpline, Wendland };

KernelType kernel_from_name(std::string_view name);  // throws std::invalid_argument
std::string kernel_name(KernelType t);

/// Kernel evaluator with the normalisation precomputed for one h.
struct Kernel {
  KernelType type = KernelType::NewCubic;
  double h = 1.0;
  double inv_h = 1.0;
  double alpha = 0.0;  // 2D normalisation factor

  Kernel() = default;
  Kernel(KernelType t, double h_) : type(t), h(h_), inv_h(1.0 / h_) {
    const double pi = std::numbers::pi;
    switch (t) {
      case KernelType::NewCubic: alpha = 1.0 / (3.0 * pi * h * h); break;        // eq. (4)
      case KernelType::CubicSpline: alpha = 5.0 / (14.0 * pi * h * h); break;   // eq. (2)
      case KernelType::Wendland: alpha = 7.0 / (4.0 * pi * h * h); break;       // Wendland C2, 2D
    }
  }
  double support() const { return 2.0 * h; }
  /// W(r) for a smoothing length h2 instead of h (variable resolution): in 2D W scales as
  /// (h / h2)^2 W(r h / h2).
  double W_at(double r, double h2) const {
    const double k = h / h2;
    return k * k * W(r * k);
  }
  /// F(r) = dW/dr / r for a smoothing length h2 instead of h: (h / h2)^4 F(r h / h2).
  double F_at(double r, double h2) const {
    const double k = h / h2;
    return k * k * k * k * F(r * k);
  }

  /// W(r, h)
  [[gnu::always_inline]] double W(double r) const {
    const double s = r * inv_h;
    if (s >= 2.0) return 0.0;
    switch (type) {
      case KernelType::NewCubic: {
        if (s < 1.0) return alpha * (s * s * s - 6.0 * s + 6.0);
        const double t = 2.0 - s;
        return alpha * t * t * t;
      }
      case KernelType::CubicSpline: {
        const double t = 2.0 - s;
        if (s < 1.0) { const double u = 1.0 - s; return alpha * (t * t * t - 4.0 * u * u * u); }
        return alpha * t * t * t;
      }
      case KernelType::Wendland: {
        const double t = 1.0 - 0.5 * s;
        const double t2 = t * t;
        return alpha * t2 * t2 * (2.0 * s + 1.0);
      }
    }
    return 0.0;
  }

  /// dW/dr. The gradient is grad_a W_ab = dWdr(r) * r_ab / r.
  [[gnu::always_inline]] double dWdr(double r) const {
    const double s = r * inv_h;
    if (s >= 2.0) return 0.0;
    switch (type) {
      case KernelType::NewCubic: {
        if (s < 1.0) return alpha * inv_h * (3.0 * s * s - 6.0);
        const double t = 2.0 - s;
        return -3.0 * alpha * inv_h * t * t;
      }
      case KernelType::CubicSpline: {
        const double t = 2.0 - s;
        if (s < 1.0) { const double u = 1.0 - s; return alpha * inv_h * (-3.0 * t * t + 12.0 * u * u); }
        return -3.0 * alpha * inv_h * t * t;
      }
      case KernelType::Wendland: {
        const double t = 1.0 - 0.5 * s;
        return -5.0 * alpha * inv_h * s * t * t * t;
      }
    }
    return 0.0;
  }

  /// dW/dr / r, so that grad_a W_ab = F(r) r_ab (no division for the Wendland kernel).
  [[gnu::always_inline]] double F(double r) const {
    if (type == KernelType::Wendland) {
      const double s = r * inv_h;
      if (s >= 2.0) return 0.0;
      const double t = 1.0 - 0.5 * s;
      return -5.0 * alpha * inv_h * inv_h * t * t * t;
    }
    return dWdr(r) / r;
  }

  /// d2W/dr2 (for the tests of the paper's claim about the new kernel).
  double d2Wdr2(double r) const {
    const double s = r * inv_h;
    if (s >= 2.0) return 0.0;
    const double ih2 = inv_h * inv_h;
    switch (type) {
      case KernelType::NewCubic:
        if (s < 1.0) return alpha * ih2 * 6.0 * s;
        return alpha * ih2 * 6.0 * (2.0 - s);
      case KernelType::CubicSpline: {
        const double t = 2.0 - s;
        if (s < 1.0) { const double u = 1.0 - s; return alpha * ih2 * (6.0 * t - 24.0 * u); }
        return alpha * ih2 * 6.0 * t;
      }
      case KernelType::Wendland: {
        const double t = 1.0 - 0.5 * s;
        return -5.0 * alpha * ih2 * (t * t * t - 1.5 * s * t * t);
      }
    }
    return 0.0;
  }
};

}  // namespace boomsph

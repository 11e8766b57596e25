// Kernels (paper eqs. 2 and 4, Wendland C2): normalisation, derivatives, and the SPH gradient
// of a linear field on a lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/kernel.hpp"
#include "core/terms.hpp"

using namespace boomsph;

namespace {
const KernelType kAll[] = {KernelType::NewCubic, KernelType::CubicSpline, KernelType::Wendland};

// integral of W over the plane, by the radial integral 2 pi int_0^2h W(r) r dr (Simpson, fine)
double radial_integral(const Kernel& K) {
  const int n = 20000;
  const double R = K.support(), d = R / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * d;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += w * K.W(r) * r;
  }
  return 2 * std::numbers::pi * s * d / 3;
}
}  // namespace

TEST(Kernel, NormalisedToOne) {
  for (auto t : kAll)
    for (double h : {0.01, 0.0611, 1.0}) {
      const Kernel K(t, h);
      EXPECT_NEAR(radial_integral(K), 1.0, 1e-6) << kernel_name(t) << " h=" << h;
    }
}

TEST(Kernel, CompactSupportAndContinuity) {
  for (auto t : kAll) {
    const Kernel K(t, 0.5);
    EXPECT_EQ(K.W(1.0), 0.0);
    EXPECT_EQ(K.W(1.2), 0.0);
    EXPECT_EQ(K.dWdr(1.0), 0.0);
    // continuous at s = 1 (the piece boundary)
    EXPECT_NEAR(K.W(0.5 - 1e-9), K.W(0.5 + 1e-9), 1e-6 * K.W(0.5));
    EXPECT_NEAR(K.dWdr(0.5 - 1e-9), K.dWdr(0.5 + 1e-9), 1e-6 * std::abs(K.dWdr(0.5)));
  }
}

TEST(Kernel, DerivativesMatchFiniteDifferences) {
  for (auto t : kAll) {
    const Kernel K(t, 0.3);
    for (double r = 0.013; r < 0.6; r += 0.047) {
      const double e = 1e-6;
      EXPECT_NEAR(K.dWdr(r), (K.W(r + e) - K.W(r - e)) / (2 * e), 1e-5 * (1 + std::abs(K.dWdr(r)))) << kernel_name(t);
      EXPECT_NEAR(K.d2Wdr2(r), (K.dWdr(r + e) - K.dWdr(r - e)) / (2 * e), 1e-4 * (1 + std::abs(K.d2Wdr2(r))))
          << kernel_name(t) << " r=" << r;
      EXPECT_NEAR(K.F(r) * r, K.dWdr(r), 1e-12 * (1 + std::abs(K.dWdr(r)))) << kernel_name(t) << " r=" << r;
    }
  }
}

TEST(Kernel, NewCubicSecondDerivativeNonNegative) {
  // The paper's reason for eq. (4): W'' >= 0 everywhere, so no tensile instability under pressure.
  const Kernel K(KernelType::NewCubic, 1.0);
  for (double r = 0; r < 2.0; r += 1e-3) EXPECT_GE(K.d2Wdr2(r), 0.0) << r;
  // ... while the cubic spline's changes sign (the paper's Figure 1)
  const Kernel C(KernelType::CubicSpline, 1.0);
  EXPECT_LT(C.d2Wdr2(0.1), 0.0);
  EXPECT_GT(C.d2Wdr2(1.5), 0.0);
}

TEST(Kernel, CorrectedGradientOfLinearFieldIsExactInTheInterior) {
  // f = 3 + 2x - 5y on a square lattice (spacing dx); the corrected SPH gradient
  // sum_b V_b (f_b - f_a) L_a grad W_ab must give (2, -5) to round-off at every h/dx.
  for (auto t : kAll)
    for (double hr : {1.3, 1.5, 2.0}) {
      const double dx = 0.01, h = hr * dx;
      const Kernel K(t, h);
      const double V = dx * dx;
      auto f = [](double x, double y) { return 3 + 2 * x - 5 * y; };
      const double xa = 0.3 * dx, ya = -0.2 * dx;  // not on a lattice point: any interior point
      double mxx = 0, mxy = 0, myy = 0, sx = 0, sy = 0, plain = 0;
      for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j) {
          const double xb = i * dx, yb = j * dx;
          const double rx = xa - xb, ry = ya - yb, r = std::hypot(rx, ry);
          if (r >= K.support() || r == 0) continue;
          const double gx = K.dWdr(r) / r * rx, gy = K.dWdr(r) / r * ry;
          mxx -= V * rx * gx;
          mxy -= V * rx * gy;
          myy -= V * ry * gy;
          sx += V * (f(xb, yb) - f(xa, ya)) * gx;
          sy += V * (f(xb, yb) - f(xa, ya)) * gy;
          plain += V * (f(xb, yb) - f(xa, ya)) * gx;
        }
      const auto L = terms::correction_matrix(mxx, mxy, myy);
      EXPECT_NEAR(L.xx * sx + L.xy * sy, 2.0, 1e-9) << kernel_name(t) << " h/dx=" << hr;
      EXPECT_NEAR(L.xy * sx + L.yy * sy, -5.0, 1e-9) << kernel_name(t) << " h/dx=" << hr;
      (void)plain;
    }
}

TEST(Kernel, UncorrectedGradientDeficitOfTheNewKernel) {
  // Documented in docs/validation.md: on a square lattice at h = 1.3 dx the plain gradient of
  // the new kernel is 2.6% short, which is why the pressure term uses the corrected gradient.
  const Kernel K(KernelType::NewCubic, 1.3);  // dx = 1
  double g = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double r = std::hypot(i, j);
      if (r == 0 || r >= K.support()) continue;
      g += j * K.dWdr(r) * (-j) / r;  // sum V (y_b - y_a) dW/dy_a with r_ab = -(i, j)
    }
  EXPECT_NEAR(g, 0.974, 0.002);
}

TEST(Kernel, Names) {
  EXPECT_EQ(kernel_from_name("new_cubic"), KernelType::NewCubic);
  EXPECT_EQ(kernel_from_name("wendland"), KernelType::Wendland);
  EXPECT_THROW(kernel_from_name("gauss"), std::invalid_argument);
}

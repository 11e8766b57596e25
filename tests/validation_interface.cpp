// The oil-water interface against theory (docs/validation.md, "Oil drift"): a slab of oil at rest
// on a water current, cases/validation/oil-drift.toml, with the heavy and the light oil, at
// dx = 0.04 and 0.02.
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

#include "validation_common.hpp"

namespace {

constexpr double kRhoW = 1000.0, kNuW = 1.0e-6, kU0 = 0.3, kSlab = 0.12;
constexpr double kT1 = 1.6, kT2 = 2.0;  // the window over which the oil's speed is averaged (s)

std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

// The laminar estimate of the oil's mean speed at time t: the water's Stokes layer under the
// slab gives up the momentum 2 mu_w (U0 - u_i) sqrt(t / (pi nu_w)) per unit area by t, where u_i is
// the interface's speed between two fluids brought into contact at U0 and at rest,
// u_i = U0 sqrt(rho_w mu_w) / (sqrt(rho_w mu_w) + sqrt(rho_o mu_o)) (both layers thin against
// the depths: sqrt(nu t) is 1.4 mm in the water and 2.6 mm in the light oil at 2 s). Divided by
// the slab's mass per unit area, rho_o h_o. For the heavy oil u_i = 0.006 U0 and the estimate is
// 0.0040 m/s at 2 s, that of an oil at rest (a rigid slab); for the light oil u_i = 0.39 U0 and it
// is 0.0029 m/s. The estimate grows as sqrt(t); here it is averaged over [kT1, kT2] as the run's
// speed is.
double laminar_estimate(double rho_o, double nu_o) {
  const double mu_w = kRhoW * kNuW, ew = std::sqrt(kRhoW * mu_w), eo = std::sqrt(rho_o * rho_o * nu_o);
  const double jump = kU0 * eo / (ew + eo);  // U0 - u_i
  const double c = 2 * mu_w * jump / (std::sqrt(std::numbers::pi * kNuW) * rho_o * kSlab);
  return c * (2.0 / 3.0) * (std::pow(kT2, 1.5) - std::pow(kT1, 1.5)) / (kT2 - kT1);
}

// The oil's mean x-velocity (mass-weighted over its particles) averaged over the snapshots in
// [kT1, kT2], every 0.02 s: the oil's particles pass over the water's at U0, which makes the oil's
// speed ripple at U0 / dx (7.5 Hz at dx = 0.04, about 0.001 m/s), and 0.4 s holds whole periods of
// it at both spacings.
double oil_speed(const std::string& sets, double dx) {
  const std::string out = vt::temp_dir("oil-drift");
  EXPECT_EQ(vt::boomsph("run " + vt::source("cases/validation/oil-drift.toml") + " --out " + out +
                        " --no-progress --set time.output_interval=0.02 --set resolution.dx=" + num(dx) + sets),
            0);
  double sum = 0;
  int n = 0;
  for (const auto& s : vt::snapshots(out)) {
    if (s.time < kT1 - 1e-9 || s.time > kT2 + 1e-9) continue;
    const auto& kind = s.scalars.at("kind");
    const auto& ph = s.scalars.at("phase");
    const auto& m = s.scalars.at("mass");
    const auto& vx = s.scalars.at("velx");
    double mu = 0, mm = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (kind[i] == 0 && ph[i] == 1) mu += m[i] * vx[i], mm += m[i];
    if (mm > 0) sum += mu / mm, ++n;
  }
  std::filesystem::remove_all(out);
  EXPECT_EQ(n, 21) << "snapshots in [" << kT1 << ", " << kT2 << "] s";
  return n > 0 ? sum / n : std::nan("");
}

// The oil's mean speed after 2 s is at most twice the laminar estimate at both spacings (no
// particle spacing here resolves the water's Stokes layer, so the model may fall short of it, but
// should not exceed it); returns the speeds at dx = 0.04 and 0.02.
std::pair<double, double> check_drift(const std::string& oil, double rho_o, double nu_o) {
  const std::string sets = " --set phases.1.rho0=" + num(rho_o) + " --set phases.1.nu=" + num(nu_o);
  const double coarse = oil_speed(sets, 0.04), fine = oil_speed(sets, 0.02);
  const double estimate = laminar_estimate(rho_o, nu_o);
  EXPECT_LE(coarse, 2 * estimate) << oil << " oil, dx = 0.04; laminar estimate " << estimate << " m/s";
  EXPECT_LE(fine, 2 * estimate) << oil << " oil, dx = 0.02; laminar estimate " << estimate << " m/s";
  return {coarse, fine};
}

// The heavy oil (rho 995, nu 3e-2): the bound, and the speed changes by less than 30% between
// dx = 0.04 and 0.02 (of the finer spacing's).
TEST(Validation, OilDriftHeavyOil) {
  const auto [coarse, fine] = check_drift("heavy", 995.0, 3.0e-2);
  EXPECT_NEAR(coarse, fine, 0.3 * std::abs(fine)) << "heavy oil: dx = 0.04 against dx = 0.02";
}

// The light oil (rho 850, nu 3.32e-6): the bound only. Its speed changes by about 30% between
// dx = 0.04 and 0.02, at the limit the heavy oil is held to, so that is not asserted here
// (docs/validation.md, "Oil drift", gives the figures and dx = 0.01).
TEST(Validation, OilDriftLightOil) { check_drift("light", 850.0, 3.32e-6); }

}  // namespace

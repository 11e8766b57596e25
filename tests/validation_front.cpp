// The oil's front against theory (docs/validation.md, "Slick release" and "Arrested front"):
// - a slick released in still water spreads as a surface gravity current at the speed of Shin,
//   Dalziel & Linden (2004), cases/validation/slick-release.toml;
// - a slick held against a barrier by a current keeps the front thickness of Benjamin (1968),
//   cases/validation/arrested-front.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "validation_common.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kG = 9.81, kRhoWater = 1000.0, kRhoOil = 850.0;
constexpr double kSlickThickness = 0.1, kDepth = 0.5;  // h0 and H of slick-release.toml

/// The front speed of a partial-depth lock release, energy-conserving (Shin, Dalziel & Linden
/// 2004): U = sqrt(g' h0 (2 - h0/H)) / 2.
double lock_release_speed(double g_reduced, double h0, double H) {
  return 0.5 * std::sqrt(g_reduced * h0 * (2.0 - h0 / H));
}

/// Benjamin's (1968) steady front: c / sqrt(g' H) as a function of a = h / H.
double benjamin_froude(double a) { return std::sqrt(a * (1 - a) * (2 - a) / (1 + a)); }

/// The depth ratio a below the maximum (a = 0.347, Froude 0.527) whose front holds a stream of
/// Froude number fr; NaN above the maximum.
double benjamin_depth_ratio(double fr) {
  double lo = 0, hi = 0.3473;
  if (!(fr >= 0) || fr > benjamin_froude(hi)) return std::nan("");
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (benjamin_froude(m) < fr ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

/// The rows' (t, y) with t in [t0, t1] and y finite.
std::vector<std::pair<double, double>> window(const vt::Csv& csv, const std::string& y, double t0, double t1) {
  const int ct = csv.col("t"), cy = csv.col(y);
  EXPECT_GE(ct, 0);
  EXPECT_GE(cy, 0) << y;
  std::vector<std::pair<double, double>> out;
  if (ct < 0 || cy < 0) return out;
  for (const auto& r : csv.rows) {
    const double t = r[static_cast<std::size_t>(ct)], v = r[static_cast<std::size_t>(cy)];
    if (t >= t0 - 1e-9 && t <= t1 + 1e-9 && std::isfinite(v)) out.emplace_back(t, v);
  }
  return out;
}

/// The mean of a column over the rows with t in [t0, t1] (finite values only).
double mean(const vt::Csv& csv, const std::string& y, double t0, double t1) {
  double n = 0, s = 0;
  for (const auto& [t, v] : window(csv, y, t0, t1)) n += 1, s += v;
  return s / n;
}

/// The least-squares slope of the column y against t over the rows with t in [t0, t1].
double slope(const vt::Csv& csv, const std::string& y, double t0, double t1) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (const auto& [t, v] : window(csv, y, t0, t1)) n += 1, st += t, sy += v, stt += t * t, sty += t * v;
  return (n * sty - st * sy) / (n * stt - st * st);
}

/// Run slick-release.toml at dx and return the front's speed toward -x over t in [1, 2] s: the
/// slope of slick_head_x (the first column from upstream holding more than dx of oil).
double front_speed(const std::string& name, double dx) {
  const std::string out = vt::temp_dir(name);
  const std::string set = " --set resolution.dx=" + std::to_string(dx);
  EXPECT_EQ(vt::boomsph("--threads 2 run " + vt::source("cases/validation/slick-release.toml") + " --out " + out +
                        " --no-progress" + set),
            0);
  const double u = -slope(vt::read_csv(out + "/timeseries.csv"), "slick_head_x", 1.0, 2.0);
  fs::remove_all(out);
  return u;
}

}  // namespace

// The front of a light-oil slick 0.1 m thick (h0/H = 0.2) released against a barrier runs at
// Shin et al.'s 0.257 m/s over t = 1-2 s. Tolerance 15%: the theory is inviscid and Boussinesq
// (the oil is 15% lighter than the water), and the experiments behind it came within about 5%;
// the front is read off h(x) on 0.01 m cells. Measured (2026-12-25, the case's model): 0.245 and
// 0.263 m/s at dx = 0.02 and 0.01 (5 and 10 particles across the slick): -5%, +2%; with the
// paper's pressure form and free-surface rule alone (2026-12-23) -42%, -17% and, at 0.005, +4%.
// At dx = 0.005 this is a long test (10 minutes on two cores); dx = 0.01 runs in CI.
TEST(Validation, SlickSpreadsAtTheLockReleaseSpeed) {
  const double theory = lock_release_speed(kG * (1 - kRhoOil / kRhoWater), kSlickThickness, kDepth);
  EXPECT_NEAR(theory, 0.257, 0.001);
  const double u = front_speed("slick-release", 0.005);
  EXPECT_NEAR(u / theory, 1.0, 0.15) << "front speed " << u << " m/s against " << theory << " m/s";
}

TEST(Validation, SlickSpreadsAtTheLockReleaseSpeedTenPerThickness) {
  const double theory = lock_release_speed(kG * (1 - kRhoOil / kRhoWater), kSlickThickness, kDepth);
  const double u = front_speed("slick-release-coarse", 0.01);
  EXPECT_NEAR(u / theory, 1.0, 0.15) << "front speed " << u << " m/s against " << theory << " m/s";
}

TEST(Validation, BenjaminsFront) {
  EXPECT_DOUBLE_EQ(benjamin_froude(0.5), 0.5);  // the energy-conserving half-depth current
  EXPECT_NEAR(benjamin_froude(0.3473), 0.5273, 1e-4);
  EXPECT_NEAR(benjamin_froude(1e-4) / std::sqrt(2e-4), 1.0, 1e-3);  // thin: c = sqrt(2 g' h)
  for (double fr : {0.2, 0.3, 0.4, 0.45, 0.5}) EXPECT_NEAR(benjamin_froude(benjamin_depth_ratio(fr)), fr, 1e-9);
  EXPECT_TRUE(std::isnan(benjamin_depth_ratio(0.53)));
}

namespace {

struct Front {
  double c = 0, fr = 0, head = 0, benjamin = 0, drift = 0;
};

/// Run arrested-front.toml at dx with the current's target speed u and read, over the last 4 s
/// (t in [16, 20]): c = q_up / eta_up, its Froude number on the depth, the mean head thickness,
/// Benjamin's thickness for that Froude number, and the nose's drift speed (m/s, + downstream).
Front arrested_front(const std::string& name, double dx, double u, const std::string& extra = "") {
  const std::string out = vt::temp_dir(name);
  const std::string set =
      " --set resolution.dx=" + std::to_string(dx) + " --set current.speed=" + std::to_string(u) + extra;
  EXPECT_EQ(vt::boomsph("--threads 2 run " + vt::source("cases/validation/arrested-front.toml") + " --out " + out +
                        " --no-progress" + set),
            0);
  const vt::Csv csv = vt::read_csv(out + "/timeseries.csv");
  fs::remove_all(out);
  Front f;
  const double t0 = 16, t1 = 20, H = mean(csv, "eta_up", t0, t1);
  f.c = mean(csv, "q_up", t0, t1) / H;
  f.fr = f.c / std::sqrt(kG * (1 - kRhoOil / kRhoWater) * H);
  f.head = mean(csv, "slick_head_thickness", t0, t1);
  f.benjamin = benjamin_depth_ratio(f.fr) * H;
  f.drift = slope(csv, "slick_head_x", t0, t1);
  return f;
}

}  // namespace

// The arrested front at dx = 0.01: the head's thickness over t = 16-20 s within 20% of Benjamin's
// for the measured c, and the nose at rest (drifting by less than 0.02 m/s, a tenth of the front's
// own speed in still water). Tolerance 20%: inviscid theory against a viscous SPH front whose
// thickness is read off h(x) on 0.01 m cells. A long test: about 19 minutes on two cores. It
// fails (docs/validation.md, "Arrested front"): measured 2026-12-25 with the case's model
// (Colagrossi's form, the consistent free surface), c = 0.344 m/s (Fr 0.40, Benjamin's head
// 0.052 m, 5 particles), head 0.161 m, the nose at rest (+0.019 m/s), and 39% of the oil drained
// under the barrier by 20 s.
TEST(Validation, ArrestedFrontHasBenjaminsThickness) {
  const Front f = arrested_front("arrested-front", 0.01, 0.36);
  EXPECT_NEAR(f.head / f.benjamin, 1.0, 0.2) << "head " << f.head << " m against Benjamin's " << f.benjamin
                                             << " m at c = " << f.c << " m/s (Fr " << f.fr << ")";
  EXPECT_LT(std::abs(f.drift), 0.02) << "the nose drifts at " << f.drift << " m/s";
}

namespace {

/// Run drainage-onset.toml's staircase at dx = 0.02 from lo to hi (steps of 0.03 m/s, each held
/// 6 s) with the extra overrides, and return its first-loss speed less the draft's Froude
/// criterion 0.5 sqrt(g' D) for the run's own draft and densities (NaN if no loss).
double drainage_onset_error(const std::string& name, double lo, double hi, const std::string& extra) {
  const std::string out = vt::temp_dir(name);
  EXPECT_EQ(vt::boomsph("--threads 2 critical " + vt::source("cases/validation/drainage-onset.toml") +
                        " --param current.speed --method stepped --lo " + std::to_string(lo) + " --hi " +
                        std::to_string(hi) + " --step 0.03 --hold 6 --settle 6 --set resolution.dx=0.02" + extra +
                        " --out " + out),
            0);
  const auto j = vt::read_json(out + "/critical.json");
  fs::remove_all(out);
  const double D = j["boom_draft"].get<double>();
  EXPECT_NEAR(D, 0.24, 1e-9);
  const double g_reduced = kG * (1 - j["rho_oil"].get<double>() / j["rho_water"].get<double>());
  const double criterion = 0.5 * std::sqrt(g_reduced * D);
  const double first = j["first_loss_speed"].is_null() ? std::nan("") : j["first_loss_speed"].get<double>();
  std::cout << name << ": first loss at " << first << " m/s against the criterion's " << criterion << " m/s\n";
  return first - criterion;
}

}  // namespace

// The onset of drainage (cases/validation/drainage-onset.toml): the stepped test's first-loss
// speed within 0.05 m/s of the draft's densimetric Froude criterion, U / sqrt(g' D) = 0.5 with the
// run's own draft D (Wilkinson 1972; Lau & Moir 1979): 0.30 m/s for the light oil behind the
// 0.24-m barrier, 0.21 m/s for an oil of 925 kg/m^3. 0.05 m/s is the bound and a step and
// a half of the staircase. At dx = 0.02 each takes 13 minutes on one core, so they are long tests
// (docs/validation.md, "Drainage onset"):
// - the light oil in the consistent model fails (2026-12-25): first loss at 0.23 m/s by
//   entrainment, 0.07 under the criterion; drainage from 0.29 m/s;
// - the 925-kg/m^3 oil in the literal model (C_p = 0.2, mu_a + mu_b) passed (2026-12-23, before
//   the case had the wall repulsion): first loss at 0.20 m/s, by drainage, the oil at the
//   barrier's face as thick as the draft.
TEST(Validation, DrainageOnsetAtTheDraftsFroudeNumber) {
  const double e = drainage_onset_error("drainage-onset", 0.20, 0.41, "");
  ASSERT_FALSE(std::isnan(e)) << "no loss up to 0.41 m/s";
  EXPECT_LT(std::abs(e), 0.05);
}

TEST(Validation, DrainageOnsetAtTheDraftsFroudeNumberHeavierOilLiteralModel) {
  const double e = drainage_onset_error("drainage-onset-925", 0.11, 0.32,
                                        " --set phases.1.rho0=925 --set physics.interface_cp=0.2"
                                        " --set 'physics.interface_viscosity=\"sum\"' --set 'physics.pressure_form=\"paper\"'"
                                        " --set physics.free_surface_lambda=0 --set physics.free_surface_lambda_cap=0");
  ASSERT_FALSE(std::isnan(e)) << "no loss up to 0.32 m/s";
  EXPECT_LT(std::abs(e), 0.05);
}

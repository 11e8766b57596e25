// Validation against theory and experiment (docs/model.md §7; docs/validation.md). Each test runs a case of
// cases/validation at a resolution that fits in CI and checks it with the tolerance written here.
#include <cmath>
#include <numbers>

#include "validation_common.hpp"

namespace {

// Hydrostatic tank: water 1 m deep; after settling, pressure within 2% of rho g depth below the
// top three particle layers (time-averaged over the last 0.5 s to remove the acoustic ringing).
void check_hydrostatic(const std::string& sets) {
  const double dx = 0.02;  // the case's own resolution
  const std::string out = vt::temp_dir("hydrostatic");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/validation/hydrostatic.toml") + " --out " + out +
                        " --no-progress --set time.end=2.0" + sets),
            0);
  const auto snaps = vt::snapshots(out);
  ASSERT_GE(snaps.size(), 10u);
  // depth bins of 0.1 m from the surface; average the particles' pressure in each bin
  const double g = 9.81, rho0 = 1000.0;
  std::vector<double> sum_p(10, 0), sum_ref(10, 0);
  // the free surface: the case's elevation gauge `eta` (where the kernel sum falls to 0.5)
  const auto csv = vt::read_csv(out + "/timeseries.csv");
  const int ceta = csv.col("eta");
  ASSERT_GE(ceta, 0);
  ASSERT_EQ(csv.rows.size(), snaps.size());
  for (std::size_t k = snaps.size() - 6; k < snaps.size(); ++k) {
    const auto& s = snaps[k];
    const auto& kind = s.scalars.at("kind");
    const auto& p = s.scalars.at("p");
    const double eta = csv.rows[k][static_cast<std::size_t>(ceta)];
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (kind[i] != 0) continue;
      const double depth = eta - s.y[i];
      if (depth < 3 * dx) continue;
      const auto b = static_cast<std::size_t>(std::min(9.0, std::floor(depth / 0.1)));
      sum_p[b] += p[i];
      sum_ref[b] += rho0 * g * depth;
    }
  }
  for (std::size_t b = 1; b < 10; ++b) {
    if (sum_ref[b] <= 0) continue;
    EXPECT_NEAR(sum_p[b] / sum_ref[b], 1.0, 0.02) << "depth bin " << b * 0.1 << "-" << (b + 1) * 0.1 << " m";
  }
  // the tank stays still: kinetic energy per unit mass below 1e-3 m^2/s^2 at the end
  const double ke = csv.rows.back()[static_cast<std::size_t>(csv.col("kinetic_energy"))];
  EXPECT_LT(ke / (rho0 * 1.0 * 1.0), 1e-3);
  std::filesystem::remove_all(out);
}

TEST(Validation, HydrostaticPressure) { check_hydrostatic(""); }
// The same tank with the Verlet scheme of the speed benchmark (one fused pass a step; no kernel
// correction, which that scheme does not have), same tolerances.
TEST(Validation, HydrostaticPressureVerletScheme) {
  check_hydrostatic(
      " --set time.scheme=verlet --set physics.kernel_correction=false --set physics.smagorinsky_cs=0");
}

// Two layers: 0.8 m water under 0.2 m oil (rho 850): the interface stays within one dx of
// 0.8 m, and no particle crosses it in 5 s.
TEST(Validation, TwoLayerColumn) {
  const double dx = 0.04;
  const std::string out = vt::temp_dir("twolayer");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/validation/two-layer.toml") + " --out " + out +
                        " --no-progress --set resolution.dx=0.04"),
            0);
  const auto snaps = vt::snapshots(out);
  ASSERT_GE(snaps.size(), 10u);
  int crossed = 0;
  double worst_interface = 0;
  for (const auto& s : snaps) {
    const auto& kind = s.scalars.at("kind");
    const auto& ph = s.scalars.at("phase");
    double top_water = -1e9, bottom_oil = 1e9;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (kind[i] != 0) continue;
      if (ph[i] == 0) top_water = std::max(top_water, s.y[i]);
      else bottom_oil = std::min(bottom_oil, s.y[i]);
    }
    if (top_water > bottom_oil) ++crossed;
    const double interface = 0.5 * (top_water + bottom_oil);
    worst_interface = std::max(worst_interface, std::abs(interface - 0.8));
  }
  EXPECT_EQ(crossed, 0) << "snapshots where a water particle lies above an oil particle";
  EXPECT_LT(worst_interface, dx);
  std::filesystem::remove_all(out);
}

// The still two-layer column's pressure is piecewise linear as the layered hydrostatic law says
// (0.8 m of water, 0.2 m of oil, rho = 850), at dx = 0.02 after 2 s:
//  - in every 0.1 m height bin below the top three particle layers, the mean pressure is
//    within max(2% of the law, rho g dx / 2) of it: the SPH free surface is only placed to
//    within half a particle spacing (here at the top particle + dx/2), which shifts the small
//    pressures of the thin oil layer by up to rho g dx / 2;
//  - the water layer's slope (a least-squares fit over the particles 2h away from the bottom
//    and the interface) is within 1% of rho_water g, and that fit, carried to the interface,
//    meets the oil's pressure there, rho_oil g (eta - 0.8), within rho g dx / 2.
TEST(Validation, TwoLayerPressure) {
  const double dx = 0.02, h = 1.3 * dx;
  const std::string out = vt::temp_dir("twolayer-p");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/validation/two-layer.toml") + " --out " + out +
                        " --no-progress --set resolution.dx=0.02 --set time.end=2.0"),
            0);
  const auto snaps = vt::snapshots(out);
  ASSERT_GE(snaps.size(), 8u);
  const double g = 9.81, rw = 1000, ro = 850, yi = 0.8;
  std::vector<double> sum_p(10, 0), sum_ref(10, 0), count(10, 0);
  double sy = 0, sp = 0, syy = 0, syp = 0, nw = 0, eta_mean = 0;
  const std::size_t k0 = snaps.size() - 4;
  for (std::size_t k = k0; k < snaps.size(); ++k) {
    const auto& s = snaps[k];
    const auto& kind = s.scalars.at("kind");
    const auto& p = s.scalars.at("p");
    double eta = -1e9;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (kind[i] == 0) eta = std::max(eta, s.y[i]);
    eta += 0.5 * dx;
    eta_mean += eta / static_cast<double>(snaps.size() - k0);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (kind[i] != 0 || eta - s.y[i] < 3 * dx) continue;
      const double y = s.y[i];
      const double ref = y >= yi ? ro * g * (eta - y) : ro * g * (eta - yi) + rw * g * (yi - y);
      const auto b = static_cast<std::size_t>(std::clamp(std::floor(y / 0.1), 0.0, 9.0));
      sum_p[b] += p[i];
      sum_ref[b] += ref;
      count[b] += 1;
      if (y > 2 * h && y < yi - 2 * h) {
        sy += y, sp += p[i], syy += y * y, syp += y * p[i], nw += 1;
      }
    }
  }
  for (std::size_t b = 0; b < 10; ++b) {
    if (count[b] == 0) continue;
    const double pm = sum_p[b] / count[b], ref = sum_ref[b] / count[b];
    const double rho = (static_cast<double>(b) + 0.5) * 0.1 < yi ? rw : ro;
    EXPECT_NEAR(pm, ref, std::max(0.02 * ref, 0.5 * rho * g * dx)) << "height bin " << static_cast<double>(b) * 0.1 << " m";
  }
  ASSERT_GT(nw, 100);
  const double slope = (nw * syp - sy * sp) / (nw * syy - sy * sy), icpt = (sp - slope * sy) / nw;
  EXPECT_NEAR(-slope / (rw * g), 1.0, 0.01) << "water layer slope";
  EXPECT_NEAR(icpt + slope * yi, ro * g * (eta_mean - yi), 0.5 * ro * g * dx) << "pressure at the interface";
  std::filesystem::remove_all(out);
}

// Poiseuille flow (Morris, Fox & Zhu 1997): particle velocities within 2% of u0 of the series
// solution at t = 0.0225 s, 0.1125 s and at steady state (t = 1.5 s, 15 viscous times).
double poiseuille(double y, double t) {
  const double F = 1e-4, L = 1e-3, nu = 1e-6;
  double s = F / (2 * nu) * y * (L - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    s -= 4 * F * L * L / (nu * std::pow(std::numbers::pi, 3) * k * k * k) * std::sin(std::numbers::pi * y * k / L) *
         std::exp(-k * k * std::numbers::pi * std::numbers::pi * nu * t / (L * L));
  }
  return s;
}

TEST(Validation, PoiseuilleProfile) {
  const std::string out = vt::temp_dir("poiseuille");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/validation/poiseuille.toml") + " --out " + out + " --no-progress"), 0);
  const double u0 = 1.25e-5;
  int checked = 0;
  for (const auto& s : vt::snapshots(out)) {
    const bool at = std::abs(s.time - 0.0225) < 1e-9 || std::abs(s.time - 0.1125) < 1e-9 || std::abs(s.time - 1.5) < 1e-9;
    if (!at) continue;
    ++checked;
    double worst = 0;
    const auto& kind = s.scalars.at("kind");
    const auto& vx = s.scalars.at("velx");
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (kind[i] == 0) worst = std::max(worst, std::abs(vx[i] - poiseuille(s.y[i], s.time)) / u0);
    EXPECT_LT(worst, 0.02) << "t = " << s.time;
  }
  EXPECT_EQ(checked, 3);
  std::filesystem::remove_all(out);
}


// Dam break beside the reference code: DualSPHysics 5.4 (CPU), run on its own CaseDambreakVal2D,
// which cases/bench/dambreak-2d.toml reproduces (a column 1 m wide and 2 m high, dp = 0.01 m,
// Wendland kernel, delta-SPH 0.1, artificial viscosity 0.02, its Verlet scheme), put the front
// (the largest x of a fluid particle) at 1.4400, 1.8600, 2.3599 and 2.9264 m at t = 0.2, 0.3, 0.4
// and 0.5 s (run side by side on the 2-core machine of docs/validation.md, 2026-12-16). The same case
// here must put its front within 3% of those positions. The comparison with the experiments of
// Koshizuka & Oka and Martin & Moyce is in docs/validation.md ("Dam break").
TEST(Validation, DamBreakFrontBesideDualSPHysics) {
  const std::string out = vt::temp_dir("dambreak-2d");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/bench/dambreak-2d.toml") + " --out " + out +
                        " --no-progress --set output.snapshots=false"),
            0);
  const auto csv = vt::read_csv(out + "/timeseries.csv");
  const int ct = csv.col("t"), cf = csv.col("front");
  ASSERT_GE(ct, 0);
  ASSERT_GE(cf, 0) << "the case's front gauge";
  const std::vector<std::pair<double, double>> dualsphysics = {{0.2, 1.4400}, {0.3, 1.8600}, {0.4, 2.3599}, {0.5, 2.9264}};
  for (const auto& [t, x] : dualsphysics) {
    double front = std::nan("");
    for (const auto& r : csv.rows)
      if (std::abs(r[static_cast<std::size_t>(ct)] - t) < 1e-9) front = r[static_cast<std::size_t>(cf)];
    ASSERT_TRUE(std::isfinite(front)) << "no row at t = " << t;
    EXPECT_NEAR(front / x, 1.0, 0.03) << "front at t = " << t << " s: " << front << " m, DualSPHysics " << x << " m";
  }
  std::filesystem::remove_all(out);
}

}  // namespace

namespace {
// The physical boom at rest in still water (cases/validation/boom-rest.toml; docs/validation.md,
// "Boom at rest"): float 0.30 m x 0.40 m, skirt 0.75 m x 0.02 m, B/W = 4, so M = 1000 (0.12 / 4 +
// 0.015) = 45 kg/m. By Archimedes the float carries M less the neutrally buoyant skirt's 15 kg/m:
// it draws 30 / (1000 x 0.30) = 0.10 m, and its centre rests 0.20 - 0.10 = 0.10 m above the still
// water's surface (1.60 m where dx divides the 1.5 m depth).
// At two resolutions, after a first second of settling, the centre must stay within dx of it, its time average within dx/4,
// and the vertical force (the fluid's on the boom as designed) must balance the weight
// within 2%.
void check_boom_at_rest(double dx) {
  const std::string out = vt::temp_dir("boomrest");
  ASSERT_EQ(vt::boomsph("run " + vt::source("cases/validation/boom-rest.toml") + " --out " + out +
                        " --no-progress --set resolution.dx=" + std::to_string(dx) +
                        " --set time.end=2.5 --set time.output_interval=0.02 --set output.snapshots=false"),
            0);
  const auto csv = vt::read_csv(out + "/timeseries.csv");
  const int ct = csv.col("t"), cy = csv.col("boom_y"), cf = csv.col("boom_fy");
  ASSERT_GE(cy, 0);
  std::ifstream sj(out + "/summary.json");
  std::string s((std::istreambuf_iterator<char>(sj)), std::istreambuf_iterator<char>());
  const auto k = s.find("\"boom_mass\":");
  ASSERT_NE(k, std::string::npos);
  const double mass = std::stod(s.substr(k + 12));
  EXPECT_NEAR(mass, 45.0, 1e-9);
  // the still water's surface: the flume filled to 1.5 m with whole rows of dx
  const double level = std::round(1.5 / dx) * dx;
  const double y_rest = level + 0.2 - (mass - 1000.0 * 0.75 * 0.02) / (1000.0 * 0.30);
  double fsum = 0, ysum = 0;
  int n = 0;
  for (const auto& r : csv.rows) {
    if (r[static_cast<std::size_t>(ct)] >= 1.0) {
      EXPECT_NEAR(r[static_cast<std::size_t>(cy)], y_rest, dx) << "t = " << r[static_cast<std::size_t>(ct)];
      fsum += r[static_cast<std::size_t>(cf)];
      ysum += r[static_cast<std::size_t>(cy)];
      ++n;
    }
  }
  ASSERT_GT(n, 10);
  EXPECT_NEAR(ysum / n, y_rest, 0.25 * dx) << "time-averaged centre, dx = " << dx;
  EXPECT_NEAR(fsum / n / (mass * 9.81), 1.0, 0.02) << "buoyancy / weight, dx = " << dx;
  std::filesystem::remove_all(out);
}

TEST(Validation, BoomAtRestFloatsAtItsWaterline) { check_boom_at_rest(0.05); }
TEST(Validation, BoomAtRestFloatsAtItsWaterlineFiner) { check_boom_at_rest(0.025); }
// At the paper's spacing dx divides neither the tank's length nor the float's width (docs/validation.md,
// "Boom at rest").
TEST(Validation, BoomAtRestFloatsAtItsWaterlineAtThePapersSpacing) { check_boom_at_rest(0.047); }
}  // namespace

namespace {
// The boom's heave decay (cases/validation/boom-heave.toml; docs/validation.md, "Boom in heave"):
// the physical boom of boom-rest.toml released 0.05 m above its rest position. Its heave, fitted
// over the first 2 s with y = y_e + e^(-s t) (a cos w t + b sin w t), gives the period
// T = 2 pi / w and the damping ratio zeta = s / sqrt(s^2 + w^2).
// Linear estimate of the period: T = 2 pi sqrt((M + A33) / (rho g B)), M = 45 kg/m, B = 0.30 m,
// and the added mass of a heaving float taken as a half circle's, A33 = rho pi B^2 / 8 =
// 35.3 kg/m, so T = 1.04 s (0.99 to 1.06 s for the 0.8 to 1.1 times that which rectangles of this
// beam-to-draft ratio, 3, have in tables of two-dimensional added mass).
struct HeaveFit {
  double period = 0, zeta = 0, rms = 0;
};

HeaveFit fit_heave(const vt::Csv& csv, double t_end) {
  const int ct = csv.col("t"), cy = csv.col("boom_y");
  std::vector<double> t, y;
  for (const auto& r : csv.rows)
    if (r[static_cast<std::size_t>(ct)] <= t_end) {
      t.push_back(r[static_cast<std::size_t>(ct)]);
      y.push_back(r[static_cast<std::size_t>(cy)]);
    }
  HeaveFit best;
  double best_e = 1e300;
  // grid over (s, w); for each the least-squares (y_e, a, b) from the 3 x 3 normal equations
  for (int is = 0; is <= 240; ++is)
    for (int iw = 0; iw <= 280; ++iw) {
      const double s = 6.0 * is / 240.0, w = 3.0 + 7.0 * iw / 280.0;
      double A[3][3] = {}, v[3] = {};
      for (std::size_t k = 0; k < t.size(); ++k) {
        const double e = std::exp(-s * t[k]);
        const double f[3] = {1.0, e * std::cos(w * t[k]), e * std::sin(w * t[k])};
        for (int i = 0; i < 3; ++i) {
          v[i] += f[i] * y[k];
          for (int j = 0; j < 3; ++j) A[i][j] += f[i] * f[j];
        }
      }
      // Cramer's rule
      auto det = [](const double M[3][3]) {
        return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
               M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
      };
      const double D = det(A);
      if (std::abs(D) < 1e-300) continue;
      double c[3];
      for (int col = 0; col < 3; ++col) {
        double M[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) M[i][j] = j == col ? v[i] : A[i][j];
        c[col] = det(M) / D;
      }
      double err = 0;
      for (std::size_t k = 0; k < t.size(); ++k) {
        const double e = std::exp(-s * t[k]);
        const double r = c[0] + e * (c[1] * std::cos(w * t[k]) + c[2] * std::sin(w * t[k])) - y[k];
        err += r * r;
      }
      if (err < best_e) {
        best_e = err;
        best.period = 2 * std::numbers::pi / w;
        best.zeta = s / std::hypot(s, w);
        best.rms = std::sqrt(err / static_cast<double>(t.size()));
      }
    }
  return best;
}

HeaveFit run_heave(double dx) {
  const std::string out = vt::temp_dir("boomheave");
  EXPECT_EQ(vt::boomsph("run " + vt::source("cases/validation/boom-heave.toml") + " --out " + out +
                        " --no-progress --set resolution.dx=" + std::to_string(dx) +
                        " --set time.end=2 --set time.output_interval=0.01 --set output.snapshots=false"),
            0);
  const HeaveFit f = fit_heave(vt::read_csv(out + "/timeseries.csv"), 2.0);
  std::filesystem::remove_all(out);
  return f;
}

// Both heave tests run at dx = 0.035 and 0.025: 3 and 4 particles across the float's 0.1-m
// draft, where the flow round its bilge is resolved by more than two (at dx = 0.05, two; the
// period there is 6% under 0.035's, the damping 1.7 times: docs/validation.md, "Boom in heave").

// The period at the two spacings within 5% of each other and within 10% of the linear estimate,
// 1.04 s; the fit must describe the motion (rms residual below a tenth of the 0.05 m release).
TEST(Validation, BoomHeavePeriod) {
  const HeaveFit a = run_heave(0.035), b = run_heave(0.025);
  for (const HeaveFit& f : {a, b}) {
    EXPECT_LT(f.rms, 0.005);
    EXPECT_NEAR(f.period / 1.04, 1.0, 0.10) << "period " << f.period << " s";
  }
  EXPECT_NEAR(a.period / b.period, 1.0, 0.05) << a.period << " s at dx = 0.035, " << b.period << " s at 0.025";
}

// The damping ratio at the two spacings within 20% of each other.
TEST(Validation, BoomHeaveDampingConverges) {
  const HeaveFit a = run_heave(0.035), b = run_heave(0.025);
  for (const HeaveFit& f : {a, b}) EXPECT_LT(f.rms, 0.005);
  EXPECT_NEAR(a.zeta / b.zeta, 1.0, 0.20) << a.zeta << " at dx = 0.035, " << b.zeta << " at 0.025";
}
}  // namespace

namespace {
// The towed boom with heave held (cases/validation/boom-tow.toml; docs/validation.md, "Towed
// boom"): towed at 0.7 m/s (ramp 0.5 s), the mean drag Fx and the mean vertical force less the
// weight, Fy - W, over t = 1.5-5 s (from the interval means boom_fx_mean, boom_fy_mean) at
// dx = 0.094, 0.0705 and 0.047. The drag must converge: its change from 0.0705 to 0.047 under
// 10% and smaller than from 0.094 to 0.0705. Fy - W is a small difference of large forces; its
// changes are measured against the weight W (the same two conditions). About 9 minutes on two
// cores for each angle, so labelled long: not in CI; `ctest --preset long` runs them.
struct TowForces {
  double fx = 0, fy_less_w = 0;
};

TowForces run_tow(double angle, double dx) {
  const std::string out = vt::temp_dir("boomtow");
  EXPECT_EQ(vt::boomsph("run " + vt::source("cases/validation/boom-tow.toml") + " --out " + out +
                        " --no-progress --set resolution.dx=" + std::to_string(dx) +
                        " --set boom.skirt_angle=" + std::to_string(angle) + " --set time.end=5"),
            0);
  const auto csv = vt::read_csv(out + "/timeseries.csv");
  const int ct = csv.col("t"), cx = csv.col("boom_fx_mean"), cy = csv.col("boom_fy_mean");
  EXPECT_GE(cx, 0);
  double sx = 0, sy = 0, st = 0;
  for (std::size_t i = 1; i < csv.rows.size() && cx >= 0; ++i) {
    const double t0 = csv.rows[i - 1][static_cast<std::size_t>(ct)], t1 = csv.rows[i][static_cast<std::size_t>(ct)];
    if (t0 < 1.5 - 1e-9 || t1 > 5.0 + 1e-9) continue;
    sx += csv.rows[i][static_cast<std::size_t>(cx)] * (t1 - t0);
    sy += csv.rows[i][static_cast<std::size_t>(cy)] * (t1 - t0);
    st += t1 - t0;
  }
  EXPECT_NEAR(st, 3.5, 1e-6);
  std::filesystem::remove_all(out);
  const double weight = 45.0 * 9.81;  // the physical boom's, B/W = 4
  return {sx / st, sy / st - weight};
}

void check_tow(double angle) {
  const TowForces a = run_tow(angle, 0.094), b = run_tow(angle, 0.0705), c = run_tow(angle, 0.047);
  const double weight = 45.0 * 9.81;
  const double dfx1 = std::abs(b.fx - a.fx) / std::abs(c.fx), dfx2 = std::abs(c.fx - b.fx) / std::abs(c.fx);
  const double dfy1 = std::abs(b.fy_less_w - a.fy_less_w) / weight, dfy2 = std::abs(c.fy_less_w - b.fy_less_w) / weight;
  const std::string say = "angle " + std::to_string(angle) + ": Fx " + std::to_string(a.fx) + ", " +
                          std::to_string(b.fx) + ", " + std::to_string(c.fx) + "; Fy - W " +
                          std::to_string(a.fy_less_w) + ", " + std::to_string(b.fy_less_w) + ", " +
                          std::to_string(c.fy_less_w) + " N/m";
  EXPECT_LT(dfx2, 0.10) << say;
  EXPECT_LT(dfx2, dfx1) << say;
  EXPECT_LT(dfy2, 0.10) << say;
  EXPECT_LT(dfy2, dfy1) << say;
}

TEST(Validation, TowedBoomForcesConvergeVertical) { check_tow(0.0); }
TEST(Validation, TowedBoomForcesConvergeForwardRaked) { check_tow(-30.0); }
TEST(Validation, TowedBoomForcesConvergeTrailing) { check_tow(30.0); }
}  // namespace

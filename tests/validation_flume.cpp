// Validation of the flume's moving parts (docs/model.md §3.3-§3.5 and §7; docs/validation.md): the oil inlet's
// released volume, the flap wave maker against linear wave-maker theory and the porous
// absorber's reflection.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "io/output.hpp"
#include "validation_common.hpp"

namespace {

// ---------- the oil inlet ----------

// docs/model.md §3.5: the inlet releases speed x width x duration (0.2 m/s x 1 m x 2 s = 0.4 m^2 in the
// paper's cases). Rows used to be made at t = 0 and then every dx of motion, each particle
// carrying dx^2 with the row count rounded, which released 0.486 m^2 at dx = 0.094 (+21%) and
// 0.4175 m^2 at dx = 0.047 (+4.4%).
// The paper's case fig4-light, in a shallow, shorter flume to keep it cheap (the inlet does not
// depend on the depth), with the boom parked far from the inlet; the run ends after the inlet
// closes. summary.json's `oil_released` (oil volume m/rho0 in the flume) must be within 1% of
// the nominal 0.4 m^2 at dx = 0.094 and 0.047, in both models. A slot skipped because its particle
// would overlap oil already there has its mass carried by the row's other particles: without that
// the consistent case released 0.3915 m^2 at dx = 0.047 (-2.1%; four slots at the zone's left edge
// from t = 1.3 s, where oil spread beside the zone had risen to the inlet's height).
double inlet_released(const std::string& model, double dx, const std::string& name) {
  const std::string out = vt::temp_dir(name);
  const std::string args = "run " + vt::source("cases/" + model + "/fig4-light.toml") + " --out " + out +
                           " --no-progress --set resolution.dx=" + std::to_string(dx) +
                           " --set flume.length=10.0 --set flume.depth=0.6 --set flume.wall_height=1.2"
                           " --set boom.x0=9.5 --set boom.speed=0.01 --set boom.skirt_length=0.2"
                           " --set absorber.x0=9.0 --set absorber.x1=10.0"
                           " --set time.end=2.3 --set time.output_interval=0.1 --set output.snapshots=false"
                           " --set output.pictures=[]";
  EXPECT_EQ(vt::boomsph(args), 0) << args;
  std::ifstream in(out + "/summary.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  std::filesystem::remove_all(out);
  if (j.is_discarded() || !j.contains("oil_released")) return std::nan("");
  return j["oil_released"].get<double>();
}

TEST(Validation, InletReleasesTheNominalVolume) {
  const double nominal = 0.2 * 1.0 * 2.0;  // speed x width x duration of fig4-light's [inlet]
  for (const std::string model : {"paper", "consistent"})
    for (const double dx : {0.094, 0.047}) {
      const double v = inlet_released(model, dx, "inlet-" + model + "-" + std::to_string(dx));
      std::printf("[ inlet    ] %s, dx = %.3f: released %.6f m^2 (nominal %.3f, %+.3f%%)\n", model.c_str(), dx, v,
                  nominal, 100.0 * (v / nominal - 1.0));
      EXPECT_NEAR(v / nominal, 1.0, 0.01) << model << ", dx = " << dx << ": released " << v << " m^2, nominal " << nominal;
    }
}

// The oil in a snapshot (fluid particles of phase 1): its volume (sum m / rho), the
// volume-weighted mean height of its particles and the lowest particle's height.
struct OilExtent {
  double volume = 0, centroid_y = std::nan(""), lowest_y = std::nan("");
};
OilExtent oil_extent(const boomsph::Snapshot& s) {
  const auto &phase = s.scalars.at("phase"), &kind = s.scalars.at("kind"), &mass = s.scalars.at("mass"),
             &rho = s.scalars.at("rho");
  OilExtent e;
  double vy = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (kind[i] != 0 || phase[i] != 1) continue;
    const double v = mass[i] / rho[i];
    e.volume += v;
    vy += v * s.y[i];
    e.lowest_y = std::isnan(e.lowest_y) ? s.y[i] : std::min(e.lowest_y, s.y[i]);
  }
  if (e.volume > 0) e.centroid_y = vy / e.volume;
  return e;
}

// docs/model.md §3.5: the heavy oil (995 kg/m^3, g' = 0.049 m/s^2) is poured 4 m wide at 0.05 m/s
// so that it enters as a slick. A pour enters as a slick when its densimetric Froude number
// w / sqrt(g' b) is small (0.11 here); the light oil's 1 m at 0.2 m/s, Fr = 0.90 for this oil,
// is a fountain that carried it 0.7 m down and on to the flume bottom at dx = 0.047 (0.2 m down
// at 0.094). Afloat, the 0.4 m^2 would be a layer about 0.1 m thick with its centroid about half
// that below the still waterline. fig5-u03 with its boom held at x = 13 m, 5 m from the pour:
// 4 s after the pour ends, the oil's centroid (particles weighted by their volume) must lie within
// 0.1 m of that, 0.05 m below the still waterline (flume.depth), and no oil particle deeper than
// 0.4 m: the fast pour fails both at either spacing.
void check_heavy_pour_floats(double dx, const std::string& name) {
  const std::string out = vt::temp_dir(name);
  const std::string args = "run " + vt::source("cases/paper/fig5-u03.toml") + " --out " + out +
                           " --no-progress --set resolution.dx=" + std::to_string(dx) +
                           " --set boom.speed=0 --set time.end=6 --set time.output_interval=0.5 --set output.pictures=[]";
  ASSERT_EQ(vt::boomsph(args), 0) << args;
  const auto snaps = boomsph::read_pvd(out + "/snapshots.pvd");
  ASSERT_FALSE(snaps.empty());
  const OilExtent oil = oil_extent(boomsph::read_vtu(out + "/" + snaps.back().second));
  const double level = 2.5;  // the case's flume.depth
  ASSERT_GT(oil.volume, 0.3) << "the inlet released " << oil.volume << " m^2 of oil, not 0.4";
  const double depth = level - oil.centroid_y, deepest = std::max(0.0, level - oil.lowest_y);
  std::printf("[ pour     ] dx = %.3f, t = %.2f s: oil centroid %.3f m below the still waterline (afloat: 0.05), "
              "deepest oil %.3f m\n", dx, snaps.back().first, depth, deepest);
  EXPECT_NEAR(depth, 0.05, 0.1) << "dx = " << dx;
  EXPECT_LT(deepest, 0.4) << "dx = " << dx;
  std::filesystem::remove_all(out);
}

TEST(Validation, HeavyOilPouredAsASlickFloats) { check_heavy_pour_floats(0.094, "heavy-pour-094"); }
TEST(Validation, HeavyOilPouredAsASlickFloatsFine) { check_heavy_pour_floats(0.047, "heavy-pour-047"); }

// cases/validation/heavy-blob.toml: a 1 x 0.4 m blob of the heavy oil, 0.5% lighter than the
// water, released at rest with its top 1.1 m below the still surface, the paper's model. Whatever
// its shape does, buoyancy lifts it: a rigid body of its size starting from rest would rise
// g' t^2 / (2 (1 + C_a)) = 0.13 m in 4 s (g' = 0.049 m/s^2; C_a = pi a^2 / (2a x 0.4) = 1.96, the
// added mass of an ellipse of half-width a = 0.5 m moving broadside on), more as it narrows, less
// with drag. Its centroid (particles weighted by volume) must rise by at least 0.05 m in 4 s.
// At dx = 0.047 it rises (0.21 m, measured 2026-12-24); at 0.094 (4 x 11 particles) it sinks to
// 0.4 m above the bottom, a known failure: the heavy-oil verdicts at 0.094 (docs/paper.md) rest on
// a slick that cannot hold its buoyancy once it is submerged.
void check_heavy_blob_rises(double dx, const std::string& name) {
  const std::string out = vt::temp_dir(name);
  const std::string args = "run " + vt::source("cases/validation/heavy-blob.toml") + " --out " + out +
                           " --no-progress --set resolution.dx=" + std::to_string(dx);
  ASSERT_EQ(vt::boomsph(args), 0) << args;
  const auto snaps = boomsph::read_pvd(out + "/snapshots.pvd");
  ASSERT_GE(snaps.size(), 2u);
  auto centroid = [&](const std::string& file) { return oil_extent(boomsph::read_vtu(out + "/" + file)).centroid_y; };
  const double y0 = centroid(snaps.front().second), y1 = centroid(snaps.back().second);
  std::printf("[ blob     ] dx = %.3f: oil centroid %.3f m at t = %.1f s, %.3f m at t = %.1f s (rise %+.3f m)\n", dx, y0,
              snaps.front().first, y1, snaps.back().first, y1 - y0);
  EXPECT_NEAR(snaps.back().first, 4.0, 1e-6);
  EXPECT_GT(y1 - y0, 0.05) << "dx = " << dx << ": the blob's centroid went from " << y0 << " to " << y1 << " m";
  std::filesystem::remove_all(out);
}

TEST(Validation, SubmergedHeavyOilBlobRises) { check_heavy_blob_rises(0.047, "heavy-blob-047"); }
TEST(Validation, SubmergedHeavyOilBlobRisesCoarse) { check_heavy_blob_rises(0.094, "heavy-blob-094"); }

// ---------- the flap wave maker and the porous absorber ----------

// Linear wave-maker theory for a flap hinged on the bottom (Dean & Dalrymple, "Water Wave
// Mechanics for Engineers and Scientists", 1991, chapter 6, the flap hinged at the bottom):
//   H / S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh),
// S the stroke at the still-water level, S = 2 h tan A for theta = A sin(2 pi t / T), and k from
// the dispersion relation omega^2 = g k tanh kh.
double wave_number(double T, double h, double g) {
  const double om = 2.0 * std::numbers::pi / T;
  double lo = 1e-9, hi = 100.0;  // om^2 - g k tanh kh falls with k
  for (int i = 0; i < 200; ++i) {
    const double k = 0.5 * (lo + hi);
    (om * om - g * k * std::tanh(k * h) > 0 ? lo : hi) = k;
  }
  return 0.5 * (lo + hi);
}
double flap_height(double T, double h, double A_deg, double g) {
  const double kh = wave_number(T, h, g) * h;
  const double S = 2.0 * h * std::tan(A_deg * std::numbers::pi / 180.0);
  return S * 4.0 * (std::sinh(kh) / kh) * (kh * std::sinh(kh) - std::cosh(kh) + 1.0) / (std::sinh(2 * kh) + 2 * kh);
}

struct WaveResult {
  double H_mean = std::nan("");      // mean over gauges of the mean (max - min) per period
  double H_incident = std::nan("");  // 2 |a_I| of the separation
  double Kr = std::nan("");          // |a_R| / |a_I|
  double Kr_envelope = std::nan("");  // (Hmax - Hmin) / (Hmax + Hmin) over the gauges
  double H_first = std::nan("");     // mean over gauges of 2 |a1|, the height of the fundamental
  std::vector<double> H_gauge;
};

// cases/validation/wavemaker.toml: water 2.5 m deep, flap amplitude 3 deg, elevation gauges
// eta4 ... eta8 at 4-8 m from the flap, the paper's absorber (d = 0.05 m, n_w = 0.5) over
// [x0, 12]. Over the window [t0, t0 + n T] (whole periods after the wave train is established at
// 8 m):
// - each gauge's wave height is the mean over the periods of (max - min) of its record (after a
//   3-sample running median, which removes single-sample spikes of the surface gauge);
// - incident and reflected waves are separated from the complex amplitudes Z_j of the fundamental
//   at the gauges x_j by least squares, Z_j = a_I exp(-i k x_j) + a_R exp(+i k x_j) (Goda & Suzuki
//   1976 for two gauges; Mansard & Funke 1980 for more).
WaveResult wave_analysis(const vt::Csv& csv, double T, double t0, int periods);

// The gauges' records of wavemaker.toml at period T up to time `end`, with the given overrides.
vt::Csv wavemaker_series(double T, double end, const std::vector<std::string>& extra, const std::string& name,
                         const std::string& case_file = "cases/validation/wavemaker.toml") {
  const std::string out = vt::temp_dir(name);
  std::string args = "run " + vt::source(case_file) + " --out " + out +
                     " --no-progress --set wavemaker.period=" + std::to_string(T) +
                     " --set time.end=" + std::to_string(end);
  for (const auto& e : extra) args += " --set " + e;
  EXPECT_EQ(vt::boomsph(args), 0) << args;
  auto csv = vt::read_csv(out + "/timeseries.csv");
  std::filesystem::remove_all(out);
  return csv;
}

WaveResult wavemaker_run(double T, double t0, int periods, const std::vector<std::string>& extra,
                         const std::string& name) {
  return wave_analysis(wavemaker_series(T, t0 + periods * T + 0.05, extra, name), T, t0, periods);
}

WaveResult wave_analysis(const vt::Csv& csv, double T, double t0, int periods) {
  WaveResult r;
  const double h = 2.5, g = 9.81, k = wave_number(T, h, g), om = 2.0 * std::numbers::pi / T;
  const std::vector<double> xs{4, 5, 6, 7, 8};
  std::vector<std::complex<double>> Z;
  double sumH = 0;
  for (const double x : xs) {
    const int c = csv.col("eta" + std::to_string(static_cast<int>(x)));
    EXPECT_GE(c, 0);
    if (c < 0) return r;
    std::vector<double> t, e;
    for (const auto& row : csv.rows) {
      t.push_back(row[0]);
      e.push_back(row[static_cast<std::size_t>(c)] - h);
    }
    std::vector<double> em = e;
    for (std::size_t i = 1; i + 1 < e.size(); ++i) {
      double a = e[i - 1], b = e[i], d = e[i + 1];
      em[i] = std::max(std::min(a, b), std::min(std::max(a, b), d));
    }
    double Hg = 0;
    for (int n = 0; n < periods; ++n) {
      double mx = -1e300, mn = 1e300;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t0 + n * T - 1e-9 && t[i] < t0 + (n + 1) * T - 1e-9) mx = std::max(mx, em[i]), mn = std::min(mn, em[i]);
      Hg += (mx - mn) / periods;
    }
    r.H_gauge.push_back(Hg);
    sumH += Hg;
    std::complex<double> z = 0;
    int m = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t0 - 1e-9 && t[i] < t0 + periods * T - 1e-9) z += e[i] * std::polar(1.0, -om * t[i]), ++m;
    Z.push_back(2.0 * z / static_cast<double>(m));
  }
  r.H_mean = sumH / static_cast<double>(xs.size());
  const auto [hmin, hmax] = std::minmax_element(r.H_gauge.begin(), r.H_gauge.end());
  r.Kr_envelope = (*hmax - *hmin) / (*hmax + *hmin);
  r.H_first = 0;
  for (const auto& z : Z) r.H_first += 2.0 * std::abs(z) / static_cast<double>(Z.size());
  // least squares for (a_I, a_R): the 2x2 normal equations M^H M a = M^H Z
  std::complex<double> A11 = 0, A12 = 0, A22 = 0, b1 = 0, b2 = 0;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    const auto p = std::polar(1.0, -k * xs[j]), q = std::polar(1.0, k * xs[j]);
    A11 += std::conj(p) * p, A12 += std::conj(p) * q, A22 += std::conj(q) * q;
    b1 += std::conj(p) * Z[j], b2 += std::conj(q) * Z[j];
  }
  const auto det = A11 * A22 - A12 * std::conj(A12);
  const auto aI = (A22 * b1 - A12 * b2) / det, aR = (A11 * b2 - std::conj(A12) * b1) / det;
  r.H_incident = 2.0 * std::abs(aI);
  r.Kr = std::abs(aR) / std::abs(aI);
  const double Hth = flap_height(T, h, 3.0, g);
  std::printf("[ wave     ] T = %.2f s, window %.2f-%.2f s: theory H = %.4f m; gauges 4-8 m:", T, t0, t0 + periods * T, Hth);
  for (const double v : r.H_gauge) std::printf(" %.4f", v);
  std::printf("; mean %.4f (%+.1f%%); 2|a1| %.4f (%+.1f%%); incident %.4f (%+.1f%%); Kr = %.3f, envelope %.3f\n",
              r.H_mean, 100 * (r.H_mean / Hth - 1), r.H_first, 100 * (r.H_first / Hth - 1), r.H_incident,
              100 * (r.H_incident / Hth - 1), r.Kr, r.Kr_envelope);
  return r;
}

}  // namespace

namespace {

// The wave maker at two periods, T = 2 s (the paper's) and 2.5 s, amplitude 3 deg (H/L = 0.05
// and 0.026), at dx = 0.1 m (25 particles over the depth, 2.4-3.2 per wave height), in the
// paper's 18 m flume. The window: two whole periods from t0, when the wave train is established
// at 8 m and before waves reflected at the absorber (x = 16 m) are back at the gauges.
// Tolerance: the wave height within 10% of linear theory (Dean & Dalrymple), both as the
// gauges' mean (max - min) per period and as the mean height of the fundamental, 2 |a1|.
// For CI time the sound speed is 50 m/s instead of the automatic 71 m/s (10 sqrt(2 g H)): still
// 100 times the largest flow speed, with hydrostatic compression g h / c^2 = 1%;
// docs/validation.md gives the figures with both.
void check_wave_height(double T, double t0) {
  const WaveResult r = wavemaker_run(T, t0, 2, {"physics.sound_speed=50.0"}, "wavemaker-" + std::to_string(T));
  const double Hth = flap_height(T, 2.5, 3.0, 9.81);
  EXPECT_NEAR(r.H_mean / Hth, 1.0, 0.10) << "T = " << T << " s: mean (max - min) over gauges 4-8 m";
  EXPECT_NEAR(r.H_first / Hth, 1.0, 0.10) << "T = " << T << " s: mean 2 |a1| over gauges 4-8 m";
}

TEST(Validation, WaveMakerHeightPeriod2s) { check_wave_height(2.0, 7.0); }
TEST(Validation, WaveMakerHeightPeriod2p5s) { check_wave_height(2.5, 5.0); }

// Variable resolution (issue 31's check): the same wave through a fixed box of half the spacing
// (cases/validation/wavemaker-refine.toml, 2 < x < 4 m, from 1 m below the surface to above it):
// its height at each gauge beyond the box (5-8 m), the mean (max - min) over two periods from
// 7 s, within 3% of the run without the box. Long (1-3 minutes on one core); it fails today:
// the refined run goes unstable before 7 s (docs/validation.md, "Variable resolution").
TEST(Validation, WaveThroughAFineBoxKeepsItsHeight) {
  const double T = 2.0, t0 = 7.0;
  const double end = t0 + 2 * T + 0.05;
  const WaveResult u = wavemaker_run(T, t0, 2, {"physics.sound_speed=50.0"}, "wave-uniform");
  const vt::Csv csv = wavemaker_series(T, end, {"physics.sound_speed=50.0"}, "wave-refine",
                                       "cases/validation/wavemaker-refine.toml");
  ASSERT_FALSE(csv.rows.empty());
  ASSERT_GE(csv.rows.back()[0], end - 0.01) << "the run with the box stopped at t = " << csv.rows.back()[0] << " s";
  const WaveResult r = wave_analysis(csv, T, t0, 2);
  ASSERT_EQ(u.H_gauge.size(), 5u);
  ASSERT_EQ(r.H_gauge.size(), 5u);
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_NEAR(r.H_gauge[i] / u.H_gauge[i], 1.0, 0.03) << "the gauge at " << 4 + i << " m";
}

// The porous absorber (24)-(26): reflected amplitude below 10% of the incident one, by the
// separation above (least squares over gauges 4-8 m) and by the envelope, Kr = (Hmax - Hmin) /
// (Hmax + Hmin) over the gauges (Ursell et al. 1960).
//
// The graded layer (`absorber.profile = "ramp"`): the paper's d = 0.05 m, n_w = 0.5 (K_p =
// 1.0e-6, C_f = 0.5), the drag of (24) times 0.3 ((x - x0) / 6 m)^2 over [9, 15] m (about one
// wavelength at T = 2 s, 0.66 of one at 2.5 s) at the end of a 15 m flume. At x1 the drag is
// 0.15 + 36 |u| 1/s, omega = pi 1/s at |u| = 0.08 m/s. Sound speed 50 m/s as in the wave-height
// tests. Measured: Kr (fit) 0.014-0.048, envelope 0.046-0.067 in these four windows; 384 s of CPU
// time for the two tests on one thread. Each period is tested over two windows of two
// periods that start once the wave reflected at x1 = 15 m can be back at the gauges (group
// speed 1.64 m/s at T = 2 s, 2.23 m/s at 2.5 s: the group leaving the flap at t = 0 is back at
// 4 m by 15.9 s and 11.7 s). Waves that the flap sends back again travel toward the layer and
// count as incident, so later windows are as good as earlier ones once the reflection is
// steady. docs/validation.md gives every window from 8 s on.
void check_absorber(double T, double t0, const std::string& name) {
  const int periods = 2, windows = 2;
  const vt::Csv csv = wavemaker_series(T, t0 + windows * periods * T + 0.05,
                                       {"physics.sound_speed=50.0", "flume.length=15.0", "absorber.x0=9.0",
                                        "absorber.x1=15.0", "absorber.profile=\"ramp\"", "absorber.ramp_power=2.0",
                                        "absorber.scale=0.3"},
                                       name);
  for (int w = 0; w < windows; ++w) {
    const double t = t0 + w * periods * T;
    const WaveResult r = wave_analysis(csv, T, t, periods);
    EXPECT_LT(r.Kr, 0.10) << "T = " << T << " s, window from " << t << " s: separation over gauges 4-8 m";
    EXPECT_LT(r.Kr_envelope, 0.10) << "T = " << T << " s, window from " << t << " s: envelope over gauges 4-8 m";
  }
}

TEST(Validation, AbsorberReflectionPeriod2s) { check_absorber(2.0, 16.0, "absorber-2"); }
// Labelled long (200 s of CPU), so not in CI; it passes (docs/validation.md). `ctest --preset
// long` runs it.
TEST(Validation, AbsorberReflectionPeriod2p5s) { check_absorber(2.5, 12.5, "absorber-2.5"); }

// The paper's uniform layer, d = 0.05 m and n_w = 0.5 over the last 2 m, in a 12 m flume
// (absorber at [10, 12]) so that the reflected wave is established at the gauges by t = 10 s,
// before the wave it sends back from the flap returns (about 14.5 s at 4 m).
// A known failure (CI runs it expecting it to fail): the layer reflects Kr = 0.3-0.47 at T = 2 s and 0.28-0.41 at 2.5 s
// (docs/validation.md): its drag, 0.5 + 121 |u| 1/s, is ten times the wave frequency, so the
// layer's face acts much like a wall.
TEST(Validation, AbsorberReflectionPaperLayer) {
  const WaveResult r = wavemaker_run(2.0, 10.0, 2, {"flume.length=12.0", "absorber.x0=10.0", "absorber.x1=12.0"},
                                     "absorber");
  EXPECT_LT(r.Kr, 0.10) << "separation (least squares over gauges 4-8 m)";
  EXPECT_LT(r.Kr_envelope, 0.10) << "envelope over gauges 4-8 m";
}

}  // namespace

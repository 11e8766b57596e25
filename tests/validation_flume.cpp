// Validation of the flume's moving parts (SPEC 2 and 5; docs/validation.md): the oil inlet's
// released volume, the flap wave maker against linear wave-maker theory and the porous
// absorber's reflection.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "validation_common.hpp"

namespace {

// ---------- the oil inlet ----------

// SPEC 2: the inlet releases speed x width x duration (0.2 m/s x 1 m x 2 s = 0.4 m^2 in the
// paper's cases). Rows used to be made at t = 0 and then every dx of motion, each particle
// carrying dx^2 with the row count rounded, which released 0.486 m^2 at dx = 0.094 (+21%).
// The paper's case fig4-light, in a shallow, shorter flume to keep it cheap (the inlet does not
// depend on the depth), with the boom parked far from the inlet; the run ends after the inlet
// closes. summary.json's `oil_released` (oil volume m/rho0 in the flume) must be within 1% of
// the nominal 0.4 m^2 at dx = 0.094 and 0.047. What could still make it differ: particles not
// created because they would overlap existing ones.
double inlet_released(double dx, const std::string& name) {
  const std::string out = vt::temp_dir(name);
  const std::string args = "run " + vt::source("cases/paper/fig4-light.toml") + " --out " + out +
                           " --no-progress --threads 1 --set resolution.dx=" + std::to_string(dx) +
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
  for (const double dx : {0.094, 0.047}) {
    const double v = inlet_released(dx, "inlet-" + std::to_string(dx));
    std::printf("[ inlet    ] dx = %.3f: released %.6f m^2 (nominal %.3f, %+.3f%%)\n", dx, v, nominal,
                100.0 * (v / nominal - 1.0));
    EXPECT_NEAR(v / nominal, 1.0, 0.01) << "dx = " << dx << ": released " << v << " m^2, nominal " << nominal;
  }
}

}  // namespace

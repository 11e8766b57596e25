#pragma once
// A case: everything a run needs, read from a TOML case file (docs/case-format.md).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "boomsph/kernel.hpp"

namespace boomsph {

using Vec2 = std::array<double, 2>;
using Polygon = std::vector<Vec2>;

struct PhaseDef {
  std::string name;
  double rho0 = 1000.0;
  double nu = 1e-6;
};

struct FluidRegion {
  int phase = 0;
  bool is_box = true;
  Vec2 min{0, 0}, max{0, 0};  // box
  Polygon polygon;            // polygon (if !is_box)
  Vec2 velocity{0, 0};
  std::string where;          // "file:line" for messages
};

struct WallDef {
  enum class Type { Box, Polyline, Polygon } type = Type::Box;
  Vec2 min{0, 0}, max{0, 0};  // box: the fluid side is inside
  bool open_top = true;       // box: no lid
  Polygon points;             // polyline (open) or polygon (filled solid)
  int layers = 3;
  std::string side = "right"; // polyline: which side of the walking direction the layers go
  std::string where;
};

struct GaugeDef {
  enum class Type { Pressure, Elevation, Front } type = Type::Pressure;
  std::string name;
  Vec2 point{0, 0};  // pressure
  double x = 0;      // elevation
  int phase = 0;     // front
};

struct FlumeDef {
  bool enabled = false;
  double length = 18.0, depth = 2.5, wall_height = 3.5;
  int layers = 3;
};

struct WaveMakerDef {
  bool enabled = false;
  double amplitude_deg = 0.0;  // theta(t) = A sin(2 pi t / T)
  double period = 2.0;
  double hinge_x = 0.0, hinge_y = 0.0;
  double height = 3.5;         // flap length from the hinge
  int layers = 3;
};

struct AbsorberDef {
  enum class Profile { Uniform, Ramp };
  bool enabled = false;
  double x0 = 16.0, x1 = 18.0;
  double d = 0.05, n_w = 0.5;  // grain size, porosity
  double Kp = 0, Cf = 0;       // from (25)-(26)
  Profile profile = Profile::Uniform;  // the paper's layer: the drag of (24) in full over [x0, x1]
  double ramp_power = 2.0;             // Ramp: the drag grows as ((x - x0) / (x1 - x0))^ramp_power
  double scale = 1.0;                  // a factor on the drag

  /// The factor on the drag of (24) for a fluid particle at x: 0 outside [x0, x1]; inside,
  /// `scale` (Uniform) or `scale` ((x - x0) / (x1 - x0))^ramp_power (Ramp).
  double weight(double x) const {
    if (!enabled || !(x >= x0 && x <= x1)) return 0.0;
    if (profile == Profile::Uniform) return scale;
    return scale * std::pow((x - x0) / (x1 - x0), ramp_power);
  }
};

struct InletDef {
  bool enabled = false;
  int phase = 1;
  double x_center = 8.0, width = 1.0, speed = 0.2, duration = 2.0;
  double y = -1;  // bottom of the creation zone; default: still-water level + dx/2
};

struct BoomDef {
  bool enabled = false;
  double x0 = 13.0;          // float centre at start
  double float_width = 0.30, float_height = 0.40, skirt_length = 0.75;
  double skirt_angle_deg = 0.0;
  double speed = 0.7;        // towing speed toward -x
  double ramp = 0.5;         // ramp-up time
  double mass = -1;          // kg per metre; <0: waterline at float mid-height
  double waterline = -1;     // y of still water for the auto mass (default: flume depth)
  double x_end = 3.0;        // the run ends when the boom centre reaches this x
  bool free_heave = true;
  bool free_rotation = false;
  int layers = 2;
  std::vector<Polygon> shapes;  // custom shape (body frame, origin at the float's centre)
};

struct FailureDef {
  double threshold = 0.05;   // escaped fraction
  double transient = -1;     // forgive escape this long after the boom meets the oil (s; default 2)
  double submergence = -1;   // the boom is submerged when its top is this far below the still
                             // waterline (m; default: its design freeboard)
  double submergence_time = 1.0;  // ... for this long (s): then it has failed by submergence
  double contact_distance = 0.5;  // the boom meets the oil when an oil particle is this close in
                                  // front of its face (m): the transient starts then
};

struct Case {
  std::string file;  // path of the case file
  std::string name, description;
  double dx = 0.01;
  double h_over_dx = 1.3;
  KernelType kernel = KernelType::NewCubic;
  std::vector<PhaseDef> phases;

  // physics
  Vec2 gravity{0.0, -9.81};
  double sound_speed = 0.0;  // 0: automatic
  int shepard_interval = 30; // 0: off
  double free_surface_beta = 0.9;  // 0: off
  double interface_cp = 0.2;
  double smagorinsky_cs = 0.12;    // 0: off
  double yoshizawa_ci = 0.0066;
  double delta_sph = 0.0;          // 0: off
  double artificial_viscosity = 0.0;
  bool laminar_viscosity = true;
  bool wall_no_slip = true;
  // pressure a wall particle carries: "extrapolated" (Shepard average of the fluid around it plus
  // the hydrostatic term, Adami et al. 2012), "mirror" (the paper's (20): p_b = p_a), or
  // "mirror_hydrostatic" (p_b = p_a + rho_a g.(r_b - r_a))
  enum class WallPressure { Extrapolated, Mirror, MirrorHydrostatic } wall_pressure = WallPressure::Extrapolated;
  // pressure term of the momentum equation: eq. (13)'s (p_a/rho_a^2 + p_b/rho_b^2) m_b, or
  // Colagrossi & Landrini's (p_a + p_b)/(rho_a rho_b) m_b, consistent across a density jump
  enum class PressureForm { Paper, Colagrossi } pressure_form = PressureForm::Paper;
  bool hydrostatic_init = true;
  bool kernel_correction = true;   // corrected kernel gradient in the pressure term (Bonet & Lok)
  Vec2 body_force{0.0, 0.0};       // extra uniform acceleration (Poiseuille driving force)

  // time
  double t_end = 1.0;
  double cfl = 0.2;
  double output_interval = 0.1;
  double dt_min = 1e-9;
  double dt_max = 1e-2;
  long max_steps = 0;  // 0: unlimited
  // time integrator: "position_verlet" (two neighbour passes a step, the default) or "verlet"
  // (DualSPHysics' Verlet: one fused pass, v and rho from two levels back, an Euler step every
  // verlet_steps steps; no kernel correction, Smagorinsky stress, bodies or inlet)
  enum class Scheme { PositionVerlet, Verlet } scheme = Scheme::PositionVerlet;
  long verlet_steps = 40;

  // domain
  bool domain_auto = true;
  Vec2 domain_min{0, 0}, domain_max{0, 0};
  bool periodic_x = false;

  // output
  bool snapshots = true;
  double checkpoint_interval = -1;  // <0: 10% of the run
  std::vector<double> picture_times;
  int picture_every = 0;            // every N-th snapshot
  bool animation = false;
  std::vector<double> zoom;         // [xmin, xmax, ymin, ymax] around the boom, optional

  std::vector<FluidRegion> fluids;
  std::vector<WallDef> walls;
  std::vector<GaugeDef> gauges;
  FlumeDef flume;
  WaveMakerDef wavemaker;
  AbsorberDef absorber;
  InletDef inlet;
  std::vector<FluidRegion> slicks;
  BoomDef boom;
  FailureDef failure;

  double h() const { return h_over_dx * dx; }
  int phase_index(const std::string& name) const;  // -1 if unknown
};

/// Load a case file, applying "section.key=value" overrides first.
/// Throws CaseError naming file, line and key.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parse a case from a string (for tests and the fuzzer); `name` is used in messages.
Case parse_case(const std::string& text, const std::string& name,
                const std::vector<std::string>& overrides = {});

}  // namespace boomsph

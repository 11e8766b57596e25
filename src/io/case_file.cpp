// Case-file loading with toml++: every key is checked for type and range, every unknown key
// is an error, and every message names the file, the line and the dotted key.
#include "io/case_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/errors.hpp"
#include "flume/geometry.hpp"
#include "flume/tow.hpp"
#include "io/files.hpp"

namespace boomsph {

namespace {

// Limits that keep a case inside what the solver can represent (and what a user can mean).
constexpr double kMaxCoord = 1.0e6;       // |x|, |y| of any geometry, in m
constexpr double kMaxSpeed = 1.0e3;       // |component| of an imposed velocity, m/s
constexpr double kMaxAccel = 1.0e3;       // |component| of gravity or a body force, m/s^2
constexpr std::size_t kMaxEntries = 1000; // [[fluid]], [[slick]], [[walls]], [[gauges]], [[boom.shape]]
constexpr std::size_t kMaxPoints = 100000;  // points of one polygon or polyline
constexpr double kMaxOutputs = 1.0e6;     // snapshots or checkpoints in one run

std::string where_of(const std::string& file, const toml::node* n) {
  if (!n) return file;  // the whole file (a missing top-level section)
  if (n->source().begin.line > 0) return fmt::format("{}:{}", file, n->source().begin.line);
  return fmt::format("{} (set on the command line)", file);
}

/// A view of one table that remembers which keys were read, so unknown keys can be reported.
class Section {
public:
  Section(const toml::table* t, std::string file, std::string path, const toml::node* self)
      : t_(t), file_(std::move(file)), path_(std::move(path)), self_(self) {}

  bool present() const { return t_ != nullptr; }
  bool has(const std::string& key) const { return t_ && t_->contains(key); }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string where() const { return where_of(file_, self_); }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* n = (t_ && t_->contains(key)) ? t_->get(key) : self_;
    throw CaseError(fmt::format("{}: key '{}': {}", where_of(file_, n), key_path(key), what));
  }
  [[noreturn]] void fail_section(const std::string& what) const {
    throw CaseError(fmt::format("{}: {}{}", where_of(file_, self_),
                                path_.empty() ? "" : fmt::format("section '{}': ", path_), what));
  }

  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_ ? t_->get(key) : nullptr;
  }

  double num(const std::string& key, double def) {
    const toml::node* n = node(key);
    if (!n) return def;
    double v;
    if (auto f = n->as_floating_point()) v = f->get();
    else if (auto i = n->as_integer()) v = static_cast<double>(i->get());
    else fail(key, fmt::format("expected a number, got {}", type_name(*n)));
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  double num_req(const std::string& key) {
    if (!has(key)) fail_section(fmt::format("missing required key '{}'", key_path(key)));
    return num(key, 0.0);
  }
  double positive(const std::string& key, double def) {
    const double v = num(key, def);
    if (!(v > 0)) fail(key, fmt::format("must be > 0 (got {})", v));
    return v;
  }
  double nonneg(const std::string& key, double def) {
    const double v = num(key, def);
    if (v < 0) fail(key, fmt::format("must be >= 0 (got {})", v));
    return v;
  }
  double in_range(const std::string& key, double def, double lo, double hi) {
    const double v = num(key, def);
    if (v < lo || v > hi) fail(key, fmt::format("must be in [{}, {}] (got {})", lo, hi, v));
    return v;
  }
  long integer(const std::string& key, long def, long lo, long hi) {
    const toml::node* n = node(key);
    if (!n) return def;
    long v;
    if (auto i = n->as_integer()) v = static_cast<long>(i->get());
    else if (auto f = n->as_floating_point(); f && std::isfinite(f->get()) && std::floor(f->get()) == f->get()) {
      if (f->get() < static_cast<double>(lo) || f->get() > static_cast<double>(hi))
        fail(key, fmt::format("must be in [{}, {}] (got {})", lo, hi, f->get()));
      v = static_cast<long>(f->get());
    } else fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
    if (v < lo || v > hi) fail(key, fmt::format("must be in [{}, {}] (got {})", lo, hi, v));
    return v;
  }
  bool boolean(const std::string& key, bool def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (auto b = n->as_boolean()) return b->get();
    fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
  }
  std::string str(const std::string& key, const std::string& def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (auto s = n->as_string()) return s->get();
    fail(key, fmt::format("expected a string, got {}", type_name(*n)));
  }
  std::string str_req(const std::string& key) {
    if (!has(key)) fail_section(fmt::format("missing required key '{}'", key_path(key)));
    return str(key, "");
  }
  std::vector<double> numbers(const std::string& key) {
    const toml::node* n = node(key);
    std::vector<double> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of numbers, got {}", type_name(*n)));
    for (const auto& e : *a) {
      double v;
      if (auto f = e.as_floating_point()) v = f->get();
      else if (auto i = e.as_integer()) v = static_cast<double>(i->get());
      else fail(key, "expected an array of numbers");
      if (!std::isfinite(v)) fail(key, "array holds a non-finite number");
      out.push_back(v);
    }
    return out;
  }
  /// [x, y] with both components in [-bound, bound] (by default: a position).
  Vec2 vec2(const std::string& key, Vec2 def, double bound = kMaxCoord) {
    if (!has(key)) {
      node(key);
      return def;
    }
    auto v = numbers(key);
    if (v.size() != 2) fail(key, fmt::format("expected [x, y] (2 numbers), got {} numbers", v.size()));
    if (std::abs(v[0]) > bound || std::abs(v[1]) > bound)
      fail(key, fmt::format("components must lie in [-{:g}, {:g}] (got [{}, {}])", bound, bound, v[0], v[1]));
    return {v[0], v[1]};
  }
  Vec2 vec2_req(const std::string& key) {
    if (!has(key)) fail_section(fmt::format("missing required key '{}'", key_path(key)));
    return vec2(key, {0, 0});
  }
  /// A scalar position (m).
  double coord(const std::string& key, double def) { return in_range(key, def, -kMaxCoord, kMaxCoord); }
  /// The required key `phase`: the index of a phase of c's [[phases]] (those read so far).
  int phase(const Case& c) {
    const std::string ph = str_req("phase");
    const int k = c.phase_index(ph);
    if (k < 0) fail("phase", fmt::format("phase '{}' is not defined in [[phases]]", ph));
    return k;
  }
  Polygon points(const std::string& key, std::size_t min_points) {
    const toml::node* n = node(key);
    Polygon out;
    if (!n) fail_section(fmt::format("missing required key '{}'", key_path(key)));
    const toml::array* a = n->as_array();
    if (!a) fail(key, "expected an array of [x, y] points");
    if (a->size() > kMaxPoints) fail(key, fmt::format("at most {} points (got {})", kMaxPoints, a->size()));
    for (const auto& e : *a) {
      const toml::array* p = e.as_array();
      if (!p || p->size() != 2) fail(key, "each point must be [x, y]");
      Vec2 q{};
      for (int k = 0; k < 2; ++k) {
        const toml::node& c = *p->get(static_cast<std::size_t>(k));
        if (auto f = c.as_floating_point()) q[k] = f->get();
        else if (auto i = c.as_integer()) q[k] = static_cast<double>(i->get());
        else fail(key, "each point must be [x, y] numbers");
        if (!std::isfinite(q[k])) fail(key, "point holds a non-finite number");
        if (std::abs(q[k]) > kMaxCoord)
          fail(key, fmt::format("coordinates must lie in [-{:g}, {:g}] m (got {})", kMaxCoord, kMaxCoord, q[k]));
      }
      out.push_back(q);
    }
    if (out.size() < min_points) fail(key, fmt::format("needs at least {} points (got {})", min_points, out.size()));
    return out;
  }

  Section sub(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return Section(nullptr, file_, key_path(key), self_);
    const toml::table* t = n->as_table();
    if (!t) fail(key, fmt::format("expected a table ([{}]), got {}", key_path(key), type_name(*n)));
    return Section(t, file_, key_path(key), n);
  }
  std::vector<Section> tables(const std::string& key, std::size_t max_entries = kMaxEntries) {
    const toml::node* n = node(key);
    std::vector<Section> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected an array of tables ([[{}]]), got {}", key_path(key), type_name(*n)));
    if (a->size() > max_entries)
      fail(key, fmt::format("at most {} entries [[{}]] (got {})", max_entries, key_path(key), a->size()));
    std::size_t k = 0;
    for (const auto& e : *a) {
      const toml::table* t = e.as_table();
      if (!t) fail(key, fmt::format("entry {} is not a table", k));
      out.emplace_back(t, file_, fmt::format("{}[{}]", key_path(key), k), &e);
      ++k;
    }
    return out;
  }

  /// Report the first key that was never read.
  void finish() const {
    if (!t_) return;
    for (const auto& [k, v] : *t_) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      if (v.is_table())
        throw CaseError(fmt::format("{}: unknown section [{}]", where_of(file_, &v), key_path(key)));
      if (v.is_array_of_tables())
        throw CaseError(fmt::format("{}: unknown section [[{}]]", where_of(file_, &v), key_path(key)));
      throw CaseError(fmt::format("{}: unknown key '{}'", where_of(file_, &v), key_path(key)));
    }
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

private:
  const toml::table* t_;
  std::string file_, path_;
  const toml::node* self_;
  std::set<std::string> used_;
};

void apply_override(toml::table& root, const std::string& spec, const std::string& file) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(fmt::format("{}: --set '{}': expected section.key=value", file, spec));
  const std::string path = spec.substr(0, eq);
  const std::string value = spec.substr(eq + 1);
  // Parse the value as a TOML value; if that fails, take it as a string.
  toml::table tmp;
  bool parsed = false;
  try {
    tmp = toml::parse("v = " + value);
    parsed = tmp.contains("v");
  } catch (const toml::parse_error&) {
    parsed = false;
  }
  std::vector<std::string> parts;
  {
    std::stringstream ss(path);
    std::string p;
    while (std::getline(ss, p, '.')) parts.push_back(p);
  }
  for (const auto& p : parts)
    if (p.empty()) throw CaseError(fmt::format("{}: --set '{}': empty key in path", file, spec));
  toml::node* cur = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (auto* t = cur->as_table()) {
      if (!t->contains(p)) t->insert(p, toml::table{});
      cur = t->get(p);
    } else if (auto* a = cur->as_array()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (*end != 0 || idx < 0 || static_cast<std::size_t>(idx) >= a->size())
        throw CaseError(fmt::format("{}: --set '{}': '{}' is not a valid index", file, spec, p));
      cur = a->get(static_cast<std::size_t>(idx));
    } else {
      throw CaseError(fmt::format("{}: --set '{}': '{}' is not a table", file, spec, p));
    }
  }
  auto* t = cur->as_table();
  if (!t) throw CaseError(fmt::format("{}: --set '{}': parent of '{}' is not a table", file, spec, parts.back()));
  if (parsed) t->insert_or_assign(parts.back(), *tmp.get("v"));
  else t->insert_or_assign(parts.back(), value);
  // A value set on the command line has no source line; messages say so.
}

FluidRegion read_region(Section& s, const Case& c, bool need_phase) {
  FluidRegion r;
  r.where = s.where();
  if (need_phase || s.has("phase")) {
    r.phase = s.phase(c);
  }
  const bool box = s.has("min") || s.has("max");
  const bool poly = s.has("polygon");
  if (box == poly) s.fail_section("give either min and max (a box) or polygon = [[x,y], ...]");
  if (box) {
    r.is_box = true;
    r.min = s.vec2_req("min");
    r.max = s.vec2_req("max");
    if (!(r.max[0] > r.min[0] && r.max[1] > r.min[1])) s.fail("max", "box must have max > min in x and y");
  } else {
    r.is_box = false;
    r.polygon = s.points("polygon", 3);
  }
  r.velocity = s.vec2("velocity", {0, 0}, kMaxSpeed);
  return r;
}

// ---------------------------------------------------------------------------------------------
// One reader per section of the case file. Each reads its keys and checks each value as it goes,
// and ends with finish() (an unknown key in the section is an error). A reader may use what the
// readers before it have read (the phases, the flume, the boom): build() calls them in a fixed
// order, and that order also decides which error a file with several is told about first.

/// A section that only a flume case can have: `name` is how messages name it ("[boom]").
void require_flume(const Section& s, const Case& c, const char* name) {
  if (!c.flume.enabled) s.fail_section(fmt::format("{} needs a [flume]", name));
}

/// The speed that rises once the boom meets the oil (a rising tow, boom.*, or a rising current,
/// current.*; `what` is "tow" or "current"): speed_ramp, and speed_max, where it ends, which needs
/// speed_ramp > 0 (or `stepped`: a staircase, current.speed_step) and is at least `speed`.
void read_rising_speed(Section& s, const char* what, double speed, double& speed_ramp, double& speed_max,
                       bool stepped = false) {
  speed_ramp = s.in_range("speed_ramp", 0.0, 0.0, 100.0);
  if (!s.has("speed_max")) return;
  if (!(speed_ramp > 0) && !stepped)
    s.fail("speed_max", fmt::format("is the speed at which a rising {} ends: it needs {} > 0", what,
                                    s.key_path("speed_ramp")));
  speed_max = s.in_range("speed_max", 0.0, 0.0, 20.0);
  if (speed_max < speed)
    s.fail("speed_max", fmt::format("must be at least {} = {} m/s (got {})", s.key_path("speed"), speed, speed_max));
}

/// [case]: the name (by default the file's stem) and a description.
void read_case_info(Section& top, Case& c) {
  Section s = top.sub("case");
  c.name = s.str("name", std::filesystem::path(c.file).stem().string());
  c.description = s.str("description", "");
  s.finish();
}

/// [resolution] (required): dx and h_over_dx; the start's perturbation (jitter, seed).
void read_resolution(Section& top, Case& c) {
  Section s = top.sub("resolution");
  if (!s.present()) top.fail_section("missing section [resolution] (it needs dx)");
  c.dx = s.num_req("dx");
  if (!(c.dx > 0)) s.fail("dx", fmt::format("must be > 0 (got {})", c.dx));
  if (c.dx < 1e-6) s.fail("dx", fmt::format("must be >= 1e-6 m (got {})", c.dx));
  c.h_over_dx = s.in_range("h_over_dx", 1.3, 0.8, 3.0);
  c.jitter = s.in_range("jitter", 0.0, 0.0, 0.1);
  c.jitter_seed = s.integer("seed", 1, 0, 2147483647);
  s.finish();
}

/// [kernel]: the smoothing kernel's type.
void read_kernel(Section& top, Case& c) {
  Section s = top.sub("kernel");
  const std::string k = s.str("type", "new_cubic");
  try {
    c.kernel = kernel_from_name(k);
  } catch (const std::invalid_argument&) {
    s.fail("type", fmt::format("unknown kernel '{}' (new_cubic, cubic_spline, wendland)", k));
  }
  s.finish();
}

/// One [[phases]] entry, appended to c.phases; returns its role as given ("" when none is).
std::string read_phase(Section& s, Case& c) {
  PhaseDef p;
  p.name = s.str_req("name");
  if (p.name.empty()) s.fail("name", "must not be empty");
  if (c.phase_index(p.name) >= 0) s.fail("name", fmt::format("phase '{}' defined twice", p.name));
  p.rho0 = s.num_req("rho0");
  if (!(p.rho0 > 0) || p.rho0 > 1e5) s.fail("rho0", fmt::format("must be in (0, 1e5] kg/m^3 (got {})", p.rho0));
  p.nu = s.nonneg("nu", 1e-6);
  if (p.nu > 100) s.fail("nu", fmt::format("must be <= 100 m^2/s (got {})", p.nu));
  const std::string role = s.has("role") ? s.str("role", "") : std::string();
  if (!role.empty() && role != "carrier" && role != "oil")
    s.fail("role", fmt::format("must be \"carrier\" (the water) or \"oil\" (got \"{}\")", role));
  s.finish();
  c.phases.push_back(p);
  return role;
}

/// The phases' roles: the carrier is the phase given role = "carrier"; without any role, the
/// phase named "water", else the first phase. Every other phase is an oil.
void assign_phase_roles(std::vector<Section>& ph, const std::vector<std::string>& roles, Case& c) {
  std::size_t carriers = 0, carrier = 0;
  bool any_role = false;
  for (std::size_t i = 0; i < roles.size(); ++i) {
    any_role = any_role || !roles[i].empty();
    if (roles[i] == "carrier") ++carriers, carrier = i;
  }
  if (carriers > 1) ph[carrier].fail("role", "only one phase can be the carrier");
  if (!any_role) {
    const int w = c.phase_index("water");
    carrier = w >= 0 ? static_cast<std::size_t>(w) : 0;
    carriers = 1;
  }
  for (std::size_t i = 0; i < c.phases.size(); ++i)
    c.phases[i].role = carriers == 1 && i == carrier ? PhaseRole::Carrier : PhaseRole::Oil;
}

/// [[phases]] (at least one): the fluid phases and their roles.
void read_phases(Section& top, Case& c) {
  auto ph = top.tables("phases", 32);
  if (ph.empty()) top.fail_section("missing [[phases]]: define at least one fluid phase (name, rho0, nu)");
  std::vector<std::string> roles;
  for (auto& s : ph) roles.push_back(read_phase(s, c));
  assign_phase_roles(ph, roles, c);
}

/// [numerics]: the floating-point precision.
void read_numerics(Section& top, Case& c) {
  Section s = top.sub("numerics");
  const std::string pr = s.str("precision", "double");
  if (pr == "double") c.precision = Model::Precision::Double;
  else if (pr == "mixed") c.precision = Model::Precision::Mixed;
  else s.fail("precision", fmt::format("must be \"double\" or \"mixed\" (got \"{}\")", pr));
  s.finish();
}

/// The [physics] keys that choose a form: wall_pressure, pressure_form, interface_viscosity and
/// interface_term.
void read_physics_forms(Section& s, Case& c) {
  const std::string wp = s.str("wall_pressure", "extrapolated");
  if (wp == "extrapolated") c.wall_pressure = Model::WallPressure::Extrapolated;
  else if (wp == "mirror") c.wall_pressure = Model::WallPressure::Mirror;
  else if (wp == "mirror_hydrostatic") c.wall_pressure = Model::WallPressure::MirrorHydrostatic;
  else s.fail("wall_pressure", "must be \"extrapolated\", \"mirror\" or \"mirror_hydrostatic\"");
  const std::string pf = s.str("pressure_form", "paper");
  if (pf == "paper") c.pressure_form = Model::PressureForm::Paper;
  else if (pf == "colagrossi") c.pressure_form = Model::PressureForm::Colagrossi;
  else s.fail("pressure_form", "must be \"paper\" or \"colagrossi\"");
  const std::string iv = s.str("interface_viscosity", "sum");
  if (iv == "sum") c.interface_viscosity = Model::InterfaceViscosity::Sum;
  else if (iv == "harmonic") c.interface_viscosity = Model::InterfaceViscosity::Harmonic;
  else s.fail("interface_viscosity", fmt::format("must be \"sum\" (eq. 14 as printed) or \"harmonic\" (got \"{}\")", iv));
  const std::string it = s.str("interface_term", "paper");
  if (it == "paper") c.interface_term = Model::InterfaceTerm::Paper;
  else if (it == "difference") c.interface_term = Model::InterfaceTerm::Difference;
  else s.fail("interface_term", fmt::format("must be \"paper\" ((1 + C_ab) on the pressure, eq. 13/16) or \"difference\" (got \"{}\")", it));
}

/// [physics]: gravity, the equation of state, the viscosity and wall models, the corrections.
void read_physics(Section& top, Case& c) {
  Section s = top.sub("physics");
  c.gravity = s.vec2("gravity", c.gravity, kMaxAccel);
  c.sound_speed = s.in_range("sound_speed", 0.0, 0.0, 1.0e5);
  c.shepard_interval = static_cast<int>(s.integer("shepard_interval", 30, 0, 1000000));
  c.free_surface_beta = s.in_range("free_surface_beta", 0.9, 0.0, 1.0);
  c.free_surface_lambda = s.in_range("free_surface_lambda", 0.0, 0.0, 1.0);
  c.free_surface_lambda_cap = s.in_range("free_surface_lambda_cap", 0.0, 0.0, 5.0);
  if (c.free_surface_lambda_cap > 0 && !(c.free_surface_lambda > 0))
    s.fail("free_surface_lambda_cap", "acts on the particles that physics.free_surface_lambda flags; set that too");
  c.interface_cp = s.in_range("interface_cp", 0.2, 0.0, 10.0);
  c.interface_pressure = s.in_range("interface_pressure", 0.0, 0.0, 1.0e6);
  c.wall_repulsion = s.in_range("wall_repulsion", 0.0, 0.0, 1.0);
  c.body_repulsion = s.in_range("body_repulsion", 0.0, 0.0, 1.0);
  c.particle_shifting = s.in_range("particle_shifting", 0.0, 0.0, 10.0);
  c.smagorinsky_cs = s.in_range("smagorinsky_cs", 0.12, 0.0, 1.0);
  c.yoshizawa_ci = s.in_range("yoshizawa_ci", 0.0066, 0.0, 1.0);
  c.delta_sph = s.in_range("delta_sph", 0.0, 0.0, 1.0);
  c.artificial_viscosity = s.in_range("artificial_viscosity", 0.0, 0.0, 10.0);
  c.laminar_viscosity = s.boolean("laminar_viscosity", true);
  c.wall_no_slip = s.boolean("wall_no_slip", true);
  read_physics_forms(s, c);
  c.hydrostatic_init = s.boolean("hydrostatic_init", true);
  c.kernel_correction = s.boolean("kernel_correction", true);
  c.body_force = s.vec2("body_force", {0, 0}, kMaxAccel);
  s.finish();
}

/// [time] (required): the end, the time step's bounds, the output interval, the scheme.
void read_time(Section& top, Case& c) {
  Section s = top.sub("time");
  if (!s.present()) top.fail_section("missing section [time] (it needs end)");
  c.t_end = s.num_req("end");
  if (!(c.t_end > 0)) s.fail("end", fmt::format("must be > 0 (got {})", c.t_end));
  c.cfl = s.in_range("cfl", 0.2, 1e-3, 1.0);
  if (c.cfl <= 0) s.fail("cfl", "must be > 0");
  c.output_interval = s.positive("output_interval", std::min(0.1, c.t_end / 10));
  c.dt_min = s.positive("dt_min", 1e-9);
  c.dt_max = s.positive("dt_max", 1e-2);
  c.max_steps = s.integer("max_steps", 0, 0, 1000000000000L);
  const std::string scheme = s.str("scheme", "position_verlet");
  if (scheme == "position_verlet") c.scheme = Model::Scheme::PositionVerlet;
  else if (scheme == "verlet") c.scheme = Model::Scheme::Verlet;
  else s.fail("scheme", fmt::format("must be \"position_verlet\" or \"verlet\" (got \"{}\")", scheme));
  if (c.scheme == Model::Scheme::Verlet && c.particle_shifting > 0)
    s.fail("scheme", "physics.particle_shifting works with \"position_verlet\" only");
  if (c.scheme == Model::Scheme::Verlet && c.free_surface_lambda > 0)
    s.fail("scheme", "physics.free_surface_lambda works with \"position_verlet\" only");
  c.verlet_steps = s.integer("verlet_steps", 40, 1, 1000000);
  if (c.dt_min > c.dt_max) s.fail("dt_min", fmt::format("must be <= time.dt_max (got {} > {})", c.dt_min, c.dt_max));
  if (c.t_end / c.output_interval > kMaxOutputs)
    s.fail("output_interval", fmt::format("{} s over end = {} s asks for {:.3g} outputs (at most {:g}); raise it",
                                          c.output_interval, c.t_end, c.t_end / c.output_interval, kMaxOutputs));
  s.finish();
}

/// A way out of the flume (domain.top, wavemaker.back): "open" (the default) gives true, "closed"
/// false; the message says what each means.
bool open_or_closed(Section& s, const std::string& key, const char* open_means, const char* closed_means) {
  const std::string v = s.str(key, "open");
  if (v == "open") return true;
  if (v != "closed")
    s.fail(key, fmt::format("must be \"open\" ({}) or \"closed\" ({}) (got \"{}\")", open_means, closed_means, v));
  return false;
}

/// [domain]: an explicit domain (min, max; else it follows from the geometry) and periodic_x.
void read_domain(Section& top, Case& c) {
  Section s = top.sub("domain");
  if (s.has("min") || s.has("max")) {
    c.domain_auto = false;
    c.domain_min = s.vec2_req("min");
    c.domain_max = s.vec2_req("max");
    if (!(c.domain_max[0] > c.domain_min[0] && c.domain_max[1] > c.domain_min[1]))
      s.fail("max", "domain must have max > min in x and y");
  }
  c.periodic_x = s.boolean("periodic_x", false);
  if (c.periodic_x && c.domain_auto) s.fail_section("periodic_x needs an explicit domain (min, max)");
  c.domain_top_open = open_or_closed(s, "top", "a fluid particle above the top is taken out and counted",
                                     "it stops the run");
  c.top_out_max = s.in_range("top_out_max", 0.001, 0.0, 1.0);
  s.finish();
}

/// [output]: snapshots, checkpoints, pictures, the animation and its zoom.
void read_output(Section& top, Case& c) {
  Section s = top.sub("output");
  c.snapshots = s.boolean("snapshots", true);
  c.checkpoint_interval = s.num("checkpoint_interval", -1);
  if (s.has("checkpoint_interval") && !(c.checkpoint_interval > 0))
    s.fail("checkpoint_interval", "must be > 0");
  if (s.has("checkpoint_interval") && c.t_end / c.checkpoint_interval > kMaxOutputs)
    s.fail("checkpoint_interval", fmt::format("asks for {:.3g} checkpoints (at most {:g}); raise it",
                                              c.t_end / c.checkpoint_interval, kMaxOutputs));
  c.picture_times = s.numbers("pictures");
  c.picture_every = static_cast<int>(s.integer("picture_every", 0, 0, 1000000));
  c.animation = s.boolean("animation", false);
  c.zoom = s.numbers("zoom");
  if (!c.zoom.empty() && (c.zoom.size() != 4 || !(c.zoom[1] > c.zoom[0]) || !(c.zoom[3] > c.zoom[2])))
    s.fail("zoom", "expected [xmin, xmax, ymin, ymax] with max > min");
  for (double z : c.zoom)
    if (std::abs(z) > kMaxCoord) s.fail("zoom", fmt::format("coordinates must lie in [-{:g}, {:g}] m", kMaxCoord, kMaxCoord));
  s.finish();
}

/// [flume]: the numerical flume (its length, depth and walls), filled with the carrier phase.
void read_flume(Section& top, Case& c) {
  Section s = top.sub("flume");
  if (s.present()) {
    c.flume.enabled = true;
    c.flume.length = s.in_range("length", 18.0, 0.1, 1e4);
    c.flume.depth = s.in_range("depth", 2.5, 0.01, 1e3);
    c.flume.wall_height = s.in_range("wall_height", 3.5, 0.01, 1e3);
    if (c.flume.wall_height <= c.flume.depth) s.fail("wall_height", "must be above the water depth");
    c.flume.layers = static_cast<int>(s.integer("layers", 3, 1, 10));
    if (c.carrier_phase() < 0)
      s.fail_section("a flume needs a carrier phase (the water it is filled with): give one [[phases]] role = \"carrier\"");
  }
  s.finish();
}

/// [[fluid]]: fluid regions (a box or a polygon, each of one phase).
void read_fluids(Section& top, Case& c) {
  for (auto& s : top.tables("fluid")) {
    c.fluids.push_back(read_region(s, c, true));
    s.finish();
  }
}

/// [[refine]]: fixed boxes of fine fluid (variable resolution, stage 1: ratio 2 only).
void read_refines(Section& top, Case& c) {
  for (auto& s : top.tables("refine")) {
    RefineDef r;
    r.where = s.where();
    r.min = s.vec2_req("min");
    r.max = s.vec2_req("max");
    if (!(r.max[0] > r.min[0] && r.max[1] > r.min[1])) s.fail("max", "box must have max > min in x and y");
    if (s.has("ratio") && s.integer("ratio", 2, 1, 1000) != 2)
      s.fail("ratio", "must be 2 (a ratio of 4 is not built yet)");
    (void)s.integer("ratio", 2, 2, 2);
    if (c.precision == Model::Precision::Mixed)
      s.fail_section("works with numerics.precision = \"double\" only");
    if (c.particle_shifting > 0) s.fail_section("does not work with physics.particle_shifting yet");
    if (c.jitter > 0) s.fail_section("does not work with resolution.jitter yet");
    if (c.scheme == Model::Scheme::Verlet) s.fail_section("works with time.scheme = \"position_verlet\" only");
    const double diffusion = s.in_range("diffusion", 0.1, 0.0, 1.0);
    if (!c.refines.empty() && diffusion != c.refine_diffusion)
      s.fail("diffusion", fmt::format("must be the same in every [[refine]] box (the first has {:g}): the two "
                                      "spacings have one coupling", c.refine_diffusion));
    c.refine_diffusion = diffusion;
    c.refine_ratio = 2;
    c.refines.push_back(r);
    s.finish();
  }
}

/// One [[walls]] entry: a box, a polyline or a polygon.
WallDef read_wall(Section& s) {
  WallDef w;
  w.where = s.where();
  const std::string type = s.str_req("type");
  w.layers = static_cast<int>(s.integer("layers", 3, 1, 10));
  if (type == "box") {
    w.type = WallDef::Type::Box;
    w.min = s.vec2_req("min");
    w.max = s.vec2_req("max");
    if (!(w.max[0] > w.min[0] && w.max[1] > w.min[1])) s.fail("max", "box must have max > min in x and y");
    w.open_top = s.boolean("open_top", true);
  } else if (type == "polyline") {
    w.type = WallDef::Type::Polyline;
    w.points = s.points("points", 2);
    w.side = s.str("side", "right");
    if (w.side != "left" && w.side != "right") s.fail("side", "must be \"left\" or \"right\"");
  } else if (type == "polygon") {
    w.type = WallDef::Type::Polygon;
    w.points = s.points("points", 3);
  } else {
    s.fail("type", fmt::format("unknown wall type '{}' (box, polyline, polygon)", type));
  }
  s.finish();
  return w;
}

/// [[walls]]: fixed walls.
void read_walls(Section& top, Case& c) {
  for (auto& s : top.tables("walls")) c.walls.push_back(read_wall(s));
}

/// [wavemaker] (a flume's): the flap wave maker at the flume's left end.
void read_wavemaker(Section& top, Case& c) {
  Section s = top.sub("wavemaker");
  if (s.present()) {
    require_flume(s, c, "[wavemaker]");
    WaveMakerDef& w = c.wavemaker;
    w.enabled = true;
    w.amplitude_deg = s.in_range("amplitude", 0.0, -45.0, 45.0);
    w.period = s.in_range("period", 2.0, 0.05, 1000.0);
    w.hinge_x = s.coord("hinge_x", 0.0);
    w.hinge_y = s.coord("hinge_y", 0.0);
    w.height = s.in_range("height", c.flume.wall_height, 1e-3, 1e3);
    w.layers = static_cast<int>(s.integer("layers", c.flume.layers, 1, 10));
    w.back_open = open_or_closed(s, "back", "a fluid particle that gets behind the flap is taken out and counted",
                                 "it stays there");
  }
  s.finish();
}

/// [absorber] (a flume's): the porous layer at the flume's right end, its drag from (25)-(26)
/// unless Kp and Cf are given.
void read_absorber(Section& top, Case& c) {
  Section s = top.sub("absorber");
  if (s.present()) {
    require_flume(s, c, "[absorber]");
    AbsorberDef& a = c.absorber;
    a.enabled = true;
    a.x0 = s.coord("x0", c.flume.length - 2.0);
    a.x1 = s.coord("x1", c.flume.length);
    if (!(a.x1 > a.x0)) s.fail("x1", "must be > x0");
    a.d = s.in_range("d", 0.05, 1e-6, 10.0);
    a.n_w = s.in_range("n_w", 0.5, 0.01, 0.99);
    const double d0 = 0.01, n = a.n_w;
    a.Kp = 1.643e-7 * n * n * n / ((1 - n) * (1 - n)) * std::pow(a.d / d0, 1.57);  // (25)
    a.Cf = 100.0 * std::pow(a.d * std::sqrt(n / a.Kp), -1.5);                      // (26)
    a.Kp = s.positive("Kp", a.Kp);
    a.Cf = s.nonneg("Cf", a.Cf);
    const std::string pr = s.str("profile", "uniform");
    if (pr == "uniform") a.profile = AbsorberDef::Profile::Uniform;
    else if (pr == "ramp") a.profile = AbsorberDef::Profile::Ramp;
    else s.fail("profile", "must be \"uniform\" or \"ramp\"");
    a.ramp_power = s.in_range("ramp_power", 2.0, 0.5, 8.0);
    a.scale = s.in_range("scale", 1.0, 1e-6, 1e3);
  }
  s.finish();
}

/// [inlet] (a flume's): where and how the oil is let in.
void read_inlet(Section& top, Case& c) {
  Section s = top.sub("inlet");
  if (s.present()) {
    require_flume(s, c, "[inlet]");
    InletDef& in = c.inlet;
    in.enabled = true;
    in.phase = s.phase(c);
    in.x_center = s.coord("x", 8.0);
    in.width = s.positive("width", 1.0);
    in.speed = s.positive("speed", 0.2);
    if (in.speed > kMaxSpeed) s.fail("speed", fmt::format("must be <= {:g} m/s (got {})", kMaxSpeed, in.speed));
    in.duration = s.positive("duration", 2.0);
    in.y = s.coord("y", -1);
    if (in.x_center - in.width / 2 < 0 || in.x_center + in.width / 2 > c.flume.length)
      s.fail("x", "the inlet must lie inside the flume");
  }
  s.finish();
}

/// [[slick]] (a flume's): oil regions present from the start.
void read_slicks(Section& top, Case& c) {
  for (auto& s : top.tables("slick")) {
    require_flume(s, c, "[[slick]]");
    c.slicks.push_back(read_region(s, c, true));
    s.finish();
  }
}

/// The boom's float and skirt: where it starts, its size, its tow speed and ramp-up.
void read_boom_body(Section& s, BoomDef& b) {
  b.x0 = s.coord("x0", 13.0);
  b.float_width = s.in_range("float_width", 0.30, 1e-3, 100.0);
  b.float_height = s.in_range("float_height", 0.40, 1e-3, 100.0);
  b.skirt_length = s.in_range("skirt_length", 0.75, 0.0, 100.0);
  b.skirt_angle_deg = s.in_range("skirt_angle", 0.0, -80.0, 80.0);
  b.speed = s.in_range("speed", 0.7, -20.0, 20.0);
  b.ramp = s.nonneg("ramp", 0.5);
  b.skirt_thickness = s.in_range("skirt_thickness", 0.02, 1e-4, 10.0);
}

/// The boom's mass rule and buoyancy-to-weight ratio.
void read_boom_mass_rule(Section& s, BoomDef& b) {
  const std::string rule = s.str("mass_rule", "buoyancy_ratio");
  if (rule == "buoyancy_ratio") b.mass_rule = BoomDef::MassRule::BuoyancyRatio;
  else if (rule == "mid_float") b.mass_rule = BoomDef::MassRule::MidFloat;
  else s.fail("mass_rule", fmt::format("must be \"buoyancy_ratio\" or \"mid_float\" (got \"{}\")", rule));
  b.buoyancy_ratio = s.num("buoyancy_ratio", 4.0);
  if (!(b.buoyancy_ratio > 1.0 && b.buoyancy_ratio <= 1000.0))
    s.fail("buoyancy_ratio", fmt::format("must be > 1 and at most 1000 (got {}): at B/W = 1 the float carries the "
                                         "boom only when fully submerged",
                                         b.buoyancy_ratio));
}

/// boom.mass, given instead of boom.buoyancy_ratio.
void read_boom_mass(Section& s, BoomDef& b) {
  b.mass = s.num("mass", -1);
  if (s.has("mass") && !(b.mass > 0)) s.fail("mass", "must be > 0 (kg per metre)");
  if (s.has("mass") && s.has("buoyancy_ratio")) s.fail("mass", "give boom.mass or boom.buoyancy_ratio, not both");
}

/// The boom's still waterline, where its tow ends, its freedoms and its particle layers.
void read_boom_motion(Section& s, const Case& c, BoomDef& b) {
  // the still water's surface as the flume is filled (within dx/2 of flume.depth)
  b.waterline = s.coord("waterline", c.flume.enabled ? cells_along(c.flume.depth, c.dx) * c.dx : c.flume.depth);
  b.x_end = s.coord("x_end", 3.0);
  b.free_heave = s.boolean("free_heave", true);
  b.free_rotation = s.boolean("free_rotation", false);
  b.heave_offset = s.in_range("heave_offset", 0.0, -10.0, 10.0);
  b.layers = s.has("layers") ? static_cast<int>(s.integer("layers", 2, 1, 10)) : -1;
}

/// A boom.mass under the buoyancy-ratio rule, without a custom shape, must be more than the
/// neutrally buoyant skirt's: the float carries the rest.
void check_boom_mass_above_skirt(Section& s, const Case& c, const BoomDef& b) {
  if (!(b.mass > 0 && b.mass_rule == BoomDef::MassRule::BuoyancyRatio && b.shapes.empty())) return;
  const int w = c.carrier_phase();
  const double rho = w >= 0 ? c.phases[static_cast<std::size_t>(w)].rho0 : 1000.0;
  const double skirt = rho * b.skirt_length * b.skirt_thickness;
  // (a mass the float cannot carry is allowed: the boom sinks, a failure by submergence)
  if (!(b.mass > skirt))
    s.fail("mass", fmt::format("{} kg/m is no more than the neutrally buoyant skirt's {:.4g} kg/m: the float "
                               "would carry nothing and stand out of the water",
                               b.mass, skirt));
}

/// The towed boom must not reach the inlet while it pours: the inlet would make its oil inside
/// the float (the run then goes unstable under it).
void check_boom_clear_of_inlet(Section& s, const Case& c) {
  const double t = boom_meets_pouring_inlet(c);
  if (t < 0) return;
  s.fail("x0", fmt::format("the towed boom reaches the inlet's zone [{:g}, {:g}] m at t = {:.3g} s, before the inlet "
                           "stops pouring at t = {:g} s (inlet.duration): start the boom farther from the inlet "
                           "(boom.x0), end its tow before it (boom.x_end), tow it slower, or pour for a shorter time",
                           c.inlet.x_center - 0.5 * c.inlet.width, c.inlet.x_center + 0.5 * c.inlet.width, t,
                           c.inlet.duration));
}

/// [boom] (a flume's): the towed boom.
void read_boom(Section& top, Case& c) {
  Section s = top.sub("boom");
  if (s.present()) {
    require_flume(s, c, "[boom]");
    BoomDef& b = c.boom;
    b.enabled = true;
    read_boom_body(s, b);
    read_boom_mass_rule(s, b);
    read_rising_speed(s, "tow", b.speed, b.speed_ramp, b.speed_max);
    if (b.speed_ramp > 0 && b.speed < 0)
      s.fail("speed_ramp", fmt::format("a rising tow goes toward -x: it needs boom.speed >= 0 (got {})", b.speed));
    read_boom_mass(s, b);
    read_boom_motion(s, c, b);
    for (auto& sh : s.tables("shape", 100)) {
      b.shapes.push_back(sh.points("polygon", 3));
      sh.finish();
    }
    check_boom_mass_above_skirt(s, c, b);
    if (b.x0 - b.float_width < 0 || b.x0 + b.float_width > c.flume.length)
      s.fail("x0", fmt::format("the boom at x0 = {} lies outside the flume [0, {}]", b.x0, c.flume.length));
    if (b.x_end < 0 || b.x_end > c.flume.length) s.fail("x_end", "must lie inside the flume");
    check_boom_clear_of_inlet(s, c);
  }
  s.finish();
}

/// [failure]: when the boom has failed (escape, submergence) and whether that ends the run.
void read_failure(Section& top, Case& c) {
  Section s = top.sub("failure");
  FailureDef& f = c.failure;
  f.threshold = s.in_range("threshold", 0.05, 0.0, 1.0);
  f.transient = s.num("transient", -1);
  if (s.has("submergence")) f.submergence = s.in_range("submergence", 0.0, 0.0, 100.0);
  f.submergence_time = s.in_range("submergence_time", 1.0, 0.0, 1e6);
  f.contact_distance = s.in_range("contact_distance", 0.5, 1e-6, 100.0);
  f.end_run = s.boolean("end_run", false);
  f.window = s.in_range("window", 1.0, 1e-6, 1e6);
  const std::string rule = s.str("rule", "loss_rate");
  if (rule == "loss_rate") f.rule = FailureDef::Rule::LossRate;
  else if (rule == "escaped_fraction") f.rule = FailureDef::Rule::EscapedFraction;
  else s.fail("rule", fmt::format("must be \"loss_rate\" or \"escaped_fraction\" (got \"{}\")", rule));
  f.first_loss_rate = s.in_range("first_loss_rate", 0.002, 0.0, 100.0);
  f.gross_loss_rate = s.in_range("gross_loss_rate", 0.02, 0.0, 100.0);
  if (f.gross_loss_rate < f.first_loss_rate)
    s.fail("gross_loss_rate", fmt::format("must be at least failure.first_loss_rate ({})", f.first_loss_rate));
  s.finish();
}

/// [measure]: the measurement grid of the oil's fields, its cells in metres (not tied to dx).
void read_measure(Section& top, Case& c) {
  Section s = top.sub("measure");
  c.measure.cell = s.in_range("cell", 0.01, 1e-3, 1.0);
  s.finish();
}

/// A current flume is a flume, periodic along x: nothing may close it or brake the current, and
/// its oil sink removes particles.
void check_current_flume(const Section& s, const Case& c) {
  if (!c.flume.enabled) s.fail_section("[current] needs a [flume] (the current flume is a periodic flume)");
  if (c.wavemaker.enabled) s.fail_section("a current flume is periodic: it has no wave maker (remove [wavemaker])");
  if (c.absorber.enabled) s.fail_section("a current flume is periodic: it has no absorber (remove [absorber])");
  if (!c.domain_auto || c.periodic_x)
    s.fail_section("a current flume sets its own periodic domain (remove domain.min, domain.max and domain.periodic_x)");
}

/// [current] (a flume's): the current flume, its target speed, its controller and its oil sink.
void read_current(Section& top, Case& c) {
  Section s = top.sub("current");
  if (s.present()) {
    check_current_flume(s, c);
    CurrentDef& k = c.current;
    k.enabled = true;
    c.periodic_x = true;
    k.speed = s.in_range("speed", 0.5, 0.0, 20.0);
    k.ramp = s.nonneg("ramp", 2.0);
    // the staircase (the stepped-speed test): speed_step, step_hold, step_settle
    if (s.has("speed_step")) {
      k.speed_step = s.in_range("speed_step", 0.0, 0.0, 20.0);
      if (!(k.speed_step > 0)) s.fail("speed_step", fmt::format("must be > 0 (got {})", k.speed_step));
      if (s.has("speed_ramp"))
        s.fail("speed_step", fmt::format("a staircase (speed_step) and a linear rise ({}): give one of them",
                                         s.key_path("speed_ramp")));
      if (!s.has("step_hold"))
        s.fail_section(fmt::format("missing required key '{}' (each step's hold, s; it goes with {})",
                                   s.key_path("step_hold"), s.key_path("speed_step")));
      k.step_hold = s.num_req("step_hold");
      if (!(k.step_hold > 0)) s.fail("step_hold", fmt::format("must be > 0 s (got {})", k.step_hold));
      k.step_settle = s.nonneg("step_settle", 0.0);
    } else {
      for (const char* key : {"step_hold", "step_settle"})
        if (s.has(key))
          s.fail(key, fmt::format("belongs to a staircase: it needs {} > 0", s.key_path("speed_step")));
    }
    read_rising_speed(s, "current", k.speed, k.speed_ramp, k.speed_max, k.speed_step > 0);
    k.gain_p = s.in_range("gain_p", 2.0, 0.0, 1e3);
    k.gain_i = s.in_range("gain_i", 1.0, 0.0, 1e3);
    // by default halfway from the boom to the flume's end
    const double L = c.flume.length;
    k.sink_x = c.boom.enabled ? c.boom.x0 + 0.5 * (L - c.boom.x0) : -1.0;
    if (s.has("sink_x")) k.sink_x = s.in_range("sink_x", 0.0, 0.0, L);
    if (s.has("straightener")) {
      const Vec2 z = s.vec2("straightener", {0, 0});
      if (!(z[0] >= 0 && z[1] <= L && z[1] > z[0]))
        s.fail("straightener", fmt::format("must be [x0, x1] with 0 <= x0 < x1 <= flume.length = {} (got [{}, {}])",
                                           L, z[0], z[1]));
      k.straightener_x0 = z[0], k.straightener_x1 = z[1];
      k.straightener_rate = s.in_range("straightener_rate", 2.0, 0.0, 100.0);
    } else if (s.has("straightener_rate")) {
      s.fail("straightener_rate", fmt::format("goes with {} = [x0, x1]", s.key_path("straightener")));
    }
    if (c.boom.enabled && c.boom.speed_ramp > 0 && k.speed_ramp > 0)
      s.fail("speed_ramp", "a rising current with a rising tow (boom.speed_ramp): give one of them");
    if (c.boom.enabled && c.boom.speed_ramp > 0 && k.speed_step > 0)
      s.fail("speed_step", "a stepped current with a rising tow (boom.speed_ramp): give one of them");
  }
  s.finish();
}

/// One [[gauges]] entry: a pressure, velocity, elevation, front or discharge gauge, its name not yet taken.
GaugeDef read_gauge(Section& s, const Case& c) {
  GaugeDef g;
  g.name = s.str_req("name");
  if (g.name.empty() || g.name.find_first_of(",\"\n") != std::string::npos)
    s.fail("name", "must be non-empty and hold no comma, quote or newline");
  for (const auto& o : c.gauges)
    if (o.name == g.name) s.fail("name", fmt::format("gauge '{}' defined twice", g.name));
  const std::string type = s.str_req("type");
  if (type == "pressure" || type == "velocity") {
    g.type = type == "pressure" ? GaugeDef::Type::Pressure : GaugeDef::Type::Velocity;
    g.point = s.vec2_req("point");
  } else if (type == "elevation" || type == "discharge") {
    g.type = type == "elevation" ? GaugeDef::Type::Elevation : GaugeDef::Type::Discharge;
    if (!s.has("x")) s.fail_section(fmt::format("missing required key '{}'", s.key_path("x")));
    g.x = s.coord("x", 0.0);
  } else if (type == "front") {
    g.type = GaugeDef::Type::Front;
    g.phase = s.phase(c);
  } else {
    s.fail("type", fmt::format("unknown gauge type '{}' (pressure, velocity, elevation, front, discharge)", type));
  }
  s.finish();
  return g;
}

/// [[gauges]]: the gauges.
void read_gauges(Section& top, Case& c) {
  for (auto& s : top.tables("gauges")) c.gauges.push_back(read_gauge(s, c));
}

/// After every section is read: no unknown section is left, and the case has some fluid.
void check_whole_case(const Section& top, const Case& c) {
  top.finish();
  if (c.fluids.empty() && !c.flume.enabled) top.fail_section("no fluid: add a [[fluid]] region or a [flume]");
}

Case build(const toml::table& root, const std::string& file) {
  Case c;
  c.file = file;
  Section top(&root, file, "", nullptr);
  // in this order: a reader uses what those before it read (the phases, the time, the domain,
  // the flume, the sections of the flume, the boom), and the first error found is the one told
  read_case_info(top, c);
  read_resolution(top, c);
  read_kernel(top, c);
  read_phases(top, c);
  read_numerics(top, c);
  read_physics(top, c);
  read_time(top, c);
  read_domain(top, c);
  read_output(top, c);
  read_flume(top, c);
  read_fluids(top, c);
  read_refines(top, c);
  read_walls(top, c);
  read_wavemaker(top, c);
  read_absorber(top, c);
  read_inlet(top, c);
  read_slicks(top, c);
  read_boom(top, c);
  read_failure(top, c);
  read_measure(top, c);
  read_current(top, c);
  read_gauges(top, c);
  check_whole_case(top, c);
  if (c.output_interval > c.t_end) c.output_interval = c.t_end;
  return c;
}

}  // namespace

Case parse_case(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, e.source().begin.line,
                                e.source().begin.column, e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o, name);
  return build(root, name);
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw CaseError(fmt::format("{}: case file not found", path));
  if (fs::is_directory(path, ec)) throw CaseError(fmt::format("{}: is a folder, not a case file", path));
  if (!fs::is_regular_file(path, ec)) throw CaseError(fmt::format("{}: not a regular file", path));
  const auto size = fs::file_size(path, ec);
  if (!ec && size > 16u * 1024u * 1024u) throw CaseError(fmt::format("{}: case file larger than 16 MiB", path));
  std::string text;
  try {
    text = read_file(path);
  } catch (const IoError&) {
    throw CaseError(fmt::format("{}: cannot be read", path));
  }
  if (text.empty()) throw CaseError(fmt::format("{}:1: the case file is empty", path));
  return parse_case(text, path, overrides);
}

}  // namespace boomsph

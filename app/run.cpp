// A whole run: outputs every output interval, checkpoints, signals, resume, the summary and
// the verdict line.
#include "run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "core/errors.hpp"
#include "flume/current.hpp"
#include "flume/oil.hpp"
#include "flume/oil_fields.hpp"
#include "flume/simulation.hpp"
#include "flume/refine_roles.hpp"
#include "flume/spray_outlet.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/exit_status.hpp"
#include "io/json_file.hpp"
#include "io/output.hpp"
#include "io/probe.hpp"
#include "post/render.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

std::string version() { return BOOMSPH_VERSION; }

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal.store(s); }

// ---------- one output ----------
constexpr std::size_t kSlickColumns = 6;
constexpr const char* kSlickKeys[kSlickColumns] = {"slick_head_thickness", "slick_head_x", "slick_length",
                                                   "slick_face_thickness", "oil_below_tip", "slick_head_resolved"};

std::string csv_header(const Case& c, bool flume) {
  std::string h = "t";
  for (const auto& g : c.gauges) {
    h += ',';
    h += g.name;
  }
  h += ",step,dt,kinetic_energy,fluid_particles";
  if (flume)
    h += ",oil_released,oil_not_released,oil_contained,oil_escaped,oil_escaped_fraction,oil_mass_error,boom_x,boom_y,"
         "boom_vy,boom_fx,boom_fy,boom_fx_mean,boom_fy_mean";
  if (flume && c.boom.speed_ramp > 0) h += ",boom_speed";
  if (c.current.enabled) h += ",current_target,current_speed,current_accel,oil_removed";
  // the loss across the boom's trailing plane (flume/oil_loss.hpp): rates over failure.window, the
  // cumulative net volume, and the verdict as it stands by the case's rule (1: failed)
  if (flume) {
    h += ",oil_loss_rate,oil_loss_rate_under,oil_loss_rate_over,oil_lost_volume";
    // the volume lost by each mode since the boom met the oil (docs/model.md §4.8)
    for (int k = 0; k < kFailureModes; ++k) h += fmt::format(",oil_lost_{}", failure_mode_name(static_cast<FailureMode>(k)));
    h += ",failed";
  }
  // the slick's measures (flume/oil_fields.hpp), the row's last kSlickColumns fields
  if (flume) h += ",slick_head_thickness,slick_head_x,slick_length,slick_face_thickness,oil_below_tip,slick_head_resolved";
  return h;
}

std::string fmtnum(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("nan"); }

// mean_force: the boom's force averaged since the previous row (Boom::take_mean_force)
std::string csv_row(const Simulation& sim, const OilTracker& oil, Vec2 mean_force) {
  const Case& c = sim.config();
  const Particles& P = sim.particles();
  std::string row = fmtnum(sim.time());
  if (!c.gauges.empty()) {
    std::vector<double> vol(P.size());
    std::vector<std::uint8_t> use(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) {
      vol[i] = P.mass[i] / P.rho[i];
      use[i] = P.counts(i);
    }
    const Interpolator I(P.x, P.y, vol, use, sim.kernel());
    for (const auto& g : c.gauges) {
      double v = std::numeric_limits<double>::quiet_NaN();
      switch (g.type) {
        case GaugeDef::Type::Pressure: v = I.at(g.point[0], g.point[1], P.p); break;
        case GaugeDef::Type::Velocity: v = I.at(g.point[0], g.point[1], P.vx); break;
        case GaugeDef::Type::Elevation: v = I.elevation(g.x); break;
        case GaugeDef::Type::Discharge: v = I.discharge(g.x, P.vx); break;
        case GaugeDef::Type::Front: {
          double xm = -1e300;
          for (std::size_t i = 0; i < P.size(); ++i)
            if (P.counts(i) && P.phase[i] == g.phase) xm = std::max(xm, P.x[i]);
          if (xm > -1e300) v = xm;
          break;
        }
      }
      row += ',';
      row += fmtnum(v);
    }
  }
  double ke = 0;
  std::size_t nf = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.counts(i)) {
      ke += 0.5 * P.mass[i] * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i]);
      ++nf;
    }
  row += fmt::format(",{},{},{},{}", sim.steps(), fmtnum(sim.dt()), fmtnum(ke), nf);
  if (oil.active()) {
    const OilAccount a = oil.account(sim);
    const Boom* b = sim.boom();
    row += fmt::format(",{},{},{},{},{},{}", fmtnum(a.released), fmtnum(a.not_released), fmtnum(a.contained),
                       fmtnum(a.escaped), fmtnum(a.escaped_fraction), fmtnum(a.mass_error));
    row += fmt::format(",{},{},{},{},{},{},{}", fmtnum(b->xc), fmtnum(b->yc), fmtnum(b->vy), fmtnum(b->fx),
                       fmtnum(b->fluid_fy()), fmtnum(mean_force[0]), fmtnum(mean_force[1]));
    if (c.boom.speed_ramp > 0) row += fmt::format(",{}", fmtnum(b->speed_at(sim.time())));
  }
  if (const Current* k = sim.current())
    row += fmt::format(",{},{},{},{}", fmtnum(k->target(sim.time())), fmtnum(k->mean_speed()), fmtnum(k->acceleration()),
                       fmtnum(sim.oil_removed_volume()));
  if (oil.active()) {
    const PlaneFlux r = oil.loss().rate();
    row += fmt::format(",{},{},{},{}", fmtnum(r.net()), fmtnum(r.under), fmtnum(r.over), fmtnum(oil.loss().lost()));
    for (double v : oil.loss_mode_volume()) {
      row += ',';
      row += fmtnum(v);
    }
    row += oil.failed() ? ",1" : ",0";
  }
  if (oil.active()) {
    const SlickMeasures m = slick_measures(sim);
    row += fmt::format(",{},{},{},{},{},{}", fmtnum(m.head_thickness), fmtnum(m.head_x), fmtnum(m.length),
                       fmtnum(m.face_thickness), fmtnum(m.below_tip), m.head_resolved ? 1 : 0);
  }
  return row;
}

void write_csv(const std::string& dir, const Case& c, bool flume, const std::vector<std::string>& rows) {
  std::string s = csv_header(c, flume) + "\n";
  for (const auto& r : rows) s += r + "\n";
  write_file_atomic(dir + "/timeseries.csv", s);
}

/// summary.json's slick measures: the means of the rows' slick columns (their last kSlickColumns
/// fields, NaN left out) over the rows of the last `window` seconds up to t_now, read back from the
/// rows so that a resumed run averages over its whole window; null where no row has a value.
/// slick_head_resolved: the mean head thickness is at least the kernel's support 2h.
void add_slick_means(json& j, const std::vector<std::string>& rows, double t_now, double window, double support) {
  std::array<double, kSlickColumns> sum{};
  std::array<int, kSlickColumns> n{};
  for (const auto& r : rows) {
    std::vector<std::string_view> f;
    for (std::size_t a = 0, b; a <= r.size(); a = b + 1) {
      b = r.find(',', a);
      if (b == std::string::npos) b = r.size();
      f.emplace_back(r.data() + a, b - a);
    }
    if (f.size() < kSlickColumns + 1) continue;
    const double t = std::strtod(std::string(f[0]).c_str(), nullptr);
    if (!(t >= t_now - window - 1e-9 * std::max(1.0, window))) continue;
    for (std::size_t k = 0; k < kSlickColumns; ++k) {
      const double v = std::strtod(std::string(f[f.size() - kSlickColumns + k]).c_str(), nullptr);
      if (std::isfinite(v)) sum[k] += v, ++n[k];
    }
  }
  for (std::size_t k = 0; k + 1 < kSlickColumns; ++k) j[kSlickKeys[k]] = n[k] > 0 ? json(sum[k] / n[k]) : json(nullptr);
  j["slick_head_resolved"] = n[0] > 0 ? json(sum[0] / n[0] >= support) : json(nullptr);
}

/// The oil a current flume's sink took out that had not crossed the boom's trailing plane (m² per
/// metre): what it removed beyond the net volume that crossed, less half a particle's volume for
/// the oil between the plane and the sink; 0 when there is none or no sink. Oil comes round to the
/// sink that way when the slick spreads upstream to the periodic seam.
double oil_removed_upstream(const Simulation& sim, const OilTracker& oil) {
  if (!sim.sink() || !oil.active()) return 0.0;
  const double extra = sim.oil_removed_volume() - std::max(0.0, oil.loss().lost());
  return extra > 0.5 * sim.config().dx * sim.config().dx ? extra : 0.0;
}

/// The run's verdict as it stands; a run that has not finished has none.
Verdict run_verdict(const Simulation& sim, const OilTracker& oil, const std::string& status) {
  Verdict v = oil.verdict(sim);
  if (status != "finished") v.mark_unfinished(status);
  return v;
}

json summary_json(const Simulation& sim, const OilTracker& oil, const RunState& st, double wall, int threads,
                  const std::string& status) {
  const Case& c = sim.config();
  json j;
  j["case"] = c.name;
  j["case_file"] = c.file;
  j["version"] = version();
  j["status"] = status;
  j["particles"] = sim.particles().size();
  j["fluid_particles"] = sim.fluid_count();
  j["steps"] = sim.steps();
  j["simulated_time"] = sim.time();
  j["wall_seconds"] = wall;
  j["particle_steps_per_second"] = wall > 0 ? static_cast<double>(sim.fluid_count()) * static_cast<double>(sim.steps()) / wall : 0.0;
  j["threads"] = threads;
  j["dx"] = c.dx;
  j["h"] = c.h();
  j["kernel"] = kernel_name(c.kernel);
  j["sound_speed"] = sim.sound_speed();
  j["snapshots"] = st.pvd.size();
  const auto& tm = sim.times();
  j["phase_seconds"] = {{"neighbour_search", tm.neighbour}, {"interactions", tm.interaction},
                        {"integration", tm.integration}, {"bodies", tm.bodies}, {"output", tm.output}};
  if (oil.active()) {
    const OilAccount a = oil.account(sim);
    j["oil_released"] = a.released;
    j["oil_contained"] = a.contained;
    j["oil_escaped"] = a.escaped;
    j["oil_escaped_fraction"] = a.escaped_fraction;
    j["oil_escaped_after_transient"] = oil.escaped_after_transient();
    j["oil_escaped_in_transient"] = oil.escaped_early();
    j["oil_mass_error"] = a.mass_error;
    const Verdict v = run_verdict(sim, oil, status);
    // "failed", "held" or "no_verdict" (no verdict also while the run has not finished)
    j["verdict"] = verdict_key(v.kind);
    j["failed"] = oil.failed();
    // the rule the verdict is by (failure.rule), and the loss across the boom's trailing plane
    j["failure_rule"] = v.rule;
    j["first_loss_rate"] = c.failure.first_loss_rate;
    j["gross_loss_rate"] = c.failure.gross_loss_rate;
    j["failure_window"] = c.failure.window;
    j["first_loss_time"] = oil.first_loss_time() >= 0 ? json(oil.first_loss_time()) : json(nullptr);
    j["gross_loss_time"] = oil.gross_loss_time() >= 0 ? json(oil.gross_loss_time()) : json(nullptr);
    {
      const PlaneFlux r = oil.loss().rate();
      j["oil_loss_rate"] = r.net();
      j["oil_loss_rate_under"] = r.under;
      j["oil_loss_rate_over"] = r.over;
      j["oil_loss_rate_max"] = oil.t_contact() >= 0 ? json(oil.max_loss_rate()) : json(nullptr);
      j["oil_lost_volume"] = oil.loss().lost();
      j["oil_lost_volume_under"] = oil.loss().lost_under();
      j["oil_lost_volume_over"] = oil.loss().lost_over();
      // the smallest mean rate a window resolves: one particle's volume crossing in it
      j["loss_rate_resolution"] = c.dx * c.dx / c.failure.window;
      // false: one particle crossing in a window is already first loss, so the rule counts particles
      j["first_loss_resolved"] = c.dx * c.dx / c.failure.window <= c.failure.first_loss_rate;
      json lv;
      for (int k = 0; k < kFailureModes; ++k)
        lv[failure_mode_name(static_cast<FailureMode>(k))] = oil.loss_mode_volume()[static_cast<std::size_t>(k)];
      j["lost_volume_by_mode"] = lv;
    }
    // the verdict by each rule, the case's and the other, so that a table can set them side by side
    json both;
    for (const auto rule : {FailureDef::Rule::LossRate, FailureDef::Rule::EscapedFraction}) {
      Verdict w = oil.verdict(sim, rule);
      if (status != "finished") w.mark_unfinished(status);
      both[w.rule] = {{"verdict", verdict_key(w.kind)},
                      {"failure_time", w.failed() ? json(w.failure_time) : json(nullptr)},
                      {"failure_mode", w.modes},
                      {"verdict_words", verdict_words(w)}};
    }
    j["verdicts"] = both;
    j["failure_mode"] = oil.modes();
    j["failure_time"] = oil.failed() ? json(oil.failure_time()) : json(nullptr);
    j["boom_submerged"] = oil.submerged();
    j["boom_lost"] = oil.boom_lost();
    j["submergence_time"] = oil.submerged() ? json(oil.submerged_time()) : json(nullptr);
    j["transient_end"] = oil.transient_end() >= 0 ? json(oil.transient_end()) : json(nullptr);
    json mv;
    for (int k = 0; k < kFailureModes; ++k)
      mv[failure_mode_name(static_cast<FailureMode>(k))] = oil.mode_volume()[static_cast<std::size_t>(k)];
    j["escaped_volume_by_mode"] = mv;
    add_slick_means(j, st.csv_rows, sim.time(), c.failure.window, sim.kernel().support());
    // the speed of the water past the boom the case imposed (tow plus current) when it failed and
    // at the end: with a rising speed (boom.speed_ramp, current.speed_ramp), the speed it failed at
    j["failure_speed"] = oil.failed() ? json(sim.imposed_speed(oil.failure_time())) : json(nullptr);
    j["speed_at_end"] = sim.imposed_speed(sim.time());
    // the same at first and gross loss (the loss-rate rule's times, whatever the case's rule)
    j["first_loss_speed"] = oil.first_loss_time() >= 0 ? json(sim.imposed_speed(oil.first_loss_time())) : json(nullptr);
    j["gross_loss_speed"] = oil.gross_loss_time() >= 0 ? json(sim.imposed_speed(oil.gross_loss_time())) : json(nullptr);
    if (const Boom* b = sim.boom()) {
      j["boom_mass"] = b->mass;
      j["boom_draft"] = b->draft;
      // the boom as designed (null under the earlier mid-float rule, where the particles give the mass)
      const BoomDesign& d = b->design();
      j["boom_buoyancy_ratio"] = d.legacy ? json(nullptr) : json(d.buoyancy_ratio);
      j["boom_reserve_buoyancy"] = d.legacy ? json(nullptr) : json(d.reserve_buoyancy);
      j["boom_design_waterline"] = d.float_draft;  // the still waterline's height above the float's bottom, at rest
      j["boom_x0"] = d.x0;  // where the tow started (boom.x0 on the fluid's lattice, docs/model.md §3.6)
      j["boom_x"] = b->xc;
      j["boom_y"] = b->yc;
      // the boom reached boom.x_end (false: time.end, a stop or a sinking boom ended the run
      // before the whole tow, so "held" is for a shorter tow); null for a boom that is not towed
      j["tow_complete"] = v.tow_complete >= 0 ? json(v.tow_complete == 1) : json(nullptr);
      if (c.boom.speed_ramp > 0)
        j["speed_rise_start"] = b->speed_rise_start() >= 0 ? json(b->speed_rise_start()) : json(nullptr);
    }
  }
  if (const SprayOutlet* out = sim.spray_outlet()) {
    // what left as spray, taken out, its oil counted as escaped: through the domain's open top
    // (domain.top) and over the wave maker (wavemaker.back)
    if (out->top()) {
      const auto& k = out->count(SprayOutlet::kTop);
      j["top_out_water"] = k.water;
      j["top_out_oil"] = k.oil;
      j["top_out_oil_volume"] = k.oil_volume;
    }
    if (out->behind_flap()) {
      const auto& k = out->count(SprayOutlet::kBehindFlap);
      j["flap_out_water"] = k.water;
      j["flap_out_oil"] = k.oil;
      j["flap_out_oil_volume"] = k.oil_volume;
    }
  }
  if (const RefineRoles* r = sim.refine_roles()) {
    // the [[refine]] boxes' role changes and the particles taken out past their passive layers
    const RoleChanges& t = r->total();
    j["refine_activated"] = t.activated;
    j["refine_deactivated"] = t.deactivated;
    j["refine_removed"] = t.removed;
    j["refine_removed_mass"] = t.removed_mass;
  }
  if (const Current* k = sim.current()) {
    j["current_target"] = k->target(sim.time());
    j["current_speed"] = k->mean_speed();
    j["current_accel"] = k->acceleration();
    if (c.current.speed_ramp > 0)
      j["speed_rise_start"] = k->speed_rise_start() >= 0 ? json(k->speed_rise_start()) : json(nullptr);
    j["oil_removed"] = sim.oil_removed_volume();
    j["oil_removed_particles"] = sim.sink() ? sim.sink()->count() : 0L;
    j["oil_removed_upstream"] = oil_removed_upstream(sim, oil);
  }
  return j;
}

int loop(const std::string& dir, Simulation& sim, OilTracker& oil, RunState& st, int threads, bool progress,
         long stop_after_steps) {
  const Case& c = sim.config();
  const bool flume = oil.active();
  const bool tty = progress && ::isatty(STDOUT_FILENO);
  const auto t_start = std::chrono::steady_clock::now();
  auto wall = [&] {
    return st.wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  const double ck_interval = c.checkpoint_interval > 0 ? c.checkpoint_interval : c.t_end / 10.0;
  double next_ck = (std::floor(sim.time() / ck_interval + 1e-9) + 1) * ck_interval;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  g_signal.store(0);
  double last_print = -1;
  long steps_this = 0;
  fs::create_directories(dir + "/snapshots");

  auto do_output = [&] {
    const double t0 = omp_get_wtime();
    const std::string name = fmt::format("snapshots/snap_{:05d}.vtu", st.output_index);
    if (c.snapshots) {
      write_vtu(dir + "/" + name, sim.particles(), sim.time(), c.h_over_dx);
      st.pvd.emplace_back(sim.time(), name);
      write_pvd(dir + "/snapshots.pvd", st.pvd);
    }
    const Vec2 mean_force = sim.boom() ? sim.boom()->take_mean_force() : Vec2{0.0, 0.0};
    st.csv_rows.push_back(csv_row(sim, oil, mean_force));
    write_csv(dir, c, flume, st.csv_rows);
    render_run_pictures(dir, sim, st.output_index, st.pictures_done);
    ++st.output_index;
    st.next_output = static_cast<double>(st.output_index) * c.output_interval;
    sim.times().output += omp_get_wtime() - t0;
  };

  if (st.output_index == 0) do_output();
  const double eps = 1e-9 * c.t_end;
  long spray_seen = sim.spray_outlet() ? sim.spray_outlet()->total() : 0;
  while (sim.time() < c.t_end - eps && !run_is_over(sim, oil)) {
    if (c.max_steps > 0 && sim.steps() >= c.max_steps) break;
    const double cap = std::min(st.next_output, c.t_end) - sim.time();
    sim.step(cap > eps ? cap : 0);
    oil.update(sim);
    ++steps_this;
    if (const SprayOutlet* out = sim.spray_outlet(); out && out->total() > spray_seen) {
      const auto& e = out->last();
      if (tty) fmt::print("\n");
      fmt::print(stderr,
                 "boomsph: note: t = {:.4g} s: fluid particle {} ({}) left {} at ({:.3g}, {:.3g}) m with velocity "
                 "({:.3g}, {:.3g}) m/s and was taken out ({} so far; {})\n",
                 e.t, e.id, c.phases[static_cast<std::size_t>(e.phase)].name,
                 e.way == SprayOutlet::kTop ? "through the domain's top" : "over the wave maker, behind the flap", e.x,
                 e.y, e.vx, e.vy, out->total(), e.way == SprayOutlet::kTop ? "domain.top" : "wavemaker.back");
      spray_seen = out->total();
    }
    if (sim.time() >= st.next_output - eps) do_output();
    if (sim.time() >= next_ck - eps) {
      write_checkpoint(dir, sim, oil, st, wall());
      next_ck += ck_interval;
    }
    if (stop_after_steps > 0 && steps_this >= stop_after_steps) g_signal.store(SIGTERM);
    const int sig = g_signal.load();
    if (sig != 0) {
      write_checkpoint(dir, sim, oil, st, wall());
      write_file_atomic(dir + "/summary.json",
                        summary_json(sim, oil, st, wall(), threads, "interrupted").dump(2) + "\n");
      if (tty) fmt::print("\n");
      fmt::print(stderr, "boomsph: stopped by signal {} at t = {:.6g} s (step {}); checkpoint written.\n"
                         "  resume with: boomsph resume {}\n", sig, sim.time(), sim.steps(), dir);
      return exit_status_of_signal(sig);
    }
    if (tty) {
      const double w = wall();
      if (w - last_print > 0.5) {
        last_print = w;
        const double pps = static_cast<double>(sim.fluid_count()) * static_cast<double>(sim.steps() - st.steps_before) /
                           std::max(1e-9, w - st.wall_before);
        const double rate = (sim.time()) / std::max(1e-9, w);
        const double eta = rate > 0 ? (c.t_end - sim.time()) / rate : 0;
        fmt::print("\r t = {:8.4f} / {:.4g} s  steps {:8d}  {:.3g} particle-steps/s  ETA {:6.0f} s   ", sim.time(),
                   c.t_end, sim.steps(), pps, eta);
        std::fflush(stdout);
      }
    }
  }
  const double last_out = st.output_index > 0 ? static_cast<double>(st.output_index - 1) * c.output_interval : -1.0;
  if (st.csv_rows.empty() || sim.time() > last_out + eps) do_output();
  if (tty) fmt::print("\n");
  if (const double up = oil_removed_upstream(sim, oil); up > 0)
    fmt::print(stderr,
               "boomsph: warning: the oil sink took out {:.3g} m² per metre that had not crossed the boom's trailing "
               "plane: the slick spread upstream to the current flume's periodic seam and came round to the sink. "
               "oil_escaped and oil_contained count it as escaped; oil_lost_volume and the loss rates do not. "
               "Lengthen the flume upstream of the slick (flume.length, moving the boom and the slick) or start with "
               "a shorter slick\n",
               up);
  if (oil.boom_lost())
    fmt::print(stderr,
               "boomsph: the boom sank to the flume bottom at t = {:.4g} s (under water since t = {:.4g} s): failure "
               "by submergence; the run ends here\n",
               sim.time(), oil.submerged_time());
  write_checkpoint(dir, sim, oil, st, wall());
  const json j = summary_json(sim, oil, st, wall(), threads, "finished");
  write_file_atomic(dir + "/summary.json", j.dump(2) + "\n");
  finish_run_pictures(dir, sim, st.pvd);
  fmt::print("boomsph: finished at t = {:.4g} s ({} steps, {:.0f} s)", sim.time(), sim.steps(), wall());
  if (flume) {
    const Verdict v = run_verdict(sim, oil, "finished");
    fmt::print(": {}", verdict_words(v));
    if (const std::string tow = tow_words(v); !tow.empty()) {
      fmt::print("\n  {}", tow);
      if (!v.boom_lost) {
        if (sim.speed_max_reached())
          fmt::print("; the rising speed reached its speed_max ({:.4g} m/s) and ended it", sim.imposed_speed(sim.time()));
        else if (c.failure.end_run && oil.failed())
          fmt::print("; failure.end_run ended it when the boom failed");
        else if (sim.time() >= c.t_end - eps)
          fmt::print("; time.end = {:.4g} s ended it: continue it with: boomsph resume {} --end T", c.t_end, dir);
        else  // time.max_steps stopped it
          fmt::print("; time.max_steps = {} ended it at t = {:.4g} s: raise time.max_steps", c.max_steps, sim.time());
      }
    }
  }
  fmt::print("\n  results in {} (summary.json, timeseries.csv, report.html)\n", dir);
  return 0;
}

bool dir_holds_run(const std::string& dir) {
  return fs::exists(dir + "/summary.json") || fs::exists(dir + "/checkpoint.bin") || fs::exists(dir + "/timeseries.csv") ||
         fs::exists(dir + "/run.json");
}

}  // namespace

int run_case(const RunOptions& opt) {
  return guarded([&] {
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    const Case c = load_case(opt.case_path, opt.overrides);
    if (opt.out_dir.empty()) throw CaseError("no output folder given (--out DIR)");
    if (fs::exists(opt.out_dir) && !fs::is_directory(opt.out_dir))
      throw IoError(fmt::format("{}: exists and is not a folder", opt.out_dir));
    if (dir_holds_run(opt.out_dir) && !opt.force)
      throw IoError(fmt::format("{}: holds another run; use --force to overwrite it, or choose another --out",
                                opt.out_dir));
    Simulation sim(c);  // built before anything is removed: a case that fails here destroys nothing
    if (opt.force && dir_holds_run(opt.out_dir)) {
      for (const char* f : {"summary.json", "checkpoint.bin", "timeseries.csv", "run.json", "snapshots.pvd", "case.toml",
                            "report.html"})
        fs::remove(opt.out_dir + "/" + f);
      fs::remove_all(opt.out_dir + "/snapshots");
      fs::remove_all(opt.out_dir + "/pictures");
    }
    fs::create_directories(opt.out_dir);
    // keep the case with the run, so that resume and reports need nothing else
    fs::copy_file(opt.case_path, opt.out_dir + "/case.toml", fs::copy_options::overwrite_existing);
    json rj;
    rj["case_file"] = fs::absolute(opt.case_path).string();
    rj["overrides"] = opt.overrides;
    rj["version"] = version();
    rj["case_name"] = c.name;
    // the verdict's rule, for a run that ends without summary.json (an unstable run)
    rj["failure_rule"] = c.failure.rule == FailureDef::Rule::LossRate ? "loss_rate" : "escaped_fraction";
    rj["first_loss_rate"] = c.failure.first_loss_rate;
    rj["gross_loss_rate"] = c.failure.gross_loss_rate;
    rj["failure_window"] = c.failure.window;
    write_file_atomic(opt.out_dir + "/run.json", rj.dump(2) + "\n");
    const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    OilTracker oil(sim);
    RunState st;
    return loop(opt.out_dir, sim, oil, st, threads, opt.progress, opt.stop_after_steps);
  });
}

int resume_run(const std::string& dir, int threads_opt, bool progress, long stop_after_steps, double end) {
  return guarded([&] {
    if (threads_opt > 0) omp_set_num_threads(threads_opt);
    if (!fs::exists(dir + "/run.json"))
      throw IoError(fmt::format("{}/run.json: not found: {} holds no boomsph run", dir, dir));
    const auto read = read_json_file(dir + "/run.json");
    if (!read || !read->is_object()) throw IoError(fmt::format("{}/run.json: unreadable (not JSON)", dir));
    json rj = *read;
    auto overrides = rj.value("overrides", std::vector<std::string>{});
    if (end > 0) {
      // a longer run: time.end=END joins the run's overrides (replacing an earlier one)
      std::erase_if(overrides, [](const std::string& o) { return o.rfind("time.end=", 0) == 0; });
      overrides.push_back(fmt::format("time.end={}", end));  // shortest exact form
    }
    Case c = load_case(dir + "/case.toml", overrides);
    c.name = rj.value("case_name", c.name);
    c.file = rj.value("case_file", c.file);
    Simulation sim(c);
    OilTracker oil(sim);
    RunState st;
    read_checkpoint(dir, sim, oil, st);
    const int threads = threads_opt > 0 ? threads_opt : omp_get_max_threads();
    if (end > 0) {
      if (end <= sim.time() * (1 + 1e-9))
        throw CaseError(fmt::format("--end {:.6g}: the run in {} is already at t = {:.6g} s; give a later time", end,
                                    dir, sim.time()));
      if (run_is_over(sim, oil))
        throw CaseError(fmt::format("--end {:.6g}: the run in {} ended because {} (t = {:.6g} s); a later "
                                    "time.end cannot continue it",
                                    end, dir,
                                    oil.boom_lost()           ? "its boom sank to the flume bottom"
                                    : boom_reached_end(sim)   ? "its boom reached boom.x_end"
                                    : sim.speed_max_reached() ? "its rising speed reached speed_max"
                                                              : "the boom failed (failure.end_run)",
                                    sim.time()));
      rj["overrides"] = overrides;
      write_file_atomic(dir + "/run.json", rj.dump(2) + "\n");
    }
    if (sim.time() >= c.t_end * (1 - 1e-9) || run_is_over(sim, oil)) {
      fmt::print(stderr, "boomsph: {} is already finished (t = {:.6g} s)\n", dir, sim.time());
      return 0;
    }
    return loop(dir, sim, oil, st, threads, progress, stop_after_steps);
  });
}

}  // namespace boomsph

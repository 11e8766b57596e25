// report.html for one run and index.html for the paper's eight runs: plain HTML with inline
// CSS, no script, nothing fetched from outside the run folder.
#include "post/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/output.hpp"
#include "io/summary.hpp"
#include "post/paper.hpp"
#include "post/render.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size() + 16);
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += ch;
    }
  }
  return o;
}

namespace {

bool is_file(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// percent-encode a relative path for href/src (keeps '/')
std::string url_path(const std::string& p) {
  static const char* hex = "0123456789ABCDEF";
  std::string o;
  for (unsigned char ch : p) {
    if (std::isalnum(ch) || ch == '/' || ch == '-' || ch == '_' || ch == '.' || ch == '~') {
      o += static_cast<char>(ch);
    } else {
      o += '%';
      o += hex[ch >> 4];
      o += hex[ch & 15];
    }
  }
  return o;
}

std::string num(double v, int sig = 6) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}g}", v, sig);
}

std::string duration(double s) {
  if (!std::isfinite(s)) return "—";
  if (s >= 7200) return fmt::format("{:.0f} s ({:.1f} h)", s, s / 3600);
  if (s >= 120) return fmt::format("{:.0f} s ({:.1f} min)", s, s / 60);
  return fmt::format("{:.3g} s", s);
}

std::string pct(double f) { return std::isfinite(f) ? fmt::format("{:.1f} %", 100.0 * f) : std::string("—"); }

double jnum(const json& j, const char* k, double dflt = std::numeric_limits<double>::quiet_NaN()) {
  if (!j.is_object() || !j.contains(k) || !j[k].is_number()) return dflt;
  return j[k].get<double>();
}

std::vector<std::string> jstrings(const json& j, const char* k) {
  std::vector<std::string> out;
  if (!j.is_object() || !j.contains(k)) return out;
  const json& v = j[k];
  if (v.is_string()) out.push_back(v.get<std::string>());
  else if (v.is_array())
    for (const auto& e : v)
      if (e.is_string()) out.push_back(e.get<std::string>());
  return out;
}

std::string json_value_html(const json& v) {
  if (v.is_null()) return "—";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) return num(v.get<double>(), 7);
  if (v.is_string()) return html_escape(v.get<std::string>());
  if (v.is_array()) {
    if (v.empty()) return "(none)";
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) s += ", ";
      s += json_value_html(v[i]);
    }
    return s;
  }
  if (v.is_object()) {
    std::string s = "<table class=\"inner\">";
    for (auto it = v.begin(); it != v.end(); ++it)
      s += fmt::format("<tr><td>{}</td><td>{}</td></tr>", html_escape(it.key()), json_value_html(it.value()));
    return s + "</table>";
  }
  return html_escape(v.dump());
}

const std::map<std::string, std::string>& summary_labels() {
  static const std::map<std::string, std::string> m = {
      {"case", "Case"},
      {"case_file", "Case file"},
      {"version", "boomsph version"},
      {"status", "Status"},
      {"particles", "Particles (all)"},
      {"fluid_particles", "Fluid particles"},
      {"steps", "Time steps"},
      {"simulated_time", "Simulated time (s)"},
      {"wall_seconds", "Wall time (s)"},
      {"particle_steps_per_second", "Fluid particle-steps per second"},
      {"threads", "Threads"},
      {"dx", "Particle spacing dx (m)"},
      {"h", "Smoothing length h (m)"},
      {"kernel", "Kernel"},
      {"sound_speed", "Sound speed (m/s)"},
      {"snapshots", "Snapshots"},
      {"phase_seconds", "Wall time by phase (s)"},
      {"oil_released", "Oil released (m² per m)"},
      {"oil_contained", "Oil contained (m² per m)"},
      {"oil_escaped", "Oil escaped (m² per m)"},
      {"oil_escaped_fraction", "Escaped fraction"},
      {"oil_escaped_after_transient", "Escaped after the transient (m² per m)"},
      {"oil_mass_error", "Oil mass error (relative)"},
      {"verdict", "Verdict"},
      {"failed", "Boom failed"},
      {"tow_complete", "Tow complete (the boom reached boom.x_end)"},
      {"failure_mode", "Failure modes"},
      {"failure_time", "Failure time (s)"},
      {"transient_end", "End of the initial transient (s)"},
      {"escaped_volume_by_mode", "Escaped volume by mode (m² per m)"},
      {"boom_mass", "Boom mass (kg per m)"},
      {"boom_draft", "Boom draft (m)"},
      {"boom_x", "Boom x at the end (m)"},
      {"boom_y", "Boom y at the end (m)"},
      {"failure_speed", "Speed past the boom at the failure (m/s)"},
      {"speed_at_end", "Speed past the boom at the end (m/s)"},
      {"speed_rise_start", "The speed started to rise at (s)"},
      {"current_target", "Current: target mean speed at the end (m/s)"},
      {"current_speed", "Current: the water's mean speed at the end (m/s)"},
      {"current_accel", "Current: driving acceleration at the end (m/s²)"},
      {"oil_removed", "Oil taken out downstream (m² per m)"},
      {"oil_removed_particles", "Oil particles taken out downstream"},
      {"top_out_water", "Water particles taken out above the domain's top (domain.top)"},
      {"top_out_oil", "Oil particles taken out above the domain's top, counted as escaped"},
      {"top_out_oil_volume", "Oil taken out above the domain's top (m² per m)"},
      {"flap_out_water", "Water particles taken out behind the wave maker's flap (wavemaker.back)"},
      {"flap_out_oil", "Oil particles taken out behind the wave maker's flap, counted as escaped"},
      {"flap_out_oil_volume", "Oil taken out behind the wave maker's flap (m² per m)"},
      {"slick_head_thickness", "Slick: headwave thickness, mean over failure.window (m)"},
      {"slick_head_x", "Slick: nose x, mean over failure.window (m)"},
      {"slick_length", "Slick: length, nose to the boom's face, mean over failure.window (m)"},
      {"slick_face_thickness", "Slick: thickness at the boom's face, mean over failure.window (m)"},
      {"oil_below_tip", "Slick: oil below the skirt tip, mean over failure.window (m² per m)"},
      {"slick_head_resolved", "Slick: headwave resolved (at least 2h thick)"},
      {"failure_rule", "Verdict's rule (failure.rule)"},
      {"first_loss_rate", "First loss: net loss rate above (m²/s per m)"},
      {"gross_loss_rate", "Gross loss: net loss rate above (m²/s per m)"},
      {"failure_window", "Window of the loss rate and the slick's means (s)"},
      {"first_loss_time", "First loss at (s)"},
      {"gross_loss_time", "Gross loss at (s)"},
      {"oil_loss_rate", "Net oil loss rate at the end, mean over failure.window (m²/s per m)"},
      {"oil_loss_rate_under", "… under the float (m²/s per m)"},
      {"oil_loss_rate_over", "… over the float (m²/s per m)"},
      {"oil_loss_rate_max", "Largest net loss rate since the boom met the oil (m²/s per m)"},
      {"oil_lost_volume", "Net oil volume lost across the trailing plane (m² per m)"},
      {"oil_lost_volume_under", "… under the float (m² per m)"},
      {"oil_lost_volume_over", "… over the float (m² per m)"},
      {"loss_rate_resolution", "Smallest loss rate a window resolves: one particle's volume (m²/s per m)"},
      {"lost_volume_by_mode", "Lost volume by mode (m² per m)"},
      {"first_loss_resolved", "First loss resolved (one particle a window is below failure.first_loss_rate)"},
  };
  return m;
}

const char* kCss = R"(
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:0 auto;max-width:1300px;padding:0 1.2em 2em;color:#222;line-height:1.45}
h1{margin:.6em 0 .1em}h2{border-bottom:2px solid #ddd;padding-bottom:.15em;margin-top:1.6em}
.desc{color:#555;margin:.2em 0 1em}
.verdict{font-size:1.25em;padding:.7em 1em;border-radius:6px;margin:1em 0;border-left:8px solid}
.verdict.failed{background:#fde8e6;border-color:#b2182b}.verdict.held{background:#e6f3ea;border-color:#1b7837}
.verdict.none{background:#eef1f5;border-color:#6b7a8f}
.verdict p{margin:0}.verdict p.tow{font-size:.8em;margin-top:.35em}
nav a{margin-right:1em}
table{border-collapse:collapse;margin:.4em 0}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f3f3f3}table.inner td{border:none;padding:0 .8em 0 0}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(420px,1fr));gap:1em}
figure{margin:0}figure img,figure video{width:100%;height:auto;border:1px solid #ddd}
figcaption{color:#444;font-size:.92em;text-align:center}
.wide img,.wide video{max-width:100%;height:auto;border:1px solid #ddd}
pre{background:#f7f7f7;border:1px solid #ddd;padding:.6em;overflow-x:auto;font-size:.88em}
.swatch{display:inline-block;width:1em;height:1em;border:1px solid #555;vertical-align:-.15em;margin-right:.3em}
.note{background:#fff8e1;border-left:4px solid #e69f00;padding:.3em .7em;margin:.3em 0}
footer{margin-top:2em;color:#777;font-size:.85em}
.pair{display:grid;grid-template-columns:1fr 1fr;gap:1.2em}.panel{border:1px solid #ddd;border-radius:6px;padding:.6em .9em}
.agree{color:#1b7837;font-weight:bold}.differ{color:#b2182b;font-weight:bold}.noverdict{color:#6b7a8f;font-weight:bold}
.caption{font-style:italic;color:#444}
@media (max-width:900px){.pair{grid-template-columns:1fr}}
)";

std::string page_head(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{}</title>\n<link rel=\"icon\" href=\"data:,\">\n<style>{}</style>\n</head>\n<body>\n",
      html_escape(title), kCss);
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

// an <img> for a run-relative PNG: embedded while the budget lasts, always linked to the file
std::string picture_html(const std::string& dir, const std::string& rel, const std::string& alt, std::size_t& budget) {
  std::string src = url_path(rel);
  const std::string bytes = read_file_or_empty(dir + "/" + rel);
  const std::size_t enc = (bytes.size() + 2) / 3 * 4;
  if (!bytes.empty() && enc <= budget) {
    src = "data:image/png;base64," + base64_encode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
    budget -= enc;
  }
  return fmt::format("<a href=\"{}\"><img src=\"{}\" alt=\"{}\" loading=\"lazy\"></a>", url_path(rel), src,
                     html_escape(alt));
}

struct PlotEntry {
  std::string file, title;
};

std::vector<PlotEntry> plot_entries(const std::string& dir) {
  std::vector<PlotEntry> out;
  const std::string idx = read_file_or_empty(dir + "/plots/index.json");
  const json j = json::parse(idx, nullptr, false);
  if (j.is_array()) {
    for (const auto& e : j)
      if (e.is_object() && e.contains("file") && e["file"].is_string()) {
        PlotEntry p{e["file"].get<std::string>(), e.value("title", std::string())};
        if (p.file.rfind("plots/", 0) != 0) p.file = "plots/" + p.file;
        if (is_file(dir + "/" + p.file)) out.push_back(p);
      }
    return out;
  }
  std::error_code ec;
  if (fs::is_directory(dir + "/plots", ec))
    for (const auto& e : fs::directory_iterator(dir + "/plots", ec))
      if (e.path().extension() == ".png") out.push_back({"plots/" + e.path().filename().string(), e.path().stem().string()});
  std::sort(out.begin(), out.end(), [](const PlotEntry& a, const PlotEntry& b) { return a.file < b.file; });
  return out;
}

std::string row(const std::string& k, const std::string& v) {
  return fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", k, v);
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

std::string numbers_text(const std::vector<double>& v) {
  if (v.empty()) return "(none)";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s;
}

std::string parameters_html(const Case& c, const json& summary) {
  std::string s = "<table>\n";
  s += row("Name", html_escape(c.name));
  if (!c.description.empty()) s += row("Description", html_escape(c.description));
  s += row("Particle spacing dx", num(c.dx) + " m");
  s += row("Smoothing length h", fmt::format("{} m ({} dx)", num(c.h()), num(c.h_over_dx)));
  s += row("Kernel", html_escape(kernel_name(c.kernel)));
  s += row("Gravity", fmt::format("({}, {}) m/s²", num(c.gravity[0]), num(c.gravity[1])));
  {
    const double cs = c.sound_speed > 0 ? c.sound_speed : jnum(summary, "sound_speed");
    s += row("Sound speed", std::isfinite(cs) ? num(cs, 4) + " m/s" + (c.sound_speed > 0 ? "" : " (automatic)") : "automatic");
  }
  s += row("End time", num(c.t_end) + " s");
  s += row("Output interval", num(c.output_interval) + " s");
  s += row("CFL number", num(c.cfl));
  s += row("Shepard filter", c.shepard_interval > 0 ? fmt::format("every {} steps", c.shepard_interval) : "off");
  s += row("Free-surface β", c.free_surface_beta > 0 ? num(c.free_surface_beta) : "off");
  s += row("Interface C<sub>p</sub>", num(c.interface_cp));
  if (c.interface_pressure > 0) s += row("Interface repulsion P<sub>I</sub>", num(c.interface_pressure) + " Pa");
  if (c.wall_repulsion > 0) s += row("Wall repulsion r<sub>0</sub>", num(c.wall_repulsion) + " dx");
  if (c.body_repulsion > 0) s += row("Body repulsion r<sub>0</sub>", num(c.body_repulsion) + " dx");
  if (c.particle_shifting > 0) s += row("Particle shifting A", num(c.particle_shifting));
  s += row("Smagorinsky C<sub>s</sub>", c.smagorinsky_cs > 0 ? num(c.smagorinsky_cs) : "off");
  s += row("δ-SPH", c.delta_sph > 0 ? num(c.delta_sph) : "off");
  if (c.flume.enabled)
    s += row("Flume", fmt::format("{} m long, water {} m deep, walls {} m", num(c.flume.length), num(c.flume.depth),
                                  num(c.flume.wall_height)));
  if (c.wavemaker.enabled)
    s += row("Wave maker", fmt::format("flap, θ(t) = {}° sin(2πt / {} s)", num(c.wavemaker.amplitude_deg),
                                       num(c.wavemaker.period)));
  if (c.absorber.enabled)
    s += row("Porous absorber",
             fmt::format("x ∈ [{}, {}] m, d = {} m, n<sub>w</sub> = {}", num(c.absorber.x0), num(c.absorber.x1),
                         num(c.absorber.d), num(c.absorber.n_w)) +
                 (c.absorber.profile == AbsorberDef::Profile::Ramp
                      ? fmt::format(", drag ramped as ((x − x0)/(x1 − x0))<sup>{}</sup>", num(c.absorber.ramp_power))
                      : std::string()) +
                 (c.absorber.scale != 1.0 ? fmt::format(", drag × {}", num(c.absorber.scale)) : std::string()));
  if (c.inlet.enabled) {
    const std::string ph = c.inlet.phase >= 0 && c.inlet.phase < static_cast<int>(c.phases.size())
                               ? c.phases[static_cast<std::size_t>(c.inlet.phase)].name
                               : std::to_string(c.inlet.phase);
    s += row("Oil inlet", fmt::format("{}, {} m wide at x = {} m, {} m/s downward for {} s", html_escape(ph),
                                      num(c.inlet.width), num(c.inlet.x_center), num(c.inlet.speed),
                                      num(c.inlet.duration)));
  }
  if (!c.slicks.empty()) s += row("Initial slicks", std::to_string(c.slicks.size()));
  if (c.current.enabled) {
    const auto& k = c.current;
    s += row("Current", fmt::format("periodic flume {} m long; the water's mean speed held at {} m/s after a {}-s start{} "
                                    "(PI controller, gains {} /s and {} /s²){}",
                                    num(c.flume_length()), num(k.speed), num(k.ramp),
                                    k.speed_ramp > 0 ? fmt::format(", rising at {} m/s² once the boom meets the oil{}",
                                                                   num(k.speed_ramp),
                                                                   std::isfinite(k.speed_max) ? fmt::format(" up to {} m/s", num(k.speed_max)) : std::string())
                                                     : std::string(),
                                    num(k.gain_p), num(k.gain_i),
                                    k.sink_x >= 0 ? fmt::format("; oil past x = {} m is taken out", num(k.sink_x)) : std::string()));
  }
  if (c.boom.enabled) {
    const auto& b = c.boom;
    if (b.speed == 0 && !(b.speed_ramp > 0))
      s += row("Boom", fmt::format("held in place at x = {} m", num(b.x0)));
    else
      s += row("Boom", fmt::format("towed at {} m/s (ramp {} s){} from x = {} m to x = {} m", num(b.speed), num(b.ramp),
                                   b.speed_ramp > 0
                                       ? fmt::format(", the speed rising at {} m/s² once the boom meets the oil{}",
                                                     num(b.speed_ramp),
                                                     std::isfinite(b.speed_max) ? fmt::format(", up to {} m/s", num(b.speed_max)) : std::string())
                                       : std::string(),
                                   num(b.x0), num(b.x_end)));
    s += row("Boom shape", b.shapes.empty()
                               ? fmt::format("float {} m × {} m, skirt {} m at {}° to the vertical", num(b.float_width),
                                             num(b.float_height), num(b.skirt_length), num(b.skirt_angle_deg))
                               : fmt::format("{} custom polygons", b.shapes.size()));
    s += row("Boom motion", fmt::format("heave {}, rotation {}", b.free_heave ? "free" : "fixed",
                                        b.free_rotation ? "free" : "fixed"));
    s += row("Failure threshold", fmt::format("{} % escaped after the transient", num(100 * c.failure.threshold)));
  }
  s += row("Pictures at", numbers_text(c.picture_times) + (c.picture_every > 0 ? fmt::format("; every {} outputs", c.picture_every) : ""));
  s += row("Animation", yes_no(c.animation));
  if (c.zoom.size() == 4)
    s += row("Zoom window", fmt::format("x ∈ [{}, {}] m, y ∈ [{}, {}] m", num(c.zoom[0]), num(c.zoom[1]), num(c.zoom[2]),
                                        num(c.zoom[3])));
  s += "</table>\n";
  // phases
  std::vector<std::string> names;
  for (const auto& p : c.phases) names.push_back(p.name);
  s += "<table>\n<tr><th>Phase</th><th>Role</th><th>ρ<sub>0</sub> (kg/m³)</th><th>ν (m²/s)</th></tr>\n";
  for (std::size_t p = 0; p < c.phases.size(); ++p) {
    const Rgb col = phase_colour(names, static_cast<int>(p), c.carrier_phase());
    s += fmt::format("<tr><td><span class=\"swatch\" style=\"background:rgb({},{},{})\"></span>{}</td><td>{}</td><td>{}</td>"
                     "<td>{}</td></tr>\n",
                     col.r, col.g, col.b, html_escape(c.phases[p].name),
                     c.phases[p].role == PhaseRole::Carrier ? "carrier" : "oil", num(c.phases[p].rho0), num(c.phases[p].nu));
  }
  s += "</table>\n";
  return s;
}

}  // namespace

std::string verdict_sentences(const Verdict& v) {
  std::string s = as_sentence(verdict_words(v));
  if (const std::string tow = tow_words(v); !tow.empty()) s += " " + as_sentence(tow);
  return s;
}

std::string failure_verdict(const std::string& summary_text, double threshold) {
  const auto v = read_verdict(json::parse(summary_text, nullptr, false), threshold);
  return v ? verdict_sentences(*v) : std::string();
}

std::optional<Verdict> read_run_verdict(const std::string& dir) {
  const json s = json::parse(read_file_or_empty(dir + "/summary.json"), nullptr, false);
  double thr = 0.05, x_end = Verdict::kUnknown;
  try {
    std::vector<std::string> sets;
    const json rj = json::parse(read_file_or_empty(dir + "/run.json"), nullptr, false);
    if (rj.is_object()) sets = rj.value("overrides", std::vector<std::string>{});
    const Case c = load_case(dir + "/case.toml", sets);
    thr = c.failure.threshold;
    x_end = c.boom.x_end;
  } catch (const std::exception&) {
    // keep the default threshold; the tow's words go without boom.x_end
  }
  return read_verdict(s, thr, x_end);
}

std::string run_verdict(const std::string& dir) {
  const auto v = read_run_verdict(dir);
  return v ? verdict_sentences(*v) : std::string();
}

void write_run_report(const std::string& dir, const std::vector<std::string>& extra_notes) {
  const json summary = json::parse(read_file_or_empty(dir + "/summary.json"), nullptr, false);
  const json rj = json::parse(read_file_or_empty(dir + "/run.json"), nullptr, false);
  std::vector<std::string> overrides;
  if (rj.is_object() && rj.contains("overrides") && rj["overrides"].is_array())
    for (const auto& o : rj["overrides"])
      if (o.is_string()) overrides.push_back(o.get<std::string>());
  std::vector<std::string> notes;
  {
    const json nj = json::parse(read_file_or_empty(dir + "/pictures/notes.json"), nullptr, false);
    if (nj.is_array())
      for (const auto& n : nj)
        if (n.is_string()) notes.push_back(n.get<std::string>());
    for (const auto& n : extra_notes)
      if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
  }
  const std::string case_text = read_file_or_empty(dir + "/case.toml");
  Case c;
  bool have_case = false;
  try {
    if (!case_text.empty()) {
      c = load_case(dir + "/case.toml", overrides);
      if (rj.is_object()) c.name = rj.value("case_name", c.name);
      have_case = true;
    }
  } catch (const std::exception& e) {
    notes.push_back(std::string("The case could not be read back: ") + e.what());
  }
  std::string name = have_case ? c.name : std::string();
  if (name.empty() && summary.is_object()) name = summary.value("case", std::string());
  if (name.empty()) name = fs::path(dir).filename().string();
  const double threshold = have_case ? c.failure.threshold : 0.05;

  std::string h = page_head("boomsph report: " + name);
  h += fmt::format("<header><h1>{}</h1>\n", html_escape(name));
  if (have_case && !c.description.empty()) h += fmt::format("<p class=\"desc\">{}</p>\n", html_escape(c.description));
  h += "</header>\n";

  // verdict
  const auto verdict = read_verdict(summary, threshold, have_case ? c.boom.x_end : Verdict::kUnknown);
  if (!summary.is_object()) {
    h += "<section class=\"verdict none\">This run has no summary.json yet: it has not finished.</section>\n";
  } else if (!verdict) {
    h += fmt::format("<section class=\"verdict none\">This case has no boom, so there is no failure verdict. "
                     "It ran to t = {} s in {} s of wall time.</section>\n",
                     num(jnum(summary, "simulated_time"), 4), num(jnum(summary, "wall_seconds"), 3));
  } else {
    const Verdict& v = *verdict;
    // red for failed, green for held, grey for no verdict; a second line when the tow is not complete
    h += fmt::format("<section class=\"verdict {}\" data-verdict=\"{}\"{}>\n<p class=\"verdict-line\">{}</p>\n",
                     v.failed() ? "failed" : v.held() ? "held" : "none", verdict_key(v.kind),
                     v.tow_complete < 0 ? std::string()
                                        : fmt::format(" data-tow-complete=\"{}\"", v.tow_complete ? "true" : "false"),
                     html_escape(as_sentence(verdict_words(v))));
    if (const std::string tow = tow_words(v); !tow.empty())
      h += fmt::format("<p class=\"tow\">{}</p>\n", html_escape(as_sentence(tow)));
    h += "</section>\n";
  }

  const auto pics_all = read_picture_index(dir);
  std::vector<PictureRecord> pics;
  for (const auto& p : pics_all)
    if (is_file(dir + "/" + p.file)) pics.push_back(p);
  const auto plots = plot_entries(dir);
  std::string anim;
  if (is_file(dir + "/animation.mp4")) anim = "animation.mp4";
  else if (is_file(dir + "/animation.png")) anim = "animation.png";

  h += "<nav><a href=\"#summary\">Summary</a><a href=\"#pictures\">Pictures</a><a href=\"#animation\">Animation</a>"
       "<a href=\"#plots\">Plots</a><a href=\"#parameters\">Parameters</a><a href=\"#files\">Files</a></nav>\n";

  // summary
  h += "<h2 id=\"summary\">Summary</h2>\n";
  if (summary.is_object()) {
    h += "<table>\n";
    const auto& labels = summary_labels();
    std::vector<std::string> keys;
    for (const auto& [k, l] : labels)
      if (summary.contains(k)) keys.push_back(k);
    // the table in a fixed, readable order, then any other keys
    static const char* order[] = {"status", "particles", "fluid_particles", "steps", "simulated_time", "wall_seconds",
                                  "particle_steps_per_second", "threads", "oil_released", "oil_contained",
                                  "oil_escaped", "oil_escaped_fraction", "oil_escaped_after_transient", "verdict", "failed",
                                  "failure_rule", "failure_mode", "failure_time", "first_loss_time", "gross_loss_time",
                                  "oil_loss_rate", "oil_loss_rate_max", "loss_rate_resolution", "first_loss_resolved", "oil_lost_volume",
                                  "lost_volume_by_mode", "transient_end", "escaped_volume_by_mode",
                                  "oil_mass_error", "tow_complete", "boom_mass", "boom_draft", "boom_x", "boom_y", "dx", "h", "kernel",
                                  "sound_speed", "snapshots", "phase_seconds", "case", "case_file", "version"};
    std::vector<std::string> shown;
    auto show = [&](const std::string& k) {
      if (!summary.contains(k) || std::find(shown.begin(), shown.end(), k) != shown.end()) return;
      shown.push_back(k);
      const auto it = labels.find(k);
      std::string val = json_value_html(summary[k]);
      if (k == "oil_escaped_fraction" && summary[k].is_number()) val = pct(summary[k].get<double>());
      if (k == "first_loss_resolved" && summary[k].is_boolean())
        val = summary[k].get<bool>() ? "yes"
                                     : "no: one particle crossing in a window is more than failure.first_loss_rate, so "
                                       "first loss is one particle's crossing at this dx";
      if (k == "slick_head_resolved" && summary[k].is_boolean())
        val = summary[k].get<bool>() ? "yes" : "no: the headwave is thinner than 2h, below what the kernel resolves";
      if (k == "failure_mode") {
        const auto m = jstrings(summary, "failure_mode");
        val = m.empty() ? "(none)" : html_escape(failure_mode_words(m));
      }
      h += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", it != labels.end() ? it->second : html_escape(k), val);
    };
    for (const char* k : order) show(k);
    for (auto it = summary.begin(); it != summary.end(); ++it) show(it.key());
    h += "</table>\n";
  } else {
    h += "<p>summary.json is missing or unreadable.</p>\n";
  }

  // pictures
  std::size_t budget = 12u << 20;  // base64 bytes embedded in all
  h += "<h2 id=\"pictures\">Pictures</h2>\n";
  if (pics.empty()) {
    h += "<p>No pictures were drawn (set <code>output.pictures</code> or <code>output.picture_every</code>).</p>\n";
  } else {
    h += "<div class=\"grid\">\n";
    for (const auto& p : pics) {
      const std::string cap = fmt::format("t = {} s{}", num(p.time, 5), p.zoom ? " (zoom)" : "");
      h += "<figure>" + picture_html(dir, p.file, name + ", " + cap, budget) +
           fmt::format("<figcaption>{}</figcaption></figure>\n", html_escape(cap));
    }
    h += "</div>\n";
  }

  // animation
  h += "<h2 id=\"animation\">Animation</h2>\n";
  if (anim == "animation.mp4")
    h += "<div class=\"wide\"><video controls loop muted preload=\"metadata\" src=\"animation.mp4\"></video></div>\n"
         "<p><a href=\"animation.mp4\">animation.mp4</a></p>\n";
  else if (anim == "animation.png")
    h += "<div class=\"wide\"><img src=\"animation.png\" alt=\"animation of the run\"></div>\n"
         "<p><a href=\"animation.png\">animation.png</a> (animated PNG)</p>\n";
  else if (have_case && c.animation)
    h += "<p>The animation could not be made; see the notes below.</p>\n";
  else
    h += "<p>No animation was asked for (set <code>output.animation = true</code>).</p>\n";

  // plots
  h += "<h2 id=\"plots\">Plots</h2>\n";
  if (plots.empty()) {
    h += "<p>No plots; see the notes below.</p>\n";
  } else {
    h += "<div class=\"grid\">\n";
    for (const auto& p : plots)
      h += "<figure>" + picture_html(dir, p.file, p.title, budget) +
           fmt::format("<figcaption>{}</figcaption></figure>\n", html_escape(p.title));
    h += "</div>\n";
  }

  // parameters
  h += "<h2 id=\"parameters\">Parameters</h2>\n";
  if (have_case) h += parameters_html(c, summary);
  h += "<h3>Overrides (<code>--set</code>)</h3>\n";
  if (overrides.empty()) {
    h += "<p>(none)</p>\n";
  } else {
    h += "<ul>\n";
    for (const auto& o : overrides) h += fmt::format("<li><code>{}</code></li>\n", html_escape(o));
    h += "</ul>\n";
  }
  if (!case_text.empty())
    h += fmt::format("<details><summary>The case file (case.toml)</summary><pre>{}</pre></details>\n",
                     html_escape(case_text));

  if (!notes.empty()) {
    h += "<h2 id=\"notes\">Notes</h2>\n";
    for (const auto& n : notes) h += fmt::format("<p class=\"note\">{}</p>\n", html_escape(n));
  }

  // files
  h += "<h2 id=\"files\">Files</h2>\n<ul>\n";
  for (const char* f : {"case.toml", "run.json", "summary.json", "timeseries.csv", "snapshots.pvd", "animation.mp4",
                        "animation.png"})
    if (is_file(dir + "/" + std::string(f))) h += fmt::format("<li><a href=\"{}\">{}</a></li>\n", url_path(f), f);
  h += "</ul>\n";
  h += fmt::format("<footer>Written by boomsph {} on {}.</footer>\n</body>\n</html>\n",
                   html_escape(summary.is_object() ? summary.value("version", std::string()) : std::string()), now_text());
  write_file_atomic(dir + "/report.html", h);
}

// ---------------------------------------------------------------------------------------
// The paper's eight runs
namespace {

std::string figure_key(std::string f) {
  std::string o;
  for (char ch : f)
    if (std::isdigit(static_cast<unsigned char>(ch))) o += ch;
  return o.empty() ? f : o;
}

// whether our verdict is the paper's; a run without a verdict neither agrees nor differs
std::string agreement_html(const PaperRunInfo& r, bool long_form) {
  if (r.verdict.kind == VerdictKind::NoVerdict) return "<span class=\"noverdict\">no verdict</span>";
  if (r.verdict.failed() == r.paper_failed)
    return long_form ? "<span class=\"agree\">agrees with the paper</span>" : "<span class=\"agree\">agrees</span>";
  return long_form ? "<span class=\"differ\">differs from the paper</span>" : "<span class=\"differ\">differs</span>";
}

std::string panel_html(const std::string& dir, const PaperRunInfo& r) {
  const std::string run = r.run_dir.empty() ? r.name : r.run_dir;
  const std::string report = run + "/report.html";
  const bool have_report = is_file(dir + "/" + report);
  std::string s = "<div class=\"panel\">\n";
  std::string side = r.side;
  if (!side.empty()) side[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(side[0])));
  s += fmt::format("<h3>{}{}{}</h3>\n", html_escape(side), side.empty() ? "" : ": ", html_escape(r.name));
  if (!r.caption.empty()) s += fmt::format("<p class=\"caption\">{}</p>\n", html_escape(r.caption));
  // one picture: the last full view the run drew
  const auto pics = read_picture_index(dir + "/" + run);
  const PictureRecord* pick = nullptr;
  for (const auto& p : pics)
    if (is_file(dir + "/" + run + "/" + p.file) && (!pick || !p.zoom)) pick = &p;
  if (pick) {
    const std::string src = url_path(run + "/" + pick->file);
    const std::string img = fmt::format("<img src=\"{}\" alt=\"{} at t = {} s\" loading=\"lazy\">", src,
                                        html_escape(r.name), num(pick->time, 4));
    s += fmt::format("<figure>{}<figcaption>t = {} s</figcaption></figure>\n",
                     have_report ? fmt::format("<a href=\"{}\">{}</a>", url_path(report), img) : img, num(pick->time, 4));
  } else {
    s += "<p>(no picture)</p>\n";
  }
  const Verdict& v = r.verdict;
  s += fmt::format("<table data-verdict=\"{}\">\n", verdict_key(v.kind));
  s += row("Paper", html_escape(r.paper_outcome));
  s += row("Ours", html_escape(verdict_sentences(v)));
  s += row("Escaped", pct(v.escaped_fraction));
  s += row("Failed", v.failed() ? "yes" : v.held() ? "no" : "no verdict");
  s += row("Modes", v.modes.empty() ? "(none)" : html_escape(failure_mode_words(v.modes)));
  s += row("Wall time", duration(r.wall_seconds));
  s += row("Agreement", agreement_html(r, true));
  s += "</table>\n";
  s += have_report ? fmt::format("<p><a href=\"{}\">Full report of {}</a></p>\n", url_path(report), html_escape(r.name))
                   : "<p>(no report.html for this run)</p>\n";
  s += "</div>\n";
  return s;
}

}  // namespace

void write_paper_index(const std::string& dir, const std::vector<PaperRunInfo>& runs, const std::string& model) {
  std::string h = page_head("boomsph: the paper's eight runs");
  h += "<header><h1>The paper's eight runs</h1>\n"
       "<p class=\"desc\">Yang &amp; Liu, “Numerical modeling of oil spill containment by boom using SPH”, "
       "Sci China Phys Mech Astron 56:315 (2013), Figures 4–7, run again by boomsph";
  if (!model.empty()) h += " with " + html_escape(model);
  h += ". Each figure has the paper's caption; each run the paper's outcome beside ours.</p></header>\n";

  // the overview table
  h += "<h2>Outcomes</h2>\n<table>\n<tr><th>Figure</th><th>Run</th><th>Paper</th><th>Ours</th><th>Escaped</th>"
       "<th>Modes</th><th>Wall time</th><th></th></tr>\n";
  std::vector<const PaperRunInfo*> sorted;
  for (const auto& r : runs) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const PaperRunInfo* a, const PaperRunInfo* b) {
    const std::string fa = figure_key(a->figure), fb = figure_key(b->figure);
    if (fa != fb) return fa < fb;
    return a->side < b->side;  // "left" before "right"
  });
  for (const auto* r : sorted) {
    const Verdict& v = r->verdict;
    const std::string run = r->run_dir.empty() ? r->name : r->run_dir;
    const std::string report = run + "/report.html";
    const std::string name = is_file(dir + "/" + report)
                                 ? fmt::format("<a href=\"{}\">{}</a>", url_path(report), html_escape(r->name))
                                 : html_escape(r->name);
    h += fmt::format("<tr data-run=\"{}\" data-verdict=\"{}\"><td>{} {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                     "<td>{}</td><td>{}</td><td>{}</td></tr>\n",
                     html_escape(r->name), verdict_key(v.kind), html_escape(figure_key(r->figure)), html_escape(r->side),
                     name, html_escape(r->paper_outcome), html_escape(verdict_sentences(v)), pct(v.escaped_fraction),
                     v.modes.empty() ? "—" : html_escape(failure_mode_words(v.modes)), duration(r->wall_seconds),
                     agreement_html(*r, false));
  }
  h += "</table>\n";

  // the figures, left and right
  std::vector<std::string> figs;
  for (const auto* r : sorted) {
    const std::string f = figure_key(r->figure);
    if (std::find(figs.begin(), figs.end(), f) == figs.end()) figs.push_back(f);
  }
  for (const auto& f : figs) {
    const std::string cap = paper_figure_caption(f);
    h += fmt::format("<h2 id=\"figure-{}\">{}</h2>\n", html_escape(f),
                     !cap.empty() ? "Figure " + html_escape(f) : html_escape(f.empty() ? "Other runs" : f));
    if (!cap.empty()) h += fmt::format("<p class=\"caption\">Paper: {}</p>\n", html_escape(cap));
    const PaperRunInfo *left = nullptr, *right = nullptr;
    std::vector<const PaperRunInfo*> other;
    for (const auto* r : sorted) {
      if (figure_key(r->figure) != f) continue;
      std::string side = r->side;
      for (char& ch : side) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (side == "left" && !left) left = r;
      else if (side == "right" && !right) right = r;
      else other.push_back(r);
    }
    h += "<div class=\"pair\">\n";
    h += left ? panel_html(dir, *left) : "<div class=\"panel\"><p>(left: not run)</p></div>\n";
    h += right ? panel_html(dir, *right) : "<div class=\"panel\"><p>(right: not run)</p></div>\n";
    h += "</div>\n";
    if (!other.empty()) {
      h += "<div class=\"pair\">\n";
      for (const auto* r : other) h += panel_html(dir, *r);
      h += "</div>\n";
    }
  }
  h += fmt::format("<footer>Written by boomsph on {}.</footer>\n</body>\n</html>\n", now_text());
  std::error_code ec;
  fs::create_directories(dir, ec);
  write_file_atomic(dir + "/index.html", h);
}

}  // namespace boomsph

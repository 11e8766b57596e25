// Sweeps: the grid, one run's outcome, sweep.csv, the failure-envelope picture, draft and Froude number.
#include "post/sweep.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "flume/boom.hpp"
#include "post/cairo_canvas.hpp"
#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/files.hpp"
#include "io/json_file.hpp"
#include "io/output.hpp"
#include "io/summary.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

namespace {

double parse_number(const std::string& s, const std::string& spec) {
  const auto v = parse_number_text(s);
  if (!v) throw CaseError(fmt::format("--vary '{}': '{}' is not a number", spec, s));
  return *v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  q += '"';
  return q;
}

std::string num(double v, const char* f = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string();
}

}  // namespace

std::string sweep_value_text(double v) {
  if (std::abs(v) < 1e-12) v = 0;  // no "-0" and no 1e-17 from a range
  return fmt::format("{:.6g}", v);
}

VaryKey parse_vary(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(fmt::format("--vary '{}': expected key=v1,v2,... or key=lo:hi:step", spec));
  VaryKey k;
  k.key = trim(spec.substr(0, eq));
  if (k.key.find('.') == std::string::npos)
    throw CaseError(fmt::format("--vary '{}': the key must be section.key (e.g. boom.speed)", spec));
  const std::string rhs = spec.substr(eq + 1);
  if (rhs.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(rhs);
    std::string p;
    while (std::getline(ss, p, ':')) parts.push_back(p);
    if (parts.size() != 3) throw CaseError(fmt::format("--vary '{}': a range is lo:hi:step", spec));
    const double lo = parse_number(parts[0], spec), hi = parse_number(parts[1], spec),
                 step = parse_number(parts[2], spec);
    if (!(step > 0)) throw CaseError(fmt::format("--vary '{}': the step must be positive", spec));
    if (hi < lo) throw CaseError(fmt::format("--vary '{}': hi is below lo", spec));
    const double n = std::floor((hi - lo) / step + 1e-3);
    if (n > 10000) throw CaseError(fmt::format("--vary '{}': more than 10000 values", spec));
    for (long i = 0; i <= static_cast<long>(n); ++i) k.values.push_back(sweep_value_text(lo + static_cast<double>(i) * step));
  } else {
    std::stringstream ss(rhs);
    std::string v;
    while (std::getline(ss, v, ',')) {
      v = trim(v);
      if (v.empty()) throw CaseError(fmt::format("--vary '{}': an empty value", spec));
      k.values.push_back(v);
    }
  }
  if (k.values.empty()) throw CaseError(fmt::format("--vary '{}': no value given", spec));
  return k;
}

std::vector<std::vector<std::string>> sweep_grid(const std::vector<VaryKey>& keys) {
  std::vector<std::vector<std::string>> out{{}};
  for (const auto& k : keys) {
    std::vector<std::vector<std::string>> next;
    for (const auto& row : out)
      for (const auto& v : k.values) {
        auto r = row;
        r.push_back(v);
        next.push_back(std::move(r));
      }
    out.swap(next);
  }
  if (keys.empty()) out.clear();
  return out;
}

std::string sweep_run_name(const std::vector<std::string>& keys, const std::vector<std::string>& values) {
  std::string s;
  for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) {
    if (i) s += "__";
    s += keys[i];
    s += '_';
    s += values[i];
  }
  for (char& ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) ch = '-';
  return s.empty() ? std::string("run") : s;
}

int RunOutcome::sign() const {
  switch (verdict.kind) {
    case VerdictKind::Failed: return 1;
    case VerdictKind::Held: return 0;
    case VerdictKind::NoVerdict: break;
  }
  return -1;
}

std::string RunOutcome::verdict_words() const { return boomsph::verdict_words(verdict); }

bool RunOutcome::known() const {
  return status == "finished" || (status == "unstable" && std::isfinite(verdict.escaped_fraction));
}

RunOutcome read_run_outcome(const std::string& dir, int exit_status, double threshold, double boom_x_end) {
  RunOutcome o;
  o.name = fs::path(dir).filename().string();
  o.exit_status = exit_status;
  o.verdict.threshold = threshold;
  const auto summary = read_json_file(dir + "/summary.json");
  const bool have = summary && summary->is_object();
  const json s = have ? *summary : json::object();
  if (have && s.value("status", "") == "finished" && exit_status <= 0) {
    o.status = "finished";
    if (o.exit_status < 0) o.exit_status = 0;
    o.wall_seconds = s.value("wall_seconds", o.wall_seconds);
    if (const auto v = read_verdict(s, threshold, boom_x_end)) o.verdict = *v;
    return o;
  }
  if (exit_status == 3) o.status = "unstable";
  else if (exit_status == 130 || exit_status == 143) o.status = "interrupted";
  else if (exit_status > 0) o.status = "error";
  else if (have) o.status = s.value("status", "missing");
  if (have) o.wall_seconds = s.value("wall_seconds", o.wall_seconds);
  if (exit_status == 3) {  // the sweep's record of an unstable run (app/pool.cpp)
    const auto e = read_json_file(dir + "/exit_status.json");
    try {
      if (e && e->is_object() && e->contains("wall_seconds") && (*e)["wall_seconds"].is_number())
        o.wall_seconds = (*e)["wall_seconds"].get<double>();
    } catch (const json::exception&) {
    }
  }
  // the last row of the time series tells how much oil had escaped when the run stopped, and
  // whether the boom had failed by the case's rule (column `failed`; absent before the loss-rate rule)
  double ef = std::numeric_limits<double>::quiet_NaN(), failed_col = std::numeric_limits<double>::quiet_NaN();
  std::ifstream csv(dir + "/timeseries.csv");
  std::string head, line, last;
  if (std::getline(csv, head)) {
    while (std::getline(csv, line))
      if (!line.empty()) last = line;
    std::vector<std::string> names, fields;
    std::stringstream hs(head), ls(last);
    std::string f;
    while (std::getline(hs, f, ',')) names.push_back(f);
    while (std::getline(ls, f, ',')) fields.push_back(f);
    for (std::size_t k = 0; k < names.size() && k < fields.size(); ++k) {
      if (names[k] != "oil_escaped_fraction" && names[k] != "failed") continue;
      try {
        (names[k] == "failed" ? failed_col : ef) = std::stod(fields[k]);
      } catch (const std::exception&) {
      }
    }
  }
  Verdict& v = o.verdict;
  v.escaped_fraction = ef;
  v.status = o.status;
  // the rule the run was judged by (run.json, written at its start)
  if (const auto rj = read_json_file(dir + "/run.json"); rj && rj->is_object()) {
    const json& r = *rj;
    v.rule = r.contains("failure_rule") && r["failure_rule"].is_string() ? r["failure_rule"].get<std::string>()
                                                                          : std::string("escaped_fraction");
    if (r.contains("first_loss_rate") && r["first_loss_rate"].is_number()) v.first_loss_rate = r["first_loss_rate"].get<double>();
    if (r.contains("gross_loss_rate") && r["gross_loss_rate"].is_number()) v.gross_loss_rate = r["gross_loss_rate"].get<double>();
    if (r.contains("failure_window") && r["failure_window"].is_number()) v.window = r["failure_window"].get<double>();
  }
  const bool lost = std::isfinite(failed_col) ? failed_col > 0.5 : std::isfinite(ef) && ef > threshold;
  v.oil_reached_boom = lost || (have && s.contains("transient_end") && !s["transient_end"].is_null());
  if (o.status == "unstable") {
    // the boom had lost the oil before the run broke down: failed; else no verdict
    v.kind = lost ? VerdictKind::Failed : VerdictKind::NoVerdict;
    v.reason = NoVerdictReason::UnstableEarly;
  } else {
    v.mark_unfinished(o.status);
  }
  return o;
}

json critical_run_json(const RunOutcome& r, double value) {
  const Verdict& v = r.verdict;
  json j;
  j["value"] = value;
  j["run"] = "runs/" + r.name;
  j["status"] = r.status;
  j["exit_status"] = r.exit_status;
  j["verdict"] = r.sign() > 0 ? "failed" : r.sign() == 0 ? "contained" : "undecided";
  j["run_verdict"] = verdict_key(v.kind);
  j["verdict_words"] = r.verdict_words();
  j["oil_reached_boom"] = v.oil_reached_boom;
  j["tow_complete"] = v.tow_complete < 0 ? json(nullptr) : json(v.tow_complete == 1);
  j["escaped_fraction"] = std::isfinite(v.escaped_fraction) ? json(v.escaped_fraction) : json(nullptr);
  j["failure_time"] = v.failed() && std::isfinite(v.failure_time) ? json(v.failure_time) : json(nullptr);
  j["failure_mode"] = v.modes;
  j["failure_rule"] = v.rule;
  j["wall_seconds"] = std::isfinite(r.wall_seconds) ? json(r.wall_seconds) : json(nullptr);
  return j;
}

std::string sweep_csv(const std::vector<VaryKey>& keys, const std::vector<RunOutcome>& runs) {
  std::string s = "run";
  for (const auto& k : keys) {
    s += ',';
    s += csv_field(k.key);
  }
  s += ",status,exit_status,escaped_fraction,failed,oil_reached_boom,failure_modes,failure_time,wall_seconds,"
       "tow_complete,verdict,verdict_words,failure_rule\n";
  for (const auto& r : runs) {
    const Verdict& v = r.verdict;
    s += csv_field(r.name);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      s += ',';
      s += i < r.values.size() ? csv_field(r.values[i]) : std::string();
    }
    std::string modes;
    for (const auto& m : v.modes) {
      if (!modes.empty()) modes += ';';
      modes += m;
    }
    const bool known = r.known();
    s += fmt::format(",{},{},{},{},{},{},{},{},{},{},{}\n", r.status, r.exit_status, num(v.escaped_fraction, "{:.6f}"),
                     known ? (v.failed() ? "true" : "false") : "", known ? (v.oil_reached_boom ? "true" : "false") : "",
                     csv_field(modes), v.failed() ? num(v.failure_time, "{:.4g}") : std::string(),
                     num(r.wall_seconds, "{:.1f}"), v.tow_complete < 0 ? "" : v.tow_complete ? "true" : "false",
                     verdict_key(v.kind), csv_field(r.verdict_words()));
    s.pop_back();
    s += "," + csv_field(v.rule) + "\n";
  }
  return s;
}

// ---------- the failure envelope ----------

namespace {

const char* mode_letter(const std::string& m) {
  if (m == "entrainment") return "E";
  if (m == "drainage") return "D";
  if (m == "critical_accumulation") return "C";
  if (m == "splash_over") return "S";
  if (m == "planing") return "P";
  if (m == "submergence") return "U";
  return "?";
}

// white (nothing escaped) through yellow (the threshold) to dark red (4x the threshold and more)
void fraction_colour(double f, double threshold, double& r, double& g, double& b) {
  const double t = std::clamp(f / std::max(1e-9, 4 * threshold), 0.0, 1.0);
  const double a = std::clamp(t * 4.0, 0.0, 1.0);  // to yellow at the threshold
  const double c = std::clamp((t - 0.25) / 0.75, 0.0, 1.0);
  r = 1.0 - 0.35 * c;
  g = 1.0 - 0.1 * a - 0.85 * c;
  b = 1.0 - 0.75 * a - 0.1 * c;
}

}  // namespace

void write_envelope_png(const std::vector<VaryKey>& keys, const std::vector<RunOutcome>& runs, double threshold,
                        const std::string& title, const std::string& path) {
  if (keys.empty() || keys.size() > 2)
    throw CaseError(fmt::format("the failure envelope needs one or two varied keys ({} given)", keys.size()));
  const VaryKey& kx = keys[0];  // columns
  const VaryKey none{"", {""}};
  const VaryKey& ky = keys.size() > 1 ? keys[1] : none;  // rows, the first value at the bottom
  const int nx = static_cast<int>(kx.values.size()), ny = static_cast<int>(ky.values.size());
  const int cw = std::clamp(700 / nx, 40, 110), ch = std::clamp(500 / ny, 34, 80);
  const int left = 120, top = 60, bottom = 155, right = 40;
  const int W = std::max(left + nx * cw + right, 820), H = top + ny * ch + bottom;
  CairoCanvas canvas(W, H);
  cairo_surface_t* surf = canvas.surf;
  cairo_t* cr = canvas.cr;
  if (!canvas.ok())
    throw IoError(fmt::format("{}: cannot create a {}x{} picture", path, W, H));
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw_picture_title(cr, title, W);
  std::map<std::pair<std::string, std::string>, const RunOutcome*> at;
  for (const auto& r : runs)
    if (!r.values.empty()) at[{r.values[0], r.values.size() > 1 ? r.values[1] : std::string()}] = &r;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = left + i * cw, y = top + (ny - 1 - j) * ch;
      auto it = at.find({kx.values[static_cast<std::size_t>(i)], ky.values[static_cast<std::size_t>(j)]});
      const RunOutcome* r = it == at.end() ? nullptr : it->second;
      double cr_ = 0.85, cg = 0.85, cb = 0.85;  // grey: no result
      const double ef = r ? r->verdict.escaped_fraction : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(ef)) fraction_colour(ef, threshold, cr_, cg, cb);
      cairo_set_source_rgb(cr, cr_, cg, cb);
      cairo_rectangle(cr, x, y, cw, ch);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
      cairo_set_line_width(cr, 1);
      cairo_rectangle(cr, x + 0.5, y + 0.5, cw - 1, ch - 1);
      cairo_stroke(cr);
      std::string mark;
      if (!r || r->status == "missing") mark = "—";
      else if (r->status == "finished") {
        if (r->failed()) {
          for (const auto& m : r->verdict.modes) mark += mode_letter(m);
          if (mark.empty()) mark = "F";
        } else {
          mark = r->verdict.held() ? "ok" : "n/c";
        }
      } else if (r->status == "unstable") {
        mark = r->failed() ? "F×" : "×";
      } else {
        mark = "…";
      }
      const bool failed = r && r->failed();
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                             failed ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, std::min(16.0, ch * 0.4));
      const double ink = (cr_ + cg + cb) / 3 < 0.45 ? 1.0 : 0.0;  // white on dark cells
      cairo_set_source_rgb(cr, ink, ink, ink);
      const bool pct = std::isfinite(ef);
      text_at(cr, mark, x + cw / 2.0, y + ch / 2.0 - (pct ? ch * 0.12 : 0.0));
      if (pct) {
        cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, std::min(11.0, ch * 0.28));
        text_at(cr, fmt::format("{:.1f}%", 100 * ef), x + cw / 2.0, y + ch * 0.72);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      if (failed) {  // failed cells get a heavy frame
        cairo_set_line_width(cr, 3);
        cairo_rectangle(cr, x + 2, y + 2, cw - 4, ch - 4);
        cairo_stroke(cr);
      }
    }
  // axes
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (int i = 0; i < nx; ++i) text_at(cr, kx.values[static_cast<std::size_t>(i)], left + (i + 0.5) * cw, top + ny * ch + 14);
  text_at(cr, kx.key, left + nx * cw / 2.0, top + ny * ch + 34);
  if (!ky.key.empty()) {
    for (int j = 0; j < ny; ++j)
      text_at(cr, ky.values[static_cast<std::size_t>(j)], left - 8, top + (ny - 1 - j + 0.5) * ch, 1.0);
    cairo_save(cr);
    cairo_translate(cr, 22, top + ny * ch / 2.0);
    cairo_rotate(cr, -std::numbers::pi / 2);
    text_at(cr, ky.key, 0, 0);
    cairo_restore(cr);
  }
  // colour bar and legend
  const double by = top + ny * ch + 55, bw = std::min(360.0, W - 2.0 * 20);
  const double bx = 20;
  for (int k = 0; k < 100; ++k) {
    double r, g, b;
    fraction_colour(4 * threshold * k / 99.0, threshold, r, g, b);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_rectangle(cr, bx + bw * k / 100.0, by, bw / 100.0 + 0.5, 14);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, bx, by, bw, 14);
  cairo_stroke(cr);
  for (int k = 0; k <= 4; ++k)
    text_at(cr, fmt::format("{:.0f}%", 100 * threshold * k), bx + bw * k / 4.0, by + 24);
  text_at(cr, "escaped fraction of the released oil (threshold: yellow)", bx, by + 42, 0.0);
  text_at(cr, "ok held · n/c the oil never reached the boom · E entrainment · D drainage · C critical accumulation · S splash-over · P planing · U submergence (the boom sank)", bx,
          by + 62, 0.0);
  text_at(cr, "× unstable run (F×: oil had escaped) · … stopped · — no result · heavy frame: failed", bx, by + 80, 0.0);
  cairo_surface_flush(surf);
  std::string data;
  const auto st = cairo_surface_write_to_png_stream(
      surf,
      [](void* closure, const unsigned char* d, unsigned int n) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(d), n);
        return CAIRO_STATUS_SUCCESS;
      },
      &data);
  if (st != CAIRO_STATUS_SUCCESS) throw IoError(fmt::format("{}: cannot encode the picture", path));
  write_file_atomic(path, data);
}

// ---------- draft and Froude number ----------

double boom_draft(const Case& c) {
  if (!c.boom.enabled) return 0;
  // the depth of its lowest point below the still water at rest
  return boom_design(c).draft;
}

double densimetric_froude(const Case& c, double speed) {
  // the carrier, and the oil the boom meets: the inlet's, else the first slick's, else the first oil
  const int w = c.carrier_phase();
  int o = c.inlet.enabled ? c.inlet.phase : !c.slicks.empty() ? c.slicks.front().phase : -1;
  for (std::size_t p = 0; p < c.phases.size() && o < 0; ++p)
    if (c.is_oil(static_cast<int>(p))) o = static_cast<int>(p);
  const double g = std::hypot(c.gravity[0], c.gravity[1]);
  const double D = boom_draft(c);
  if (w < 0 || o < 0 || o == w || o >= static_cast<int>(c.phases.size()) || !(D > 0) || !(g > 0))
    return std::numeric_limits<double>::quiet_NaN();
  const double ratio = c.phases[static_cast<std::size_t>(o)].rho0 / c.phases[static_cast<std::size_t>(w)].rho0;
  if (!(ratio < 1)) return std::numeric_limits<double>::quiet_NaN();
  return speed / std::sqrt(g * D * (1 - ratio));
}

}  // namespace boomsph

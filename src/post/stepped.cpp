#include "post/stepped.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"
#include "flume/oil.hpp"
#include "io/files.hpp"
#include "post/cairo_canvas.hpp"

namespace boomsph {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// The mean of the finite values (NaN if none).
double finite_mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n > 0 ? s / n : kNaN;
}

/// About five round tick values covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * span; v += step) out.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  return out;
}

std::string tick_text(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

std::vector<StepRow> read_step_rows(const std::string& csv_text, const std::string& what,
                                    std::vector<std::string>* gauge_names) {
  std::stringstream in(csv_text);
  std::string line;
  if (!std::getline(in, line)) throw IoError(fmt::format("{}: empty, no header", what));
  const std::vector<std::string> head = split(line);
  auto col = [&](const char* name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end())
      throw IoError(fmt::format("{}: no column '{}' (the stepped test needs a current flume's time series)", what, name));
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t ct = col("t"), cu = col("current_target"), cf = col("boom_fx_mean"), cl = col(kLossVolumeColumn),
                    ch = col("slick_head_thickness"), cs = col("slick_face_thickness"), cc = col("oil_contained");
  // the gauges: the columns after t and before step (app/run.cpp's header)
  const auto step_it = std::find(head.begin(), head.end(), "step");
  const std::size_t cstep = step_it == head.end() ? ct + 1 : std::max(ct + 1, static_cast<std::size_t>(step_it - head.begin()));
  if (gauge_names) gauge_names->assign(head.begin() + static_cast<std::ptrdiff_t>(ct + 1), head.begin() + static_cast<std::ptrdiff_t>(cstep));
  // the volume by mode, where the series has it
  std::vector<std::size_t> cm;
  for (int k = 0; k < kFailureModes; ++k) {
    const std::string name = std::string("oil_lost_") + failure_mode_name(static_cast<FailureMode>(k));
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) {
      cm.clear();
      break;
    }
    cm.push_back(static_cast<std::size_t>(it - head.begin()));
  }
  std::vector<StepRow> rows;
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != head.size())
      throw IoError(fmt::format("{}: line {} has {} fields, the header {}", what, n, f.size(), head.size()));
    auto num = [&](std::size_t k) {
      try {
        return std::stod(f[k]);
      } catch (const std::exception&) {
        throw IoError(fmt::format("{}: line {}, column '{}': not a number ('{}')", what, n, head[k], f[k]));
      }
    };
    StepRow r;
    r.t = num(ct), r.target = num(cu), r.force = num(cf), r.lost = num(cl), r.head = num(ch), r.face = num(cs);
    r.contained = num(cc);
    for (std::size_t k : cm) r.lost_by_mode.push_back(num(k));
    for (std::size_t k = ct + 1; k < cstep; ++k) r.gauges.push_back(num(k));
    rows.push_back(r);
  }
  return rows;
}

std::vector<StepResult> reduce_steps(const std::vector<StepRow>& rows, const std::vector<double>& speeds, double hold,
                                     double part) {
  std::vector<StepResult> out;
  for (const double u : speeds) {
    // the step's rows: those at its target (a staircase visits each speed once)
    std::vector<const StepRow*> at;
    for (const auto& r : rows)
      if (std::abs(r.target - u) <= 1e-9) at.push_back(&r);
    if (at.empty()) continue;
    StepResult s;
    s.speed = u;
    s.t_start = at.front()->t;
    s.t_end = at.back()->t;
    const double from = s.t_end - part * hold;
    // complete: held for the whole hold, to within one and a half of its rows' spacing (its rows
    // run from the first at the speed to the last before the next); a step the run left early is
    // not, even when it lasted the reduced part (that part would then be the step's start)
    const double spacing = at.size() > 1 ? (s.t_end - s.t_start) / static_cast<double>(at.size() - 1) : 0.0;
    s.complete = s.t_end - s.t_start >= hold - 1.5 * spacing - 1e-9 * std::max(1.0, hold);
    std::vector<const StepRow*> w;
    for (const StepRow* r : at)
      if (r->t >= from - 1e-9 * std::max(1.0, hold)) w.push_back(r);
    s.window_start = w.front()->t;
    std::vector<double> f, h, fa;
    // boom_fx_mean is the mean since the previous row: the window's first row averages over the
    // interval before it, so it is left out when there are others
    for (std::size_t i = w.size() > 1 ? 1 : 0; i < w.size(); ++i) f.push_back(w[i]->force);
    for (const StepRow* r : w) h.push_back(r->head), fa.push_back(r->face);
    s.tow_force = finite_mean(f);
    s.head_thickness = finite_mean(h);
    s.face_thickness = finite_mean(fa);
    const double dt = w.back()->t - w.front()->t;
    s.loss_rate = dt > 0 ? (w.back()->lost - w.front()->lost) / dt : kNaN;
    s.contained_volume = at.back()->contained;
    for (std::size_t k = 0; k < w.front()->gauges.size(); ++k) {
      std::vector<double> g;
      for (const StepRow* r : w)
        if (k < r->gauges.size()) g.push_back(r->gauges[k]);
      s.gauges.push_back(finite_mean(g));
    }
    const std::vector<double>& m0 = w.front()->lost_by_mode;
    const std::vector<double>& m1 = w.back()->lost_by_mode;
    if (m0.size() == static_cast<std::size_t>(kFailureModes) && m1.size() == m0.size()) {
      std::vector<double> d(m0.size());
      double total = 0;
      for (std::size_t k = 0; k < d.size(); ++k) total += d[k] = std::max(0.0, m1[k] - m0[k]);
      std::vector<int> idx(d.size());
      for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<int>(k);
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return d[static_cast<std::size_t>(a)] > d[static_cast<std::size_t>(b)]; });
      for (int k : idx)
        if (total > 0 && d[static_cast<std::size_t>(k)] >= 0.1 * total)
          s.modes.emplace_back(failure_mode_name(static_cast<FailureMode>(k)));
    }
    out.push_back(std::move(s));
  }
  return out;
}

int first_step_at_loss(const std::vector<StepResult>& steps, double rate) {
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (steps[i].complete && std::isfinite(steps[i].loss_rate) && steps[i].loss_rate >= rate) return static_cast<int>(i);
  return -1;
}

void write_stepped_png(const std::vector<StepResult>& steps, double first_loss_rate, double gross_loss_rate,
                       const std::string& title, const std::string& path) {
  const int W = 900, left = 110, right = 40, top = 70, panel = 260, gap = 70, bottom = 90;
  const int H = top + 2 * panel + gap + bottom;
  CairoCanvas canvas(W, H);
  cairo_t* cr = canvas.cr;
  if (!canvas.ok()) throw IoError(fmt::format("{}: cannot create a {}x{} picture", path, W, H));
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw_picture_title(cr, title, W);
  // the speed axis, shared by both panels
  double u0 = 0, u1 = 1;
  if (!steps.empty()) {
    u0 = steps.front().speed, u1 = steps.back().speed;
    const double pad = std::max(0.02, 0.05 * (u1 - u0));
    u0 -= pad, u1 += pad;
  }
  const double pw = W - left - right;
  auto px = [&](double u) { return left + (u - u0) / (u1 - u0) * pw; };
  struct Panel {
    const char* label;
    double StepResult::*field;
    double r, g, b;
  };
  const Panel panels[2] = {{"net loss rate (m²/s per metre)", &StepResult::loss_rate, 0.80, 0.15, 0.10},
                           {"tow force on the boom (N/m)", &StepResult::tow_force, 0.0, 0.35, 0.70}};
  for (int p = 0; p < 2; ++p) {
    const Panel& P = panels[p];
    const double y0p = top + p * (panel + gap);
    double v0 = 0, v1 = 0;
    for (const auto& s : steps)
      if (std::isfinite(s.*P.field)) v0 = std::min(v0, s.*P.field), v1 = std::max(v1, s.*P.field);
    if (p == 0) v1 = std::max(v1, 1.1 * gross_loss_rate);
    if (!(v1 > v0)) v1 = v0 + 1;
    const double vpad = 0.05 * (v1 - v0);
    v0 = v0 < 0 ? v0 - vpad : 0.0;
    v1 += vpad;
    auto py = [&](double v) { return y0p + panel - (v - v0) / (v1 - v0) * panel; };
    // frame, grid and ticks
    cairo_set_line_width(cr, 1);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 11);
    for (double v : ticks(v0, v1)) {
      cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
      cairo_move_to(cr, left, py(v) + 0.5), cairo_line_to(cr, left + pw, py(v) + 0.5);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_at(cr, tick_text(v), left - 6, py(v), 1.0);
    }
    for (double u : ticks(u0, u1)) {
      cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
      cairo_move_to(cr, px(u) + 0.5, y0p), cairo_line_to(cr, px(u) + 0.5, y0p + panel);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_at(cr, tick_text(u), px(u), y0p + panel + 12);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, left + 0.5, y0p + 0.5, pw, panel);
    cairo_stroke(cr);
    cairo_set_font_size(cr, 12);
    text_at(cr, "speed of the water past the boom (m/s)", left + pw / 2, y0p + panel + 30);
    cairo_save(cr);
    cairo_translate(cr, 22, y0p + panel / 2.0);
    cairo_rotate(cr, -std::numbers::pi / 2);
    text_at(cr, P.label, 0, 0);
    cairo_restore(cr);
    if (p == 0) {
      // the first-loss and gross-loss rates, dashed
      const double dash[] = {6, 4};
      cairo_set_dash(cr, dash, 2, 0);
      for (const auto& [rate, name] : {std::pair{first_loss_rate, "first loss"}, std::pair{gross_loss_rate, "gross loss"}}) {
        if (!(rate >= v0 && rate <= v1)) continue;
        cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
        cairo_move_to(cr, left, py(rate)), cairo_line_to(cr, left + pw, py(rate));
        cairo_stroke(cr);
        text_at(cr, fmt::format("{} {:.3g}", name, rate), left + pw - 4, py(rate) - 9, 1.0);
      }
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    // the steps: a line through them, a filled dot each (hollow: not held for the whole part)
    cairo_set_source_rgb(cr, P.r, P.g, P.b);
    cairo_set_line_width(cr, 2);
    bool pen = false;
    for (const auto& s : steps) {
      if (!std::isfinite(s.*P.field)) {
        pen = false;
        continue;
      }
      if (pen) cairo_line_to(cr, px(s.speed), py(s.*P.field));
      else cairo_move_to(cr, px(s.speed), py(s.*P.field));
      pen = true;
    }
    cairo_stroke(cr);
    for (const auto& s : steps) {
      if (!std::isfinite(s.*P.field)) continue;
      cairo_arc(cr, px(s.speed), py(s.*P.field), 4.5, 0, 2 * std::numbers::pi);
      if (s.complete) cairo_fill(cr);
      else cairo_stroke(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 11);
  text_at(cr,
          fmt::format("one point a step: the mean over the last {:.0f}% of its hold (hollow: the run ended before that "
                      "part was held)",
                      100 * kStepReducedPart),
          20, H - 25, 0.0);
  cairo_surface_flush(canvas.surf);
  std::string data;
  const auto st = cairo_surface_write_to_png_stream(
      canvas.surf,
      [](void* closure, const unsigned char* d, unsigned int n) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(d), n);
        return CAIRO_STATUS_SUCCESS;
      },
      &data);
  if (st != CAIRO_STATUS_SUCCESS) throw IoError(fmt::format("{}: cannot encode the picture", path));
  write_file_atomic(path, data);
}

}  // namespace boomsph

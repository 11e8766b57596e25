// A picture of a run: particles coloured by phase, walls and bodies, water velocity arrows on a
// regular grid, legend, time and axes in metres; drawn with Cairo into a PNG. The run's pictures
// (when and where they are drawn) are in run_pictures.cpp, its animation in animation.cpp, its
// plots in plots.cpp.
#include "post/render.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "io/output.hpp"
#include "post/cairo_canvas.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Cairo's toy text API makes fontconfig load its configuration and keep font patterns for the
// life of the process; LeakSanitizer reports those one-time allocations (about 1 kB) as leaks.
// Only stacks that pass through fontconfig are suppressed: a cairo surface or context that
// boomsph forgot to destroy is still reported.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif

namespace boomsph {

// ---------------------------------------------------------------------------------------
// Colours
namespace {
constexpr Rgb kWater{155, 203, 235};  // light blue
// oils: orange, brown, black, vermillion, reddish purple, yellow (Okabe-Ito based)
constexpr Rgb kOils[] = {{230, 159, 0}, {140, 81, 10}, {30, 30, 30}, {213, 94, 0}, {204, 121, 167}, {240, 228, 66}};
constexpr int kNumOils = static_cast<int>(sizeof(kOils) / sizeof(kOils[0]));
constexpr Rgb kWall{136, 136, 136};
constexpr Rgb kBody{165, 15, 21};

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}
}  // namespace

int water_phase_index(const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (lower(names[i]).find("water") != std::string::npos) return static_cast<int>(i);
  return 0;
}

Rgb phase_colour(const std::vector<std::string>& names, int phase, int carrier) {
  const int water = carrier >= 0 ? carrier : water_phase_index(names);
  if (phase == water || phase < 0) return kWater;
  // names that ask for a tone take it; the others take the next free palette entry, in order
  const int n = static_cast<int>(names.size());
  std::vector<int> slot(static_cast<std::size_t>(std::max(n, phase + 1)), -1);
  std::vector<bool> used(kNumOils, false);
  for (int p = 0; p < n; ++p) {
    if (p == water) continue;
    const std::string s = lower(names[static_cast<std::size_t>(p)]);
    int want = -1;
    if (s.find("light") != std::string::npos) want = 0;
    else if (s.find("heavy") != std::string::npos) want = 1;
    if (want >= 0 && !used[static_cast<std::size_t>(want)]) {
      slot[static_cast<std::size_t>(p)] = want;
      used[static_cast<std::size_t>(want)] = true;
    }
  }
  int next = 0;
  for (int p = 0; p < static_cast<int>(slot.size()); ++p) {
    if (p == water || slot[static_cast<std::size_t>(p)] >= 0) continue;
    int k = 0;
    while (k < kNumOils && used[static_cast<std::size_t>((next + k) % kNumOils)]) ++k;
    const int pick = k < kNumOils ? (next + k) % kNumOils : next % kNumOils;
    slot[static_cast<std::size_t>(p)] = pick;
    used[static_cast<std::size_t>(pick)] = true;
    next = pick + 1;
    if (std::all_of(used.begin(), used.end(), [](bool b) { return b; })) std::fill(used.begin(), used.end(), false);
  }
  return kOils[slot[static_cast<std::size_t>(phase)]];
}

Rgb wall_colour() { return kWall; }
Rgb body_colour() { return kBody; }

// ---------------------------------------------------------------------------------------
// Layout
namespace {

struct Layout {
  int W = 0, H = 0;
  double fs = 12;                          // font size, pixels
  double px0 = 0, py0 = 0, pw = 1, ph = 1; // plot rectangle (pixels)
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;   // view (metres), aspect kept
  double s = 1;                            // pixels per metre
  double title_h = 0, row_h = 0;
  int legend_rows = 0;
  double key_res = 0;                      // width kept for the velocity key's arrow (pixels)
  double key_len = 0;                      // the key arrow's length (pixels)
};

struct Legend {
  std::string label;
  Rgb colour;
  bool arrow = false;
};

std::vector<Legend> legend_entries(const PictureInput& in, const PictureOptions& opt) {
  std::vector<Legend> e;
  for (std::size_t p = 0; p < in.phase_names.size(); ++p)
    e.push_back({in.phase_names[p], phase_colour(in.phase_names, static_cast<int>(p), in.carrier), false});
  e.push_back({"wall", kWall, false});
  e.push_back({in.body_label.empty() ? std::string("moving body") : in.body_label, kBody, false});
  if (opt.arrows) e.push_back({"0.0000 m/s", Rgb{0, 0, 0}, true});
  return e;
}

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

double entry_width(cairo_t* cr, const Legend& e, double fs, double key_len) {
  const double sw = e.arrow ? key_len : fs;
  return sw + 0.4 * fs + text_width(cr, e.label) + 1.3 * fs;
}

// rows of the legend for an available width: the index of the first entry of each row
std::vector<std::size_t> legend_rows(cairo_t* cr, const std::vector<Legend>& es, double fs, double key_len,
                                     double avail) {
  std::vector<std::size_t> starts;
  double x = 0;
  for (std::size_t i = 0; i < es.size(); ++i) {
    const double w = entry_width(cr, es[i], fs, key_len);
    if (i == 0 || x + w > avail) {
      starts.push_back(i);
      x = 0;
    }
    x += w;
  }
  return starts;
}

std::array<double, 4> view_of(const PictureInput& in, const PictureOptions& opt) {
  std::array<double, 4> v = opt.view_auto ? auto_view(in) : std::array<double, 4>{opt.xmin, opt.xmax, opt.ymin, opt.ymax};
  for (double& a : v)
    if (!std::isfinite(a)) a = 0;
  if (!(v[1] > v[0])) v[0] -= 0.5, v[1] = v[0] + 1.0;
  if (!(v[3] > v[2])) v[2] -= 0.5, v[3] = v[2] + 1.0;
  return v;
}

Layout make_layout(cairo_t* cr, const PictureInput& in, const PictureOptions& opt) {
  Layout L;
  const int width = std::clamp(opt.width, 200, 8000);
  const int max_height = std::clamp(opt.max_height, 150, 8000);
  L.fs = std::clamp(width / 80.0, 10.0, 22.0);
  const auto v = view_of(in, opt);
  L.x0 = v[0], L.x1 = v[1], L.y0 = v[2], L.y1 = v[3];
  const double left = 4.6 * L.fs, right = 1.4 * L.fs, bottom = 3.3 * L.fs;
  L.title_h = 1.9 * L.fs;
  L.row_h = 1.5 * L.fs;
  const auto entries = legend_entries(in, opt);
  set_font(cr, L.fs);
  const double min_plot_h = 4 * L.fs;
  const double ratio = (L.y1 - L.y0) / (L.x1 - L.x0);
  double W = width;
  for (int iter = 0; iter < 4; ++iter) {
    L.pw = W - left - right;
    L.key_res = 3.5 * L.fs;
    L.legend_rows = static_cast<int>(legend_rows(cr, entries, L.fs, L.key_res, W - 2 * L.fs).size());
    const double top = L.title_h + L.legend_rows * L.row_h + 0.6 * L.fs;
    double ph = L.pw * ratio;
    double pw = L.pw;
    if (top + ph + bottom > max_height) {
      ph = std::max(min_plot_h, max_height - top - bottom);
      pw = ph / ratio;
    }
    const double Wnew = std::max(pw + left + right, std::min<double>(width, 28 * L.fs));
    L.pw = pw;
    L.ph = ph;
    L.py0 = top;
    L.H = static_cast<int>(std::ceil(top + ph + bottom));
    if (std::abs(Wnew - W) < 0.5) break;
    W = Wnew;
  }
  L.W = static_cast<int>(std::ceil(W));
  if (L.W % 2) ++L.W;
  if (L.H % 2) ++L.H;
  if (L.ph < min_plot_h) {  // a very wide view: show more height rather than distort
    const double yc = 0.5 * (L.y0 + L.y1), half = 0.5 * min_plot_h / L.pw * (L.x1 - L.x0);
    L.y0 = yc - half, L.y1 = yc + half;
    L.H += static_cast<int>(std::ceil(min_plot_h - L.ph));
    if (L.H % 2) ++L.H;
    L.ph = min_plot_h;
  }
  L.s = L.pw / (L.x1 - L.x0);
  // centre the plot in the space right of the y labels
  L.px0 = left + std::max(0.0, 0.5 * (L.W - left - right - L.pw));
  L.key_res = 3.5 * L.fs;
  return L;
}

// 1, 2, 2.5, 5 x 10^k, at least `raw`
double nice_step(double raw) {
  if (!(raw > 0)) return 1;
  const double e = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * e >= raw * (1 - 1e-9)) return m * e;
  return 10 * e;
}

// 1, 2, 5 x 10^k, at most v
double nice_floor(double v) {
  const double e = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * e <= v * (1 + 1e-9)) return m * e;
  return e;
}

std::string tick_label(double v, double step) {
  int dec = 0;
  while (dec < 6 && std::abs(std::round(step * std::pow(10.0, dec)) - step * std::pow(10.0, dec)) > 1e-6) ++dec;
  if (std::abs(v) < step * 1e-6) v = 0;
  return fmt::format("{:.{}f}", v, dec);
}

std::string time_text(double t) {
  std::string s = fmt::format("{:.3f}", t);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? std::string("0") : s;
}

std::string speed_text(double v) {
  if (v >= 1e-4) {
    std::string s = fmt::format("{:.4f}", v);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s + " m/s";
  }
  return fmt::format("{:.0e} m/s", v);
}

inline std::uint32_t pix(Rgb c) {
  return 0xFF000000u | (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | std::uint32_t{c.b};
}

// fill a disc of radius R (pixels) centred at (cx, cy) into an RGB24 buffer, clipped to [ix0, ix1) x [iy0, iy1)
void fill_disc(std::uint32_t* data, int stride, int ix0, int iy0, int ix1, int iy1, double cx, double cy, double R,
               std::uint32_t col) {
  const int jc = static_cast<int>(std::floor(cy)), ic = static_cast<int>(std::floor(cx));
  if (ic >= ix0 && ic < ix1 && jc >= iy0 && jc < iy1) data[static_cast<std::size_t>(jc) * stride + ic] = col;
  const int j0 = std::max(iy0, static_cast<int>(std::floor(cy - R))), j1 = std::min(iy1 - 1, static_cast<int>(std::floor(cy + R)));
  const double R2 = R * R;
  for (int j = j0; j <= j1; ++j) {
    const double dy = j + 0.5 - cy;
    const double r2 = R2 - dy * dy;
    if (r2 < 0) continue;
    const double half = std::sqrt(r2);
    const int i0 = std::max(ix0, static_cast<int>(std::ceil(cx - half - 0.5)));
    const int i1 = std::min(ix1 - 1, static_cast<int>(std::floor(cx + half - 0.5)));
    std::uint32_t* row = data + static_cast<std::size_t>(j) * stride;
    for (int i = i0; i <= i1; ++i) row[i] = col;
  }
}

void draw_arrow(cairo_t* cr, double xa, double ya, double xb, double yb, double lw) {
  const double dx = xb - xa, dy = yb - ya, len = std::hypot(dx, dy);
  if (len < 1e-9) return;
  const double head = std::min(0.38 * len, 4.5 * lw + 2.0);
  const double ux = dx / len, uy = dy / len;
  const double ca = std::cos(0.45), sa = std::sin(0.45);
  const double hx1 = xb - head * (ux * ca - uy * sa), hy1 = yb - head * (uy * ca + ux * sa);
  const double hx2 = xb - head * (ux * ca + uy * sa), hy2 = yb - head * (uy * ca - ux * sa);
  cairo_move_to(cr, xa, ya);
  cairo_line_to(cr, xb - 0.5 * head * ux, yb - 0.5 * head * uy);
  cairo_stroke(cr);
  cairo_move_to(cr, xb, yb);
  cairo_line_to(cr, hx1, hy1);
  cairo_line_to(cr, hx2, hy2);
  cairo_close_path(cr);
  cairo_fill(cr);
}

void set_rgb(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0); }

cairo_status_t png_append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct CairoScratch : CairoCanvas {  // a tiny surface to measure text on
  CairoScratch() : CairoCanvas(4, 4) {}
};

}  // namespace

std::array<double, 4> auto_view(const PictureInput& in) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  if (in.x && in.y) {
    const std::size_t n = std::min(in.x->size(), in.y->size());
    for (std::size_t i = 0; i < n; ++i) {
      const double x = (*in.x)[i], y = (*in.y)[i];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (!(x1 >= x0)) return {0, 1, 0, 1};
  const double m = std::max(in.dx, 0.02 * std::max(x1 - x0, y1 - y0));
  return {x0 - m, x1 + m, y0 - m, y1 + m};
}

std::pair<int, int> picture_size(const PictureInput& in, const PictureOptions& opt) {
  CairoScratch sc;
  const Layout L = make_layout(sc.cr, in, opt);
  return {L.W, L.H};
}

std::string render_png_data(const PictureInput& in, const PictureOptions& opt) {
  Layout L;
  {
    CairoScratch sc;
    L = make_layout(sc.cr, in, opt);
  }
  CairoCanvas canvas(L.W, L.H);
  cairo_surface_t* surf = canvas.surf;
  cairo_t* cr = canvas.cr;
  if (!canvas.ok())
    throw IoError(fmt::format("cannot create a {}x{} picture: {}", L.W, L.H,
                              cairo_status_to_string(cairo_surface_status(surf))));

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_surface_flush(surf);

  const std::size_t n = in.x && in.y ? std::min(in.x->size(), in.y->size()) : 0;
  auto phase_at = [&](std::size_t i) -> int { return in.phase && i < in.phase->size() ? (*in.phase)[i] : 0; };
  auto kind_at = [&](std::size_t i) -> int { return in.kind && i < in.kind->size() ? (*in.kind)[i] : 0; };
  const int nph = static_cast<int>(in.phase_names.size());
  const int water = in.carrier >= 0 ? in.carrier : water_phase_index(in.phase_names);
  const int arrow_phase = opt.arrow_phase >= 0 && opt.arrow_phase < std::max(1, nph) ? opt.arrow_phase : water;

  // ---- particles, straight into the pixel buffer: water, then oils; walls and bodies are
  // painted after the arrows, so that they lie on top
  const double R = std::max(0.75, 0.71 * in.dx * L.s);  // 0.71 dx: a square lattice is covered
  std::vector<std::uint32_t> pcols(static_cast<std::size_t>(std::max(1, nph)));
  for (int p = 0; p < static_cast<int>(pcols.size()); ++p)
    pcols[static_cast<std::size_t>(p)] = pix(phase_colour(in.phase_names, p, in.carrier));
  auto paint_layers = [&](int lay0, int lay1) {
    cairo_surface_flush(surf);
    std::uint32_t* data = reinterpret_cast<std::uint32_t*>(cairo_image_surface_get_data(surf));
    const int stride = cairo_image_surface_get_stride(surf) / 4;
    const int ix0 = static_cast<int>(std::floor(L.px0)), iy0 = static_cast<int>(std::floor(L.py0));
    const int ix1 = std::min(L.W, static_cast<int>(std::ceil(L.px0 + L.pw)));
    const int iy1 = std::min(L.H, static_cast<int>(std::ceil(L.py0 + L.ph)));
    // layer of a particle: 0 water, 1 other fluid, 2 wall, 3 body
    auto layer = [&](std::size_t i) {
      const int k = kind_at(i);
      if (k == 1) return 2;
      if (k == 2) return 3;
      return phase_at(i) == water ? 0 : 1;
    };
    const double xm = L.x0 - R / L.s, xM = L.x1 + R / L.s, ym = L.y0 - R / L.s, yM = L.y1 + R / L.s;
    for (int lay = lay0; lay <= lay1; ++lay) {
      for (std::size_t i = 0; i < n; ++i) {
        const double x = (*in.x)[i], y = (*in.y)[i];
        if (!(x >= xm && x <= xM && y >= ym && y <= yM)) continue;
        if (layer(i) != lay) continue;
        std::uint32_t col;
        if (lay == 2) col = pix(kWall);
        else if (lay == 3) col = pix(kBody);
        else {
          const int p = phase_at(i);
          col = p >= 0 && p < static_cast<int>(pcols.size()) ? pcols[static_cast<std::size_t>(p)] : pix(kOils[kNumOils - 1]);
        }
        fill_disc(data, stride, ix0, iy0, ix1, iy1, L.px0 + (x - L.x0) * L.s, L.py0 + (L.y1 - y) * L.s, R, col);
      }
    }
    cairo_surface_mark_dirty(surf);
  };
  paint_layers(0, 1);

  // ---- velocity arrows: the chosen phase's particles binned into a regular grid, averaged
  double vref = 0, vmax = 0;
  const double lw = std::max(1.0, L.fs / 13.0);
  if (opt.arrows && in.vx && in.vy && n > 0) {
    // cells of at least two particle spacings, so that each holds a few particles
    const int cols = std::clamp(static_cast<int>((L.x1 - L.x0) / (2.0 * std::max(in.dx, 1e-9))), 2,
                                std::max(2, opt.arrow_columns));
    const double cw = (L.x1 - L.x0) / cols;
    const int rows = std::max(1, static_cast<int>(std::round((L.y1 - L.y0) / cw)));
    const double chh = (L.y1 - L.y0) / rows;
    std::vector<double> su(static_cast<std::size_t>(cols * rows)), sv(su.size());
    std::vector<int> cnt(su.size());
    for (std::size_t i = 0; i < n && i < in.vx->size() && i < in.vy->size(); ++i) {
      if (kind_at(i) != 0 || phase_at(i) != arrow_phase) continue;
      const double x = (*in.x)[i], y = (*in.y)[i];
      const int cx = static_cast<int>(std::floor((x - L.x0) / cw)), cy = static_cast<int>(std::floor((y - L.y0) / chh));
      if (cx < 0 || cx >= cols || cy < 0 || cy >= rows) continue;
      const double u = (*in.vx)[i], w = (*in.vy)[i];
      if (!std::isfinite(u) || !std::isfinite(w)) continue;
      const auto k = static_cast<std::size_t>(cy * cols + cx);
      su[k] += u, sv[k] += w, ++cnt[k];
    }
    const double expected = cw * chh / std::max(1e-12, in.dx * in.dx);
    const int min_count = std::max(1, static_cast<int>(std::ceil(0.3 * expected)));
    std::vector<double> speeds;
    for (std::size_t k = 0; k < su.size(); ++k)
      if (cnt[k] >= min_count) {
        su[k] /= cnt[k], sv[k] /= cnt[k];
        speeds.push_back(std::hypot(su[k], sv[k]));
      } else {
        cnt[k] = 0;
      }
    // the arrow scale: the 95th percentile of the cell speeds (a splash does not shrink all
    // the other arrows); faster cells get arrows up to 1.6 cells long
    if (!speeds.empty()) {
      const std::size_t q = std::min(speeds.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(speeds.size())));
      std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(q), speeds.end());
      vmax = speeds[q];
    }
    if (vmax > 1e-12) {
      const double cell_px = std::min(cw, chh) * L.s;
      const double lmax = 0.92 * cell_px;
      vref = nice_floor(vmax * std::min(1.0, L.key_res / lmax));
      L.key_len = std::max(1.0, vref / vmax * lmax);
      cairo_save(cr);
      cairo_rectangle(cr, L.px0, L.py0, L.pw, L.ph);
      cairo_clip(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 0) cairo_set_source_rgba(cr, 1, 1, 1, 0.75), cairo_set_line_width(cr, lw * 2.6);
        else cairo_set_source_rgb(cr, 0, 0, 0), cairo_set_line_width(cr, lw);
        for (int cy = 0; cy < rows; ++cy)
          for (int cx = 0; cx < cols; ++cx) {
            const auto k = static_cast<std::size_t>(cy * cols + cx);
            if (!cnt[k]) continue;
            const double len = std::hypot(su[k], sv[k]) / vmax * lmax;
            if (len < std::max(2.5, 0.06 * lmax)) continue;
            const double f = len > 1.6 * lmax ? 1.6 * lmax / len : 1.0;
            const double xc = L.px0 + (cx + 0.5) * cw * L.s, yc = L.py0 + (L.y1 - (L.y0 + (cy + 0.5) * chh)) * L.s;
            const double ux = f * su[k] / vmax * lmax * 0.5, uy = -f * sv[k] / vmax * lmax * 0.5;
            if (pass == 0) {
              cairo_move_to(cr, xc - ux, yc - uy);
              cairo_line_to(cr, xc + ux, yc + uy);
              cairo_stroke(cr);
            } else {
              draw_arrow(cr, xc - ux, yc - uy, xc + ux, yc + uy, lw);
            }
          }
      }
      cairo_restore(cr);
    }
  }

  paint_layers(2, 3);

  // ---- frame, ticks and tick labels, axis titles
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(L.px0) + 0.5, std::round(L.py0) + 0.5, std::round(L.pw), std::round(L.ph));
  cairo_stroke(cr);
  set_font(cr, 0.85 * L.fs);
  const double tick = 0.45 * L.fs;
  {
    const double step = nice_step((L.x1 - L.x0) / std::max(2.0, L.pw / (5.5 * L.fs)));
    for (double v = std::ceil(L.x0 / step - 1e-9) * step; v <= L.x1 + 1e-9 * step; v += step) {
      const double px = std::round(L.px0 + (v - L.x0) * L.s) + 0.5;
      cairo_move_to(cr, px, L.py0 + L.ph);
      cairo_line_to(cr, px, L.py0 + L.ph + tick);
      cairo_stroke(cr);
      const std::string lab = tick_label(v, step);
      cairo_move_to(cr, px - 0.5 * text_width(cr, lab), L.py0 + L.ph + tick + 1.05 * L.fs);
      cairo_show_text(cr, lab.c_str());
    }
    const double stepy = nice_step((L.y1 - L.y0) / std::max(2.0, L.ph / (3.0 * L.fs)));
    for (double v = std::ceil(L.y0 / stepy - 1e-9) * stepy; v <= L.y1 + 1e-9 * stepy; v += stepy) {
      const double py = std::round(L.py0 + (L.y1 - v) * L.s) + 0.5;
      cairo_move_to(cr, L.px0, py);
      cairo_line_to(cr, L.px0 - tick, py);
      cairo_stroke(cr);
      const std::string lab = tick_label(v, stepy);
      cairo_move_to(cr, L.px0 - tick - 0.3 * L.fs - text_width(cr, lab), py + 0.32 * L.fs);
      cairo_show_text(cr, lab.c_str());
    }
  }
  set_font(cr, 0.95 * L.fs);
  {
    const std::string xl = "x (m)";
    cairo_move_to(cr, L.px0 + 0.5 * L.pw - 0.5 * text_width(cr, xl), L.py0 + L.ph + tick + 2.45 * L.fs);
    cairo_show_text(cr, xl.c_str());
    const std::string yl = "y (m)";
    cairo_save(cr);
    cairo_move_to(cr, L.px0 - 3.6 * L.fs, L.py0 + 0.5 * L.ph + 0.5 * text_width(cr, yl));
    cairo_rotate(cr, -0.5 * std::numbers::pi);
    cairo_show_text(cr, yl.c_str());
    cairo_restore(cr);
  }

  // ---- title and time
  {
    set_font(cr, 1.15 * L.fs, true);
    const std::string title = in.title.empty() ? std::string("boomsph") : in.title;
    cairo_move_to(cr, L.fs, 1.35 * L.fs);
    cairo_show_text(cr, title.c_str());
    const std::string tt = fmt::format("t = {} s", time_text(in.time));
    cairo_move_to(cr, L.W - L.fs - text_width(cr, tt), 1.35 * L.fs);
    cairo_show_text(cr, tt.c_str());
  }

  // ---- legend: phase names, wall, body (when drawn), velocity key
  {
    set_font(cr, L.fs);
    bool has_wall = false, has_body = false;  // in the view
    for (std::size_t i = 0; i < n; ++i) {
      const int k = kind_at(i);
      if (k == 0) continue;
      const double x = (*in.x)[i], y = (*in.y)[i];
      if (!(x >= L.x0 && x <= L.x1 && y >= L.y0 && y <= L.y1)) continue;
      has_wall = has_wall || k == 1;
      has_body = has_body || k == 2;
    }
    const auto all = legend_entries(in, opt);
    const double key_len_layout = L.key_res;
    const auto starts = legend_rows(cr, all, L.fs, key_len_layout, L.W - 2 * L.fs);
    std::size_t row = 0;
    double x = L.fs;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (row + 1 < starts.size() && i == starts[row + 1]) ++row, x = L.fs;
      const double yb = L.title_h + row * L.row_h + 1.0 * L.fs;  // text baseline
      const double w = entry_width(cr, all[i], L.fs, key_len_layout);
      Legend e = all[i];
      const bool is_wall = i == in.phase_names.size();
      const bool is_body = i == in.phase_names.size() + 1;
      if ((is_wall && !has_wall) || (is_body && !has_body)) continue;
      if (e.arrow) {
        if (vref <= 0) continue;
        e.label = speed_text(vref);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_line_width(cr, lw);
        draw_arrow(cr, x, yb - 0.35 * L.fs, x + L.key_len, yb - 0.35 * L.fs, lw);
        cairo_move_to(cr, x + L.key_len + 0.4 * L.fs, yb);
        cairo_show_text(cr, e.label.c_str());
      } else {
        set_rgb(cr, e.colour);
        cairo_rectangle(cr, x, yb - 0.8 * L.fs, L.fs, L.fs);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, x + 1.4 * L.fs, yb);
        cairo_show_text(cr, e.label.c_str());
      }
      x += w;
    }
  }

  cairo_surface_flush(surf);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw IoError(fmt::format("drawing failed: {}", cairo_status_to_string(cairo_status(cr))));
  std::string png;
  png.reserve(static_cast<std::size_t>(L.W) * static_cast<std::size_t>(L.H) / 4);
  const cairo_status_t st = cairo_surface_write_to_png_stream(surf, png_append, &png);
  if (st != CAIRO_STATUS_SUCCESS) throw IoError(fmt::format("PNG encoding failed: {}", cairo_status_to_string(st)));
  return png;
}

void render_png(const PictureInput& in, const PictureOptions& opt, const std::string& path) {
  std::string png;
  try {
    png = render_png_data(in, opt);
  } catch (const IoError& e) {
    throw IoError(fmt::format("{}: {}", path, e.what()));
  }
  write_file_atomic(path, png);
}

}  // namespace boomsph

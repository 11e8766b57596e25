#pragma once
// A Cairo image surface and its drawing context, released together (for the pictures of
// render.cpp, the failure envelope of sweep.cpp and the stepped test's chart of stepped.cpp).
#include <cairo.h>

#include <string>

namespace boomsph {

struct CairoCanvas {
  cairo_surface_t* surf;
  cairo_t* cr;
  CairoCanvas(int width, int height)
      : surf(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)), cr(cairo_create(surf)) {}
  ~CairoCanvas() {
    cairo_destroy(cr);
    cairo_surface_destroy(surf);
  }
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;
  bool ok() const { return cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS; }
};

/// Text at (x, y), its middle at y; anchor_x 0: starting at x, 0.5: centred on it, 1: ending there.
inline void text_at(cairo_t* cr, const std::string& s, double x, double y, double anchor_x = 0.5) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - anchor_x * e.x_advance, y + 0.35 * e.height);
  cairo_show_text(cr, s.c_str());
}

/// A picture's title across the top of a picture `width` pixels wide: its first line in bold,
/// the rest (the settings) smaller, cut with an ellipsis to the picture's width.
inline void draw_picture_title(cairo_t* cr, const std::string& title, int width) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 15);
  cairo_set_source_rgb(cr, 0, 0, 0);
  {
    const auto nl = title.find('\n');
    text_at(cr, title.substr(0, nl), width / 2.0, 20);
    if (nl != std::string::npos) {
      std::string sub = title.substr(nl + 1);
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
      cairo_set_font_size(cr, 11);
      auto extent = [&](const std::string& t) {
        cairo_text_extents_t e;
        cairo_text_extents(cr, t.c_str(), &e);
        return e.x_advance;
      };
      bool cut = false;
      while (sub.size() > 4 && extent(sub + "…") > width - 20) {
        sub.pop_back();
        cut = true;
      }
      if (cut) {
        while (!sub.empty() && (static_cast<unsigned char>(sub.back()) & 0xC0) == 0x80) sub.pop_back();  // whole characters
        if (!sub.empty() && static_cast<unsigned char>(sub.back()) >= 0xC0) sub.pop_back();
        sub += "…";
      }
      text_at(cr, sub, width / 2.0, 40);
    }
  }
}

}  // namespace boomsph

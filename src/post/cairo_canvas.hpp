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

}  // namespace boomsph

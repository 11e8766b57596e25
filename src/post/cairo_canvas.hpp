#pragma once
// A Cairo image surface and its drawing context, released together (for the pictures of
// render.cpp and the failure envelope of sweep.cpp).
#include <cairo.h>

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

}  // namespace boomsph

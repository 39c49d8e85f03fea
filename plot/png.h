// The PNG encoder of the figures and snapshots (docs/figures.md, "PNG files").
#pragma once
#include <cairo.h>

#include <string>

namespace silo::plot {

// The PNG of an ARGB32 image surface with the pixels cairo_surface_write_to_png writes
// (cairo 1.16: RGB when every pixel is opaque, else RGBA un-premultiplied with cairo's
// rounding; 8 bits, no interlace, a white bKGD chunk), so that a decoder reads the same
// pixels, but compressed faster: zlib level 1 and the Sub filter on every row, instead of
// level 6 and libpng's adaptive choice among the five filters per row. `what` names the
// file in errors (silo::Error).
std::string encode_png(cairo_surface_t* surface, const std::string& what);

}  // namespace silo::plot

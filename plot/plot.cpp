#include "plot/plot.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <png.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "analysis/arches.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/walls.h"
#include "plot/png.h"

namespace silo::plot {

namespace {

// What libpng writes: the surface's pixels and the encoder's output.
struct Png_image {
  const unsigned char* data;
  int width, height, stride;
  bool opaque;
  std::string* bytes;
  unsigned char* row;  // width * (opaque ? 3 : 4) bytes
};

std::uint32_t png_pixel(const Png_image& im, int x, int y) {
  std::uint32_t v;
  std::memcpy(&v, im.data + static_cast<std::ptrdiff_t>(y) * im.stride + 4 * x, 4);
  return v;
}

// The PNG of `im` through png and info; false if libpng reported an error (it
// longjmps back here). Nothing live across the setjmp is modified after it (no
// clobbered locals: the image is a const reference, the loops' variables come after).
bool write_png(png_structp png, png_infop info, const Png_image& im) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(
      png, im.bytes,
      [](png_structp p, png_bytep chunk, png_size_t length) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(chunk), length);
      },
      [](png_structp) {});
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(im.width), static_cast<png_uint_32>(im.height), 8,
               im.opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color_16 white{};
  white.gray = white.red = white.green = white.blue = 0xff;
  png_set_bKGD(png, info, &white);
  png_write_info(png, info);
  for (int y = 0; y < im.height; ++y) {
    unsigned char* out = im.row;
    for (int x = 0; x < im.width; ++x) {
      const std::uint32_t v = png_pixel(im, x, y);
      const std::uint32_t a = v >> 24, r = (v >> 16) & 0xff, g = (v >> 8) & 0xff, b = v & 0xff;
      if (im.opaque) {
        *out++ = static_cast<unsigned char>(r);
        *out++ = static_cast<unsigned char>(g);
        *out++ = static_cast<unsigned char>(b);
      } else if (a == 0) {
        out = std::fill_n(out, 4, static_cast<unsigned char>(0));
      } else {
        *out++ = static_cast<unsigned char>((r * 255 + a / 2) / a);
        *out++ = static_cast<unsigned char>((g * 255 + a / 2) / a);
        *out++ = static_cast<unsigned char>((b * 255 + a / 2) / a);
        *out++ = static_cast<unsigned char>(a);
      }
    }
    png_write_row(png, im.row);
  }
  png_write_end(png, info);
  return true;
}

}  // namespace

std::string encode_png(cairo_surface_t* surface, const std::string& what) {
  std::string bytes;
  cairo_surface_flush(surface);
  Png_image im{};
  im.width = cairo_image_surface_get_width(surface);
  im.height = cairo_image_surface_get_height(surface);
  im.stride = cairo_image_surface_get_stride(surface);
  im.data = cairo_image_surface_get_data(surface);
  if (!im.data || im.width <= 0 || im.height <= 0) throw Error(what + ": cannot encode an empty image");
  im.opaque = true;
  for (int y = 0; y < im.height && im.opaque; ++y)
    for (int x = 0; x < im.width; ++x)
      if ((png_pixel(im, x, y) >> 24) != 0xff) {
        im.opaque = false;
        break;
      }
  std::vector<unsigned char> row(static_cast<std::size_t>(im.width) * (im.opaque ? 3 : 4));
  im.row = row.data();
  im.bytes = &bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(what + ": out of memory for the PNG encoder");
  }
  const bool written = write_png(png, info, im);
  png_destroy_write_struct(&png, &info);
  if (!written) throw Error(what + ": PNG encoding failed");
  return bytes;
}

namespace {

namespace fs = std::filesystem;

using Draw = std::function<void(cairo_t*)>;

constexpr Rgb palette[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {1.00, 0.50, 0.05},
                           {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                           {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
constexpr int palette_size = sizeof(palette) / sizeof(palette[0]);

const char* const font_family = "DejaVu Sans";

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const fs::path& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw Error(path.string() + ": cannot draw figure: " + cairo_status_to_string(status));
}

// Cairo names each SVG surface after a process-wide counter ("surface379"), so a
// second figure of the same drawing in one process (silo.run twice in a Python
// session) would differ from the first in its ids. Renumbered in order of
// appearance, the bytes depend on the drawing alone.
std::string renumber_svg_surfaces(const std::string& svg) {
  static constexpr std::string_view key = "surface";
  std::map<std::string, std::size_t, std::less<>> ids;
  std::string out;
  out.reserve(svg.size());
  std::size_t pos = 0;
  for (std::size_t k; (k = svg.find(key, pos)) != std::string::npos;) {
    std::size_t end = k + key.size(), digits = end;
    while (digits < svg.size() && svg[digits] >= '0' && svg[digits] <= '9') ++digits;
    out.append(svg, pos, end - pos);
    if (digits > end)
      out += std::to_string(ids.try_emplace(svg.substr(end, digits - end), ids.size() + 1).first->second);
    pos = digits;
  }
  out.append(svg, pos);
  return out;
}

// Bytes of address space the process may still map under its limits (ulimit -v against VmSize,
// ulimit -d against VmData), or the largest value when no limit is set.
std::uint64_t address_space_left() {
  std::uint64_t left = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t size_kb = 0, data_kb = 0;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) size_kb = std::strtoull(line.c_str() + 7, nullptr, 10);
    if (line.rfind("VmData:", 0) == 0) data_kb = std::strtoull(line.c_str() + 7, nullptr, 10);
  }
  const auto limit = [&](int resource, std::uint64_t used_kb) {
    rlimit r{};
    if (::getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return;
    const std::uint64_t used = used_kb * 1024;
    left = std::min<std::uint64_t>(left, r.rlim_cur > used ? r.rlim_cur - used : 0);
  };
  limit(RLIMIT_AS, size_kb);
  limit(RLIMIT_DATA, data_kb);
  return left;
}

// Address space the first text of a process needs: fontconfig and FreeType load the font
// configuration and caches, and die with SIGSEGV, not an error, when an allocation fails on the
// way (docs/reliability.md). Measured under ulimit -v on Debian 12: 21 MB left was too little
// (SIGSEGV in FcInitLoadConfigAndFonts), 36 MB enough.
constexpr std::uint64_t font_loading_reserve = 40ull << 20;
// Beyond the pixels (the canvas, the PNG encoder's rows and output: three times the canvas),
// what a figure needs once the fonts are loaded.
constexpr std::uint64_t drawing_reserve = 4ull << 20;
std::atomic<bool> fonts_loaded{false};

// Refuses to draw when the limits leave less than the drawing needs: the failure is then one
// line naming the figure, not a crash inside the font library.
void require_drawing_memory(int w, int h, const fs::path& figure) {
  const std::uint64_t need = (fonts_loaded.load() ? drawing_reserve : font_loading_reserve) +
                             3ull * 4 * static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h);
  const std::uint64_t left = address_space_left();
  if (left < need)
    throw Error(figure.string() + ": cannot draw figure: out of memory (" + std::to_string(left >> 20) +
                " MB of address space left under the process's limit, ulimit -v; drawing needs " +
                std::to_string(need >> 20) + " MB)");
}

// Draws with `draw` onto a white w x h canvas, once per requested format.
void render(int w, int h, const Draw& draw, const fs::path& png, const fs::path* svg) {
  require_drawing_memory(w, h, png);
  {
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy);
    check(cairo_surface_status(surface.get()), png);
    cairo_t* cr = cairo_create(surface.get());
    draw(cr);
    const auto status = cairo_status(cr);
    cairo_destroy(cr);
    check(status, png);
    fonts_loaded = true;  // every figure has text
    std::string bytes;
    bytes = encode_png(surface.get(), png.string());
    io::write_file_atomically(png, bytes);
  }
  if (svg) {
    std::string bytes;
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_svg_surface_create_for_stream(append_bytes, &bytes, w, h), cairo_surface_destroy);
    check(cairo_surface_status(surface.get()), *svg);
    cairo_t* cr = cairo_create(surface.get());
    draw(cr);
    const auto status = cairo_status(cr);
    cairo_destroy(cr);
    check(status, *svg);
    cairo_surface_finish(surface.get());
    check(cairo_surface_status(surface.get()), *svg);
    io::write_file_atomically(*svg, renumber_svg_surfaces(bytes));
  }
}

void set_color(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, font_family, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// A tick label: base text with an optional superscript (for 10^k).
struct Label {
  std::string text, sup;
};

double label_width(cairo_t* cr, const Label& label, double size) {
  cairo_text_extents_t e;
  set_font(cr, size);
  cairo_text_extents(cr, label.text.c_str(), &e);
  double w = e.x_advance;
  if (!label.sup.empty()) {
    set_font(cr, size * 0.7);
    cairo_text_extents(cr, label.sup.c_str(), &e);
    w += e.x_advance + 1;
  }
  return w;
}

double text_width(cairo_t* cr, const std::string& text, double size, bool bold = false) {
  cairo_text_extents_t e;
  set_font(cr, size, bold);
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

// Draws a label with its baseline at y, horizontally anchored: 0 left, 0.5 center, 1 right.
void draw_label(cairo_t* cr, const Label& label, double size, double x, double y, double anchor) {
  const double w = label_width(cr, label, size);
  double left = x - anchor * w;
  set_font(cr, size);
  cairo_move_to(cr, left, y);
  cairo_show_text(cr, label.text.c_str());
  if (!label.sup.empty()) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.text.c_str(), &e);
    set_font(cr, size * 0.7);
    cairo_move_to(cr, left + e.x_advance + 1, y - size * 0.45);
    cairo_show_text(cr, label.sup.c_str());
  }
}

void draw_text(cairo_t* cr, const std::string& text, double size, double x, double y, double anchor,
               bool bold = false) {
  const double w = text_width(cr, text, size, bold);
  set_font(cr, size, bold);
  cairo_move_to(cr, x - anchor * w, y);
  cairo_show_text(cr, text.c_str());
}

double nice_number(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice;
  if (round)
    nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  else
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  return nice * std::pow(10.0, exponent);
}

double tick_step(double lo, double hi, int target) { return nice_number((hi - lo) / std::max(1, target - 1), true); }

std::string format_tick(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0;
  char buf[64];
  const double magnitude = std::max(std::abs(v), step);
  if (magnitude >= 1e6 || step < 1e-5) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

Label format_log_tick(double v) {
  const int k = static_cast<int>(std::lround(std::log10(v)));
  if (std::abs(std::log10(v) - k) < 1e-9 && (k < -2 || k > 4)) return {"10", std::to_string(k)};
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return {buf, ""};
}

struct Axis {
  double lo = 0, hi = 1;  // data range shown
  bool log = false;
  double px_lo = 0, px_hi = 1;  // pixel positions of lo and hi
  std::vector<double> ticks;
  std::vector<Label> labels;

  double fraction(double v) const {
    return log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
  }
  double to_px(double v) const { return px_lo + fraction(v) * (px_hi - px_lo); }
  bool shows(double v) const { return std::isfinite(v) && (!log || v > 0); }
};

// Range of `values` (ignoring what the axis cannot show), padded by a few percent.
void set_range(Axis& axis, const std::vector<double>& values, bool starts_at_zero) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (axis.shows(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) {
    lo = axis.log ? 1 : 0;
    hi = axis.log ? 10 : 1;
  }
  if (axis.log) {
    if (hi / lo < 10) {  // show at least one decade
      const double mid = std::sqrt(hi * lo);
      lo = mid / std::sqrt(10.0);
      hi = mid * std::sqrt(10.0);
    }
    const double pad = std::pow(hi / lo, 0.04);
    axis.lo = lo / pad;
    axis.hi = hi * pad;
    return;
  }
  if (lo == hi) {
    const double half = std::max(0.5 * std::abs(lo), 0.5);
    lo -= half;
    hi += half;
  }
  const double pad = 0.04 * (hi - lo);
  axis.lo = starts_at_zero && lo == 0 ? 0 : lo - pad;
  axis.hi = hi + pad;
}

void set_ticks(Axis& axis, int target, bool integer = false) {
  axis.ticks.clear();
  axis.labels.clear();
  if (axis.log) {
    const int k_lo = static_cast<int>(std::ceil(std::log10(axis.lo) - 1e-12));
    const int k_hi = static_cast<int>(std::floor(std::log10(axis.hi) + 1e-12));
    const int decades = k_hi - k_lo + 1;
    const int every = std::max(1, (decades + target - 1) / std::max(1, target));
    for (int k = k_lo; k <= k_hi; ++k)
      if ((k - k_lo) % every == 0) axis.ticks.push_back(std::pow(10.0, k));
    if (axis.ticks.size() < 3) {  // few decades: add 2 and 5 times each decade
      std::vector<double> more;
      for (int k = k_lo - 1; k <= k_hi; ++k)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, k);
          if (v >= axis.lo && v <= axis.hi) more.push_back(v);
        }
      axis.ticks = more;
    }
    for (double v : axis.ticks) axis.labels.push_back(format_log_tick(v));
    return;
  }
  axis.ticks = linear_ticks(axis.lo, axis.hi, target);
  if (integer && axis.ticks.size() >= 2 && axis.ticks[1] - axis.ticks[0] < 1) {
    axis.ticks.clear();
    for (double v = std::ceil(axis.lo); v <= axis.hi; v += 1) axis.ticks.push_back(v);
  }
  const double step = axis.ticks.size() >= 2 ? axis.ticks[1] - axis.ticks[0] : 1.0;
  for (double v : axis.ticks) axis.labels.push_back({format_tick(v, step), ""});
}

// Shapes by index: circle, square, triangle up, diamond, triangle down.
void draw_marker(cairo_t* cr, int shape, double x, double y, double s) {
  switch (shape % 5) {
    case 0:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, s, 0, 2 * M_PI);
      break;
    case 1: cairo_rectangle(cr, x - 0.9 * s, y - 0.9 * s, 1.8 * s, 1.8 * s); break;
    case 2:
      cairo_move_to(cr, x, y - 1.2 * s);
      cairo_line_to(cr, x + 1.1 * s, y + 0.8 * s);
      cairo_line_to(cr, x - 1.1 * s, y + 0.8 * s);
      cairo_close_path(cr);
      break;
    case 3:
      cairo_move_to(cr, x, y - 1.3 * s);
      cairo_line_to(cr, x + 1.1 * s, y);
      cairo_line_to(cr, x, y + 1.3 * s);
      cairo_line_to(cr, x - 1.1 * s, y);
      cairo_close_path(cr);
      break;
    default:
      cairo_move_to(cr, x, y + 1.2 * s);
      cairo_line_to(cr, x + 1.1 * s, y - 0.8 * s);
      cairo_line_to(cr, x - 1.1 * s, y - 0.8 * s);
      cairo_close_path(cr);
  }
  cairo_fill(cr);
}

struct Legend_entry {
  enum Kind { series, bars, hline } kind;
  std::string label;
  Rgb color;
  int shape = 0;
  bool points = true, lines = true;
};

void draw_plot(cairo_t* cr, const Plot& plot) {
  const double W = plot.width, H = plot.height;
  const double title_size = 18, label_size = 15, tick_size = 13, legend_size = 13;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  Axis ax, ay;
  ax.log = plot.logx;
  ay.log = plot.logy;
  std::vector<double> xs, ys;
  for (const auto& s : plot.series) {
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!ax.shows(s.x[k]) || !ay.shows(s.y[k])) continue;
      xs.push_back(s.x[k]);
      ys.push_back(s.y[k]);
      if (k < s.err.size() && std::isfinite(s.err[k])) {
        ys.push_back(s.y[k] + s.err[k]);
        if (!plot.logy || s.y[k] - s.err[k] > 0) ys.push_back(s.y[k] - s.err[k]);
      }
    }
  }
  bool has_bars = false;
  for (const auto& b : plot.bars)
    for (const auto& bar : b.bars) {
      xs.push_back(bar.lo);
      xs.push_back(bar.hi);
      ys.push_back(bar.value);
      if (!plot.logy) ys.push_back(0);
      has_bars = true;
    }
  for (const auto& h : plot.hlines) ys.push_back(h.y);
  set_range(ax, xs, false);
  if (!plot.xcategories.empty()) {  // every category in view, half a step beyond the ends
    ax.lo = -0.5;
    ax.hi = static_cast<double>(plot.xcategories.size()) - 0.5;
  }
  set_range(ay, ys, has_bars);

  // Layout: measure tick labels for the left margin, then place the axes.
  const double top = plot.title.empty() ? 16 : 16 + title_size + 12;
  const double bottom_margin = 10 + tick_size + 10 + (plot.xlabel.empty() ? 0 : label_size + 10);
  const double right_margin = 28;
  ay.px_lo = H - bottom_margin;
  ay.px_hi = top;
  set_ticks(ay, std::clamp(static_cast<int>((ay.px_lo - ay.px_hi) / 55), 3, 10));
  double ytick_w = 0;
  for (const auto& l : ay.labels) ytick_w = std::max(ytick_w, label_width(cr, l, tick_size));
  const double left_margin = 12 + (plot.ylabel.empty() ? 0 : label_size + 10) + ytick_w + 10;
  ax.px_lo = left_margin;
  ax.px_hi = W - right_margin;
  // Fewer x ticks until their labels leave gaps between them.
  for (int target = std::clamp(static_cast<int>((ax.px_hi - ax.px_lo) / 80), 3, 10); target >= 2; --target) {
    set_ticks(ax, target, plot.integer_xticks);
    if (!plot.xcategories.empty()) {
      ax.ticks.clear();
      ax.labels.clear();
      for (std::size_t k = 0; k < plot.xcategories.size(); ++k) {
        ax.ticks.push_back(static_cast<double>(k));
        ax.labels.push_back({plot.xcategories[k], ""});
      }
      break;
    }
    double widest = 0;
    for (const auto& l : ax.labels) widest = std::max(widest, label_width(cr, l, tick_size));
    double min_gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < ax.ticks.size(); ++k)
      min_gap = std::min(min_gap, std::abs(ax.to_px(ax.ticks[k]) - ax.to_px(ax.ticks[k - 1])));
    if (widest + 16 <= min_gap) break;
  }
  const double px0 = ax.px_lo, px1 = ax.px_hi, py0 = ay.px_hi, py1 = ay.px_lo;  // plot box

  // Grid, frame, ticks.
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  for (double t : ax.ticks) {
    const double p = std::round(ax.to_px(t)) + 0.5;
    cairo_move_to(cr, p, py0);
    cairo_line_to(cr, p, py1);
  }
  for (double t : ay.ticks) {
    const double p = std::round(ay.to_px(t)) + 0.5;
    cairo_move_to(cr, px0, p);
    cairo_line_to(cr, px1, p);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (std::size_t k = 0; k < ax.ticks.size(); ++k) {
    const double p = std::round(ax.to_px(ax.ticks[k])) + 0.5;
    cairo_move_to(cr, p, py1);
    cairo_line_to(cr, p, py1 + 5);
    draw_label(cr, ax.labels[k], tick_size, p, py1 + 8 + tick_size, 0.5);
  }
  for (std::size_t k = 0; k < ay.ticks.size(); ++k) {
    const double p = std::round(ay.to_px(ay.ticks[k])) + 0.5;
    cairo_move_to(cr, px0, p);
    cairo_line_to(cr, px0 - 5, p);
    draw_label(cr, ay.labels[k], tick_size, px0 - 8, p + tick_size * 0.35, 1.0);
  }
  cairo_stroke(cr);
  cairo_rectangle(cr, std::round(px0) + 0.5, std::round(py0) + 0.5, std::round(px1 - px0), std::round(py1 - py0));
  cairo_stroke(cr);
  if (!plot.title.empty()) draw_text(cr, plot.title, title_size, 0.5 * (px0 + px1), 16 + title_size, 0.5, true);
  if (!plot.xlabel.empty()) draw_text(cr, plot.xlabel, label_size, 0.5 * (px0 + px1), H - 12, 0.5);
  if (!plot.ylabel.empty()) {
    cairo_save(cr);
    cairo_translate(cr, 12 + label_size, 0.5 * (py0 + py1));
    cairo_rotate(cr, -M_PI / 2);
    draw_text(cr, plot.ylabel, label_size, 0, 0, 0.5);
    cairo_restore(cr);
  }

  // Data, clipped to the plot box.
  cairo_save(cr);
  cairo_rectangle(cr, px0, py0, px1 - px0, py1 - py0);
  cairo_clip(cr);
  std::vector<Legend_entry> legend;
  std::vector<std::pair<double, double>> occupied;  // pixel positions of drawn data, for the legend
  int color_index = 0;
  for (const auto& b : plot.bars) {
    const Rgb c = b.color.value_or(palette[color_index++ % palette_size]);
    const double base = plot.logy ? py1 : ay.to_px(std::max(0.0, ay.lo));
    for (const auto& bar : b.bars) {
      if (!ax.shows(bar.lo) || !ax.shows(bar.hi) || !ay.shows(bar.value)) continue;
      const double x0 = ax.to_px(bar.lo), x1 = ax.to_px(bar.hi), y = ay.to_px(bar.value);
      cairo_rectangle(cr, x0, y, x1 - x0, base - y);
      set_color(cr, c, 0.75);
      cairo_fill_preserve(cr);
      set_color(cr, c);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      for (double f = 0; f <= 1.0; f += 0.25)
        for (double g = 0; g <= 1.0; g += 0.25) occupied.emplace_back(x0 + f * (x1 - x0), y + g * (base - y));
    }
    if (!b.label.empty()) legend.push_back({Legend_entry::bars, b.label, c});
  }
  for (std::size_t k = 0; k < plot.hlines.size(); ++k) {
    const auto& h = plot.hlines[k];
    if (!ay.shows(h.y)) continue;
    const Rgb c{0.35, 0.35, 0.35};
    const double dash[] = {7, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.5);
    set_color(cr, c);
    cairo_move_to(cr, px0, ay.to_px(h.y));
    cairo_line_to(cr, px1, ay.to_px(h.y));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (double f = 0; f <= 1.0; f += 0.05) occupied.emplace_back(px0 + f * (px1 - px0), ay.to_px(h.y));
    if (!h.label.empty()) legend.push_back({Legend_entry::hline, h.label, c});
  }
  int shape = 0;
  for (const auto& s : plot.series) {
    const Rgb c = s.color.value_or(palette[color_index++ % palette_size]);
    std::vector<std::pair<double, double>> pts;
    std::vector<std::size_t> index;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
      if (ax.shows(s.x[k]) && ay.shows(s.y[k])) {
        pts.emplace_back(ax.to_px(s.x[k]), ay.to_px(s.y[k]));
        index.push_back(k);
      }
    set_color(cr, c);
    cairo_set_line_width(cr, 1.2);
    for (std::size_t m = 0; m < pts.size(); ++m) {  // error bars
      const std::size_t k = index[m];
      if (k >= s.err.size() || !std::isfinite(s.err[k]) || s.err[k] <= 0) continue;
      const double hi = ay.to_px(s.y[k] + s.err[k]);
      const double lo = s.y[k] - s.err[k] > 0 || !plot.logy ? ay.to_px(s.y[k] - s.err[k]) : py1;
      cairo_move_to(cr, pts[m].first, lo);
      cairo_line_to(cr, pts[m].first, hi);
      cairo_move_to(cr, pts[m].first - 3, lo);
      cairo_line_to(cr, pts[m].first + 3, lo);
      cairo_move_to(cr, pts[m].first - 3, hi);
      cairo_line_to(cr, pts[m].first + 3, hi);
    }
    cairo_stroke(cr);
    if (s.lines && pts.size() >= 2) {
      cairo_set_line_width(cr, 2);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      cairo_move_to(cr, pts[0].first, pts[0].second);
      for (std::size_t m = 1; m < pts.size(); ++m) {
        cairo_line_to(cr, pts[m].first, pts[m].second);
        for (double f = 0.25; f < 1.0; f += 0.25)  // the segment occupies space too
          occupied.emplace_back(pts[m - 1].first + f * (pts[m].first - pts[m - 1].first),
                                pts[m - 1].second + f * (pts[m].second - pts[m - 1].second));
      }
      cairo_stroke(cr);
    }
    const double marker = pts.size() > 150 ? 2.0 : 3.5;
    if (s.points)
      for (const auto& p : pts) draw_marker(cr, shape, p.first, p.second, marker);
    occupied.insert(occupied.end(), pts.begin(), pts.end());
    if (!s.label.empty()) legend.push_back({Legend_entry::series, s.label, c, shape, s.points, s.lines});
    ++shape;
  }
  cairo_restore(cr);

  // Legend in the corner of the plot box that hides the fewest data points.
  if (legend.empty()) return;
  double text_w = 0;
  for (const auto& e : legend) text_w = std::max(text_w, text_width(cr, e.label, legend_size));
  const double row = legend_size + 7, sample = 30;
  const double box_w = 10 + sample + 8 + text_w + 10, box_h = 8 + row * legend.size() + 2;
  struct Corner {
    double x, y;
  };
  const Corner corners[] = {{px1 - 10 - box_w, py0 + 10},
                            {px0 + 10, py0 + 10},
                            {px1 - 10 - box_w, py1 - 10 - box_h},
                            {px0 + 10, py1 - 10 - box_h}};
  std::size_t best = 0, best_hidden = std::numeric_limits<std::size_t>::max();
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t hidden = 0;
    for (const auto& [x, y] : occupied)
      if (x >= corners[c].x - 4 && x <= corners[c].x + box_w + 4 && y >= corners[c].y - 4 &&
          y <= corners[c].y + box_h + 4)
        ++hidden;
    if (hidden < best_hidden) {
      best = c;
      best_hidden = hidden;
    }
  }
  const double bx = corners[best].x, by = corners[best].y;
  cairo_rectangle(cr, bx + 0.5, by + 0.5, box_w, box_h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const auto& e = legend[k];
    const double cy = by + 8 + row * k + row * 0.5 - 2;
    const double sx = bx + 10;
    set_color(cr, e.color);
    if (e.kind == Legend_entry::bars) {
      cairo_rectangle(cr, sx + 6, cy - 5, sample - 12, 10);
      set_color(cr, e.color, 0.75);
      cairo_fill(cr);
    } else if (e.kind == Legend_entry::hline) {
      const double dash[] = {7, 4};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sample, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    } else {
      if (e.lines) {
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, sx, cy);
        cairo_line_to(cr, sx + sample, cy);
        cairo_stroke(cr);
      }
      if (e.points) draw_marker(cr, e.shape, sx + sample / 2, cy, 3.5);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, e.label, legend_size, sx + sample + 8, cy + legend_size * 0.35, 0);
  }
}

// A scratch context for measuring text before the canvas size is known (the first text of a
// process loads the fonts: the memory is checked first, as for a canvas).
struct Measure {
  explicit Measure(const fs::path& figure) {
    require_drawing_memory(1, 1, figure);
    surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cr = cairo_create(surface);
  }
  Measure(const Measure&) = delete;
  Measure& operator=(const Measure&) = delete;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  ~Measure() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
};

}  // namespace

std::vector<double> linear_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = tick_step(lo, hi, std::max(2, target));
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1) {
    const double v = k * step;
    if (v > hi + step * 1e-9) break;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

void write_plot(const Plot& plot, const fs::path& png, const fs::path* svg) {
  if (plot.width < 200 || plot.height < 150)
    throw Error(png.string() + ": figure size " + std::to_string(plot.width) + "x" + std::to_string(plot.height) +
                " is too small (at least 200x150)");
  render(
      plot.width, plot.height, [&](cairo_t* cr) { draw_plot(cr, plot); }, png, svg);
}

Bar_series bars_from_counts(const std::vector<std::size_t>& counts, std::string label, std::size_t first,
                            double bar_width) {
  Bar_series out;
  out.label = std::move(label);
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] == 0) continue;
    const double center = static_cast<double>(first + k);
    out.bars.push_back({center - 0.5 * bar_width, center + 0.5 * bar_width, static_cast<double>(counts[k])});
  }
  return out;
}

void write_histogram(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Bar_series>& bars, const fs::path& png, const fs::path* svg, bool logy) {
  Plot plot;
  plot.title = title;
  plot.xlabel = xlabel;
  plot.ylabel = ylabel;
  plot.bars = bars;
  plot.logy = logy;
  plot.integer_xticks = true;
  for (const auto& b : bars)
    for (const auto& bar : b.bars)
      if (0.5 * (bar.lo + bar.hi) != std::round(0.5 * (bar.lo + bar.hi))) plot.integer_xticks = false;
  write_plot(plot, png, svg);
}

Rgb palette_color(std::size_t k) { return palette[k % palette_size]; }

Rgb viridis(double t) {
  // viridis sampled at 9 points (the viewer's VIRIDIS, viewer/web/viewer.js), linearly interpolated.
  static constexpr double stops[9][3] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                         {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  if (!(t > 0)) t = 0;
  if (t > 1) t = 1;
  const double u = t * 8;
  const int k = std::min(7, static_cast<int>(u));
  const double f = u - k;
  auto mix = [&](int c) { return ((1 - f) * stops[k][c] + f * stops[k + 1][c]) / 255.0; };
  return {mix(0), mix(1), mix(2)};
}

// What a container has beyond the box (docs/containers.md), filled over the drawing: the
// solid below each hopper wall (grey #bbbbbb, outlined black) and the obstacles (#777777).
// Nothing for a box.
template <class Px, class Py>
void draw_container_solids(cairo_t* cr, const Container& c, const Px& px, const Py& py) {
  const Slopes slopes = slopes_of(c);
  if (slopes.on) {
    const double corners[2][3][2] = {{{0.0, slopes.wall[0].top}, {slopes.wall[0].x0, 0.0}, {0.0, 0.0}},
                                     {{c.width, slopes.wall[1].top}, {slopes.wall[1].x0, 0.0}, {c.width, 0.0}}};
    for (const auto& tri : corners) {
      cairo_move_to(cr, px(tri[0][0]), py(tri[0][1]));
      cairo_line_to(cr, px(tri[1][0]), py(tri[1][1]));
      cairo_line_to(cr, px(tri[2][0]), py(tri[2][1]));
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, 0xbb / 255.0, 0xbb / 255.0, 0xbb / 255.0);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    }
  }
  for (const Obstacle& o : c.obstacles) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, px(o.x), py(o.y), std::abs(px(o.radius) - px(0)), 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 0x77 / 255.0, 0x77 / 255.0, 0x77 / 255.0);
    cairo_fill(cr);
  }
}

void write_snapshot(const Packing& p, const fs::path& png, const fs::path* svg, const Snapshot_options& options) {
  const double W = p.container.width;
  if (options.colour_by && options.colour_by->values.size() != p.size())
    throw Error(png.string() + ": " + std::to_string(options.colour_by->values.size()) + " colour values for " +
                std::to_string(p.size()) + " disks");
  if (options.colour_by && !(options.colour_by->hi > options.colour_by->lo))
    throw Error(png.string() + ": colour range needs lo < hi");
  double top = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  const double below = 0.4;  // room under the base for the aperture marks, in d
  const analysis::Arch_report arches = analysis::analyse_arches(p);

  char caption[160];
  std::snprintf(caption, sizeof caption, "%zu disk%s, %zu arch%s (%.1f%% of disks), W = %.4g d%s", p.size(),
                p.size() == 1 ? "" : "s", arches.arches.size(), arches.arches.size() == 1 ? "" : "es",
                100 * arches.fraction_in_arches, W,
                p.container.aperture > 0 ? (", D = " + format_double(p.container.aperture) + " d").c_str() : "");
  const double title_size = 16, caption_size = 12, margin = 16;
  double text_w;
  {
    Measure m(png);
    text_w = std::max(text_width(m.cr, options.title, title_size, true), text_width(m.cr, caption, caption_size));
    fonts_loaded = true;  // the first text loaded the fonts
  }
  const double title_h = options.title.empty() ? 0 : title_size + 12;
  const double bar_h = options.colour_by ? 52 : 0;  // colour bar, its ticks and its title
  const double caption_h = caption_size + 12 + bar_h;
  const double scale = std::min((options.max_width - 2 * margin) / W,
                                (options.max_height - 2 * margin - title_h - caption_h) / (top + below));
  if (!(scale > 0)) throw Error(png.string() + ": snapshot box too small for a container of width " + format_double(W));
  const int width = static_cast<int>(std::ceil(std::max(W * scale + 2 * margin, text_w + 2 * margin)));
  const int height = static_cast<int>(std::ceil((top + below) * scale + 2 * margin + title_h + caption_h));
  const double ox = 0.5 * (width - W * scale), oy = margin + title_h + top * scale;  // pixel of (0, 0)
  auto px = [&](double x) { return ox + x * scale; };
  auto py = [&](double y) { return oy - y * scale; };

  auto draw = [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    // Disks.
    const double outline = std::clamp(0.04 * scale, 0.4, 1.2);
    if (options.colour_by) {
      const Snapshot_colouring& c = *options.colour_by;
      for (std::size_t i = 0; i < p.size(); ++i) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, px(p.x[i]), py(p.y[i]), p.r[i] * scale, 0, 2 * M_PI);
        if (std::isnan(c.values[i]))
          cairo_set_source_rgb(cr, 0.87, 0.89, 0.92);
        else
          set_color(cr, viridis((c.values[i] - c.lo) / (c.hi - c.lo)));
        cairo_fill(cr);
      }
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, px(p.x[i]), py(p.y[i]), p.r[i] * scale, 0, 2 * M_PI);
    }
    if (!options.colour_by) {
      cairo_set_source_rgb(cr, 0.87, 0.89, 0.92);
      cairo_fill_preserve(cr);
    }
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.5);
    cairo_set_line_width(cr, outline);
    cairo_stroke(cr);
    // Contacts with recorded disk supports (to the nearest image in a periodic strip).
    cairo_save(cr);
    cairo_rectangle(cr, px(0), py(top), W * scale, (top + below) * scale);
    cairo_clip(cr);
    auto partner_x = [&](std::size_t i, std::size_t j) {
      double dx = p.x[j] - p.x[i];
      if (p.container.periodic) dx -= W * std::round(dx / W);
      return p.x[i] + dx;
    };
    if (options.contacts) {
      for (std::size_t i = 0; i < p.size(); ++i)
        for (Support s : {p.s1[i], p.s2[i]})
          if (is_disk(s) && static_cast<std::size_t>(s) < p.size()) {
            const auto j = static_cast<std::size_t>(s);
            cairo_move_to(cr, px(p.x[i]), py(p.y[i]));
            cairo_line_to(cr, px(partner_x(i, j)), py(p.y[j]));
          }
      cairo_set_source_rgb(cr, 0.05, 0.3, 0.95);
      cairo_set_line_width(cr, std::clamp(0.04 * scale, 1.0, 2.0));
      cairo_stroke(cr);
    }
    if (options.arches) {
      for (const auto& [a, b] : analysis::mutually_stable_pairs(arches)) {
        cairo_move_to(cr, px(p.x[a]), py(p.y[a]));
        cairo_line_to(cr, px(partner_x(a, b)), py(p.y[b]));
      }
      cairo_set_source_rgb(cr, 0.9, 0.05, 0.05);
      cairo_set_line_width(cr, std::clamp(0.2 * scale, 3.0, 8.0));
      cairo_stroke(cr);
    }
    cairo_restore(cr);
    // Walls (dashed boundaries when periodic), base with the aperture gap.
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double wall = std::clamp(0.08 * scale, 2.0, 4.0);
    cairo_set_line_width(cr, wall);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    if (p.container.periodic) {
      const double dash[] = {6, 4};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
      cairo_set_line_width(cr, 1.5);
    }
    cairo_move_to(cr, px(0), py(top));
    cairo_line_to(cr, px(0), py(0));
    cairo_move_to(cr, px(W), py(top));
    cairo_line_to(cr, px(W), py(0));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, wall);
    const bool open = p.container.aperture > 0;
    const double lo = open ? p.container.aperture_lo() : W, hi = open ? p.container.aperture_hi() : W;
    cairo_move_to(cr, px(0), py(0));
    cairo_line_to(cr, px(lo), py(0));
    if (open) {
      cairo_move_to(cr, px(hi), py(0));
      cairo_line_to(cr, px(W), py(0));
    }
    cairo_stroke(cr);
    if (open) {  // edge marks under the gap
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, px(lo), py(0));
      cairo_line_to(cr, px(lo), py(-below));
      cairo_move_to(cr, px(hi), py(0));
      cairo_line_to(cr, px(hi), py(-below));
      cairo_stroke(cr);
    }
    draw_container_solids(cr, p.container, px, py);
    if (!options.title.empty()) draw_text(cr, options.title, title_size, 0.5 * width, margin + title_size, 0.5, true);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    draw_text(cr, caption, caption_size, 0.5 * width, height - margin - bar_h, 0.5);
    if (options.colour_by) {  // colour bar: 64 steps, ticks, title
      const Snapshot_colouring& c = *options.colour_by;
      const double bw = std::min(360.0, width - 2 * margin), bx = 0.5 * (width - bw);
      const double by = height - margin - bar_h + 10, bh = 12;
      constexpr int steps = 64;
      for (int k = 0; k < steps; ++k) {
        set_color(cr, viridis((k + 0.5) / steps));
        cairo_rectangle(cr, bx + bw * k / steps, by, bw / steps + 0.5, bh);
        cairo_fill(cr);
      }
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      cairo_set_line_width(cr, 1);
      cairo_rectangle(cr, bx, by, bw, bh);
      cairo_stroke(cr);
      for (const double t : linear_ticks(c.lo, c.hi, 5)) {
        const double x = bx + bw * (t - c.lo) / (c.hi - c.lo);
        cairo_move_to(cr, x, by + bh);
        cairo_line_to(cr, x, by + bh + 4);
        cairo_stroke(cr);
        char text[32];
        std::snprintf(text, sizeof text, "%g", t);
        draw_text(cr, text, 10, x, by + bh + 15, 0.5);
      }
      draw_text(cr, c.label, 11, 0.5 * width, by + bh + 30, 0.5);
    }
  };
  render(width, height, draw, png, svg);
}

}  // namespace silo::plot

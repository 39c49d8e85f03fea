// Figures (docs/protocol.md section 7) drawn with cairo: line/scatter plots with error bars,
// bar charts for distributions, and snapshots of a packing. Each figure is drawn
// once into a cairo context and written as PNG and optionally SVG, so both files
// show the same picture. API and conventions: docs/figures.md.
//
// Guarantees: axes carry labels, nice tick values (1, 2, 5 x 10^k; decades on log
// axes) and a legend placed in the plot corner that hides the fewest data points;
// points that a log axis cannot show (values <= 0) are left out, never clamped;
// snapshots keep the aspect ratio of the container. Files are written atomically;
// failures throw silo::Error naming the file.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/packing.h"

namespace silo::plot {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
};

// One named curve. `err` is empty or one (symmetric) error bar per point.
struct Series {
  std::string label;
  std::vector<double> x, y, err;
  bool points = true;
  bool lines = true;
  std::optional<Rgb> color;  // default: the next palette colour
};

// A horizontal dashed line across the plot, listed in the legend (e.g. "initial mean density").
struct Reference_line {
  double y = 0;
  std::string label;
};

// Bars from x = lo to x = hi of height value (a histogram bin).
struct Bar {
  double lo = 0, hi = 0, value = 0;
};

struct Bar_series {
  std::string label;
  std::vector<Bar> bars;
  std::optional<Rgb> color;
};

struct Plot {
  std::string title;
  std::string xlabel, ylabel;  // with units, e.g. "r (d)", "density (1/d²)"
  std::vector<Series> series;
  std::vector<Bar_series> bars;  // drawn below the series
  std::vector<Reference_line> hlines;
  bool logx = false, logy = false;
  bool integer_xticks = false;    // x ticks at whole numbers only (e.g. sizes, counts)
  std::vector<std::string> xcategories;  // a categorical x axis: x = 0, 1, ... labelled with these
  int width = 900, height = 600;  // pixels of the PNG (points of the SVG)
};

// Draws `plot` into `png` and, if `svg` is given, into that SVG file.
void write_plot(const Plot& plot, const std::filesystem::path& png, const std::filesystem::path* svg = nullptr);

// Bars of width `bar_width` centred on first, first + 1, ...: counts[k] at x = first + k
// (e.g. arch_size_histogram() with first = 0; empty bins are left out).
Bar_series bars_from_counts(const std::vector<std::size_t>& counts, std::string label, std::size_t first = 0,
                            double bar_width = 0.8);

// A bar chart of one or more distributions (a Plot with only bars).
void write_histogram(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Bar_series>& bars, const std::filesystem::path& png,
                     const std::filesystem::path* svg = nullptr, bool logy = false);

// Disks filled by a value each (e.g. local_phi): the viridis map from `lo` (dark
// violet) to `hi` (yellow), values outside clamped, NaN in the plain fill; a colour
// bar titled `label` under the picture.
struct Snapshot_colouring {
  std::vector<double> values;  // one per disk, by id
  double lo = 0, hi = 1;
  std::string label;
};

// The k-th colour of the palette that series take by default (k modulo its size), to give
// related series of one figure the same colour.
Rgb palette_color(std::size_t k);

// The viridis colour of t in [0, 1] (clamped), as the viewer's scale.
Rgb viridis(double t);

struct Snapshot_options {
  std::string title;
  std::optional<Snapshot_colouring> colour_by;
  int max_width = 1000, max_height = 1400;  // the picture fits in this box, aspect ratio kept
  bool contacts = true;                     // thin blue lines to recorded disk supports
  bool arches = true;                       // thick red lines between mutually stable disks
};

// A packing: disks (light fill, thin outline), contacts, arches (analysis/arches.h),
// walls, base and the aperture gap.
void write_snapshot(const Packing& packing, const std::filesystem::path& png, const std::filesystem::path* svg,
                    const Snapshot_options& options);
inline void write_snapshot(const Packing& packing, const std::filesystem::path& png, const std::filesystem::path* svg,
                           const std::string& title) {
  Snapshot_options options;
  options.title = title;
  write_snapshot(packing, png, svg, options);
}

// Nice tick values covering [lo, hi] (about `target` of them), exposed for tests.
std::vector<double> linear_ticks(double lo, double hi, int target);

}  // namespace silo::plot

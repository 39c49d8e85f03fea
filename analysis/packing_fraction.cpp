#include "analysis/packing_fraction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/disk_rectangle.h"

namespace silo {

double packing_fraction_in(const Packing& p, const Window& w) {
  const double area = (w.x1 - w.x0) * (w.y1 - w.y0);
  if (!(area > 0)) return 0.0;
  double covered = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i], y = p.y[i], r = p.r[i];
    if (x + r <= w.x0 || x - r >= w.x1 || y + r <= w.y0 || y - r >= w.y1) continue;
    covered += geo::disk_rectangle_area(x, y, r, w.x0, w.x1, w.y0, w.y1);
  }
  return covered / area;
}

std::vector<double> column_tops(const Packing& p) {
  const double W = p.container.width;
  const int cols = std::max(1, static_cast<int>(std::floor(W)));
  std::vector<double> top(static_cast<std::size_t>(cols), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int c = std::clamp(static_cast<int>(p.x[i] / W * cols), 0, cols - 1);
    top[static_cast<std::size_t>(c)] = std::max(top[static_cast<std::size_t>(c)], p.y[i] + p.r[i]);
  }
  return top;
}

double bed_height(const Packing& p) {
  const std::vector<double> top = column_tops(p);
  double s = 0;
  for (double t : top) s += t;
  return s / static_cast<double>(top.size());
}

Window bulk_window(const Packing& p, double margin) {
  const double W = p.container.width;
  // Free surface: the lowest of the column tops (so the window stays below every valley).
  const std::vector<double> top = column_tops(p);
  const double surface = *std::min_element(top.begin(), top.end());
  Window w{margin, W - margin, margin, surface - margin};
  if (p.container.periodic) {
    w.x0 = 0;
    w.x1 = W;
  }
  return w;
}

double bulk_packing_fraction(const Packing& p, double margin) {
  const Window w = bulk_window(p, margin);
  if (w.x1 <= w.x0 || w.y1 <= w.y0) return std::numeric_limits<double>::quiet_NaN();
  return packing_fraction_in(p, w);
}

}  // namespace silo

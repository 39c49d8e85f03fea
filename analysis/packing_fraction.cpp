#include "analysis/packing_fraction.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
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

namespace {

// The tops of the columns that hold a disk, by column index in increasing order, and how
// many columns there are: memory follows the disks, not the width (a container 1e9 wide has
// 1e9 columns, nearly all empty; a dense vector of them took 8 GB).
struct Occupied_tops {
  std::int64_t columns = 1;
  std::vector<std::pair<std::int64_t, double>> tops;  // (column, top), columns distinct, increasing
};

Occupied_tops occupied_column_tops(const Packing& p) {
  const double W = p.container.width;
  Occupied_tops out;
  out.columns = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(W)));
  const auto cols = static_cast<double>(out.columns);
  out.tops.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    out.tops.emplace_back(std::clamp(static_cast<std::int64_t>(p.x[i] / W * cols), std::int64_t{0}, out.columns - 1),
                          p.y[i] + p.r[i]);
  std::sort(out.tops.begin(), out.tops.end());
  std::size_t kept = 0;  // per column the highest top (the last after sorting)
  for (std::size_t k = 0; k < out.tops.size(); ++k) {
    if (kept > 0 && out.tops[kept - 1].first == out.tops[k].first)
      out.tops[kept - 1].second = out.tops[k].second;
    else
      out.tops[kept++] = out.tops[k];
  }
  out.tops.resize(kept);
  return out;
}

}  // namespace

std::vector<double> column_tops(const Packing& p) {
  const Occupied_tops o = occupied_column_tops(p);
  std::vector<double> top(static_cast<std::size_t>(o.columns), 0.0);
  for (const auto& [c, t] : o.tops) top[static_cast<std::size_t>(c)] = t;
  return top;
}

double bed_height(const Packing& p) {
  // The sum over the columns in order: the empty ones add 0 and change no bit.
  const Occupied_tops o = occupied_column_tops(p);
  double s = 0;
  for (const auto& [c, t] : o.tops) s += t;
  return s / static_cast<double>(o.columns);
}

Window bulk_window(const Packing& p, double margin) {
  const double W = p.container.width;
  // Free surface: the lowest of the column tops (so the window stays below every valley;
  // 0 when some column is empty).
  const Occupied_tops o = occupied_column_tops(p);
  double surface = o.tops.size() < static_cast<std::size_t>(o.columns) ? 0.0 : o.tops.front().second;
  for (const auto& [c, t] : o.tops) surface = std::min(surface, t);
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

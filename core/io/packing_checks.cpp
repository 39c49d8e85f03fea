// Wall, base and overlap checks on a uniform hashed cell grid.
#include "core/io/packing_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/io/packing_io.h"

namespace silo::io {

namespace {

// Cell index of a coordinate, clamped so that absurd but finite coordinates
// cannot overflow; clamping only merges far-away cells, which adds candidate
// pairs but never loses one.
std::int64_t cell_of(double coordinate, double cell_size) {
  constexpr double limit = 1e15;
  return static_cast<std::int64_t>(std::clamp(std::floor(coordinate / cell_size), -limit, limit));
}

std::uint64_t cell_key(std::int64_t cx, std::int64_t cy) {
  // Mix the two indices; collisions only add candidates.
  return static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(cy);
}

// Amounts in messages: a few significant digits say enough.
std::string amount(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

void require_well_formed(const Packing& p, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  const Container& box = p.container;
  if (!std::isfinite(box.width) || !(box.width > 0))
    fail("width " + format_double(box.width) + " is not a positive number");
  if (!std::isfinite(box.aperture) || !(box.aperture >= 0) || !(box.aperture < box.width))
    fail("aperture " + format_double(box.aperture) + " must be a number >= 0 and smaller than the width " +
         format_double(box.width));
  const std::size_t n = p.size();
  if (p.y.size() != n || p.r.size() != n || p.s1.size() != n || p.s2.size() != n)
    fail("x, y, r, s1 and s2 have different lengths");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string disk = "disk " + std::to_string(i);
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]))
      fail(disk + " has a center (" + format_double(p.x[i]) + ", " + format_double(p.y[i]) + ") that is not finite");
    if (!std::isfinite(p.r[i]) || !(p.r[i] > 0)) fail(disk + " has radius " + format_double(p.r[i]) + " (must be > 0)");
    for (const Support s : {p.s1[i], p.s2[i]}) {
      if (s < support_right || s >= static_cast<long long>(n))
        fail(disk + " has support " + std::to_string(s) + ", which is neither a disk id nor a support code");
      if (s == static_cast<Support>(i)) fail(disk + " names itself as support");
    }
    if (p.s1[i] == support_none && p.s2[i] != support_none) fail(disk + " has s2 without s1");
    if (p.s1[i] != support_none && p.s1[i] == p.s2[i]) fail(disk + " has s1 and s2 the same support");
  }
}

void require_inside_and_disjoint(const Packing& p, const std::string& source, double tolerance) {
  const Container& box = p.container;
  const std::size_t n = p.size();
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  auto disk = [](std::size_t i) { return "disk " + std::to_string(i); };

  if (!(box.width <= max_coordinate))
    fail("width " + amount(box.width) + " exceeds " + amount(max_coordinate) + " diameters");
  double max_radius = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.r[i]) || !(p.r[i] > 0))
      fail(disk(i) + " has a non-finite position or a radius <= 0");
    if (std::abs(p.x[i]) > max_coordinate || std::abs(p.y[i]) > max_coordinate || p.r[i] > max_coordinate)
      fail(disk(i) + " at (" + amount(p.x[i]) + ", " + amount(p.y[i]) + ") radius " + amount(p.r[i]) + " lies beyond " +
           amount(max_coordinate) + " diameters (no geometry is resolved there)");
    max_radius = std::max(max_radius, p.r[i]);
    if (p.y[i] - p.r[i] < -tolerance)
      fail(disk(i) + " crosses the base by " + amount(p.r[i] - p.y[i]) + " (tolerance " + amount(tolerance) + ")");
    if (box.periodic) {
      if (2 * p.r[i] > box.width + tolerance)
        fail(disk(i) + " (diameter " + amount(2 * p.r[i]) + ") overlaps its own periodic image (width " +
             amount(box.width) + ")");
      continue;
    }
    if (p.x[i] - p.r[i] < -tolerance)
      fail(disk(i) + " crosses the left wall by " + amount(p.r[i] - p.x[i]) + " (tolerance " + amount(tolerance) + ")");
    if (p.x[i] + p.r[i] > box.width + tolerance)
      fail(disk(i) + " crosses the right wall by " + amount(p.x[i] + p.r[i] - box.width) + " (tolerance " +
           amount(tolerance) + ")");
  }
  if (n < 2) return;

  // Two disks can only overlap if their centers are closer than 2 * max_radius,
  // so with cells that large only the 3 x 3 neighbourhood matters. In a periodic
  // box the x cells tile the width exactly and wrap.
  const double cell = 2 * max_radius;
  std::int64_t columns = 0;
  double cell_x = cell;
  if (box.periodic) {
    columns = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::min(box.width / cell, 1e6)));
    cell_x = box.width / static_cast<double>(columns);
  }
  auto wrapped_x = [&](std::size_t i) {
    return box.periodic ? p.x[i] - box.width * std::floor(p.x[i] / box.width) : p.x[i];
  };
  auto column_of = [&](std::size_t i) {
    const std::int64_t c = cell_of(wrapped_x(i), cell_x);
    return box.periodic ? std::clamp<std::int64_t>(c, 0, columns - 1) : c;
  };

  // The pair test, in the order of the search: i, then its 3 x 3 cells, then j by index
  // (the first overlapping pair in that order is the one named). hypot only for pairs
  // whose squared distance may be below the reach (a margin of 1e-9 of the radii far
  // exceeds the rounding of either), so the verdict is hypot's.
  auto test_pair = [&](std::size_t i, std::size_t j) {
    const double ddx = p.x[i] - box.nearest_image_x(p.x[j], p.x[i]);
    const double ddy = p.y[i] - p.y[j];
    const double reach = p.r[i] + p.r[j] - tolerance;
    if (!(reach > 0)) return;
    const double margin = reach + 1e-9 * (p.r[i] + p.r[j]);
    if (ddx * ddx + ddy * ddy > margin * margin) return;
    const double distance = std::hypot(ddx, ddy);
    const double overlap = p.r[i] + p.r[j] - distance;
    if (overlap > tolerance)
      fail("disks " + std::to_string(i) + " and " + std::to_string(j) + " overlap by " + amount(overlap) +
           " (tolerance " + amount(tolerance) + ")");
  };

  if (!box.periodic) {
    // A dense grid over the occupied cells when it is small (a packing: a few disks per
    // cell), the cells' disks in index order; the same cells and order as the hashed grid.
    std::int64_t x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t cx = cell_of(p.x[i], cell), cy = cell_of(p.y[i], cell);
      if (i == 0 || cx < x_lo) x_lo = cx;
      if (i == 0 || cx > x_hi) x_hi = cx;
      if (i == 0 || cy < y_lo) y_lo = cy;
      if (i == 0 || cy > y_hi) y_hi = cy;
    }
    const std::int64_t nx = x_hi - x_lo + 1, ny = y_hi - y_lo + 1;
    const auto limit = static_cast<std::int64_t>(4 * n + 64);
    if (nx <= limit && ny <= limit && nx * ny <= limit) {
      std::vector<std::uint32_t> start(static_cast<std::size_t>(nx * ny) + 1, 0);
      std::vector<std::uint32_t> cell_index(n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t c = (cell_of(p.y[i], cell) - y_lo) * nx + (cell_of(p.x[i], cell) - x_lo);
        cell_index[i] = static_cast<std::uint32_t>(c);
        ++start[static_cast<std::size_t>(c) + 1];
      }
      for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
      std::vector<std::uint32_t> members(n);
      {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) members[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t cx = cell_of(p.x[i], cell) - x_lo, cy = cell_of(p.y[i], cell) - y_lo;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          if (cx + dx < 0 || cx + dx >= nx) continue;
          for (std::int64_t dy = -1; dy <= 1; ++dy) {
            if (cy + dy < 0 || cy + dy >= ny) continue;
            const auto c = static_cast<std::size_t>((cy + dy) * nx + cx + dx);
            for (std::uint32_t m = start[c]; m < start[c + 1]; ++m)
              if (members[m] > i) test_pair(i, members[m]);
          }
        }
      }
      return;
    }
  }

  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  cells.reserve(n);
  for (std::size_t i = 0; i < n; ++i) cells[cell_key(column_of(i), cell_of(p.y[i], cell))].push_back(i);

  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t cx = column_of(i), cy = cell_of(p.y[i], cell);
    const std::int64_t dx_range = box.periodic ? std::min<std::int64_t>(1, columns / 2) : 1;
    for (std::int64_t dx = -dx_range; dx <= dx_range; ++dx) {
      // With one or two columns, -1 and +1 name the same column: visit it once.
      if (box.periodic && columns == 2 && dx == 1) continue;
      const std::int64_t nx = box.periodic ? ((cx + dx) % columns + columns) % columns : cx + dx;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find(cell_key(nx, cy + dy));
        if (it == cells.end()) continue;
        for (const std::size_t j : it->second)
          if (j > i) test_pair(i, j);
      }
    }
  }
}

Packing read_admissible_packing(const std::filesystem::path& path) {
  Packing p = read_packing(path);
  require_inside_and_disjoint(p, path.string(), strict_tolerance);
  return p;
}

Packing read_analysable_packing(const std::filesystem::path& path) {
  Packing p = read_packing(path);
  require_inside_and_disjoint(p, path.string(), analysis_tolerance);
  return p;
}

}  // namespace silo::io

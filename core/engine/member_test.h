// The lock-step group's entry test at the start of a run (Engine::setup): which
// free-falling disks are clear of every other disk by more than a margin. The
// disks are put once into one flat array ordered by cell (no grid of per-cell
// vectors), queried, and dropped before the run moves anything, so the run's
// peak memory holds no third grid (docs/performance.md, "Large beds").
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/packing.h"
#include "geometry/cell_grid.h"

namespace silo::engine {

// Fixed points (disk centers) in one array ordered by cell, for queries of the
// points within a radius. The cells, the block of cells a query scans and the
// test of each point are geo::Cell_grid's (geo::cells; block_of and scan_block
// do the same), so a query reports the same pairs
// (id, image shift) as Cell_grid::for_each_within over the same points and
// cell size, in another order. (Cell_grid scans every point instead when a
// block has more cells than points + 16; a block of the member test has at
// most 4 x 4 cells, the radius r_i + r_max + margin being at most the cell
// side 2 r_max + margin, so that never happens here.) The cells' starts are a
// dense array when the rows up to the highest point hold at most 4n + 1024
// cells, else the rows are found by binary search.
class Packed_cells {
 public:
  Packed_cells(const Packing& p, double cell_size) : width_(p.container.width), periodic_(p.container.periodic) {
    geo::cells::layout(width_, periodic_, cell_size, cols_, cell_);
    inv_cell_ = 1.0 / cell_;
    const std::size_t n = p.size();
    std::vector<Key> key(n);
    std::int64_t rows = 0;
    for (std::size_t i = 0; i < n; ++i) {
      key[i] = {row_of(p.y[i]), geo::cells::col_of(p.x[i], inv_cell_, cols_, periodic_)};
      rows = std::max(rows, key[i].row + 1);
    }
    e_.resize(n);
    if (rows <= static_cast<std::int64_t>(4 * n + 1024) / cols_) {  // counting sort by cell
      rows_ = rows;
      start_.assign(static_cast<std::size_t>(rows * cols_ + 1), 0);
      for (const Key& k : key) ++start_[static_cast<std::size_t>(k.row * cols_ + k.col + 1)];
      for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
      std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        e_[fill[static_cast<std::size_t>(key[i].row * cols_ + key[i].col)]++] = {key[i], p.x[i], p.y[i], static_cast<int>(i)};
    } else {
      for (std::size_t i = 0; i < n; ++i) e_[i] = {key[i], p.x[i], p.y[i], static_cast<int>(i)};
      std::sort(e_.begin(), e_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
    }
  }

  // Calls f(id, shift) for every point (image) within radius of (px, py).
  template <class F>
  void for_each_within(double px, double py, double radius, F&& f) const {
    const double r2 = radius * radius;
    const std::int64_t row_lo = row_of(py - radius), row_hi = row_of(py + radius);
    std::int64_t col_lo = col_index(px - radius), col_hi = col_index(px + radius);
    if (!periodic_) {
      col_lo = std::max<std::int64_t>(col_lo, 0);
      col_hi = std::min<std::int64_t>(col_hi, cols_ - 1);
    }
    // Unrolled column u is column u - k cols of image k (shift k W), k = floor(u / cols).
    const std::int64_t k_lo = periodic_ ? floor_div(col_lo, cols_) : 0, k_hi = periodic_ ? floor_div(col_hi, cols_) : 0;
    for (std::int64_t row = row_lo; row <= row_hi; ++row)
      for (std::int64_t k = k_lo; k <= k_hi; ++k) {
        const std::int64_t a = std::max<std::int64_t>(col_lo - k * cols_, 0);
        const std::int64_t b = std::min<std::int64_t>(col_hi - k * cols_, cols_ - 1);
        const double shift = static_cast<double>(k) * width_;
        const Entry *it, *end;
        if (!start_.empty()) {
          if (row >= rows_) break;
          it = e_.data() + start_[static_cast<std::size_t>(row * cols_ + a)];
          end = e_.data() + start_[static_cast<std::size_t>(row * cols_ + b + 1)];
        } else {
          it = e_.data() + (std::lower_bound(e_.begin(), e_.end(), Key{row, a},
                                             [](const Entry& e, const Key& q) { return e.key < q; }) -
                            e_.begin());
          end = e_.data() + e_.size();
        }
        for (; it != end && it->key.row == row && it->key.col <= b; ++it) {
          const double dx = it->x + shift - px, dy = it->y - py;
          if (dx * dx + dy * dy <= r2) f(it->id, shift);
        }
      }
  }

 private:
  struct Key {
    std::int64_t row, col;
    bool operator<(const Key& o) const { return row < o.row || (row == o.row && col < o.col); }
  };
  struct Entry {
    Key key;
    double x, y;
    int id;
  };
  static std::int64_t floor_div(std::int64_t a, std::int64_t b) { return geo::cells::floor_div(a, b); }
  std::int64_t row_of(double y) const { return geo::cells::row_of(y, inv_cell_); }
  std::int64_t col_index(double x) const { return geo::cells::col_index(x, inv_cell_); }

  double width_;
  bool periodic_;
  std::int64_t cols_ = 1, rows_ = 0;
  double cell_ = 1, inv_cell_ = 1;
  std::vector<Entry> e_;
  std::vector<std::size_t> start_;  // dense: the first entry of each cell (row-major), and the end
};

}  // namespace silo::engine

// The neighbour index of the Monte Carlo moves of a tap (core/tapping.h).
//
// An accepted move never ends closer to another disk than contact, so two
// centers are never closer than the smallest contact distance 2 r_min (up to
// the rounding of pairs that started closer). Cells whose diagonal is below
// that, with a margin far above rounding, therefore hold at most one center
// each ("exclusive cells"): a query reads a fixed block of cells, one slot per
// cell with the center and radius stored in it, with no list to walk. The
// overlap test of every disk found is the same expression as with any other
// index, and the block covers every disk the test can find overlapping, so the
// decisions are the same as the Cell_grid's.
//
// Where exclusive cells cannot be used, the index is the Cell_grid over the
// centers (Kind::cell_grid): two centers in one cell at the start (an input
// whose pairs overlap by more than the margin), a block of more than
// max_block_side cells per side (radii too unequal), or more cells than a
// budget proportional to the disks (a packing spread very high; also when a
// move would need such a row: the index then turns into a Cell_grid).
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/packing.h"
#include "geometry/cell_grid.h"

namespace silo {

class Mc_index {
 public:
  enum class Kind { exclusive_cells, cell_grid };

  // An index over the packing's centers: exclusive cells where they can be
  // used (unless `kind` asks for the Cell_grid), else the Cell_grid.
  explicit Mc_index(const Packing& packing, Kind kind = Kind::exclusive_cells);

  Kind kind() const { return grid_ ? Kind::cell_grid : Kind::exclusive_cells; }
  double r_max() const { return r_max_; }

  // True if the disk of radius r centered at (x, y), which is disk i moved,
  // is closer than contact (center distance < r + r_k, as computed by
  // ((x_k + shift) - x)^2 + (y_k - y)^2 < (r + r_k)^2) to some disk k != i
  // (periodic: to some image of it).
  bool overlaps(const Packing& packing, std::size_t i, double x, double y, double r) {
    if (grid_) return overlaps_in_grid(packing, i, x, y, r);
    // i's own cell reads as empty meanwhile (a NaN center is never closer than contact).
    double& own_x = cell_x_[static_cast<std::size_t>(where_[i])];
    const double x_i = own_x;
    own_x = empty_x;
    const bool hit = periodic_ ? overlaps_in_periodic_cells(x, y, r) : overlaps_in_cells(x, y, r);
    own_x = x_i;
    return hit;
  }
  // Disk i has moved to (packing.x[i], packing.y[i]), a position that overlaps
  // no other disk (overlaps() was false).
  void move(const Packing& packing, std::size_t i);

 private:
  static constexpr double empty_x = std::numeric_limits<double>::quiet_NaN();
  static constexpr std::int64_t max_block_side = 6;

  bool overlaps_in_grid(const Packing& packing, std::size_t i, double x, double y, double r) const {
    return grid_->any_within({x, y}, r + r_max_, [&](int id, double shift) {
      const auto k = static_cast<std::size_t>(id);
      if (k == i) return false;
      const double ex = packing.x[k] + shift - x;
      const double ey = packing.y[k] - y;
      const double contact = r + packing.r[k];
      return ex * ex + ey * ey < contact * contact;
    });
  }
  // Every cell of the block is tested without a branch: an empty cell's center
  // is NaN, so its test is false (the occupancy of a cell is too random for a
  // branch on it to be predicted). Two cells at a time (SSE2): a row's cells
  // col_lo..col_hi and, if their number is odd, col_hi + 1 (a cell of the row
  // or its empty padding cell; a cell beyond the block has no disk closer than
  // contact, so the answer is the same).
  bool overlaps_in_cells(double x, double y, double r) const {
    const double reach = (r + r_max_) * (1 + 1e-9) + 1e-9;  // rounding of the block's bounds
    const std::int64_t row_lo = row_of(y - reach), row_hi = std::min(row_of(y + reach), rows_ - 1);
    const std::int64_t col_lo = std::max<std::int64_t>(col_of(x - reach), 0);
    const std::int64_t col_hi = std::min<std::int64_t>(col_of(x + reach), cols_ - 1);
#if defined(__SSE2__)
    const __m128d vx = _mm_set1_pd(x), vy = _mm_set1_pd(y), vr = _mm_set1_pd(r);
    for (std::int64_t row = row_lo; row <= row_hi; ++row) {
      const auto base = static_cast<std::size_t>(row * stride_);
      const double* cx = &cell_x_[base];
      const double* cy = &cell_y_[base];
      const double* cr = &cell_r_[base];
      __m128d hit = _mm_setzero_pd();
      for (std::int64_t col = col_lo; col <= col_hi; col += 2) {
        const __m128d ex = _mm_sub_pd(_mm_loadu_pd(cx + col), vx);
        const __m128d ey = _mm_sub_pd(_mm_loadu_pd(cy + col), vy);
        const __m128d contact = _mm_add_pd(vr, _mm_loadu_pd(cr + col));
        const __m128d d2 = _mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey));
        hit = _mm_or_pd(hit, _mm_cmplt_pd(d2, _mm_mul_pd(contact, contact)));
      }
      if (_mm_movemask_pd(hit) != 0) return true;
    }
    return false;
#else
    for (std::int64_t row = row_lo; row <= row_hi; ++row) {
      const auto base = static_cast<std::size_t>(row * stride_);
      bool hit = false;
      for (std::int64_t col = col_lo; col <= col_hi; ++col) hit |= hits(base + static_cast<std::size_t>(col), x, y, r, 0.0);
      if (hit) return true;
    }
    return false;
#endif
  }
  // (Without the image's shift, as ((x_k + 0) - x)^2: they differ only in the sign of a zero.)
  bool hits(std::size_t c, double x, double y, double r, double shift) const {
    const double ex = (cell_x_[c] + shift) - x;
    const double ey = cell_y_[c] - y;
    const double contact = r + cell_r_[c];
    return ex * ex + ey * ey < contact * contact;
  }
  // Periodic: column col is cell col - k cols_ of image k (shift k W).
  bool overlaps_in_periodic_cells(double x, double y, double r) const {
    const double reach = (r + r_max_) * (1 + 1e-9) + 1e-9;  // rounding of the block's bounds
    const std::int64_t row_lo = row_of(y - reach), row_hi = std::min(row_of(y + reach), rows_ - 1);
    const std::int64_t col_lo = col_of(x - reach), col_hi = col_of(x + reach);
    const std::int64_t k_lo = col_lo >= 0 ? col_lo / cols_ : -((cols_ - 1 - col_lo) / cols_);
    for (std::int64_t row = row_lo; row <= row_hi; ++row) {
      const auto base = static_cast<std::size_t>(row * stride_);
      std::int64_t k = k_lo, c = col_lo - k_lo * cols_;
      double shift = static_cast<double>(k) * width_;
      bool hit = false;
      for (std::int64_t col = col_lo; col <= col_hi; ++col) {
        hit |= hits(base + static_cast<std::size_t>(c), x, y, r, shift);
        if (++c == cols_) {
          c = 0;
          shift = static_cast<double>(++k) * width_;
        }
      }
      if (hit) return true;
    }
    return false;
  }
  // floor(y / cell), clamped to [0, 4e18] (NaN: 0); callers clamp to the rows.
  std::int64_t row_of(double y) const {
    const double v = y * inv_cell_;
    if (!(v >= 1)) return 0;
    return v < 4e18 ? static_cast<std::int64_t>(v) : std::int64_t{4000000000000000000};
  }
  // floor(x / cell), not wrapped or clamped (the block's columns; |x| is bounded).
  std::int64_t col_of(double x) const {
    const double v = x * inv_cell_;
    const auto t = static_cast<std::int64_t>(v);  // toward zero
    return static_cast<double>(t) <= v ? t : t - 1;
  }
  // The cell of a center inside the container.
  std::int64_t cell_of(double x, double y) const {
    const std::int64_t col = std::clamp<std::int64_t>(col_of(x), 0, cols_ - 1);
    return row_of(y) * stride_ + col;
  }
  void resize_cells(std::int64_t rows);
  void clear_cell(std::size_t c) {
    cell_x_[c] = empty_x;
    cell_y_[c] = 0;
    cell_r_[c] = 0;
    cell_id_[c] = -1;
  }
  bool try_cells(const Packing& packing, double r_min, double y_max);
  void use_grid(const Packing& packing);
  [[gnu::noinline]] void relocate(const Packing& packing, std::size_t i, std::int64_t cell);

  double width_ = 0, r_max_ = 0, cell_ = 1, inv_cell_ = 1;
  bool periodic_ = false;
  std::int64_t cols_ = 1, rows_ = 0, max_cells_ = 0;
  std::int64_t stride_ = 2;  // cells per row: cols_ and an empty padding cell
  // Per cell (row * stride_ + col): the center and radius of its disk, or
  // x = NaN, y = r = 0 and id -1 if empty.
  std::vector<double> cell_x_, cell_y_, cell_r_;
  std::vector<int> cell_id_;
  std::vector<std::int64_t> where_;  // per disk: its cell
  std::unique_ptr<geo::Cell_grid> grid_;
};

}  // namespace silo

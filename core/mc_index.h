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
//
// Internal to core/ (tapping.cpp, unclog.cpp), the tests and the benchmarks: not
// installed. The Monte Carlo moves over it are declared here too.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "core/packing.h"
#include "core/random.h"
#include "core/walls.h"
#include "geometry/cell_grid.h"

namespace silo {

class Mc_index {
 public:
  enum class Kind { exclusive_cells, cell_grid };

  // An index over the packing's centers: exclusive cells where they can be
  // used (unless `kind` asks for the Cell_grid), else the Cell_grid.
  explicit Mc_index(const Packing& packing, Kind kind = Kind::exclusive_cells);

  Kind kind() const { return grid_ ? Kind::cell_grid : Kind::exclusive_cells; }
  // The 4 x 4 blocks of equal disks tested a row (four cells) at a time with
  // AVX where the CPU has it (the default, used by monte_carlo_sweep), else two
  // cells at a time (SSE2): the same expression per cell, the same answers.
  bool wide() const { return wide_; }
  void set_wide(bool wide) { wide_ = wide && cpu_has_wide(); }
  static bool cpu_has_wide();
  double r_max() const { return r_max_; }

  // True if the disk of radius r centered at (x, y), which is disk i moved,
  // is closer than contact (center distance < r + r_k, as computed by
  // ((x_k + shift) - x)^2 + (y_k - y)^2 < (r + r_k)^2) to some disk k != i
  // (periodic: to some image of it). (The queries are defined in core/tapping.cpp.)
  bool overlaps(const Packing& packing, std::size_t i, double x, double y, double r);
  // The same, in code compiled for AVX (only where cpu_has_wide()).
  bool overlaps_wide(const Packing& packing, std::size_t i, double x, double y, double r);
  // Disk i has moved to (packing.x[i], packing.y[i]), a position that overlaps
  // no other disk (overlaps() was false).
  void move(const Packing& packing, std::size_t i);

 private:
  static constexpr double empty_x = std::numeric_limits<double>::quiet_NaN();
  static constexpr std::int64_t max_block_side = 6;

  template <bool (Mc_index::*Block4)(double, double, double) const>
  bool overlaps_with(const Packing& packing, std::size_t i, double x, double y, double r);
  bool overlaps_in_grid(const Packing& packing, std::size_t i, double x, double y, double r) const;
  // Every cell of the block is tested without a branch: an empty cell's center
  // is NaN, so its test is false (the occupancy of a cell is too random for a
  // branch on it to be predicted). Two cells at a time (SSE2): a row's cells
  // col_lo..col_hi and, if their number is odd, col_hi + 1 (a cell of the row
  // or its empty padding cell; a cell beyond the block has no disk closer than
  // contact, so the answer is the same).
  bool overlaps_in_cells(double x, double y, double r) const;
  // A block of at most 4 x 4 cells (block4_: equal or nearly equal radii), tested
  // as the fixed block of rows row_lo..row_lo + 3 and columns col_lo..col_lo + 3
  // from its lowest cell (clamped into the container's cells): no bounds at the
  // top and right, no loop control. Its other cells are cells of the grid beyond
  // the block, which hold no disk closer than contact, or empty padding (three
  // cells at the end of every row, three rows at the top), so the answer is the
  // same.
  std::size_t block4_base(double x, double y, double r) const;
  bool overlaps_in_block4(double x, double y, double r) const;
  bool overlaps_in_block4_wide(double x, double y, double r) const;
  // (Without the image's shift, as ((x_k + 0) - x)^2: they differ only in the sign of a zero.)
  bool hits(std::size_t c, double x, double y, double r, double shift) const;
  // Periodic: column col is cell col - k cols_ of image k (shift k W).
  bool overlaps_in_periodic_cells(double x, double y, double r) const;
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
  bool wide_ = cpu_has_wide();
  bool block4_ = false;  // every query's block spans at most 4 cells per side (overlaps_in_block4)
  std::int64_t cols_ = 1, rows_ = 0, max_cells_ = 0;
  // Cells per row: cols_ and three empty padding cells; rows_ rows and three
  // empty padding rows above them.
  std::int64_t stride_ = 4;
  // Per cell (row * stride_ + col): the center and radius of its disk, or
  // x = NaN, y = r = 0 and id -1 if empty.
  std::vector<double> cell_x_, cell_y_, cell_r_;
  std::vector<int> cell_id_;
  std::vector<std::int64_t> where_;  // per disk: its cell
  std::unique_ptr<geo::Cell_grid> grid_;
};

// Moves disk i by (dx, dy) if the new position overlaps no other disk, wall or
// base (the guarantees of core/tapping.h); updates the packing and the index (built
// over the packing, core/mc_index.h) and returns true, or leaves both unchanged
// and returns false.
bool try_displacement(Packing& packing, Mc_index& index, std::size_t i, double dx, double dy);

// The container beyond the box for a Monte Carlo move (docs/model.md, "Tapping a
// hopper or obstacles"): the closed container is the convex polygon of the base,
// the side walls and the hopper walls, so a disk is inside when its center is at
// least r from each of their lines; and it must not overlap an obstacle (center
// distance >= r + radius, as between disks). Obstacles never move.
struct Mc_walls {
  Slopes slopes;
  std::vector<Obstacle> obstacles;
  explicit Mc_walls(const Container& container) : slopes(slopes_of(container)), obstacles(container.obstacles) {}
  bool clear_of_obstacles(double x, double y, double r) const {
    for (const Obstacle& o : obstacles) {
      const double ex = o.x - x, ey = o.y - y, contact = r + o.radius;
      if (ex * ex + ey * ey < contact * contact) return false;
    }
    return true;
  }
  // Clear of the hopper walls and the obstacles (the base and side walls are tested by the move).
  bool clear(double x, double y, double r) const {
    if (slopes.on)
      for (const Slope& w : slopes.wall)
        if (w.gap(x, y) < r) return false;
    return clear_of_obstacles(x, y, r);
  }
};

// try_displacement, and the new position also clear of `walls` (a separate
// instantiation of the move: the box's own has no test of walls).
bool try_displacement(Packing& packing, Mc_index& index, const Mc_walls& walls, std::size_t i, double dx, double dy);

// One Monte Carlo sweep: every disk tried once, in an order shuffled with the
// Rng (Fisher-Yates), each with a displacement of length uniform in
// (0, max_step) and uniformly random direction. Returns the accepted moves.
std::int64_t monte_carlo_sweep(Packing& packing, Mc_index& index, double max_step, Rng& rng);
// The same sweep whose moves also stay clear of `walls` (a hopper, obstacles).
std::int64_t monte_carlo_sweep(Packing& packing, Mc_index& index, const Mc_walls& walls, double max_step, Rng& rng);

}  // namespace silo

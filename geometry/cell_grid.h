// A uniform cell grid over moving points (disk centers), concrete and inline so
// that hot loops (the deposition engine, the Monte Carlo moves) query it without
// a virtual call or a result vector. Grid_index (spatial_index.h) wraps it for
// the generic interface.
//
// Guarantees:
//  - A query reports every stored point within the radius (each periodic image
//    within reach once, with the x-shift of that image), in no particular order.
//  - Memory follows the number of points, not the area they spread over: rows
//    are stored densely only up to a budget proportional to the capacity; cells
//    beyond it (a very wide container, a disk 1e13 above the others) go to a
//    hash map. Cell indices are clamped, so absurd but finite coordinates only
//    merge far-away cells (more candidates, never a lost one).
//  - A query whose range covers more cells than there are points scans the
//    points instead, so a huge radius costs O(points), not O(area).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "geometry/predicates.h"

namespace silo::geo {

// The cell arithmetic of Cell_grid, shared with the structures that must find
// the same cells (engine::Packed_cells).
namespace cells {
constexpr std::int64_t max_cols = std::int64_t{1} << 24;
constexpr double max_row = 4e18;
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
// The columns and the cell side of square cells of side >= cell_size (periodic:
// a whole number of cells over the width).
inline void layout(double width, bool periodic, double cell_size, std::int64_t& cols, double& cell) {
  const double c = periodic ? std::floor(width / cell_size) : std::ceil(width / cell_size);
  cols = static_cast<std::int64_t>(std::clamp(c, 1.0, static_cast<double>(max_cols)));
  cell = periodic ? width / static_cast<double>(cols) : std::max(cell_size, width / static_cast<double>(cols));
}
// floor(y / cell), clamped to [0, max_row] (NaN: 0).
inline std::int64_t row_of(double y, double inv_cell) {
  const double v = y * inv_cell;
  if (!(v >= 1)) return 0;
  return v < max_row ? static_cast<std::int64_t>(v) : static_cast<std::int64_t>(max_row);
}
// floor(x / cell), clamped; not wrapped (periodic queries wrap per column).
inline std::int64_t col_index(double x, double inv_cell) {
  constexpr double lim = static_cast<double>(max_cols) * 4;
  const double v = x * inv_cell;
  if (v >= 0) return v < lim ? static_cast<std::int64_t>(v) : static_cast<std::int64_t>(lim);
  if (!(v > -lim)) return -static_cast<std::int64_t>(lim);
  const auto t = static_cast<std::int64_t>(v);  // toward zero
  return static_cast<double>(t) == v ? t : t - 1;
}
// The column of the cell of a point at x: col_index wrapped (periodic), clamped to the grid.
inline std::int64_t col_of(double x, double inv_cell, std::int64_t cols, bool periodic) {
  std::int64_t col = col_index(x, inv_cell);
  if (periodic) col = ((col % cols) + cols) % cols;
  return std::clamp<std::int64_t>(col, 0, cols - 1);
}
}  // namespace cells

class Cell_grid {
 public:
  // Square cells of side >= cell_size (periodic: the width is a whole number of
  // cells) over x in [0, width) and y >= 0; ids are 0..capacity-1.
  Cell_grid(double width, bool periodic, double cell_size, std::size_t capacity)
      : span_(capacity),
        all_slot_(capacity, -1) {
    set_geometry(width, periodic, cell_size, capacity);
  }

  // The grid the constructor with these arguments makes, empty, keeping the
  // storage of the cells it has (for a grid built again and again: the
  // deposition engine's, once per tap). Queries after it report what a new
  // grid's would, in the same order for the same inserts and moves.
  void reset(double width, bool periodic, double cell_size, std::size_t capacity) {
    set_geometry(width, periodic, cell_size, capacity);
    // Whole dense rows only (scan_block and cell count rows as dense_.size() / cols_).
    const std::int64_t rows = std::min<std::int64_t>(static_cast<std::int64_t>(dense_.size()) / cols_, dense_rows_max_);
    dense_.resize(static_cast<std::size_t>(rows * cols_));
    for (auto& c : dense_) c.clear();
    sparse_.clear();
    span_.assign(capacity, Span{});
    sparse_where_.clear();
    all_slot_.assign(capacity, -1);
    all_.clear();
  }

  std::size_t size() const { return all_.size(); }
  bool contains(int id) const { return span_[static_cast<std::size_t>(id)].slot >= 0; }

  void insert(int id, Point p) {
    const Cell_key k = key_of(p);
    place(id, k, p);
    all_slot_[static_cast<std::size_t>(id)] = static_cast<int>(all_.size());
    all_.push_back(id);
  }
  [[gnu::always_inline]] void move(int id, Point p) {
    // Still in its dense cell (most moves): the entry is updated in place,
    // tested against the cell's bounds in units of cells (Span) instead of
    // computing the cell.
    const Span& b = span_[static_cast<std::size_t>(id)];
    const double vx = p.x * inv_cell_, vy = p.y * inv_cell_;
    if ((vx >= static_cast<double>(b.x_lo)) & (vx < static_cast<double>(b.x_hi)) &
        (vy >= static_cast<double>(b.y_lo)) & (vy < static_cast<double>(b.y_hi))) {
      dense_[static_cast<std::size_t>(b.cell)][static_cast<std::size_t>(b.slot)] = {
          p.x, p.y, id};
      return;
    }
    move_off_span(id, p);
  }
  void remove(int id) {
    unplace(id);
    span_[static_cast<std::size_t>(id)] = Span{};
    const int s = all_slot_[static_cast<std::size_t>(id)];
    const int last = all_.back();
    all_[static_cast<std::size_t>(s)] = last;
    all_slot_[static_cast<std::size_t>(last)] = s;
    all_.pop_back();
    all_slot_[static_cast<std::size_t>(id)] = -1;
  }

  // Calls f(id, shift_x) for every stored point within `radius` of p.
  template <class F>
  void for_each_within(Point p, double radius, F&& f) const {
    visit(p, radius, [&](int id, double shift, double, double) {
      f(id, shift);
      return false;
    });
  }
  // Calls f(id, shift_x) for every stored point within `radius` of p, as
  // for_each_within does, and returns how far the points it does not report
  // are: every stored point (every periodic image) not reported is at least the
  // value returned (>= radius, up to rounding) from p, up to an error of a few
  // ulps of the coordinates and the cell size. The value is the least distance
  // of the points scanned beyond the radius, and of the edges of the block of
  // cells scanned (edges where key_of clamps, row 0 and without periodicity the
  // first and last column, have nothing beyond them). A query that scans every
  // point instead of cells (scan_all) returns radius.
  template <class F>
  double for_each_within_clear(Point p, double radius, F&& f) const {
    const double r2 = radius * radius;
    const Block b = block_of(p, radius);
    const auto [row_lo, row_hi, col_lo, col_hi] = b;
    if (col_lo > col_hi || too_many_cells(b)) {
      auto g = [&](int id, double shift, double, double) {
        f(id, shift);
        return false;
      };
      scan_all(p, radius, g);
      return radius;
    }
    double out2 = inf;  // the least squared distance scanned beyond the radius
    scan_block(b, [&](const std::vector<Entry>& v, double shift) {
      for (const Entry& e : v) {
        const double dx = e.x + shift - p.x, dy = e.y - p.y;
        const double d2 = dx * dx + dy * dy;
        if (d2 <= r2)
          f(e.id, shift);
        else
          out2 = std::min(out2, d2);
      }
      return false;
    });
    // A point of a cell below row_lo has y / cell < row_lo, of a cell above
    // row_hi y / cell >= row_hi + 1, and likewise for the columns (periodic:
    // the image in unrolled column c + k cols_ of cell c is x + k W).
    double edge = static_cast<double>(row_hi + 1) * cell_ - p.y;
    if (row_lo > 0) edge = std::min(edge, p.y - static_cast<double>(row_lo) * cell_);
    if (periodic_ || col_lo > 0) edge = std::min(edge, p.x - static_cast<double>(col_lo) * cell_);
    if (periodic_ || col_hi < cols_ - 1) edge = std::min(edge, static_cast<double>(col_hi + 1) * cell_ - p.x);
    return std::max(radius, std::min(edge, std::sqrt(out2)));
  }
  // True if pred(id, shift_x) holds for some stored point within `radius` of p
  // (the points are visited as by for_each_within, up to the first that holds).
  template <class Pred>
  bool any_within(Point p, double radius, Pred&& pred) const {
    return visit(p, radius, [&](int id, double shift, double, double) { return pred(id, shift); });
  }
  // The same with pred(id, dx, dy): (dx, dy) is the point's image minus p, as
  // computed for the radius test (x + shift - p.x, y - p.y), so that a caller
  // testing the offset does not read the point's coordinates again.
  template <class Pred>
  bool any_offset_within(Point p, double radius, Pred&& pred) const {
    return visit(p, radius, [&](int id, double, double dx, double dy) { return pred(id, dx, dy); });
  }

 private:
  // The width, the columns, the cell side and the dense rows' budget (the
  // constructor's and reset's common part); nothing changes if the arguments are refused.
  void set_geometry(double width, bool periodic, double cell_size, std::size_t capacity) {
    if (!(cell_size > 0) || !(width > 0) || !std::isfinite(width) || !std::isfinite(cell_size))
      throw std::invalid_argument("grid index needs a positive finite width and cell size");
    width_ = width;
    periodic_ = periodic;
    cells::layout(width_, periodic_, cell_size, cols_, cell_);
    inv_cell_ = 1.0 / cell_;
    // (At most 2^31 - 1 cells: a dense cell's index is a Span's int32.)
    const std::size_t budget = std::min<std::size_t>(4 * capacity + 1024, std::numeric_limits<std::int32_t>::max());
    dense_rows_max_ = static_cast<std::int64_t>(budget) / cols_;
  }

  // Visits the points within radius of p until f(id, shift, dx, dy) returns
  // true ((dx, dy): the image's offset from p); returns whether it did.
  template <class F>
  bool visit(Point p, double radius, F&& f) const {
    const double r2 = radius * radius;
    const Block b = block_of(p, radius);
    if (too_many_cells(b)) return scan_all(p, radius, f);
    auto scan = [&](const std::vector<Entry>& v, double shift) {
      for (const Entry& e : v) {
        const double dx = e.x + shift - p.x, dy = e.y - p.y;
        if (dx * dx + dy * dy <= r2 && f(e.id, shift, dx, dy)) return true;
      }
      return false;
    };
    return scan_block(b, scan);
  }

  // The block of cells a query of radius around p scans: rows and columns of the
  // square's corners (columns clamped to the grid without periodicity).
  struct Block {
    std::int64_t row_lo, row_hi, col_lo, col_hi;
  };
  [[gnu::always_inline]] Block block_of(Point p, double radius) const {
    Block b{row_of(p.y - radius), row_of(p.y + radius), col_index(p.x - radius), col_index(p.x + radius)};
    if (!periodic_) {
      b.col_lo = std::max<std::int64_t>(b.col_lo, 0);
      b.col_hi = std::min<std::int64_t>(b.col_hi, cols_ - 1);
    }
    return b;
  }
  // A block with more cells than points (plus slack) is cheaper scanned point by point.
  bool too_many_cells(Block b) const {
    const double n_cells =
        static_cast<double>(b.row_hi - b.row_lo + 1) * static_cast<double>(b.col_hi - b.col_lo + 1);
    return n_cells > static_cast<double>(all_.size()) + 16;
  }
  // Calls cell(entries, shift_x) for every cell of the block of rows row_lo..row_hi
  // and columns col_lo..col_hi (unrolled across the seam when periodic) until it
  // returns true; returns whether it did.
  template <class Cell>
  bool scan_block(Block b, Cell&& cell) const {
    const auto [row_lo, row_hi, col_lo, col_hi] = b;
    const std::int64_t dense_rows = static_cast<std::int64_t>(dense_.size()) / cols_;
    // Periodic: column col is cell col - k cols_ of image k (shift k W), k = floor(col / cols_).
    const std::int64_t k_lo = periodic_ ? floor_div(col_lo, cols_) : 0;
    for (std::int64_t row = row_lo; row <= row_hi; ++row) {
      if (row < dense_rows) {
        const std::vector<Entry>* row_cells = &dense_[static_cast<std::size_t>(row * cols_)];
        if (!periodic_) {
          for (std::int64_t col = col_lo; col <= col_hi; ++col)
            if (cell(row_cells[col], 0.0)) return true;
          continue;
        }
        std::int64_t k = k_lo, c = col_lo - k_lo * cols_;
        double shift = static_cast<double>(k) * width_;
        for (std::int64_t col = col_lo; col <= col_hi; ++col) {
          if (cell(row_cells[c], shift)) return true;
          if (++c == cols_) {
            c = 0;
            shift = static_cast<double>(++k) * width_;
          }
        }
        continue;
      }
      if (sparse_.empty() || row < dense_rows_max_) continue;
      for (std::int64_t col = col_lo; col <= col_hi; ++col) {
        std::int64_t c = col;
        double shift = 0;
        if (periodic_) {
          const std::int64_t k = floor_div(col, cols_);
          c = col - k * cols_;
          shift = static_cast<double>(k) * width_;
        }
        const auto it = sparse_.find({row, c});
        if (it != sparse_.end() && cell(it->second, shift)) return true;
      }
    }
    return false;
  }

  struct Entry {
    double x, y;
    int id;
  };
  struct Cell_key {
    std::int64_t row = -1, col = -1;
  };
  // Where a point is (24 bytes per id): its cell, its slot there, and the values of x / cell
  // and y / cell (as key_of computes them) for which key_of gives that dense
  // cell: key_of truncates them, so [col, col + 1) and [row, row + 1), open to
  // -inf at row 0 (row_of gives 0 below 1) and, without periodicity, at column
  // 0 and to +inf at the last column (key_of clamps there). The bounds are
  // int32 (columns are at most 2^24, dense rows and cells below 2^31), the
  // infinite ones the int32 limits: a value beyond those (a coordinate beyond
  // 2^31 cells) fails the test and takes move_off_span, which finds the same
  // cell. A sparse cell has an empty span, cell -1 and its key in
  // sparse_where_. The test is exact (whole numbers below 2^53), so move
  // updates in place when key_of would give the same cell, and otherwise
  // move_off_span decides.
  using lim = std::numeric_limits<std::int32_t>;
  struct Span {
    std::int32_t x_lo = lim::max(), x_hi = lim::min(), y_lo = lim::max(), y_hi = lim::min();
    std::int32_t cell = -1;  // index in dense_, -1: sparse
    std::int32_t slot = -1;  // the point's place in its cell (-1: not stored)
  };
  static constexpr double inf = std::numeric_limits<double>::infinity();
  Span span_of(Cell_key k) const {
    Span b;
    if (k.row >= dense_rows_max_) return b;
    b.x_lo = !periodic_ && k.col == 0 ? lim::min() : static_cast<std::int32_t>(k.col);
    b.x_hi = !periodic_ && k.col == cols_ - 1 ? lim::max() : static_cast<std::int32_t>(k.col + 1);
    b.y_lo = k.row == 0 ? lim::min() : static_cast<std::int32_t>(k.row);
    b.y_hi = static_cast<std::int32_t>(k.row + 1);
    b.cell = static_cast<std::int32_t>(k.row * cols_ + k.col);
    return b;
  }
  // The cell of a placed point.
  Cell_key where(int id) const {
    const std::int32_t c = span_[static_cast<std::size_t>(id)].cell;
    if (c >= 0) return {c / cols_, c % cols_};
    return sparse_where_.find(id)->second;
  }
  struct Key_hash {
    std::size_t operator()(const Cell_key& k) const {
      return static_cast<std::size_t>(static_cast<std::uint64_t>(k.row) * 0x9E3779B97F4A7C15ull ^
                                      static_cast<std::uint64_t>(k.col));
    }
  };
  struct Key_equal {
    bool operator()(const Cell_key& a, const Cell_key& b) const { return a.row == b.row && a.col == b.col; }
  };
  static std::int64_t floor_div(std::int64_t a, std::int64_t b) { return cells::floor_div(a, b); }
  std::int64_t row_of(double y) const { return cells::row_of(y, inv_cell_); }
  std::int64_t col_index(double x) const { return cells::col_index(x, inv_cell_); }
  Cell_key key_of(Point p) const { return {row_of(p.y), cells::col_of(p.x, inv_cell_, cols_, periodic_)}; }

  const std::vector<Entry>* find_cell(Cell_key k) const {
    if (k.row < dense_rows_max_) {
      const std::size_t i = static_cast<std::size_t>(k.row * cols_ + k.col);
      return i < dense_.size() ? &dense_[i] : nullptr;
    }
    const auto it = sparse_.find(k);
    return it == sparse_.end() ? nullptr : &it->second;
  }
  std::vector<Entry>& cell(Cell_key k) {
    if (k.row < dense_rows_max_) {
      const std::size_t i = static_cast<std::size_t>(k.row * cols_ + k.col);
      if (i >= dense_.size()) dense_.resize(static_cast<std::size_t>((k.row + 1) * cols_));
      return dense_[i];
    }
    return sparse_[k];
  }
  // A move that the span test does not settle: the cell computed as before
  // (the span's bounds are exact, so this is a change of cell, a sparse cell
  // or a coordinate the bounds cannot order, NaN).
  [[gnu::noinline]] void move_off_span(int id, Point p) {
    const Cell_key k = key_of(p);
    const Cell_key w = where(id);
    if (k.row == w.row && k.col == w.col) {
      // (A placed point's dense cell exists: no lookup that may grow the rows.)
      const auto s = static_cast<std::size_t>(span_[static_cast<std::size_t>(id)].slot);
      if (k.row < dense_rows_max_)
        dense_[static_cast<std::size_t>(k.row * cols_ + k.col)][s] = {p.x, p.y, id};
      else
        sparse_.find(k)->second[s] = {p.x, p.y, id};
      return;
    }
    relocate(id, k, p);
  }
  // The point changes cell.
  void relocate(int id, Cell_key k, Point p) {
    unplace(id);
    place(id, k, p);
  }
  void place(int id, Cell_key k, Point p) {
    auto& v = cell(k);
    Span& b = span_[static_cast<std::size_t>(id)];
    b = span_of(k);
    b.slot = static_cast<std::int32_t>(v.size());
    if (k.row >= dense_rows_max_) sparse_where_[id] = k;
    v.push_back({p.x, p.y, id});
  }
  void unplace(int id) {
    const Cell_key k = where(id);
    auto& v = cell(k);
    const int s = span_[static_cast<std::size_t>(id)].slot;
    v[static_cast<std::size_t>(s)] = v.back();
    span_[static_cast<std::size_t>(v[static_cast<std::size_t>(s)].id)].slot = s;
    v.pop_back();
    if (k.row >= dense_rows_max_) {
      sparse_where_.erase(id);
      if (v.empty()) sparse_.erase(k);
    }
  }
  template <class F>
  bool scan_all(Point p, double radius, F& f) const {
    const double r2 = radius * radius;
    for (const int id : all_) {
      const Cell_key k = where(id);
      const Entry& e = (*find_cell(k))[static_cast<std::size_t>(span_[static_cast<std::size_t>(id)].slot)];
      if (!periodic_) {
        const double dx = e.x - p.x, dy = e.y - p.y;
        if (dx * dx + dy * dy <= r2 && f(id, 0.0, dx, dy)) return true;
        continue;
      }
      // Every image within reach: x + k W for the k near (p.x - x) / W.
      const double dy = e.y - p.y;
      if (dy * dy > r2) continue;
      const double k_lo = std::ceil((p.x - radius - e.x) / width_), k_hi = std::floor((p.x + radius - e.x) / width_);
      for (double k = k_lo; k <= k_hi; ++k) {
        const double shift = k * width_;
        const double dx = e.x + shift - p.x;
        if (dx * dx + dy * dy <= r2 && f(id, shift, dx, dy)) return true;
      }
    }
    return false;
  }

  double width_;
  bool periodic_;
  double cell_ = 1, inv_cell_ = 1;
  std::int64_t cols_ = 1, dense_rows_max_ = 0;
  std::vector<std::vector<Entry>> dense_;
  std::unordered_map<Cell_key, std::vector<Entry>, Key_hash, Key_equal> sparse_;
  std::vector<Span> span_;
  std::unordered_map<int, Cell_key> sparse_where_;  // the cells of the points in sparse cells
  std::vector<int> all_slot_, all_;
};

}  // namespace silo::geo

// Uniform cell grid backend of Spatial_index. Rows are added on demand as points
// go higher; a point stores its cell and slot so moves and removals are O(1).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/spatial_index.h"

namespace silo::geo {

namespace {

class Grid_index final : public Spatial_index {
 public:
  Grid_index(double width, bool periodic, double cell_size, std::size_t capacity)
      : width_(width), periodic_(periodic), where_(capacity, -1), slot_(capacity, -1), points_(capacity) {
    if (periodic_) {
      cols_ = std::max(1, static_cast<int>(std::floor(width / cell_size)));
      cell_ = width / cols_;
    } else {
      cell_ = cell_size;
      cols_ = std::max(1, static_cast<int>(std::ceil(width / cell_size)));
    }
    inv_cell_ = 1.0 / cell_;
  }

  void insert(int id, Point p) override {
    points_[id] = p;
    place(id, cell_of(p));
    ++count_;
  }
  void move(int id, Point p) override {
    points_[id] = p;
    const int c = cell_of(p);
    if (c != where_[id]) {
      unplace(id);
      place(id, c);
    }
  }
  void remove(int id) override {
    unplace(id);
    where_[id] = -1;
    --count_;
  }
  bool contains(int id) const override { return where_[id] >= 0; }
  std::size_t size() const override { return count_; }

  void query(Point p, double radius, int /*near_id*/, std::vector<Neighbor>& out) const override {
    const double r2 = radius * radius;
    const int rows = static_cast<int>(cells_.size()) / cols_;
    const int row_lo = std::max(0, static_cast<int>(std::floor((p.y - radius) * inv_cell_)));
    const int row_hi = std::min(rows - 1, static_cast<int>(std::floor((p.y + radius) * inv_cell_)));
    int col_lo = static_cast<int>(std::floor((p.x - radius) * inv_cell_));
    int col_hi = static_cast<int>(std::floor((p.x + radius) * inv_cell_));
    if (!periodic_) {
      col_lo = std::max(col_lo, 0);
      col_hi = std::min(col_hi, cols_ - 1);
    }
    for (int col = col_lo; col <= col_hi; ++col) {
      int c = col;
      double shift = 0;
      if (periodic_) {
        const int k = static_cast<int>(std::floor(static_cast<double>(col) / cols_));
        c = col - k * cols_;
        shift = k * width_;
      }
      for (int row = row_lo; row <= row_hi; ++row) {
        for (const int id : cells_[static_cast<std::size_t>(row) * cols_ + c]) {
          const Point q = points_[id];
          const double dx = q.x + shift - p.x, dy = q.y - p.y;
          if (dx * dx + dy * dy <= r2) out.push_back({id, shift});
        }
      }
    }
  }

 private:
  int cell_of(Point p) {
    int col = static_cast<int>(std::floor(p.x * inv_cell_));
    if (periodic_) col = ((col % cols_) + cols_) % cols_;
    col = std::clamp(col, 0, cols_ - 1);
    const int row = std::max(0, static_cast<int>(std::floor(p.y * inv_cell_)));
    const std::size_t needed = static_cast<std::size_t>(row + 1) * cols_;
    if (cells_.size() < needed) cells_.resize(needed);
    return row * cols_ + col;
  }
  void place(int id, int c) {
    where_[id] = c;
    slot_[id] = static_cast<int>(cells_[c].size());
    cells_[c].push_back(id);
  }
  void unplace(int id) {
    auto& v = cells_[where_[id]];
    const int s = slot_[id];
    const int last = v.back();
    v[s] = last;
    slot_[last] = s;
    v.pop_back();
  }

  double width_;
  bool periodic_;
  double cell_ = 1, inv_cell_ = 1;
  int cols_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<int> where_, slot_;
  std::vector<Point> points_;
  std::size_t count_ = 0;
};

}  // namespace

std::unique_ptr<Spatial_index> make_grid_index(double width, bool periodic, double cell_size, std::size_t capacity) {
  if (!(cell_size > 0) || !(width > 0)) throw std::invalid_argument("grid index needs positive width and cell size");
  return std::make_unique<Grid_index>(width, periodic, cell_size, capacity);
}

std::unique_ptr<Spatial_index> make_index(Index_kind kind, double width, bool periodic, double cell_size,
                                          std::size_t capacity) {
  if (kind == Index_kind::delaunay)
    return periodic ? make_periodic_delaunay_index(width, capacity) : make_delaunay_index(width, periodic, capacity);
  return make_grid_index(width, periodic, cell_size, capacity);
}

Index_kind parse_index_kind(const std::string& name) {
  if (name == "grid") return Index_kind::grid;
  if (name == "delaunay") return Index_kind::delaunay;
  throw std::invalid_argument("unknown index '" + name + "' (grid or delaunay)");
}

const char* to_string(Index_kind kind) { return kind == Index_kind::grid ? "grid" : "delaunay"; }

}  // namespace silo::geo

// Uniform cell grid backend of Spatial_index: the generic face of Cell_grid
// (geometry/cell_grid.h), whose memory follows the number of points.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/cell_grid.h"
#include "geometry/spatial_index.h"

namespace silo::geo {

namespace {

class Grid_index final : public Spatial_index {
 public:
  Grid_index(double width, bool periodic, double cell_size, std::size_t capacity)
      : grid_(width, periodic, cell_size, capacity) {}

  void insert(int id, Point p) override { grid_.insert(id, p); }
  void move(int id, Point p) override { grid_.move(id, p); }
  void remove(int id) override { grid_.remove(id); }
  bool contains(int id) const override { return grid_.contains(id); }
  std::size_t size() const override { return grid_.size(); }
  void query(Point p, double radius, int /*near_id*/, std::vector<Neighbor>& out) const override {
    grid_.for_each_within(p, radius, [&](int id, double shift) { out.push_back({id, shift}); });
  }

 private:
  Cell_grid grid_;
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

// The engine's view of its spatial index: the grid used directly (inline
// queries), any other backend through geo::Spatial_index.
#pragma once
#include <memory>
#include <vector>

#include "geometry/cell_grid.h"
#include "geometry/spatial_index.h"

namespace silo::engine {
// (Internal linkage: the engine's templates instantiated with these views, the
// near lists' rebuild for one, are local to the engine's file, and inline there
// as they would within one class.)
namespace {

using geo::Point;

// The engine's view of an index backend: the grid is used directly (inline
// queries); any other backend through the Spatial_index interface.
class Generic_index {
 public:
  explicit Generic_index(std::unique_ptr<geo::Spatial_index> index) : index_(std::move(index)) {}
  void insert(int id, Point p) { index_->insert(id, p); }
  void move(int id, Point p) { index_->move(id, p); }
  void remove(int id) { index_->remove(id); }
  // Calls f(id, shift) for every stored point within radius of p (f must not query again).
  template <class F>
  void for_each_within(Point p, double radius, F&& f, int near_id = -1) const {
    buffer_.clear();
    index_->query(p, radius, near_id, buffer_);
    for (const auto& nb : buffer_) f(nb.id, nb.shift_x);
  }
  // The same, returning a distance that every point not reported is beyond
  // (Cell_grid::for_each_within_clear; here only the radius is known).
  template <class F>
  double for_each_within_clear(Point p, double radius, F&& f, int near_id = -1) const {
    for_each_within(p, radius, f, near_id);
    return radius;
  }

 private:
  std::unique_ptr<geo::Spatial_index> index_;
  mutable std::vector<geo::Neighbor> buffer_;
};

struct Grid_index_view : geo::Cell_grid {
  using geo::Cell_grid::Cell_grid;
  explicit Grid_index_view(geo::Cell_grid&& g) : geo::Cell_grid(std::move(g)) {}
  template <class F>
  void for_each_within(Point p, double radius, F&& f, int /*near_id*/ = -1) const {
    geo::Cell_grid::for_each_within(p, radius, f);
  }
  template <class F>
  double for_each_within_clear(Point p, double radius, F&& f, int /*near_id*/ = -1) const {
    return geo::Cell_grid::for_each_within_clear(p, radius, f);
  }
};

}  // namespace
}  // namespace silo::engine

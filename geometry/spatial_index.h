// Neighbour queries over moving points (the disk centers), with two backends
// behind one interface: a uniform cell grid and a CGAL Delaunay triangulation
// kept up to date as points move. A query reports candidates only (every stored
// point within the radius, with the x-shift of the periodic image it was found
// at); the caller decides contacts with predicates. Both backends report the same
// set for the same query, so the engine (which orders candidates by id) gives
// identical results on either.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "geometry/predicates.h"

namespace silo::geo {

struct Neighbor {
  int id;
  double shift_x;  // add to the stored x to get the image near the query point
};

enum class Index_kind { grid, delaunay };

Index_kind parse_index_kind(const std::string& name);  // "grid" | "delaunay"; throws std::invalid_argument
const char* to_string(Index_kind kind);

class Spatial_index {
 public:
  virtual ~Spatial_index() = default;
  virtual void insert(int id, Point p) = 0;
  virtual void move(int id, Point p) = 0;
  virtual void remove(int id) = 0;
  virtual bool contains(int id) const = 0;
  virtual std::size_t size() const = 0;
  // Appends every stored point within `radius` of p (ids of all periodic images
  // within reach). `near_id`, if >= 0, is a stored id close to p (a hint).
  virtual void query(Point p, double radius, int near_id, std::vector<Neighbor>& out) const = 0;
};

// Grid of square cells of side >= cell_size over x in [0, width), y upward.
// Ids are 0..capacity-1.
std::unique_ptr<Spatial_index> make_grid_index(double width, bool periodic, double cell_size, std::size_t capacity);

// Delaunay triangulation of the stored points (CGAL, Epick); queries walk the
// triangulation from the nearest vertex.
std::unique_ptr<Spatial_index> make_delaunay_index(double width, bool periodic, std::size_t capacity);

std::unique_ptr<Spatial_index> make_index(Index_kind kind, double width, bool periodic, double cell_size,
                                          std::size_t capacity);

}  // namespace silo::geo

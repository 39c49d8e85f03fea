// Neighbour queries over moving points (the disk centers), with backends behind
// one interface: a uniform cell grid, a CGAL Delaunay triangulation kept up to
// date as points move, and for periodic containers CGAL's periodic Delaunay
// triangulation (docs/periodic.md). A query reports candidates only (every stored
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
  // Stores point `id` (0 <= id < capacity, not stored yet) at p.
  virtual void insert(int id, Point p) = 0;
  // Moves stored point `id` to p.
  virtual void move(int id, Point p) = 0;
  // Forgets stored point `id`.
  virtual void remove(int id) = 0;
  virtual bool contains(int id) const = 0;  // true if `id` is stored
  virtual std::size_t size() const = 0;     // number of stored points
  // Appends every stored point within `radius` of p (ids of all periodic images
  // within reach, each (id, shift) once, in no particular order: callers sort).
  // `near_id`, if >= 0, is a stored id close to p (a hint). Every backend
  // reports the same pairs for the same stored points and query.
  virtual void query(Point p, double radius, int near_id, std::vector<Neighbor>& out) const = 0;
};

// Grid of square cells of side >= cell_size over x in [0, width), y upward.
// Ids are 0..capacity-1.
std::unique_ptr<Spatial_index> make_grid_index(double width, bool periodic, double cell_size, std::size_t capacity);

// Delaunay triangulation of the stored points (CGAL, Epick); queries walk the
// triangulation from the nearest vertex. Periodic x is handled by one walk per
// x-image of the query point (the triangulation itself is not periodic).
std::unique_ptr<Spatial_index> make_delaunay_index(double width, bool periodic, std::size_t capacity);

// Periodic Delaunay triangulation (CGAL Periodic_2_Delaunay_triangulation_2) of
// the centers wrapped onto the square torus [0, width)^2; x-periodic with period
// `width`. Queries walk the torus and keep the true neighbours (docs/periodic.md),
// so they report exactly what the periodic grid reports. Ids are 0..capacity-1;
// stored x must lie in [0, width) up to wrapping, any y >= 0 (y is never wrapped
// in what the queries report). Throws std::invalid_argument if width <= 0.
std::unique_ptr<Spatial_index> make_periodic_delaunay_index(double width, std::size_t capacity);

// The backend of `kind` for a container of this width: the grid (cells of side
// >= cell_size), or for delaunay the plain triangulation when not periodic and
// the periodic triangulation when periodic.
std::unique_ptr<Spatial_index> make_index(Index_kind kind, double width, bool periodic, double cell_size,
                                          std::size_t capacity);

}  // namespace silo::geo

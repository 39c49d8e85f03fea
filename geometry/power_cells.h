// The radical (power) tessellation of disks, clipped exactly to a rectangle.
//
// The power cell of disk i is {p : |p - c_i|^2 - r_i^2 <= |p - c_j|^2 - r_j^2 for all j}:
// for unequal radii the correct generalisation of the Voronoi cell (it contains the disk when
// disks do not overlap, and its edges pass through the contact points). For equal radii it
// is the Voronoi cell. Cells are clipped to the rectangle [x_lo, x_hi] x [y_lo, y_hi], so
// their areas tile it.
//
// Method (docs/structure.md): CGAL's Regular_triangulation_2 (Epick, weights r^2) gives the
// power neighbours of every disk (equal radii: its Delaunay_triangulation_2, the same edges,
// checked, with the regular one wherever an in-circle test is degenerate); each cell is the rectangle clipped by the power bisector of
// each neighbour (Sutherland-Hodgman in coordinates centered on the disk). Periodic in x
// (period x_hi - x_lo): CGAL 5.5 has no periodic *regular* 2D triangulation, so the disks are
// triangulated with their images shifted by -W and +W; that is exact for every cell (the
// proof is in docs/structure.md), and a cell is then bounded in x by its own images and
// clipped only in y.
//
// Guarantees: every edge of a cell is labelled by what bounds it (a disk and the x-shift of
// its image, or a side of the rectangle); vertices are counter-clockwise; areas agree with
// exact half-plane clipping to 1e-12 (tests/geometry/test_power_cells.cpp); the output depends
// on the input alone, bit for bit (not on memory layout or threads). Pure geometry:
// knows nothing of packings. CGAL only in the .cpp.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "geometry/cell_area.h"
#include "geometry/predicates.h"

namespace silo::geo {

// What bounds an edge of a cell: a disk id (>= 0), or a side of the rectangle.
inline constexpr int side_left = -1;
inline constexpr int side_right = -2;
inline constexpr int side_bottom = -3;
inline constexpr int side_top = -4;
// side_clip - k: the line of half-plane k of clip_power_cells.
inline constexpr int side_clip = -5;

struct Power_region {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  bool periodic_x = false;  // x wraps with period x_hi - x_lo; the sides x_lo, x_hi bound nothing
};

// A power neighbour: a disk whose image at x-shift `shift_x` shares a triangulation edge
// with the disk (its cell edge, possibly of zero length or outside the region).
struct Power_neighbor {
  int id = 0;
  double shift_x = 0;
};

struct Power_cells {
  std::size_t size() const { return area.size(); }

  // The centers as triangulated: x wrapped into [x_lo, x_hi) in a periodic region, else as
  // given. Vertices and neighbour shifts refer to these.
  std::vector<double> center_x;

  // Cell k: vertices vertex[offset[k] .. offset[k + 1]), counter-clockwise. The edge from
  // vertex v to the next one (cyclically) is bounded by edge_bound[v] (a disk id or a side
  // code) with edge_shift[v] the x-shift of that disk's image (0 unless periodic).
  std::vector<std::size_t> offset;
  std::vector<Point> vertex;
  std::vector<int> edge_bound;
  std::vector<double> edge_shift;
  std::vector<double> area;  // area of each clipped cell

  // Power neighbours of disk k: neighbor[neighbor_offset[k] .. neighbor_offset[k + 1]),
  // each (id, shift) once, ordered by id and then shift.
  std::vector<std::size_t> neighbor_offset;
  std::vector<Power_neighbor> neighbor;
};

// The power cells of the disks (x[k], y[k], r[k]) clipped to `region`. In a periodic region
// x may lie anywhere (it is taken modulo the period; the vertices then lie around the wrapped
// center). Throws std::invalid_argument if the sizes differ, a value is not finite, a radius
// is negative, the region is empty, or a disk has no power cell at all (CGAL hides it: e.g. a
// disk concentric with a larger one; disks that do not overlap are never hidden); the message
// names the disk. A disk that overlaps others can also have a cell that misses the region
// (area 0): callers that need non-empty cells refuse overlapping disks first.
Power_cells power_cells(std::span<const double> x, std::span<const double> y, std::span<const double> r,
                        const Power_region& region);

// Clips every cell to the half-planes (in order; a container's hopper walls), relabelling:
// an edge along half-plane k's line is bounded by side_clip - k. Areas are recomputed
// (shoelace); neighbours are kept (a neighbour whose shared edge is cut away stays listed,
// as one whose edge lies outside the region does). Not for a periodic region.
void clip_power_cells(Power_cells& cells, std::span<const Half_plane> planes);

}  // namespace silo::geo

// Periodic CGAL Delaunay backend of Spatial_index (docs/periodic.md).
//
// The packing is periodic in x only, but CGAL's Periodic_2_Delaunay_triangulation_2
// is periodic in x and y over a square domain. We triangulate the torus
// [0, W) x [0, W): a center (x, y) becomes the site (x mod W, y mod W). The torus
// distance between two sites is at most the true distance between the nearest
// x-images of their centers (it minimises over y-images too), so every true
// neighbour within the radius is a site within the radius on the torus: the walk
// on the torus reports a superset, and the exact test below (the same arithmetic
// as the grid backend, per x-image) keeps exactly the true neighbours.
//
// Centers W apart in y wrap onto the same site; CGAL would merge them, so a site
// carries a chain of ids (every id at that wrapped point) instead of a single id.
//
// A periodic triangulation of few or badly spread sites is only valid on CGAL's
// 9-sheeted covering, and CGAL converts back and forth as sites come and go (a
// full rebuild each time; at the start of a deposit few disks are indexed). A
// fixed 6 x 6 grid of anchor sites with no ids keeps it a 1-sheeted covering
// for good: every empty circle of a superset of the anchors has a radius below
// W sqrt(2) / 12, so every Delaunay edge is shorter than W / 4, below CGAL's
// bound W / sqrt(6). Anchors are walked through like any site and report nothing.
//
// The walk is the one of the plain Delaunay backend, on the torus: the lift of
// the periodic triangulation to the plane is the Delaunay triangulation of the
// periodic point set, and there every site within the radius is joined to the
// site nearest the query by a path of sites inside the disk (greedy routing);
// each of them is inside the disk on the torus, so a walk that only continues
// through sites within the torus radius (with a small safety margin: only the
// final exact test must be exact) reaches all of them.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_2.h>
#include <CGAL/Periodic_2_Delaunay_triangulation_traits_2.h>
#include <CGAL/Periodic_2_triangulation_face_base_2.h>
#include <CGAL/Periodic_2_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "geometry/spatial_index.h"

namespace silo::geo {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = CGAL::Periodic_2_Delaunay_triangulation_traits_2<K>;
struct Site {
  int head = -1;               // first id of the chain of ids at this wrapped point (-1: none)
  bool anchor = false;         // one of the fixed anchor sites, never removed
  mutable unsigned stamp = 0;  // visit mark of the current query
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<Site, Gt, CGAL::Periodic_2_triangulation_vertex_base_2<Gt>>;
using Fb = CGAL::Periodic_2_triangulation_face_base_2<Gt>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Pdt = CGAL::Periodic_2_Delaunay_triangulation_2<Gt, Tds>;
using Vertex_handle = Pdt::Vertex_handle;

class Periodic_delaunay_index final : public Spatial_index {
  static constexpr int anchors_per_side = 6;

 public:
  Periodic_delaunay_index(double width, std::size_t capacity)
      : width_(width),
        pdt_(Gt::Iso_rectangle_2(0, 0, width, width)),
        handles_(capacity),
        next_(capacity, -1),
        prev_(capacity, -1),
        points_(capacity),
        present_(capacity, 0) {
    for (int i = 0; i < anchors_per_side; ++i)
      for (int j = 0; j < anchors_per_side; ++j) {
        const Vertex_handle v =
            pdt_.insert(K::Point_2((i + 0.5) * width / anchors_per_side, (j + 0.5) * width / anchors_per_side));
        v->info().anchor = true;
      }
  }

  void insert(int id, Point p) override {
    points_[id] = p;
    link(id);
    present_[id] = 1;
    ++count_;
  }
  void move(int id, Point p) override {
    const K::Point_2 old_site = site_of(points_[id]);
    points_[id] = p;
    if (site_of(p) == old_site) return;
    // Locate the new site from near the old one (a move is short): from the old
    // vertex, or from a neighbour if the old vertex goes away with the move.
    Vertex_handle near = handles_[id];
    if (!near->info().anchor && near->info().head == id && next_[id] < 0)
      near = pdt_.get_original_vertex(pdt_.adjacent_vertices(near));
    unlink(id);
    const Pdt::Face_handle hint = near->face();
    link(id, hint);
  }
  void remove(int id) override {
    unlink(id);
    present_[id] = 0;
    --count_;
  }
  bool contains(int id) const override { return present_[id] != 0; }
  std::size_t size() const override { return count_; }

  void query(Point p, double radius, int near_id, std::vector<Neighbor>& out) const override {
    if (count_ == 0) return;
    const K::Point_2 q = site_of(p);
    // Torus test with a margin well above the rounding of the wrapping; the
    // exact per-image test decides.
    const double reach = radius + 1e-9 * (width_ + radius);
    const double reach2 = reach * reach;
    const double r2 = radius * radius;
    auto inside_torus = [&](Vertex_handle v) {
      double dx = v->point().x() - q.x(), dy = v->point().y() - q.y();
      dx -= width_ * std::nearbyint(dx / width_);
      dy -= width_ * std::nearbyint(dy / width_);
      return dx * dx + dy * dy <= reach2;
    };
    Vertex_handle start = (near_id >= 0 && present_[near_id] && site_of(points_[near_id]) == q)
                              ? handles_[near_id]
                              : pdt_.get_original_vertex(pdt_.nearest_vertex(q));
    ++epoch_;
    stack_.clear();
    stack_.push_back(start);
    start->info().stamp = epoch_;
    while (!stack_.empty()) {
      const Vertex_handle v = stack_.back();
      stack_.pop_back();
      if (inside_torus(v)) report(v->info().head, p, radius, r2, out);
      auto circ = pdt_.adjacent_vertices(v), done = circ;
      if (circ == nullptr) continue;
      do {
        const Vertex_handle w = pdt_.get_original_vertex(circ);
        if (w->info().stamp == epoch_) continue;
        if (!inside_torus(w)) continue;
        w->info().stamp = epoch_;
        stack_.push_back(w);
      } while (++circ != done);
    }
  }

 private:
  double wrap(double v) const {
    double w = v - width_ * std::floor(v / width_);
    if (!(w >= 0)) w = 0;
    if (w >= width_) w = 0;  // v just below a multiple of W can round up to W
    return w;
  }
  K::Point_2 site_of(Point p) const { return K::Point_2(wrap(p.x), wrap(p.y)); }

  // Appends every x-image of every id at the site that lies within the radius,
  // with the grid backend's arithmetic, so both report the same pairs.
  void report(int head, Point p, double radius, double r2, std::vector<Neighbor>& out) const {
    for (int id = head; id >= 0; id = next_[id]) {
      const Point s = points_[id];
      const int k_lo = static_cast<int>(std::floor((p.x - radius - s.x) / width_)) - 1;
      const int k_hi = static_cast<int>(std::ceil((p.x + radius - s.x) / width_)) + 1;
      for (int k = k_lo; k <= k_hi; ++k) {
        const double shift = k * width_;
        const double dx = s.x + shift - p.x, dy = s.y - p.y;
        if (dx * dx + dy * dy <= r2) out.push_back({id, shift});
      }
    }
  }

  // Puts id (with points_[id] set) at its site, creating the vertex if needed
  // (CGAL returns the existing vertex of a site already present).
  void link(int id, Pdt::Face_handle hint = Pdt::Face_handle()) {
    const Vertex_handle v = pdt_.insert(site_of(points_[id]), hint);
    const int head = v->info().head;
    next_[id] = head;
    if (head >= 0) prev_[head] = id;
    prev_[id] = -1;
    v->info().head = id;
    handles_[id] = v;
  }
  // Takes id out of its site's chain; removes the vertex when it was alone.
  void unlink(int id) {
    const Vertex_handle v = handles_[id];
    if (prev_[id] >= 0)
      next_[prev_[id]] = next_[id];
    else
      v->info().head = next_[id];
    if (next_[id] >= 0) prev_[next_[id]] = prev_[id];
    if (v->info().head < 0 && !v->info().anchor) pdt_.remove(v);
    next_[id] = prev_[id] = -1;
  }

  double width_;
  Pdt pdt_;
  std::vector<Vertex_handle> handles_;
  std::vector<int> next_, prev_;  // chains of ids sharing a site
  std::vector<Point> points_;     // true (unwrapped in y) positions
  std::vector<char> present_;
  mutable unsigned epoch_ = 0;
  mutable std::vector<Vertex_handle> stack_;
  std::size_t count_ = 0;
};

}  // namespace

std::unique_ptr<Spatial_index> make_periodic_delaunay_index(double width, std::size_t capacity) {
  if (!(width > 0) || !std::isfinite(width))
    throw std::invalid_argument("periodic Delaunay index needs a positive width");
  return std::make_unique<Periodic_delaunay_index>(width, capacity);
}

}  // namespace silo::geo

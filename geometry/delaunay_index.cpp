// CGAL Delaunay backend of Spatial_index. Points are vertices (with their id as
// info) of a Delaunay_triangulation_2 over Epick; a move relocates the vertex.
// A query walks outward from the vertex nearest to the query point, visiting
// neighbours that lie within the radius: in a Delaunay triangulation every site
// inside a disk is joined to the site nearest the disk's center by a path of
// sites whose distance to the center decreases (greedy routing), so the walk
// finds all of them. Periodic x: the walk runs once per image of the query point.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <vector>

#include "geometry/spatial_index.h"

namespace silo::geo {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
using Vertex_handle = Dt::Vertex_handle;

class Delaunay_index final : public Spatial_index {
 public:
  Delaunay_index(double width, bool periodic, std::size_t capacity)
      : width_(width), periodic_(periodic), handles_(capacity), present_(capacity, 0), stamp_(capacity, 0) {}

  void insert(int id, Point p) override {
    Vertex_handle v = dt_.insert(K::Point_2(p.x, p.y));
    v->info() = id;
    handles_[id] = v;
    present_[id] = 1;
    ++count_;
  }
  void move(int id, Point p) override {
    Vertex_handle v = dt_.move_if_no_collision(handles_[id], K::Point_2(p.x, p.y));
    if (v != handles_[id]) {
      // Collision with another site (cannot happen between disjoint disks).
      dt_.remove(handles_[id]);
      v = dt_.insert(K::Point_2(p.x, p.y));
    }
    v->info() = id;
    handles_[id] = v;
  }
  void remove(int id) override {
    dt_.remove(handles_[id]);
    present_[id] = 0;
    --count_;
  }
  bool contains(int id) const override { return present_[id] != 0; }
  std::size_t size() const override { return count_; }

  void query(Point p, double radius, int near_id, std::vector<Neighbor>& out) const override {
    if (count_ == 0) return;
    walk(p, radius, 0.0, near_id, out);
    if (periodic_) {
      walk(Point{p.x - width_, p.y}, radius, width_, -1, out);
      walk(Point{p.x + width_, p.y}, radius, -width_, -1, out);
    }
  }

 private:
  // Visits sites within `radius` of q (q is the query point moved by -shift).
  void walk(Point q, double radius, double shift, int near_id, std::vector<Neighbor>& out) const {
    const double r2 = radius * radius;
    const K::Point_2 qp(q.x, q.y);
    Vertex_handle start = (near_id >= 0 && present_[near_id] && shift == 0.0) ? handles_[near_id]
                                                                               : dt_.nearest_vertex(qp);
    if (start == Vertex_handle()) return;
    ++epoch_;
    stack_.clear();
    stack_.push_back(start);
    stamp_[start->info()] = epoch_;
    auto inside = [&](Vertex_handle v) {
      const double dx = v->point().x() - q.x, dy = v->point().y() - q.y;
      return dx * dx + dy * dy <= r2;
    };
    while (!stack_.empty()) {
      Vertex_handle v = stack_.back();
      stack_.pop_back();
      if (inside(v)) out.push_back({v->info(), shift});
      auto circ = dt_.incident_vertices(v), done = circ;
      if (circ == nullptr) continue;
      do {
        Vertex_handle w = circ;
        if (dt_.is_infinite(w)) continue;
        const int id = w->info();
        if (stamp_[id] == epoch_) continue;
        if (!inside(w)) continue;
        stamp_[id] = epoch_;
        stack_.push_back(w);
      } while (++circ != done);
    }
  }

  double width_;
  bool periodic_;
  Dt dt_;
  std::vector<Vertex_handle> handles_;
  std::vector<char> present_;
  mutable std::vector<unsigned> stamp_;
  mutable unsigned epoch_ = 0;
  mutable std::vector<Vertex_handle> stack_;
  std::size_t count_ = 0;
};

}  // namespace

std::unique_ptr<Spatial_index> make_delaunay_index(double width, bool periodic, std::size_t capacity) {
  return std::make_unique<Delaunay_index>(width, periodic, capacity);
}

}  // namespace silo::geo

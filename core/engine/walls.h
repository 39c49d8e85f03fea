// The container beyond the flat box in a run (docs/containers.md, docs/model.md
// "Hoppers and obstacles"): the obstacles as fixed disks of the run
// (Obstacles_in_run), and the hopper walls' part of every move: a fall that
// meets a wall (fall_ahead), a roll that meets one (roll_ahead, called by
// Roll_rule::find_event) and the slide of a disk whose only support is a wall
// (find_slide, apply_slide). A box (no hopper, no obstacles) never reaches
// this code: the engine's hooks test Slope_rule::on() or the obstacle count.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/check.h"
#include "core/deposition.h"
#include "core/engine/types.h"
#include "core/packing.h"
#include "core/walls.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"
#include "geometry/predicates.h"

namespace silo::engine {

// The obstacles take part in a run as fixed disks: appended to the packing as
// disks n .. n + m - 1 on the base (stable, so never moved and never released),
// the supports obstacle-K read as those ids. At the end (restore, or the
// destructor) the last m disks are taken off again and their ids read back as
// obstacle-K. Removed disks come before them, so erasing those keeps the
// obstacles last.
class Obstacles_in_run {
 public:
  explicit Obstacles_in_run(Packing& p) : p_(p), m_(p.container.obstacles.size()) {
    if (m_ == 0) return;
    const Support n = static_cast<Support>(p.size());
    for (auto* v : {&p.s1, &p.s2})
      for (Support& s : *v)
        if (is_obstacle(s)) s = n + obstacle_index(s);
    for (const Obstacle& o : p.container.obstacles) p.add_disk(o.x, o.y, o.radius, support_base, support_none);
  }
  ~Obstacles_in_run() { restore(); }
  Obstacles_in_run(const Obstacles_in_run&) = delete;
  Obstacles_in_run& operator=(const Obstacles_in_run&) = delete;
  void restore() {
    if (m_ == 0) return;
    const std::size_t n = p_.size() - m_;
    p_.x.resize(n);
    p_.y.resize(n);
    p_.r.resize(n);
    p_.s1.resize(n);
    p_.s2.resize(n);
    const Support first = static_cast<Support>(n);
    for (auto* v : {&p_.s1, &p_.s2})
      for (Support& s : *v)
        if (s >= first) s = obstacle_support(s - first);
    m_ = 0;
  }

 private:
  Packing& p_;
  std::size_t m_;
};

// A slide's outcome (find_slide): blocked at once, or the first event on the
// way of length delta down the wall.
struct Slide_event {
  Support wall = support_none;  // the wall slid on
  bool off = false;             // not touching the wall (or past its end): it falls
  bool base_block = false;
  int blocker = -1, eq_blocker = -1;
  Support wall_block = support_none;  // a wall touched that the motion goes into
  Event event = Event::step;
  int hit = -1;
  Support hit_wall = support_none;
  double nx = 0, ny = 0;  // where the move ends
};

template <class Policy>
class Slope_rule {
 public:
  using Real = typename Policy::Real;
  static constexpr bool exact = Policy::exact;

  Slope_rule(const Packing& p, const Deposition_options& o)
      : p_(p),
        s_(slopes_of(p.container)),
        tol_(o.tolerances.contact),
        dir_tol_(o.tolerances.direction),
        delta_(o.delta) {}
  void set_order(const int* ord) { ord_ = ord; }  // (as Roll_rule::set_order)
  bool on() const { return s_.on; }
  double top() const { return s_.top; }

  // A lower bound on the gap from a disk at (x, y) of radius r to the base and the walls.
  double floor_gap(double x, double y, double r) const { return std::min(y - r, wall_gap(x, y, r)); }
  // The least gap from a disk at (x, y) of radius r to the walls' lines (the clearance
  // certificates, core/engine/certificates.h; no hopper: infinite).
  double wall_gap(double x, double y, double r) const {
    double g = std::numeric_limits<double>::infinity();
    if (s_.on)
      for (const Slope& w : s_.wall) g = std::min(g, w.gap(x, y) - r);
    return g;
  }

  // The walls against a fall of (xi, yi, ri) by up to `travel`: the wall that
  // blocks it at once (touching on the wall, the fall going into it), else the
  // wall met first within travel (strictly: a tie goes to the base found before;
  // the disks, searched after, take the event only when strictly nearer).
  // (Out of line, its results by value: the fall's locals stay in registers.)
  struct Fall_hit {
    Support block = support_none, wall = support_none;
    double travel = 0, y = 0;
  };
  [[gnu::noinline]] Fall_hit fall_ahead(double xi, double yi, double ri, double travel) const {
    Fall_hit h;
    h.travel = travel;
    for (const Slope& w : s_.wall) {
      const double g = w.gap(xi, yi) - ri;
      if (g <= tol_) {
        if (h.block == support_none && w.along(xi, yi) >= 0 && w.uy > dir_tol_) h.block = w.code;
        continue;
      }
      const double yc = (ri - (xi - w.x0) * w.ux) / w.uy;  // gap(xi, yc) = ri
      const double t = yi - yc;
      if (t < h.travel && w.along(xi, yc) >= 0) {
        h.travel = t;
        h.y = yc;
        h.wall = w.code;
      }
    }
    return h;
  }

  // The walls against the roll framed in e (cj, R, v, dir; (tx, ty) its unit
  // tangent) of a disk at (xi, yi) of radius ri: a wall touched that the motion
  // goes into (block), and the first crossing of the rolling circle with a
  // wall's contact line (on the wall): Roll_rule::find_event compares its angle
  // with the event's. (Out of line, by value, as fall_ahead.)
  // A wall farther than `far` (delta + 1e-9 + slack) is skipped: every crossing with
  // its contact line lies at an angle above the step's, where find_event would not
  // take it (docs/model.md, "Hoppers and obstacles").

  struct Roll_hit {
    Support block = support_none, wall = support_none;
    Real angle = 0;
    geo::Vec<Real> pos{0, 0};
  };
  template <class Roll_event>
  [[gnu::noinline]] Roll_hit roll_ahead(double xi, double yi, double ri, const Roll_event& e, double tx,
                                        double ty, double far) const {
    using std::abs, std::sqrt;
    Roll_hit hit;
    for (const Slope& w : s_.wall) {
      const double g = w.gap(xi, yi) - ri;
      if (g <= tol_) {
        if (hit.block == support_none && w.along(xi, yi) >= 0 && -(tx * w.ux + ty * w.uy) > dir_tol_)
          hit.block = w.code;
        continue;  // touching and leaving it (or along it): nothing ahead
      }
      if (g > far) continue;  // (beyond the step)
      const Real ux = Real(w.ux), uy = Real(w.uy);
      const Real d = (e.cj.x - Real(w.x0)) * ux + e.cj.y * uy - Real(ri);  // cj's distance to the contact line
      if (!(abs(d) < e.R)) continue;
      const Real h = sqrt((e.R - abs(d)) * (e.R + abs(d)));
      const Real fx = -d * ux, fy = -d * uy;  // the foot, from cj
      const geo::Vec<Real> oP{fx + h * Real(w.dx), fy + h * Real(w.dy)}, oQ{fx - h * Real(w.dx), fy - h * Real(w.dy)};
      const Real aP = geo::swept_angle<Real>(e.v, oP, e.dir), aQ = geo::swept_angle<Real>(e.v, oQ, e.dir);
      const geo::Vec<Real> o = aP <= aQ ? oP : oQ;
      const Real a = std::min(aP, aQ);
      const double hx = static_cast<double>(e.cj.x + o.x), hy = static_cast<double>(e.cj.y + o.y);
      if (w.along(hx, hy) < 0) continue;  // past the wall's end
      if (hit.wall == support_none || a < hit.angle) {
        hit.wall = w.code;
        hit.angle = a;
        hit.pos = {e.cj.x + o.x, e.cj.y + o.y};
      }
    }
    return hit;
  }

  // The slide of disk i down the wall s (its only support) among the candidates
  // `cand`: what blocks it at once, else the first event within delta: a disk,
  // the other wall or a side wall, the base level y = r_i (ties: lowest
  // candidate, then disk before wall before base); else the step of delta.
  [[gnu::noinline]] Slide_event find_slide(int i, Support s, const Growing_buffer<Candidate>& cand) const {
    Slide_event e;
    e.wall = s;
    const Slope& w = s_.of(s);
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    if (!(w.gap(xi, yi) - ri <= tol_) || w.along(xi, yi) < 0) {
      e.off = true;
      return e;
    }
    const double ux = w.dx, uy = w.dy;
    double best = delta_;
    const Candidate* hit = nullptr;
    const Candidate* blocker = nullptr;
    const Candidate* eq_blocker = nullptr;
    const geo::Contact_normal nw = geo::Contact_normal::vector(w.nx, w.ny);
    for (const Candidate& c : cand) {
      const int k = c.id;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k], Rk = ri + p_.r[k];
      const double wx = xk - xi, wy = yk - yi;
      const double touch = Rk + tol_;
      if (geo::compare_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch) <= 0) {
        if ((ux * wx + uy * wy) / std::sqrt(wx * wx + wy * wy) > dir_tol_) {
          if ((!eq_blocker || precedes(c, *eq_blocker, ord_)) &&
              geo::is_in_equilibrium<exact>({xi, yi}, nw, geo::Contact_normal::disk({xk, yk})))
            eq_blocker = &c;
          if (!blocker || precedes(c, *blocker, ord_)) blocker = &c;
        }
        continue;
      }
      // |c_i + t u - c_k| = Rk: t^2 - 2 (u . w) t + |w|^2 - Rk^2 = 0, the first root.
      const double b = ux * wx + uy * wy, q = wx * wx + wy * wy - Rk * Rk, disc = b * b - q;
      if (!(b > 0) || disc < 0) continue;
      const double t = q / (b + std::sqrt(disc));
      if (t < best || (t == best && e.event == Event::disk && precedes(c, *hit, ord_))) {
        best = t;
        e.event = Event::disk;
        hit = &c;
      }
    }
    if (blocker) e.blocker = blocker->id;
    if (eq_blocker) e.eq_blocker = eq_blocker->id;
    if (hit) e.hit = hit->id;
    // The other wall, and the side wall the slide moves toward.
    for (const Slope& o : s_.wall) {
      if (o.code == s) continue;
      const double g = o.gap(xi, yi) - ri, rate = ux * o.ux + uy * o.uy;
      if (g <= tol_) {
        if (o.along(xi, yi) >= 0 && -rate > dir_tol_ && e.wall_block == support_none) e.wall_block = o.code;
      } else if (rate < 0) {
        const double t = g / -rate;
        if (t < best && o.along(xi + t * ux, yi + t * uy) >= 0) {
          best = t;
          e.event = Event::slope;
          e.hit_wall = o.code;
        }
      }
    }
    const double W = p_.container.width;
    const double side_gap = ux > 0 ? W - ri - xi : xi - ri;
    if (side_gap <= tol_) {
      if (std::fabs(ux) > dir_tol_ && e.wall_block == support_none)
        e.wall_block = ux > 0 ? support_right : support_left;
    } else if (side_gap < best * std::fabs(ux)) {
      best = side_gap / std::fabs(ux);
      e.event = Event::wall;
      e.hit_wall = ux > 0 ? support_right : support_left;
    }
    const double base_gap = yi - ri;
    if (base_gap <= tol_) {
      e.base_block = true;
    } else if (base_gap < best * -uy) {
      best = base_gap / -uy;
      e.event = Event::base;
    }
    e.nx = xi + best * ux;
    e.ny = e.event == Event::base ? ri : yi + best * uy;
    if (e.event == Event::step) {  // back onto the contact line (no drift from the wall)
      const double off = ri - w.gap(e.nx, e.ny);
      e.nx += off * w.ux;
      e.ny += off * w.uy;
    }
    return e;
  }

  // What the slide e of disk i does, told to fx as Roll_rule::apply tells its effects.
  template <class Effects>
  [[gnu::noinline]] void apply_slide(int i, const Slide_event& e, Effects&& fx) const {
    const double xi = p_.x[i], yi = p_.y[i];
    if (e.off) {
      fx.fall();
      return;
    }
    const auto held = [&](double x, double y, Support a, Support b) {
      return geo::is_in_equilibrium<exact>({x, y}, support_normal(p_, a, is_disk(a) ? p_.x[a] : 0.0),
                                           support_normal(p_, b, is_disk(b) ? p_.x[b] : 0.0));
    };
    // Blocked at once: no displacement (trap 1). The same steps as Roll_rule::apply's; one shared
    // helper cost the box's discharges 0.2-0.3 % more instructions (docs/performance-tapping.md).
    if (e.base_block) {
      if (over_aperture(xi)) {
        fx.exit();
      } else {
        fx.set_s1(support_base);
        fx.set_s2(support_none);
      }
      return;
    }
    if (e.eq_blocker >= 0) {
      fx.set_s2(e.eq_blocker);
      return;
    }
    if (e.wall_block != support_none && held(xi, yi, e.wall, e.wall_block)) {
      fx.set_s2(e.wall_block);
      return;
    }
    if (e.blocker >= 0) {  // trap 3: it goes on on the disk that blocks
      fx.set_s1(e.blocker);
      fx.set_s2(support_none);
      return;
    }
    if (e.wall_block != support_none) {
      fx.fall();
      return;
    }
    if (e.event == Event::base && over_aperture(e.nx)) {
      fx.exit();
      return;
    }
    fx.move(e.nx, e.ny);
    switch (e.event) {
      case Event::base:
        fx.set_s1(support_base);
        fx.set_s2(support_none);
        break;
      case Event::disk:
        if (held(e.nx, e.ny, e.wall, e.hit)) {
          fx.set_s2(e.hit);
        } else {  // it rolls on on the disk (away from the wall)
          fx.set_s1(e.hit);
          fx.set_s2(support_none);
        }
        break;
      case Event::slope:
      case Event::wall:
        if (held(e.nx, e.ny, e.wall, e.hit_wall)) fx.set_s2(e.hit_wall);
        break;
      default: break;
    }
  }

 private:
  bool over_aperture(double x) const { return p_.container.is_over_aperture(x); }

  const int* ord_ = nullptr;
  const Packing& p_;
  Slopes s_;
  double tol_, dir_tol_, delta_;
};

}  // namespace silo::engine

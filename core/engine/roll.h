// The roll rule (docs/model.md, "The roll"): a disk resting on one disk support
// turns about it by delta along the circle of contact, up to the first event on
// the way (a second contact, the wall it moves toward, the base, the support's
// center height) or the step's end, and what that event does to it. Every test
// of the rule is here once, over the packing's values and the parameters of
// the run (Roll_rule); the engine (core/deposition.cpp) calls the full event
// search (find_event, then apply) and the certified path (plain_step_ahead,
// passes_over, step_end: core/engine/certificates.h) calls the same tests.
// The constructions are in geometry/motion.h, the angle ordering in
// core/engine/turn.h.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "core/check.h"
#include "core/deposition.h"
#include "core/engine/turn.h"
#include "core/engine/walls.h"
#include "core/engine/types.h"
#include "core/packing.h"
#include "core/random.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"
#include "geometry/predicates.h"

namespace silo::engine {

constexpr double two_pi = 2.0 * M_PI;
// The margin of crossings_apart (geometry/motion.h) in the touching candidates' pre-test.
constexpr double away_e = 1e-9;

// The first event of a roll (find_event) and what it does (apply).
// find_event sets j, xj, side, dir, cj, v, t, R and angle, and hit_pos with
// every event that reads it (disk, wall, base): those are left uninitialised
// here, which saves zeroing them for each of the millions of rolls of a tap.
template <class Real>
struct Roll_event {
  int j;      // the support rolled on
  double xj;  // x of its image nearest to the rolling disk
  int side;   // +1: the disk is right of the support, -1 left
  int dir;    // -1 clockwise, +1 counter-clockwise
  geo::Vec<Real> cj, v, t;
  Real R;
  // Obstacles touched at the start that the motion goes into (no displacement).
  bool base_block = false, wall_block = false;
  int blocker = -1, eq_blocker = -1;
  Support wall = support_none;  // the wall the roll moves toward
  // A hopper wall touched that the motion goes into, or met on the arc (core/engine/walls.h).
  bool slope_block = false;
  Support slope = support_none;
  // Otherwise the first event along the arc. (angle: its angle where the search
  // needed it; an event taken on a certain comparison leaves it as it was,
  // turn_verdict. Nothing after the search reads it.)
  Event event = Event::step;
  Real angle;
  int hit = -1;
  double hit_shift = 0;
  geo::Vec<Real> hit_pos;
};

// The step's angle on a circle of radius R, with its sine and cosine and the
// chord thresholds of find_event (memoized: monodisperse beds have one R).
template <class Real>
struct Step_angle {
  Real R = -1, angle = 0, sin_step = 0, cos_step = 1, tan_step = 0;
  Real near_chord2 = 0, far_chord2 = 0;  // squared chords just below and well above the step's
  bool filter = false;                   // thresholds usable (the step is well below a half turn)
  double arc_pad = 0;                    // the arc's reach from its tangent midpoint (Arc_reach)
  bool away = false;                     // the pre-test of touching candidates usable (classify)
  double chord = 0;                      // the step's chord (double)
};

// What a candidate k is to the roll at the start of the step (classify).
enum class Contact {
  apart,     // not touching: its crossings are searched (unless beyond the arc's reach)
  into,      // touching, and the motion goes into it: it blocks the roll
  away,      // touching, moving away from it (or along it), its crossings one near the start and one
             // beyond the step: it cannot be the event
  touching,  // touching otherwise: its far crossing is searched
};

// The tangent midpoint m = q(0) + (delta / 2) t of the step's arc q (find_event
// has the bound: every arc point is within arc_pad - 1e-9 - slack of m).
struct Arc_reach {
  double mx, my;
  // A candidate not touching the roller whose center is farther than Rk + arc_pad from m has no
  // crossing within the step.
  [[gnu::always_inline]] bool beyond(double xk, double yk, double Rk, double arc_pad) const {
    const double mkx = xk - mx, mky = yk - my, lim = Rk + arc_pad;
    return mkx * mkx + mky * mky > lim * lim;
  }
};

// The wall the roll moves toward (closed container): the line x = xw the
// roller's center meets it on, the gap to it, whether it touches at the start,
// and whether the rolling circle (center x xj, radius R) reaches that line.
struct Wall_ahead {
  double xw, gap;
  bool touching;
  template <class Real>
  bool in_reach(double xj, Real R) const {
    return std::fabs(xw - xj) <= static_cast<double>(R);
  }
};
// The base level y = r_i: the gap to it, whether the roller touches it at the
// start, and whether the rolling circle reaches it (the support's center yj below it).
struct Base_ahead {
  double gap, ri;
  bool touching;
  bool in_reach(double yj) const { return yj < ri; }
};

// The roll rule over the packing's values, for one run's parameters. Policy:
// the number type of the constructions (Real) and whether the predicates fall
// back to exact arithmetic (exact).
template <class Policy>
class Roll_rule {
 public:
  using Real = typename Policy::Real;
  static constexpr bool exact = Policy::exact;

  // A candidate of the event search whose crossings are computed (find_event's second pass).
  struct Deferred {
    const Candidate* c;
    bool touching;
  };

  Roll_rule(const Packing& p, const Deposition_options& o)
      : p_(p), tol_(o.tolerances.contact), dir_tol_(o.tolerances.direction), dir_tol_nonneg_(dir_tol_ >= 0),
        tangent_angle_(o.tolerances.tangent_angle), delta_(o.delta), width_(p.container.width),
        periodic_(p.container.periodic), slopes_(p, o) {
    if (p.container.aperture > 0.0) {
      hole_lo_ = p.container.aperture_lo();
      hole_hi_ = p.container.aperture_hi();
    }
  }
  // slack: the rounding margin of positions; r_max: the largest radius (for the step's thresholds).
  void set_bounds(double slack, double r_max) {
    slack_ = slack;
    r_max_ = r_max;
    slope_far_ = delta_ + 1e-9 + slack;
  }

  // Ties between candidates by original id (ord: core/engine/renumber.h; null: ids are original).
  void set_order(const int* ord) {
    ord_ = ord;
    slopes_.set_order(ord);
  }

  // The hopper walls' part of the moves (core/engine/walls.h).
  const Slope_rule<Policy>& slopes() const { return slopes_; }

  // p_.container.is_over_aperture(x), its bounds computed once (no aperture: nothing is over it).
  bool over_aperture(double x) const { return x > hole_lo_ && x < hole_hi_; }

  static Real sq(Real a) { return a * a; }
  static Real dist0(Real a) { return std::min(a, Real(two_pi) - a); }

  [[gnu::always_inline]] const Step_angle<Real>& step_angle(Real R) {
    if (R == step_angle_.R) return step_angle_;
    return new_step_angle(R);
  }
  [[gnu::noinline]] const Step_angle<Real>& new_step_angle(Real R) {
    using std::cos, std::sin, std::tan;
    Step_angle<Real>& a = step_angle_;
    a.R = R;
    a.angle = Real(delta_) / R;
    a.sin_step = sin(a.angle);
    a.cos_step = cos(a.angle);
    a.tan_step = tan(a.angle);
    const Real half = 2 * R * sin(a.angle / 2);  // the step's chord
    a.near_chord2 = sq(half * Real(1 + 1e-7));
    a.far_chord2 = sq(half * Real(1 + 1e-5));
    a.filter = a.angle < Real(1);
    const double ang = static_cast<double>(a.angle);
    a.arc_pad = 0.5 * delta_ * (1 + ang * ang) + 1e-9 + slack_;
    a.chord = static_cast<double>(half);
    a.away =
        a.filter && geo::crossings_apart_usable(static_cast<double>(R), 2 * r_max_, a.chord, away_e, 1e-9 + slack_);
    return a;
  }

  // The circle of a roll of i on the image of j at xj: sets e.j, xj, R, cj and v;
  // returns the side (compare_x; 0: exactly above).
  [[gnu::always_inline]] int frame(int i, int j, double xj, Roll_event<Real>& e) const {
    const double xi = p_.x[i], yi = p_.y[i], yj = p_.y[j];
    e.j = j;
    e.xj = xj;
    e.R = Real(p_.r[i]) + Real(p_.r[j]);
    e.cj = {Real(xj), Real(yj)};
    e.v = {Real(xi) - e.cj.x, Real(yi) - e.cj.y};
    return geo::compare_x({xi, yi}, {xj, yj});
  }
  // The unit tangent of the motion at the start (dir: -1 clockwise, +1 counter-clockwise; vlen = |v|).
  [[gnu::always_inline]] static geo::Vec<Real> tangent(geo::Vec<Real> v, Real vlen, int dir) {
    return dir < 0 ? geo::Vec<Real>{v.y / vlen, -v.x / vlen} : geo::Vec<Real>{-v.y / vlen, v.x / vlen};
  }
  // The support's center height is certainly not reached within the step:
  // sin(a_end) = v.y / |v| exceeds sin(a_step) by far more than rounding.
  [[gnu::always_inline]] static bool short_of_support_end(const geo::Vec<Real>& v, Real vlen, const Step_angle<Real>& sa) {
    return v.y > vlen * sa.sin_step * Real(1 + 1e-9) && sa.filter;
  }
  // Candidate k at (xk, yk), Rk = r_i + r_k, against the roll of i at (xi, yi)
  // framed in e (v, R), tangent (tx, ty).
  [[gnu::always_inline]] Contact classify(double xi, double yi, double xk, double yk, double Rk, const Roll_event<Real>& e, double tx,
                   double ty, const Step_angle<Real>& sa) const {
    const double touch = Rk + tol_;
    if (!geo::within_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch)) return Contact::apart;
    const double wx = xk - xi, wy = yk - yi;
    // The cosine along / |w| exceeds dir_tol_ >= 0 only if along > 0 (else it is at most 0, or
    // NaN for w = 0): the square root and the division only then.
    const double along = tx * wx + ty * wy;
    if ((along > 0 || !dir_tol_nonneg_) && along / std::sqrt(wx * wx + wy * wy) > dir_tol_) return Contact::into;
    // Moving away from k (or along it): its crossings lie one near the start
    // and one beyond the step (geo::crossings_apart), so the search would take
    // its `touching` continue (docs/model.md).
    if (sa.away && geo::crossings_apart({static_cast<double>(e.v.x), static_cast<double>(e.v.y)}, {wx, wy},
                                        static_cast<double>(e.R), Rk, away_e, sa.chord))
      return Contact::away;
    return Contact::touching;
  }
  // The step arc's tangent midpoint of the roll on the image of j at xj framed in e (dir, R set).
  [[gnu::always_inline]] Arc_reach arc_reach(double xj, double yj, const Roll_event<Real>& e, double tx, double ty) const {
    const double ux = e.dir < 0 ? -ty : ty, uy = e.dir < 0 ? tx : -tx;  // v / |v|
    const double R_d = static_cast<double>(e.R), half_step = 0.5 * delta_;
    return {xj + R_d * ux + half_step * tx, yj + R_d * uy + half_step * ty};
  }
  [[gnu::always_inline]] Wall_ahead wall_ahead(double xi, double ri, int dir) const {
    const double xw = dir < 0 ? width_ - ri : ri;
    const double gap = dir < 0 ? xw - xi : xi - xw;
    return {xw, gap, gap <= tol_};
  }
  [[gnu::always_inline]] Base_ahead base_ahead(double yi, double ri) const {
    const double gap = yi - ri;
    return {gap, ri, gap <= tol_};
  }

  // Candidate k (at xk, yk) does nothing to the roll of i framed in e (dir, v, R
  // set; (tx, ty) its tangent): touching, not moved into, its crossings apart; or not
  // touching and beyond the arc's reach. The certified path's test of a
  // watched disk (false: the full search decides).
  bool passes_over(int i, double xj, double yj, int k, double xk, double yk, const Roll_event<Real>& e,
                   double tx, double ty, const Step_angle<Real>& sa) const {
    const double Rk = p_.r[i] + p_.r[k];
    switch (classify(p_.x[i], p_.y[i], xk, yk, Rk, e, tx, ty, sa)) {
      case Contact::away: return true;
      case Contact::apart: return sa.filter && arc_reach(xj, yj, e, tx, ty).beyond(xk, yk, Rk, sa.arc_pad);
      default: return false;
    }
  }
  // The step of the roll of i framed in e (side, dir set; vlen = |v|) ends as a
  // plain step as far as the support's end, the wall and the base go: none of
  // them touches at the start, and those in reach are farther than `far`
  // (beyond the step). False: the full search decides.
  [[gnu::always_inline]] bool plain_step_ahead(int i, const Roll_event<Real>& e, Real vlen, double far) {
    if (!short_of_support_end(e.v, vlen, step_angle(e.R))) return false;
    const double yi = p_.y[i], ri = p_.r[i];
    if (!periodic_) {
      const Wall_ahead w = wall_ahead(p_.x[i], ri, e.dir);
      if (w.touching || (w.in_reach(e.xj, e.R) && !(w.gap > far))) return false;
    }
    const Base_ahead b = base_ahead(yi, ri);
    return !(b.touching || (b.in_reach(p_.y[e.j]) && !(b.gap > far)));
  }

  // Where a step of the full angle ends (Event::step).
  [[gnu::always_inline]] void step_end(const Roll_event<Real>& e, double& nx, double& ny) {
    using std::sqrt;
    const Step_angle<Real>& sa = step_angle(e.R);
    const auto w = geo::rotate<Real>(e.v, sa.cos_step, sa.sin_step, e.dir);
    const Real wl = sqrt(w.x * w.x + w.y * w.y);
    nx = static_cast<double>(e.cj.x + e.R * w.x / wl);
    ny = static_cast<double>(e.cj.y + e.R * w.y / wl);
  }

  // The first event of a roll of i on j (at x image xj) among the candidates
  // `cand` (every disk within the candidate radius but i): obstacles touched at
  // the start that the motion goes into, else the first crossing along the arc
  // of length delta (ties: lowest candidate, then disk before wall before base).
  // rng draws the side of a disk exactly above its support.
  [[gnu::always_inline]] Roll_event<Real> find_event(int i, int j, double xj, const Growing_buffer<Candidate>& cand, Rng& rng) {
    std::vector<Deferred>& defer = defer_;
    Roll_event<Real> e;
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i], yj = p_.y[j];
    const double shift_j = xj - p_.x[j];
    int side = frame(i, j, xj, e);
    if (side == 0) side = rng.coin() ? 1 : -1;  // exactly above: a side at random
    e.side = side;
    e.dir = side > 0 ? -1 : 1;  // right: clockwise; left: counter-clockwise
    const int dir = e.dir;
    const auto& v = e.v;
    using std::atan2, std::sqrt;
    const Real vlen = sqrt(v.x * v.x + v.y * v.y);
    e.t = tangent(v, vlen, dir);
    const Step_angle<Real>& sa = step_angle(e.R);
    const Real a_step = sa.angle;
    e.angle = a_step;
    // The support's center height is reached within this step iff a_end <= a_step,
    // a_end in (0, pi/2]: certainly not when sin(a_end) = v.y / |v| exceeds
    // sin(a_step) by far more than rounding (then atan2 is not needed).
    if (!short_of_support_end(v, vlen, sa)) {
      const Real a_end = dir < 0 ? atan2(v.y, v.x) : atan2(v.y, -v.x);
      if (a_end <= a_step) {
        e.angle = a_end;
        e.event = Event::support_end;
      }
    }
    // The event angle's tangent for turn_verdict: a_step's, or a_end's = atan2(v.y, x).
    Event_angle<Real> order;
    order.tan = sa.tan_step;
    if (e.event == Event::support_end) {
      const Real x = dir < 0 ? v.x : -v.x;
      order.tan = x > 0 && v.y >= 0 ? v.y / x : std::numeric_limits<Real>::quiet_NaN();
    }
    const Real tangent_angle = Real(tangent_angle_);
    const Candidate* hit = nullptr;
    const Candidate* blocker = nullptr;
    const Candidate* eq_blocker = nullptr;
    const double tx = static_cast<double>(e.t.x), ty = static_cast<double>(e.t.y);
    // Candidates the step's arc cannot reach (Arc_reach). The arc is q(th) = cj
    // + R u(th), th in [0, a_step], u(0) = v / |v|; with m = q(0) + (delta / 2)
    // t (delta = R a_step), |q(th) - m|^2 = R^2 ((sin th - a/2)^2 + (1 - cos
    // th)^2) <= (delta / 2)^2 (1 + a^2) for a = a_step < 1 (then 0 <= sin th <=
    // a and 1 - cos th <= a^2 / 2), so every arc point is within arc_pad - 1e-9
    // - slack_ of m. The crossings circle_intersections computes lie within a
    // few ulps of both circles (the half chord's rounding moves them along the
    // common tangent; the clamp of a tangent pair moves them by ulps), and
    // swept_angle gives their angle to a few ulps. So for a candidate not
    // touching i whose center is farther than Rk + arc_pad from m, no crossing
    // has an angle in [0, a_step]: every angle swept_angle gives exceeds a_step
    // >= e.angle, and the loop below would `continue` or not take it either
    // way. Such a candidate is skipped before circle_intersections; the event
    // is the same. (m is computed at the first candidate that needs it: most
    // rolls have none.)
    const bool cull = sa.filter;
    bool have_m = false;
    Arc_reach m{0, 0};
    if (defer.size() < cand.size()) defer.resize(cand.size());  // (grows only: no capacity checks below)
    Deferred* deferred_end = defer.data();
    for (const auto& c : cand) {
      const int k = c.id;
      if (k == j && c.shift == shift_j) continue;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      const Contact contact = classify(xi, yi, xk, yk, ri + p_.r[k], e, tx, ty, sa);
      if (contact == Contact::into) {
        if ((!eq_blocker || precedes(c, *eq_blocker, ord_)) &&
            geo::is_held_by_disks<exact>({xi, yi}, {p_.x[j] + shift_j, yj}, {xk, yk}))
          eq_blocker = &c;
        if (!blocker || precedes(c, *blocker, ord_)) blocker = &c;
        continue;
      }
      if (contact == Contact::away) continue;
      *deferred_end++ = {&c, contact == Contact::touching};
    }
    // A roll blocked at once does not move (apply reads the blockers, the
    // wall and the base, never the event on the arc): with a blocker the
    // crossings of the other candidates cannot change the move.
    if (blocker) deferred_end = defer.data();
    for (const Deferred* dp = defer.data(); dp != deferred_end; ++dp) {
      const Deferred& dc = *dp;
      const Candidate& c = *dc.c;
      const bool touching = dc.touching;
      const int k = c.id;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      const double Rk = ri + p_.r[k];
      if (!touching && cull) {
        if (!have_m) {
          m = arc_reach(xj, yj, e, tx, ty);
          have_m = true;
        }
        if (m.beyond(xk, yk, Rk, sa.arc_pad)) continue;
      }
      // The crossings of the rolling circle with k's reach. Outside it now, the
      // first crossing along the roll enters it; touching it (tangent or moving
      // away), only the far crossing counts, unless it is the near crossing of a
      // tangent contact.
      geo::Vec<Real> P, Q;
      const geo::Vec<Real> ck{Real(xk), Real(yk)};
      if (!geo::circle_intersections<Real>(e.cj, e.R, ck, Real(Rk), P, Q)) continue;
      const geo::Vec<Real> oP{P.x - e.cj.x, P.y - e.cj.y}, oQ{Q.x - e.cj.x, Q.y - e.cj.y};
      // A crossing whose chord from the start is longer than the step's (by far
      // more than rounding) lies at an angle beyond a_step either way round: it
      // cannot be the event, and its angle (an atan2) is not needed. The choice
      // between the two crossings is then the same as with both angles known.
      const Real chord_P = sq(P.x - Real(xi)) + sq(P.y - Real(yi)), chord_Q = sq(Q.x - Real(xi)) + sq(Q.y - Real(yi));
      const bool far_P = sa.filter && chord_P > sa.far_chord2, far_Q = sa.filter && chord_Q > sa.far_chord2;
      if (far_P && far_Q) continue;
      // Touching: only the crossing farther from the start (either way round) counts.
      if (touching && ((far_P && chord_Q <= sa.near_chord2) || (far_Q && chord_P <= sa.near_chord2))) continue;
      bool take_P;
      if (sa.filter) {  // the decision without atan2 where it is certain (see Turn)
        const Verdict d = turn_verdict(touching, far_P, far_Q, v, oP, oQ, dir, tangent_angle, order);
        if (d == Verdict::reject) continue;
        if (d != Verdict::exact) {
          take_P = d == Verdict::take_P;
          e.event = Event::disk;
          hit = &c;
          e.hit_pos = take_P ? P : Q;
          order.take(take_P ? oP : oQ, take_P ? order.t_P : order.t_Q);
          continue;
        }
      }
      order.settle(v, dir, e.angle);
      Real aP, aQ;
      if (touching) {
        aP = geo::swept_angle<Real>(v, oP, dir);
        aQ = geo::swept_angle<Real>(v, oQ, dir);
        take_P = dist0(aP) > dist0(aQ);
      } else if (far_P) {
        aQ = geo::swept_angle<Real>(v, oQ, dir);
        aP = aQ;
        take_P = false;
      } else if (far_Q) {
        aP = geo::swept_angle<Real>(v, oP, dir);
        aQ = aP;
        take_P = true;
      } else {
        aP = geo::swept_angle<Real>(v, oP, dir);
        aQ = geo::swept_angle<Real>(v, oQ, dir);
        take_P = aP <= aQ;
      }
      const Real a = take_P ? aP : aQ;
      if (touching && dist0(a) <= tangent_angle) continue;
      if (a < e.angle || (a == e.angle && e.event == Event::disk && precedes(c, *hit, ord_))) {
        e.angle = a;
        e.event = Event::disk;
        hit = &c;
        e.hit_pos = take_P ? P : Q;
        order.set_known(Turn<Real>::of(v, take_P ? oP : oQ, dir));
      }
    }
    if (hit) {
      e.hit = hit->id;
      e.hit_shift = hit->shift;
    }
    if (blocker) e.blocker = blocker->id;
    if (eq_blocker) e.eq_blocker = eq_blocker->id;
    // Walls: the one the roll moves toward.
    if (!periodic_) {
      const Wall_ahead w = wall_ahead(xi, ri, dir);
      const double into = dir < 0 ? tx : -tx;
      if (w.touching) {
        if (into > dir_tol_) e.wall_block = true;
      } else if (w.in_reach(xj, e.R)) {
        const auto o = geo::circle_at_x<Real>(e.cj, e.R, Real(w.xw));
        const Real a = geo::swept_angle<Real>(v, o, dir);
        order.settle(v, dir, e.angle);
        if (a < e.angle) {
          e.angle = a;
          e.event = Event::wall;
          e.hit_pos = {Real(w.xw), e.cj.y + o.y};
        }
      }
      e.wall = dir < 0 ? support_right : support_left;
    }
    if (slopes_.on()) {
      const auto h = slopes_.roll_ahead(xi, yi, ri, e, tx, ty, slope_far_);
      if (h.block != support_none) {
        e.slope_block = true;
        e.slope = h.block;
      } else if (h.wall != support_none) {
        order.settle(v, dir, e.angle);
        if (h.angle < e.angle) {
          e.angle = h.angle;
          e.event = Event::slope;
          e.slope = h.wall;
          e.hit_pos = h.pos;
        }
      }
    }
    // The base level y = r_i, reachable only when the support's center is below it.
    const Base_ahead b = base_ahead(yi, ri);
    if (b.touching) {
      if (-ty > dir_tol_) e.base_block = true;
    } else if (b.in_reach(yj)) {
      const auto o = geo::circle_at_y<Real>(e.cj, e.R, Real(ri), side);
      const Real a = geo::swept_angle<Real>(v, o, dir);
      order.settle(v, dir, e.angle);
      if (a < e.angle) {
        e.angle = a;
        e.event = Event::base;
        e.hit_pos = {e.cj.x + o.x, Real(ri)};
      }
    }
    return e;
  }

  // What the event e of a roll of i does (docs/protocol.md section 2, traps 1 and 3), told
  // to fx: exit() (it leaves through the aperture), move(x, y) (wrapped into
  // the period; the dependents released), fall() (it starts to fall), set_s1,
  // set_s2 (its supports). Blocked at once, it does not move.
  template <class Effects>
  void apply(int i, const Roll_event<Real>& e, Effects&& fx) {
    const double xi = p_.x[i], yi = p_.y[i];
    const int j = e.j;
    // Blocked at once: no displacement, so nobody is released (trap 1).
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
    if (e.wall_block && geo::is_in_equilibrium<exact>({xi, yi}, normal_of(j, e.xj - p_.x[j]), normal_of(e.wall, 0))) {
      fx.set_s2(e.wall);
      return;
    }
    if (e.slope_block && geo::is_in_equilibrium<exact>({xi, yi}, normal_of(j, e.xj - p_.x[j]), normal_of(e.slope, 0))) {
      fx.set_s2(e.slope);
      return;
    }
    if (e.blocker >= 0) {
      // Trap 3: continue on the disk that blocks, not on the one that is blocked.
      fx.set_s1(e.blocker);
      fx.set_s2(support_none);
      return;
    }
    if (e.slope_block) {  // it slides down the hopper wall
      fx.set_s1(e.slope);
      fx.set_s2(support_none);
      return;
    }
    if (e.wall_block) {
      fx.fall();  // a wall alone holds nothing
      return;
    }
    // Move to the first event on the arc.
    double nx, ny;
    if (e.event == Event::step) {
      step_end(e, nx, ny);
    } else if (e.event == Event::support_end) {
      nx = static_cast<double>(e.cj.x + e.R * e.side);
      ny = p_.y[j];
    } else {
      nx = static_cast<double>(e.hit_pos.x);
      ny = static_cast<double>(e.hit_pos.y);
    }
    if (e.event == Event::base && over_aperture(nx)) {
      fx.exit();
      return;
    }
    if (periodic_) nx -= width_ * std::floor(nx / width_);
    fx.move(nx, ny);
    switch (e.event) {
      case Event::support_end: fx.fall(); break;
      case Event::base:
        fx.set_s1(support_base);
        fx.set_s2(support_none);
        break;
      case Event::wall:
        if (geo::is_in_equilibrium<exact>({nx, ny}, normal_of(j, image_shift(j, nx)), normal_of(e.wall, 0)))
          fx.set_s2(e.wall);
        break;
      case Event::slope:  // not held: it keeps j, and the next roll, blocked by the wall, slides
        if (geo::is_in_equilibrium<exact>({nx, ny}, normal_of(j, image_shift(j, nx)), normal_of(e.slope, 0)))
          fx.set_s2(e.slope);
        break;
      case Event::disk: {
        const double xk = p_.x[e.hit] + e.hit_shift;
        if (geo::is_held_by_disks<exact>({nx, ny}, {p_.x[j] + image_shift(j, nx), p_.y[j]}, {xk, p_.y[e.hit]})) {
          fx.set_s2(e.hit);
        } else if (geo::compare_y({xk, p_.y[e.hit]}, {e.xj, p_.y[j]}) < 0) {
          fx.set_s1(e.hit);  // the lower of the two carries the roll on
        }
        break;
      }
      default: break;
    }
  }

 private:
  // The contact normal of support s (a disk: its image shifted by `shift` in x).
  geo::Contact_normal normal_of(Support s, double shift) const {
    return support_normal(p_, s, is_disk(s) ? p_.x[s] + shift : 0.0);
  }
  // Shift of the image of disk j nearest to x.
  double image_shift(int j, double x) const { return p_.container.nearest_image_x(p_.x[j], x) - p_.x[j]; }

  const Packing& p_;
  double tol_, dir_tol_;
  bool dir_tol_nonneg_;  // dir_tol_ >= 0 (classify)
  double tangent_angle_, delta_, width_;
  bool periodic_;
  double slack_ = 0, r_max_ = 0;
  double slope_far_ = delta_ + 1e-9;  // a hopper wall farther is beyond the step (Slope_rule::roll_ahead)
  double hole_lo_ = std::numeric_limits<double>::infinity(), hole_hi_ = -std::numeric_limits<double>::infinity();
  Slope_rule<Policy> slopes_;
  const int* ord_ = nullptr;
  Step_angle<Real> step_angle_;
  std::vector<Deferred> defer_;  // the candidates whose crossings find_event searches (it only grows)
};

}  // namespace silo::engine

// The order of the roll search's crossing angles without atan2 (Turn,
// Event_angle, turn_verdict), used by the event search of core/engine/roll.h.
#pragma once
#include <limits>

#include "geometry/motion.h"

namespace silo::engine {

// The order of crossing angles without atan2 (Roll_rule::find_event). swept_angle(v,
// w, dir) is a = atan2(y, x), y = cross(v, w) dir, x = dot(v, w), plus 2 pi if
// negative; the roll search only compares such angles (with each other, with
// the step's angle a_step < 1 and with the tangent tolerance), and nothing after
// it reads the event's angle. For x > 0 the tangent t = |y| / x orders them:
//  - ahead (y >= 0, -0 included): a = atan2(y, x) in [0, pi/2], a = atan(y / x)
//    within an ulp (glibc's atan2 and tan are accurate to about an ulp);
//  - behind (y < 0): a = fl(2 pi - atan(t)) in [3 pi / 2, 2 pi], above any
//    angle of the step (< 1); dist0(a) = 2 pi - a is exact (Sterbenz) and
//    within 2^-51 (half an ulp of 2 pi) of atan(t), times 1 +- 2^-52;
//  - x <= 0 (or t too small to be normal): unknown, atan2 decides.
// t itself is y / x to half an ulp. Decisions (turn_verdict) are taken only
// where the tangents differ by far more than these errors (relative margin
// turn_mu where both sides are angles known to an ulp relative: atan is
// increasing and, on [0, 1.6], its slope 1 / (1 + t^2) is at least 1 / 3.6, so
// a relative gap mu in t leaves a relative gap of at least mu / 3.6 in the
// angles, far above 2 ulps; absolute margin turn_tau where an angle is known
// only to 2^-51 absolute, the tangents then being at most 1, slope at least
// 1 / 2). In between atan2 is computed and compared exactly as before, so every
// decision, ties (which need equal angles, so fall in between) included, is the
// atan2 comparison's.
template <class Real>
struct Turn {
  Real t = 0;
  int kind = 0;  // +1 ahead, -1 behind, 0 unknown
  static Turn of(geo::Vec<Real> v, geo::Vec<Real> w, int dir) {
    const Real cross = v.x * w.y - v.y * w.x;  // (swept_angle's expressions)
    const Real dot = v.x * w.x + v.y * w.y;
    const Real y = cross * dir, x = dot;
    Turn r;
    if (x > 0) {
      if (y >= 0) {
        r.t = y / x;
        r.kind = 1;
      } else {
        r.t = -y / x;
        r.kind = r.t >= std::numeric_limits<Real>::min() ? -1 : 0;
      }
    }
    return r;
  }
};
constexpr double turn_mu = 1e-12, turn_tau = 1e-13;

// The event angle of the roll search as far as it is known: `tan`, the tangent
// of its angle (t above; NaN: none, comparisons go to atan2), and whether
// e.angle holds the angle itself (else w is the offset of the crossing taken,
// whose swept_angle gives it: settle, when a comparison needs it).
template <class Real>
struct Event_angle {
  Real tan;
  bool is_known = true;
  geo::Vec<Real> w{0, 0};  // (set by take before settle reads it; zeroed for the compiler's flow analysis)
  Real t_P = 0, t_Q = 0;  // the tangents of the crossings of the last turn_verdict
  void take(geo::Vec<Real> w_taken, Real t) {
    w = w_taken;
    tan = t;
    is_known = false;
  }
  void set_known(const Turn<Real>& k) {
    tan = k.kind > 0 ? k.t : std::numeric_limits<Real>::quiet_NaN();
    is_known = true;
  }
  void settle(geo::Vec<Real> v, int dir, Real& angle) {
    if (is_known) return;
    angle = geo::swept_angle<Real>(v, w, dir);
    is_known = true;
  }
  // +1: the crossing's angle certainly exceeds the event's; -1: certainly below it; 0: unknown.
  int versus(const Turn<Real>& k) const {
    if (k.kind < 0) return 1;  // behind: above the step's angle
    if (k.kind == 0) return 0;
    if (k.t > tan * Real(1 + turn_mu) + std::numeric_limits<Real>::min()) return 1;
    if (k.t < tan * Real(1 - turn_mu)) return -1;
    return 0;
  }
};

enum class Verdict { reject, take_P, take_Q, exact };

// What the atan2 comparisons of Roll_rule::find_event decide for the crossings P, Q
// (offsets oP, oQ from the support's center) of one candidate, when that is
// certain (see Turn); exact: compute the angles. Only for a step angle below 1
// (then every event angle is below 1, below any angle behind or with x <= 0).
//  - Touching: the crossing with the larger dist0 (tangents apart by turn_tau,
//    both at most 1); skipped if behind (dist0 within the tangent tolerance or
//    its angle above the event's) or if its dist0 is certainly within the
//    tangent tolerance; else it must be certainly beyond the tolerance (atan t
//    >= t - t^3 / 3) and certainly below or above the event's angle.
//  - Not touching: the crossings not far (chord) certainly above the event's
//    angle are dropped; of the rest, one certainly below it is taken; two
//    certainly below it are ordered by their tangents (margin turn_mu: the
//    smaller angle, so never a tie).
template <class Real>
[[gnu::always_inline]] inline Verdict turn_verdict(bool touching, bool far_P, bool far_Q, geo::Vec<Real> v, geo::Vec<Real> oP, geo::Vec<Real> oQ,
                     int dir, Real tangent_angle, Event_angle<Real>& ev) {
  if (touching) {
    const Turn<Real> p = Turn<Real>::of(v, oP, dir), q = Turn<Real>::of(v, oQ, dir);
    if (p.kind == 0 || q.kind == 0 || p.t > 1 || q.t > 1) return Verdict::exact;
    bool P_farther;
    if (p.t > q.t + Real(turn_tau))
      P_farther = true;
    else if (q.t > p.t + Real(turn_tau))
      P_farther = false;
    else
      return Verdict::exact;
    const Turn<Real>& k = P_farther ? p : q;
    if (k.kind < 0 || k.t + Real(turn_tau) < tangent_angle) return Verdict::reject;
    if (!(k.t - k.t * k.t * k.t / 3 - Real(turn_tau) > tangent_angle)) return Verdict::exact;
    const int r = ev.versus(k);
    if (r > 0) return Verdict::reject;
    if (r == 0) return Verdict::exact;
    ev.t_P = p.t;
    ev.t_Q = q.t;
    return P_farther ? Verdict::take_P : Verdict::take_Q;
  }
  if (far_P || far_Q) {  // (not both: the caller skips those)
    const Turn<Real> k = Turn<Real>::of(v, far_P ? oQ : oP, dir);
    const int r = ev.versus(k);
    if (r > 0) return Verdict::reject;
    if (r == 0) return Verdict::exact;
    ev.t_P = ev.t_Q = k.t;
    return far_P ? Verdict::take_Q : Verdict::take_P;
  }
  const Turn<Real> p = Turn<Real>::of(v, oP, dir), q = Turn<Real>::of(v, oQ, dir);
  const int rp = ev.versus(p), rq = ev.versus(q);
  ev.t_P = p.t;
  ev.t_Q = q.t;
  if (rp > 0 && rq > 0) return Verdict::reject;
  if (rp > 0) return rq < 0 ? Verdict::take_Q : Verdict::exact;
  if (rq > 0) return rp < 0 ? Verdict::take_P : Verdict::exact;
  if (rp < 0 && rq < 0) {
    if (p.t < q.t * Real(1 - turn_mu)) return Verdict::take_P;
    if (p.t > q.t * Real(1 + turn_mu)) return Verdict::take_Q;
  }
  return Verdict::exact;
}

}  // namespace silo::engine

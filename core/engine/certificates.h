// The clearance certificates (docs/model.md, "Clearance certificates"): a
// roll of a disk provably clear of every disk but its support skips the event
// search. The engine (core/deposition.cpp: roll, certify, certified_roll)
// makes and uses them; the tests of the certified step are the roll rule's own
// (core/engine/roll.h).
//
// A roll of i whose disk is clear of every disk but its support always ends
// as a plain step (Event::step, nothing blocking, nothing released); the
// certificate lets such rolls skip gather, the event search and the release
// of dependents. The rule (docs/model.md, "Clearance certificates"):
//  - At a full event search of i in sweep s0 (before its move), C is the least
//    gap from i to the index's disks other than the support's image rolled on
//    (support, shift): exactly over i's near list, and for the disks outside
//    it reach + k - r_max - (m + (s0 - b) + 1) step_bound (the list,
//    built at sweep b with its skin k, had no other disk within r_i + reach
//    + k; m: i's moves since; counting as in gather, Near_lists::closing). Disks
//    enter the index only by wake (Engine::on_insert voids the certificates within
//    r_max + reach + skin_cap, so a disk entering farther away starts at
//    least reach + skin_cap - r_max >= reach + k - r_max from i); removed
//    disks only add clearance.
//  - Every move is at most step_bound long and each disk moves at most once
//    per sweep, so before i's move in sweep s > s0 every gap counted is at
//    least C - (2 (s - s0) + 1) step_bound. The certificate covers the sweeps
//    in which that exceeds step_bound + tol + margin. Then along the step
//    (at most step_bound long) no disk comes within tol + margin of i: no
//    candidate touches i or is crossed, and margin is far above the rounding
//    of every test of the search, so the disk part of the search returns
//    nothing, bit for bit.
//  - No dependents: a disk that has i as a support touched i when the support
//    was recorded, and stays so until i moves (which releases it) or it rolls
//    on i (staying in contact); so while the certificate holds only the
//    support itself can depend on i, and the certified step releases it as
//    the full path does (dependents_touch checks the supports given at the
//    start).
//  - Hopper walls: they do not move, so before i's move in sweep s the gap from
//    i to a wall's line is at least Cw - (s - s0) step_bound (Cw: the least gap at
//    s0, Slope_rule::wall_gap); the certificate also needs that to exceed
//    step_bound + tol + margin, and then the roll's wall search finds nothing
//    (no wall touched; every crossing with a contact line beyond the step's angle).
//  - The rest of the search is cheap and done each certified step with the
//    current positions (Engine::certified_roll): the side (0: the full search draws a
//    coin), the support's end, walls and base; anything that could be an
//    event takes the full path. The position is computed by the full path's
//    own code (Roll_rule::step_end), so the bits are the same.
//  - Watched disks: up to max_watched disks of the near list too near to be
//    counted in C are left out of it and put through the search's own tests at
//    every certified step instead (watched_pass, Roll_rule::passes_over); a watched disk that was a
//    candidate and depends on i is released (Engine::release_watched).
//  - Void: the support or its image changed (checked), a move longer than a
//    step (a periodic wrap: Near_lists::void_all_from), a disk entering the index nearby
//    (Engine::on_insert), every full search (made anew). Only Engine::run makes and uses
//    certificates (its sweeps bound every disk's moves; single steps do not).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/engine/roll.h"
#include "core/engine/slot_pool.h"
#include "core/engine/types.h"
#include "core/packing.h"

namespace silo::engine {

constexpr int max_watched = 2;

struct Certificate {
  std::int64_t until = stale_sweep;  // the last sweep whose move it covers
  std::int64_t built = stale_sweep;  // the sweep it was made (void if before the near lists' epoch)
  double shift = 0;                  // the image shift of the support excluded
  Support support = support_none;    // the support excluded
  int watched = 0;                   // watch[0, watched): near-list disks not counted in C
  Candidate watch[max_watched];
};

// The run's bounds a certificate is made with: the longest move, the contact
// tolerance and the margin of every test for rounding.
struct Clearance_bounds {
  double step_bound, tol, margin;
};

// The certificates of one run: at most one per disk, stored only for the
// disks that have one (core/engine/slot_pool.h; a dense array cost 64 bytes per
// disk of a large bed, where few disks hold a certificate at once). The sink
// holds none (until stale: voiding writes it again); a disk keeps its entry
// for its next certificate, and the entries whose certificate is void or has
// expired are collected (from engine::Checks::pool_collect_min entries on).
// Having no certificate and having a void or expired one are the same to the
// engine (every use tests until >= sweep first), so where they are stored
// changes nothing but the memory.
class Certificates {
 public:
  // n disks without certificates (collect_min: the pool is not collected while smaller).
  void start(std::size_t n, std::size_t collect_min) { pool_.start(n, collect_min); }
  // i's certificate (until < the current sweep if it has none: void, expired or the sink's).
  const Certificate& operator[](int i) const { return pool_[i]; }
  void void_one(int i) { pool_[i].until = stale_sweep; }
  // Certificate c covers a roll on `support` in `sweep` (epoch: the near lists').
  static bool holds(const Certificate& c, Support support, std::int64_t sweep, std::int64_t epoch) {
    return c.until >= sweep && c.built >= epoch && c.support == support;
  }
  // Entries in use (for tests: the certificates stored, void and expired ones not yet collected).
  std::size_t stored() const { return pool_.stored(); }

  // The certificate of i, made at a full search in `sweep` (after gather)
  // before its move on the image (support, shift); near: i's near list, outside:
  // a lower bound on the gap from i to the index's disks outside it; walls: the
  // least gap from i to the hopper walls' lines (infinite without a hopper).
  // (Made only when the support is the only candidate: any other candidate is
  // within reach - r_k of i, a small gap unless radii differ widely.) i's
  // former certificate, if any, stays as it was when none is made (the engine
  // voids it first).
  [[gnu::always_inline]] void make(int i, Support support, double shift, std::span<const Candidate> near,
                                   double outside, double walls, const Packing& p, const char* removed,
                                   const Clearance_bounds& b, std::int64_t sweep) {
    Candidate watch[max_watched];
    int watched = 0;
    // (Rebuilding an aged list to lengthen the certificate costs more than it saves.)
    const double clear = list_clearance(i, support, shift, near, outside, p, removed, b, watch, watched);
    // Sweeps s > s0 with clear - (2 (s - s0) + 1) step_bound > step_bound + tol + margin,
    // and walls - (s - s0) step_bound > step_bound + tol + margin (the walls do not move).
    double x = (clear - 2 * b.step_bound - b.tol - b.margin) / (2 * b.step_bound);
    // (walls >= clear: the disks' bound is the lower, or none holds.)
    if (walls < clear) x = std::min(x, (walls - b.step_bound - b.tol - b.margin) / b.step_bound);
    if (!(x > 1)) return;
    // (A void or expired certificate, until < sweep, never holds again: sweeps only advance.)
    Certificate& c = pool_.has(i) ? pool_[i] : pool_.take(i, [sweep](const Certificate& e) { return e.until < sweep; });
    c.until = sweep + static_cast<std::int64_t>(std::ceil(x)) - 1;
    c.built = sweep;
    c.support = support;
    c.shift = shift;
    c.watched = watched;
    for (int w = 0; w < watched; ++w) c.watch[w] = watch[w];
  }

 private:
  Slot_pool<Certificate> pool_;

  // min(bound, the least gap from i to the disks of its near list, the
  // support's image and the watched disks aside); 0 as soon as a gap is too
  // small for a certificate. The disks of the list nearer than too_small (at
  // most max_watched of them) are watched instead (watch[0, watched): the
  // certificate's watch), checked at every
  // certified step by the search's own tests (watched_pass).
  [[gnu::always_inline]] static double list_clearance(int i, Support support, double shift,
                                                      std::span<const Candidate> near, double bound, const Packing& p,
                                                      const char* removed, const Clearance_bounds& b,
                                                      Candidate* watch, int& watched) {
    const double xi = p.x[i], yi = p.y[i], ri = p.r[i];
    const double too_small = 4 * b.step_bound + b.tol + b.margin;  // (covers no sweep)
    double clear = bound;
    watched = 0;
    for (const Candidate& k : near) {
      if ((k.id == support && k.shift == shift) || removed[k.id]) continue;
      const double dx = p.x[k.id] + k.shift - xi, dy = p.y[k.id] - yi, R = ri + p.r[k.id];
      const double d2 = dx * dx + dy * dy;
      if (d2 <= (R + too_small) * (R + too_small)) {
        if (watched == max_watched) return 0;
        watch[watched++] = k;
        continue;
      }
      if (d2 < (R + clear) * (R + clear)) clear = std::min(clear, std::sqrt(d2) - R);
    }
    return clear;
  }
};

// The watched disks of i's certificate c pass the event search of the roll
// framed in e (dir, v, R set; vlen = |v|): each is either no candidate (within
// `radius` = r_i + reach: gather's test) or one the search passes over without
// effect (Roll_rule::passes_over). Returns -1 if one does not, else the bits of
// the watched disks that are candidates.
template <class Policy>
[[gnu::noinline]] int watched_pass(Roll_rule<Policy>& rule, const Certificate& c, const Packing& p,
                                   const char* removed, int i, const Roll_event<typename Policy::Real>& e,
                                   typename Policy::Real vlen, double radius) {
  using Real = typename Policy::Real;
  const double xi = p.x[i], yi = p.y[i], yj = p.y[e.j];
  const double r2 = radius * radius;
  const Step_angle<Real>& sa = rule.step_angle(e.R);
  const geo::Vec<Real> t = Roll_rule<Policy>::tangent(e.v, vlen, e.dir);
  const double tx = static_cast<double>(t.x), ty = static_cast<double>(t.y);
  int candidates = 0;
  for (int w = 0; w < c.watched; ++w) {
    const Candidate& cw = c.watch[w];
    const int k = cw.id;
    if (removed[k]) continue;
    const double xk = p.x[k] + cw.shift, yk = p.y[k];
    {
      const double dx = xk - xi, dy = yk - yi;
      if (!(dx * dx + dy * dy <= r2)) continue;  // (gather's filter)
    }
    candidates |= 1 << w;
    if (!rule.passes_over(i, e.xj, yj, k, xk, yk, e, tx, ty, sa)) return -1;
  }
  return candidates;
}

// Every disk support recorded at the start is within step_bound of the disk
// (supports the engine records touch; a file could give others).
inline bool dependents_touch(const Packing& p, double step_bound) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Support s : {p.s1[i], p.s2[i]}) {
      if (!is_disk(s)) continue;
      const double xs = p.container.nearest_image_x(p.x[s], p.x[i]);
      const double dx = xs - p.x[i], dy = p.y[s] - p.y[i];
      if (!(std::sqrt(dx * dx + dy * dy) - p.r[i] - p.r[s] <= step_bound)) return false;
    }
  return true;
}

}  // namespace silo::engine

// The deposition engine. Layout: per-disk hot state lives in the Packing's
// arrays (x, y, r, s1, s2) plus a few engine arrays (fall anchors, flags); the
// active set holds the unstable disks that are not in the lazy free-fall group.
#include "core/deposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/random.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"

namespace silo {

namespace {

using geo::Point;

constexpr double two_pi = 2.0 * M_PI;

enum class Event { none, step, support_end, disk, wall, base, leave };

struct Candidate {
  int id;
  double shift;
};

}  // namespace

namespace detail {

class Engine {
 public:
  Engine(Packing& p, const Deposition_options& o) : p_(p), o_(o), rng_(o.seed, 0x5e1f) {
    const std::size_t n = p_.size();
    width_ = p_.container.width;
    periodic_ = p_.container.periodic;
    r_max_ = 0;
    for (double r : p_.r) r_max_ = std::max(r_max_, r);
    tol_ = o_.tolerances.contact;
    reach_ = r_max_ + o_.delta + 2 * tol_ + 1e-9;
    index_ = geo::make_index(o_.index, width_, periodic_, r_max_ + reach_, n);
    anchor_.assign(n, 0.0);
    steps_.assign(n, 0);
    removed_.assign(n, 0);
    in_active_.assign(n, 0);
    in_group_.assign(n, 0);
  }

  // One move of disk i, as a sweep would make it (for tests and diagnostics).
  void single_step(int i) {
    if (!set_up_) {
      setup();
      set_up_ = true;
    }
    if (!removed_[i] && !is_stable(i)) step(i);
  }
  bool is_removed(int i) const { return removed_[i] != 0; }

  Deposition_result run() {
    setup();
    Deposition_result result;
    std::int64_t idle = 0;
    std::vector<int> visit;
    while (true) {
      wake_group();
      // Disks unstable at the start of the sweep, lowest center first.
      std::size_t kept = 0;
      for (const int i : active_) {
        if (!removed_[i] && !is_stable(i)) active_[kept++] = i;
        else in_active_[i] = 0;
      }
      active_.resize(kept);
      const std::size_t group_left = group_count_;
      if (active_.empty()) {
        if (group_left == 0) break;
        skip_to_next_wake();
        continue;
      }
      // The previous sweep's order is nearly right (disks move by at most delta),
      // so an insertion sort costs little more than a pass.
      auto lower = [&](int a, int b) { return p_.y[a] < p_.y[b] || (p_.y[a] == p_.y[b] && a < b); };
      for (std::size_t k = 1; k < active_.size(); ++k) {
        const int v = active_[k];
        std::size_t m = k;
        for (; m > 0 && lower(v, active_[m - 1]); --m) active_[m] = active_[m - 1];
        active_[m] = v;
      }
      visit.assign(active_.begin(), active_.end());
      moved_this_sweep_ = false;
      for (const int i : visit) {
        if (removed_[i] || is_stable(i)) continue;
        step(i);
      }
      stats_.lazy_moves += static_cast<std::int64_t>(group_left);
      ++stats_.sweeps;
      ++sweep_;
      idle = moved_this_sweep_ ? 0 : idle + 1;
      if (idle > o_.max_idle_sweeps) report_stall();
      if (o_.progress && stats_.sweeps % o_.progress_every == 0) o_.progress(progress());
    }
    if (o_.progress) o_.progress(progress());
    result.stats = stats_;
    result.removed = removed_order_;
    compact();
    return result;
  }

 private:
  // ----- state ------------------------------------------------------------
  bool is_stable(int i) const {
    return p_.s1[i] == support_base || (p_.s1[i] != support_none && p_.s2[i] != support_none);
  }
  Point center(int i) const { return {p_.x[i], p_.y[i]}; }

  void activate(int i) {
    if (!in_active_[i]) {
      in_active_[i] = 1;
      active_.push_back(i);
    }
  }
  void start_fall(int i) {
    p_.s1[i] = support_none;
    p_.s2[i] = support_none;
    anchor_[i] = p_.y[i];
    steps_[i] = 0;
  }

  // ----- setup and the lazy free-fall group ---------------------------------
  // Group disks fall in lock-step without being moved: at sweep k a member is at
  // anchor - (k - base) delta, the position the eager fall computes. A member is
  // woken (made an ordinary active disk) before anything can reach it: its
  // clearance to every non-member and to the base shrinks by at most 2 delta per
  // sweep (it falls delta, the other moves at most delta), so a clearance c is
  // safe for floor((c - margin) / (2 delta)) sweeps; members are re-examined then.
  // Members never approach each other (they move together), so the group holds
  // only disks that start clear of every other disk by more than 2 delta.
  void setup() {
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i) {
      // A wall alone holds nothing.
      if (is_wall(p_.s1[i]) && p_.s2[i] == support_none) p_.s1[i] = support_none;
      if (p_.s1[i] == support_none) start_fall(static_cast<int>(i));
    }
    std::vector<char> member(n, 0);
    margin_ = 2 * tol_ + 1e-9;
    if (o_.lazy_free_fall) {
      frame_ = geo::make_grid_index(width_, periodic_, 2 * r_max_ + wake_reach, n);
      for (std::size_t i = 0; i < n; ++i) frame_->insert(static_cast<int>(i), center(static_cast<int>(i)));
      std::vector<geo::Neighbor> near;
      for (std::size_t i = 0; i < n; ++i) {
        if (p_.s1[i] != support_none) continue;
        near.clear();
        frame_->query(center(static_cast<int>(i)), p_.r[i] + r_max_ + 2 * o_.delta + 2 * tol_, -1, near);
        bool clear = true;
        for (const auto& nb : near) {
          if (nb.id == static_cast<int>(i)) continue;
          const double dx = p_.x[nb.id] + nb.shift_x - p_.x[i], dy = p_.y[nb.id] - p_.y[i];
          const double reach = p_.r[i] + p_.r[nb.id] + 2 * o_.delta + 2 * tol_;
          if (dx * dx + dy * dy <= reach * reach) clear = false;
        }
        member[i] = clear;
      }
      for (std::size_t i = 0; i < n; ++i)
        if (!member[i]) frame_->remove(static_cast<int>(i));
    }
    base_sweep_.assign(n, 0);
    scheduled_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int id = static_cast<int>(i);
      if (member[i]) {
        in_group_[i] = 1;
        ++group_count_;
        base_sweep_[i] = 0;
        schedule(id, 0);
      } else {
        index_->insert(id, center(id));
        if (!is_stable(id)) activate(id);
      }
    }
    sweep_ = 0;
  }

  // Height of a group member at the start of the current sweep.
  double group_y(int g) const { return anchor_[g] - static_cast<double>(sweep_ - base_sweep_[g]) * o_.delta; }

  void schedule(int g, std::int64_t sweep) {
    scheduled_[g] = sweep;
    wake_queue_.push_back({sweep, g});
    std::push_heap(wake_queue_.begin(), wake_queue_.end(), later);
  }

  // Sweeps for which a clearance c stays safe.
  std::int64_t safe_sweeps(double c) const {
    if (!(c > margin_)) return 0;
    return static_cast<std::int64_t>(std::floor((c - margin_) / (2 * o_.delta)));
  }

  // Clearance of group member g to the base and to every disk not in the group.
  double clearance(int g) {
    const double y = group_y(g);
    double c = std::min(y - p_.r[g], wake_reach);
    nb_.clear();
    index_->query({p_.x[g], y}, p_.r[g] + r_max_ + wake_reach, -1, nb_);
    for (const auto& nb : nb_) {
      const double dx = p_.x[nb.id] + nb.shift_x - p_.x[g], dy = p_.y[nb.id] - y;
      c = std::min(c, std::sqrt(dx * dx + dy * dy) - p_.r[g] - p_.r[nb.id]);
    }
    nb_.clear();
    return c;
  }

  void wake_group() {
    while (!wake_queue_.empty() && wake_queue_.front().sweep <= sweep_) {
      std::pop_heap(wake_queue_.begin(), wake_queue_.end(), later);
      const Wake w = wake_queue_.back();
      wake_queue_.pop_back();
      if (!in_group_[w.id] || scheduled_[w.id] != w.sweep) continue;  // stale entry
      const std::int64_t safe = safe_sweeps(clearance(w.id));
      if (safe >= 1) schedule(w.id, sweep_ + safe);
      else wake(w.id);
    }
  }

  void wake(int g) {
    const double y = group_y(g);
    in_group_[g] = 0;
    --group_count_;
    steps_[g] = sweep_ - base_sweep_[g];
    const Point frame_pos{p_.x[g], p_.y[g]};
    p_.y[g] = y;
    frame_->remove(g);
    index_->insert(g, center(g));
    activate(g);
    // Members near g must now keep clear of it (it will soon slow down).
    std::vector<geo::Neighbor> near;
    frame_->query(frame_pos, p_.r[g] + r_max_ + wake_reach, -1, near);
    for (const auto& nb : near) {
      const int h = nb.id;
      const double dx = p_.x[h] + nb.shift_x - frame_pos.x, dy = p_.y[h] - frame_pos.y;
      const double c = std::sqrt(dx * dx + dy * dy) - p_.r[g] - p_.r[h];
      const std::int64_t at = sweep_ + safe_sweeps(c);
      if (at < scheduled_[h]) schedule(h, at);
    }
  }

  // Nothing is active: jump the group ahead to the next scheduled examination.
  void skip_to_next_wake() {
    std::int64_t next = sweep_ + 1;
    if (!wake_queue_.empty()) next = std::max(next, wake_queue_.front().sweep);
    stats_.lazy_moves += (next - sweep_) * static_cast<std::int64_t>(group_count_);
    stats_.sweeps += next - sweep_;
    sweep_ = next;
  }

  // ----- moves ---------------------------------------------------------------
  void step(int i) {
    ++stats_.moves;
    if (o_.numeric == geo::Numeric_mode::extended) step_in<long double>(i);
    else step_in<double>(i);
  }

  template <class Real>
  void step_in(int i) {
    const Support s = p_.s1[i];
    if (is_disk(s)) {
      roll<Real>(i);
    } else {
      if (s != support_none) start_fall(i);  // a wall alone holds nothing
      fall<Real>(i);
    }
  }

  void gather(int i) {
    cand_.clear();
    index_->query(center(i), p_.r[i] + reach_, i, nb_);
    for (const auto& nb : nb_)
      if (nb.id != i) cand_.push_back({nb.id, nb.shift_x});
    nb_.clear();
    // Canonical order, so that both index backends give identical runs.
    std::sort(cand_.begin(), cand_.end(),
              [](const Candidate& a, const Candidate& b) { return a.id < b.id || (a.id == b.id && a.shift < b.shift); });
  }

  template <class Real>
  void fall(int i) {
    ++stats_.falls;
    gather(i);
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double target = anchor_[i] - static_cast<double>(steps_[i] + 1) * o_.delta;
    double travel = yi - target;
    Event event = Event::step;
    int hit = -1;
    int blocker = -1;
    double blocker_dot = -1;
    bool blocked_by_base = false;
    const bool over_hole = p_.container.is_over_aperture(xi);
    if (!over_hole) {
      const double gap = yi - ri;
      if (gap <= tol_) blocked_by_base = true;
      else if (gap <= travel) {
        travel = gap;
        event = Event::base;
      }
    }
    double contact_y = 0;
    for (const auto& c : cand_) {
      const int k = c.id;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      if (!(yk < yi)) continue;  // level or above: a fall moves away from it
      const double R = ri + p_.r[k];
      const double dx = xk - xi, dy = yk - yi;
      const double d2 = dx * dx + dy * dy;
      const double touch = R + tol_;
      if (geo::compare_squared_distance({xi, yi}, {xk, yk}, touch * touch) <= 0) {
        const double dot = -dy / std::sqrt(d2);
        if (dot > o_.tolerances.direction && dot > blocker_dot) {
          blocker = k;
          blocker_dot = dot;
        }
        continue;
      }
      if (std::fabs(dx) >= R) continue;
      const double yc = static_cast<double>(geo::fall_contact_y<Real>(xi, xk, yk, R));
      const double t = yi - yc;
      if (t < travel) {
        travel = t;
        event = Event::disk;
        hit = k;
        contact_y = yc;
      }
    }
    if (blocked_by_base) {
      p_.s1[i] = support_base;
      p_.s2[i] = support_none;
      return;
    }
    if (blocker >= 0) {
      p_.s1[i] = blocker;
      p_.s2[i] = support_none;
      return;
    }
    const double y_new = event == Event::step ? target : event == Event::base ? ri : contact_y;
    if (over_hole && y_new < ri) {
      leave(i);
      return;
    }
    displace(i, xi, y_new);
    if (event == Event::step) {
      ++steps_[i];
    } else if (event == Event::base) {
      p_.s1[i] = support_base;
    } else {
      p_.s1[i] = hit;
    }
  }

  // Position of disk j's image nearest to x (periodic containers).
  double image_x(int j, double x) const {
    const double xj = p_.x[j];
    if (!periodic_) return xj;
    return xj + width_ * std::round((x - xj) / width_);
  }

  geo::Contact_normal normal_of(Support s, double shift) const {
    if (s == support_left) return geo::Contact_normal::axis(1, 0);
    if (s == support_right) return geo::Contact_normal::axis(-1, 0);
    if (s == support_base) return geo::Contact_normal::axis(0, 1);
    return geo::Contact_normal::disk({p_.x[s] + shift, p_.y[s]});
  }

  template <class Real>
  void roll(int i) {
    const int j = p_.s1[i];
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double xj = image_x(j, xi), yj = p_.y[j];
    const double shift_j = xj - p_.x[j];
    // Trap 2: a support whose center is not below ours holds nothing: fall now.
    if (geo::compare_y({xj, yj}, {xi, yi}) >= 0) {
      start_fall(i);
      fall<Real>(i);
      return;
    }
    ++stats_.rolls;
    gather(i);
    const Real R = Real(ri) + Real(p_.r[j]);
    const geo::Vec<Real> cj{Real(xj), Real(yj)};
    const geo::Vec<Real> v{Real(xi) - cj.x, Real(yi) - cj.y};
    int side = geo::compare_x({xi, yi}, {xj, yj});
    if (side == 0) side = rng_.coin() ? 1 : -1;  // exactly above: a side at random
    const int dir = side > 0 ? -1 : 1;           // right: clockwise; left: counter-clockwise
    using std::atan2, std::sqrt;
    const Real vlen = sqrt(v.x * v.x + v.y * v.y);
    const geo::Vec<Real> t = dir < 0 ? geo::Vec<Real>{v.y / vlen, -v.x / vlen} : geo::Vec<Real>{-v.y / vlen, v.x / vlen};
    const Real a_end = dir < 0 ? atan2(v.y, v.x) : atan2(v.y, -v.x);
    const Real a_step = Real(o_.delta) / R;
    Real best = a_step;
    Event event = Event::step;
    if (a_end <= a_step) {
      best = a_end;
      event = Event::support_end;
    }
    int hit = -1;
    double hit_shift = 0;
    geo::Vec<Real> hit_pos{0, 0};
    // Obstacles touched at the start that the motion goes into.
    int blocker = -1, eq_blocker = -1;
    bool base_block = false, wall_block = false;
    const double dir_tol = o_.tolerances.direction;
    for (const auto& c : cand_) {
      const int k = c.id;
      if (k == j && c.shift == shift_j) continue;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      const double Rk = ri + p_.r[k];
      const geo::Vec<Real> ck{Real(xk), Real(yk)};
      const double touch = Rk + tol_;
      const bool touching = geo::compare_squared_distance({xi, yi}, {xk, yk}, touch * touch) <= 0;
      if (touching) {
        const double wx = xk - xi, wy = yk - yi;
        const double dot = (static_cast<double>(t.x) * wx + static_cast<double>(t.y) * wy) / std::sqrt(wx * wx + wy * wy);
        if (dot > dir_tol) {
          if (eq_blocker < 0 &&
              geo::is_in_equilibrium({xi, yi}, normal_of(j, shift_j), geo::Contact_normal::disk({xk, yk})))
            eq_blocker = k;
          if (blocker < 0) blocker = k;
          continue;
        }
      }
      // The crossings of the rolling circle with k's reach. Outside it now, the
      // first crossing along the roll enters it; touching it (tangent or moving
      // away), only the far crossing counts, unless it is the near crossing of a
      // tangent contact.
      geo::Vec<Real> P, Q;
      if (!geo::circle_intersections<Real>(cj, R, ck, Real(Rk), P, Q)) continue;
      const geo::Vec<Real> oP{P.x - cj.x, P.y - cj.y}, oQ{Q.x - cj.x, Q.y - cj.y};
      const Real aP = geo::swept_angle<Real>(v, oP, dir), aQ = geo::swept_angle<Real>(v, oQ, dir);
      auto dist0 = [](Real a) { return std::min(a, Real(two_pi) - a); };
      const bool take_P = touching ? dist0(aP) > dist0(aQ) : aP <= aQ;
      const Real a = take_P ? aP : aQ;
      if (touching && dist0(a) <= Real(o_.tolerances.tangent_angle)) continue;
      if (a < best) {
        best = a;
        event = Event::disk;
        hit = k;
        hit_shift = c.shift;
        hit_pos = take_P ? P : Q;
      }
    }
    // Walls: the one the roll moves toward.
    Support wall = support_none;
    if (!periodic_) {
      const double xw = dir < 0 ? width_ - ri : ri;
      const double gap = dir < 0 ? xw - xi : xi - xw;
      const double into = dir < 0 ? static_cast<double>(t.x) : -static_cast<double>(t.x);
      if (gap <= tol_) {
        if (into > dir_tol) wall_block = true;
      } else if (std::fabs(xw - xj) <= static_cast<double>(R)) {
        const auto o = geo::circle_at_x<Real>(cj, R, Real(xw));
        const Real a = geo::swept_angle<Real>(v, o, dir);
        if (a < best) {
          best = a;
          event = Event::wall;
          hit_pos = {cj.x + o.x, cj.y + o.y};
          hit_pos.x = Real(xw);
        }
      }
      wall = dir < 0 ? support_right : support_left;
    }
    // The base level y = r_i, reachable only when the support's center is below it.
    {
      const double gap = yi - ri;
      if (gap <= tol_) {
        if (-static_cast<double>(t.y) > dir_tol) base_block = true;
      } else if (yj < ri) {
        const auto o = geo::circle_at_y<Real>(cj, R, Real(ri), side);
        const Real a = geo::swept_angle<Real>(v, o, dir);
        if (a < best) {
          best = a;
          event = Event::base;
          hit_pos = {cj.x + o.x, Real(ri)};
        }
      }
    }
    // Blocked at once: no displacement, so nobody is released (trap 1).
    if (base_block) {
      if (p_.container.is_over_aperture(xi)) leave(i);
      else {
        p_.s1[i] = support_base;
        p_.s2[i] = support_none;
      }
      return;
    }
    if (eq_blocker >= 0) {
      p_.s2[i] = eq_blocker;
      return;
    }
    if (wall_block && geo::is_in_equilibrium({xi, yi}, normal_of(j, shift_j), normal_of(wall, 0))) {
      p_.s2[i] = wall;
      return;
    }
    if (blocker >= 0) {
      // Trap 3: continue on the disk that blocks, not on the one that is blocked.
      p_.s1[i] = blocker;
      p_.s2[i] = support_none;
      return;
    }
    if (wall_block) {
      start_fall(i);  // a wall alone holds nothing
      return;
    }
    // Move to the first event on the arc.
    double nx, ny;
    if (event == Event::step) {
      const auto w = geo::rotate<Real>(v, best, dir);
      const Real wl = sqrt(w.x * w.x + w.y * w.y);
      nx = static_cast<double>(cj.x + R * w.x / wl);
      ny = static_cast<double>(cj.y + R * w.y / wl);
    } else if (event == Event::support_end) {
      nx = static_cast<double>(cj.x + R * side);
      ny = yj;
    } else {
      nx = static_cast<double>(hit_pos.x);
      ny = static_cast<double>(hit_pos.y);
    }
    if (event == Event::base && p_.container.is_over_aperture(nx)) {
      leave(i);
      return;
    }
    if (periodic_) nx -= width_ * std::floor(nx / width_);
    displace(i, nx, ny);
    switch (event) {
      case Event::support_end: start_fall(i); break;
      case Event::base:
        p_.s1[i] = support_base;
        p_.s2[i] = support_none;
        break;
      case Event::wall:
        if (geo::is_in_equilibrium({nx, ny}, normal_of(j, image_x(j, nx) - p_.x[j]), normal_of(wall, 0)))
          p_.s2[i] = wall;
        break;
      case Event::disk: {
        const double xk = p_.x[hit] + hit_shift;
        const double xjn = image_x(j, nx);
        if (geo::is_in_equilibrium({nx, ny}, normal_of(j, xjn - p_.x[j]), geo::Contact_normal::disk({xk, p_.y[hit]}))) {
          p_.s2[i] = hit;
        } else if (geo::compare_y({xk, p_.y[hit]}, {xj, yj}) < 0) {
          p_.s1[i] = hit;  // the lower of the two carries the roll on
        }
        break;
      }
      default: break;
    }
  }

  // Moves disk i and releases the disks it supported (SPEC: after every move,
  // each disk that had the moved disk as a support loses that support).
  void displace(int i, double nx, double ny) {
    const double dx = nx - p_.x[i], dy = ny - p_.y[i];
    if (dx * dx + dy * dy > 1e-24) moved_this_sweep_ = true;
    p_.x[i] = nx;
    p_.y[i] = ny;
    index_->move(i, {nx, ny});
    release_dependents(i);
  }

  void release_dependents(int i) {
    for (const auto& c : cand_) {
      const int d = c.id;
      if (p_.s1[d] != i && p_.s2[d] != i) continue;
      if (p_.s1[d] == i) {
        p_.s1[d] = p_.s2[d];
        p_.s2[d] = support_none;
      } else {
        p_.s2[d] = support_none;
      }
      if (p_.s1[d] == support_none || is_wall(p_.s1[d])) start_fall(d);
      activate(d);
    }
  }

  void leave(int i) {
    removed_[i] = 1;
    moved_this_sweep_ = true;
    removed_order_.push_back(i);
    index_->remove(i);
    release_dependents(i);
  }

  [[noreturn]] void report_stall() const {
    std::string ids;
    int count = 0;
    for (const int i : active_) {
      if (removed_[i] || is_stable(i)) continue;
      if (count < 12) ids += (ids.empty() ? "" : ", ") + std::to_string(i);
      ++count;
    }
    throw Error("deposition stopped making progress: " + std::to_string(count) + " unstable disk(s) did not move in " +
                std::to_string(o_.max_idle_sweeps) + " sweeps (disks " + ids + ")");
  }

  Deposition_progress progress() const {
    Deposition_progress pr;
    pr.sweeps = stats_.sweeps;
    pr.moves = stats_.moves;
    pr.lazy_moves = stats_.lazy_moves;
    std::size_t unstable = 0, total = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (removed_[i]) continue;
      ++total;
      if (!is_stable(static_cast<int>(i))) ++unstable;
    }
    pr.unstable = unstable;
    pr.total = total;
    return pr;
  }

  // Erases removed disks, renumbering the rest and remapping their supports.
  void compact() {
    if (removed_order_.empty()) return;
    const std::size_t n = p_.size();
    std::vector<int> new_id(n, -1);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!removed_[i]) new_id[i] = static_cast<int>(m++);
    auto remap = [&](Support s) { return is_disk(s) ? static_cast<Support>(new_id[s]) : s; };
    for (std::size_t i = 0; i < n; ++i) {
      if (removed_[i]) continue;
      const auto k = static_cast<std::size_t>(new_id[i]);
      p_.x[k] = p_.x[i];
      p_.y[k] = p_.y[i];
      p_.r[k] = p_.r[i];
      p_.s1[k] = remap(p_.s1[i]);
      p_.s2[k] = remap(p_.s2[i]);
    }
    p_.x.resize(m);
    p_.y.resize(m);
    p_.r.resize(m);
    p_.s1.resize(m);
    p_.s2.resize(m);
  }

  Packing& p_;
  const Deposition_options& o_;
  Rng rng_;
  double width_ = 0, r_max_ = 0, tol_ = 0, reach_ = 0, front_ = 0, margin_ = 0;
  bool periodic_ = false;
  std::unique_ptr<geo::Spatial_index> index_;
  std::vector<double> anchor_;
  std::vector<std::int64_t> steps_;
  std::vector<char> removed_, in_active_, in_group_;
  std::vector<int> active_, removed_order_;
  struct Wake {
    std::int64_t sweep;
    int id;
  };
  static bool later(const Wake& a, const Wake& b) { return a.sweep > b.sweep || (a.sweep == b.sweep && a.id > b.id); }
  static constexpr double wake_reach = 2.0;  // how far a member looks for obstacles (diameters)
  std::unique_ptr<geo::Spatial_index> frame_;  // group members at their (fixed) frame positions
  std::vector<std::int64_t> base_sweep_, scheduled_;
  std::vector<Wake> wake_queue_;
  std::size_t group_count_ = 0;
  std::int64_t sweep_ = 0;
  std::vector<Candidate> cand_;
  std::vector<geo::Neighbor> nb_;
  bool moved_this_sweep_ = false;
  bool set_up_ = false;
  Deposition_stats stats_;
};

}  // namespace detail

Single_stepper::Single_stepper(Packing& packing, const Deposition_options& options) : options_(options) {
  options_.lazy_free_fall = false;
  engine_ = std::make_unique<detail::Engine>(packing, options_);
}
Single_stepper::~Single_stepper() = default;
void Single_stepper::step(int i) { engine_->single_step(i); }
bool Single_stepper::is_removed(int i) const { return engine_->is_removed(i); }

Deposition_result deposit(Packing& packing, const Deposition_options& options) {
  if (!(options.delta > 0) || !std::isfinite(options.delta)) throw Error("delta must be a positive number");
  if (packing.size() == 0) return {};
  const auto previous = geo::numeric_mode();
  geo::set_numeric_mode(options.numeric);
  detail::Engine engine(packing, options);
  Deposition_result result;
  try {
    result = engine.run();
  } catch (...) {
    geo::set_numeric_mode(previous);
    throw;
  }
  geo::set_numeric_mode(previous);
  return result;
}

}  // namespace silo

// The deposition engine (docs/protocol.md section 2). Layout: per-disk state lives in the
// Packing's arrays (x, y, r, s1, s2) plus the engine's fall anchors and flags;
// the active set holds the disks the sweeps move; the lock-step group
// (Free_fall_group) holds free-falling disks that are not moved at all until
// something that does not fall in lock-step can reach them (docs/model.md,
// "Lock-step free fall", has the proof that this gives the eager run's bits).
#include "core/deposition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>

#include "core/check.h"
#include "core/error.h"
#include "core/random.h"
#include "core/validate.h"
#include "core/engine/free_fall_group.h"
#include "core/engine/index_view.h"
#include "core/engine/near_lists.h"
#include "core/engine/turn.h"
#include "core/engine/types.h"
#include "geometry/cell_grid.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"

namespace silo {

namespace {

using geo::Point;
using engine::Candidate, engine::Event, engine::Event_angle, engine::Free_fall_group, engine::Generic_index,
    engine::Grid_index_view, engine::Growing_buffer, engine::Near_list, engine::Sweep_key, engine::Turn,
    engine::Verdict, engine::key_less, engine::precedes, engine::rests, engine::stale_sweep, engine::turn_verdict;

constexpr double two_pi = 2.0 * M_PI;

// Numeric policies (Deposition_options::numeric): the number type of the
// constructions and whether the predicates fall back to exact arithmetic.
struct Filtered_policy {
  using Real = double;
  static constexpr bool exact = true;
};
struct Plain_policy {
  using Real = double;
  static constexpr bool exact = false;
};
struct Extended_policy {
  using Real = long double;
  static constexpr bool exact = true;
};

// Storage one engine run hands on to the next on the same thread (a chain of
// taps deposits once per tap): the grids' cells and the near lists' entries
// keep their allocations. Only storage: every run starts from empty grids
// (Cell_grid::reset) and stale, empty near lists, as with new ones.
struct Engine_spares {
  std::vector<geo::Cell_grid> grids;
  std::vector<Near_list> near_lists;
};
thread_local Engine_spares engine_spares;

// An empty grid as Cell_grid(width, periodic, cell, n) makes, from the spares if there is one.
geo::Cell_grid take_grid(double width, bool periodic, double cell, std::size_t n) {
  auto& spare = engine_spares.grids;
  if (spare.empty()) return geo::Cell_grid(width, periodic, cell, n);
  geo::Cell_grid g = std::move(spare.back());
  spare.pop_back();
  g.reset(width, periodic, cell, n);
  return g;
}
// (The last grid given is the first taken.)
void give_grid(geo::Cell_grid&& g) {
  if (engine_spares.grids.size() < 4) engine_spares.grids.push_back(std::move(g));
}

// The first event of a roll (find_roll_event) and what it does (apply_roll).
// find_roll_event sets j, xj, side, dir, cj, v, t, R and angle, and hit_pos with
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
  // Otherwise the first event along the arc. (angle: its angle where the search
  // needed it; an event taken on a certain comparison leaves it as it was,
  // turn_verdict. Nothing after the search reads it.)
  Event event = Event::step;
  Real angle;
  int hit = -1;
  double hit_shift = 0;
  geo::Vec<Real> hit_pos;
};

}  // namespace

namespace detail {

class Engine_base {
 public:
  virtual ~Engine_base() = default;
  virtual void single_step(int i) = 0;
};

template <class Policy, class Index>
class Engine final : public Engine_base {
  using Real = typename Policy::Real;
  static constexpr bool exact = Policy::exact;

 public:
  Engine(Packing& p, const Deposition_options& o)
      : p_(p), o_(o), rng_(o.seed, 0x5e1f), index_(make_engine_index(p, o)) {
    const std::size_t n = p_.size();
    width_ = p_.container.width;
    periodic_ = p_.container.periodic;
    if (p_.container.aperture > 0.0) {
      hole_lo_ = p_.container.aperture_lo();
      hole_hi_ = p_.container.aperture_hi();
    }
    r_max_ = 0;
    double y_max = 1;
    for (std::size_t i = 0; i < n; ++i) {
      r_max_ = std::max(r_max_, p_.r[i]);
      y_max = std::max(y_max, std::fabs(p_.y[i]));
    }
    tol_ = o_.tolerances.contact;
    reach_ = r_max_ + o_.delta + 2 * tol_ + 1e-9;
    // Rounding of positions: a fall step anchor - (k + 1) delta moves by delta
    // only up to a few ulps of the coordinates; margins absorb that.
    slack_ = 16 * std::numeric_limits<double>::epsilon() * (y_max + r_max_ + width_);
    step_bound_ = o_.delta + slack_;
    margin_ = 2 * tol_ + 1e-9 + slack_;
    zone_reach_ = std::max(zone_reach_min, 2 * step_bound_ + 2 * margin_);
    anchor_.assign(n, 0.0);
    steps_.assign(n, 0);
    removed_.assign(n, 0);
    in_active_.assign(n, 0);
    lockstep_.assign(n, 0);
    near_lists_ = std::move(engine_spares.near_lists);
    for (Near_list& nl : near_lists_) nl.clear();
    near_lists_.resize(n);
    verify_ = o_.verify_near_lists;
    skin_ = p_.container.aperture > 0.0 ? discharge_skin : skin;
    skin_cap_ = p_.container.aperture > 0.0 ? discharge_skin_cap : skin_cap;
    cert_.assign(n, Certificate{});
  }

  ~Engine() override {
    // (LIFO: the grids go back in the order the next run takes them, index last.)
    if (group_) give_grid(group_->release_frame());
    if constexpr (std::is_same_v<Index, Grid_index_view>) give_grid(std::move(static_cast<geo::Cell_grid&>(index_)));
    engine_spares.near_lists = std::move(near_lists_);
  }

  // The engine's index, with cells as large as a candidate query's radius.
  static Index make_engine_index(const Packing& p, const Deposition_options& o) {
    double r_max = 0;
    for (const double r : p.r) r_max = std::max(r_max, r);
    const double cell = 2 * r_max + o.delta + 2 * o.tolerances.contact + 1e-9;
    if constexpr (std::is_same_v<Index, Grid_index_view>)
      return Index(take_grid(p.container.width, p.container.periodic, cell, p.size()));
    else
      return Index(geo::make_index(o.index, p.container.width, p.container.periodic, cell, p.size()));
  }

  void single_step(int i) override {
    if (!set_up_) {
      setup();
      set_up_ = true;
    }
    if (!removed_[i] && !is_stable(i)) step(i);
  }

  Deposition_result run() {
    setup();
    near_cache_ = true;  // sweeps bound every disk's moves (single steps do not)
    certify_ = o_.clearance_certificates && dependents_touch();
    Deposition_result result;
    std::int64_t idle = 0;
    while (true) {
      examine_due_members();
      collect_active();
      if (active_.empty()) {
        if (!group_ || group_->empty()) break;
        skip_to_next_examination();
        continue;
      }
      // Members falling in lock-step are progress too.
      moved_this_sweep_ = group_ && !group_->empty();
      const std::size_t group_left = group_ ? group_->size() : 0;
      // A disk of visit_ is still unstable and present at its turn, and so is
      // a member woken during the sweep (see collect_active): no test here.
      // (visit_ does not change during the sweep: read through locals.)
      const Sweep_key* const visit = visit_.data();
      const std::size_t n_visit = visit_.size();
      for (std::size_t k = 0; k < n_visit || !late_.empty();) {
        // Members woken during the sweep take their place in the sweep order.
        if (!late_.empty() && (k == n_visit || key_less(late_.front(), visit[k]))) {
          std::pop_heap(late_.begin(), late_.end(), Later_key{});
          current_ = late_.back();
          late_.pop_back();
        } else {
          current_ = visit[k++];
        }
        if (o_.verify_sweep_sets) verify_mover(current_.id);
        step(current_.id);
      }
      stats_.lazy_moves += static_cast<std::int64_t>(group_left);
      ++stats_.sweeps;
      ++sweep_;
      idle = moved_this_sweep_ ? 0 : idle + 1;
      if (idle > o_.max_idle_sweeps) report_stall();
      if (o_.progress && stats_.sweeps % o_.progress_every == 0) o_.progress(progress());
      if (o_.stop && o_.stop->load(std::memory_order_relaxed)) throw Interrupted();
    }
    if (o_.progress) o_.progress(progress());
    result.stats = stats_;
    result.removed = removed_order_;
    compact();
    return result;
  }

 private:
  // ----- state ------------------------------------------------------------
  bool is_stable(int i) const { return rests(p_.s1[i], p_.s2[i]); }
  Point center(int i) const { return {p_.x[i], p_.y[i]}; }
  // p_.container.is_over_aperture(x), its bounds computed once (no aperture: nothing is over it).
  bool over_aperture(double x) const { return x > hole_lo_ && x < hole_hi_; }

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

  // The disks unstable at the start of the sweep, lowest center first, as
  // sweep keys in visit_ (and their ids in active_, in the same order).
  // Stability changes only by a disk's own move (fall, roll: the mover's
  // supports), by release (a support lost: unstable) and by leave (removed in
  // its own move), so each of them is still unstable and present at its turn
  // (docs/model.md, "The sweep's movers"). Disks
  // activated since the last sweep sit at the end: the old part is nearly in
  // order (disks move by at most delta), so it gets an insertion sort; the new
  // part a sort; then the two are merged. The keys are sorted, not the ids, so
  // the comparisons read contiguous keys instead of the heights of scattered
  // disks; (y, id) is a strict total order, so the order is the same either way.
  void collect_active() {
    // (Through locals: the stores to in_active_ may alias the vectors' members.)
    const std::size_t n_active = active_.size();
    visit_.resize(n_active);
    const int* const ids = active_.data();
    Sweep_key* const keys = visit_.data();
    const double* const y = p_.y.data();
    const Support* const s1 = p_.s1.data();
    const Support* const s2 = p_.s2.data();
    const char* const removed = removed_.data();
    char* const in_active = in_active_.data();
    std::size_t kept = 0;
    const auto scan = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        const int i = ids[k];
        if (!removed[i] && !rests(s1[i], s2[i]))
          keys[kept++] = {y[i], i};
        else
          in_active[i] = 0;
      }
    };
    scan(0, sorted_);
    const std::size_t kept_sorted = kept;
    scan(sorted_, n_active);
    visit_.resize(kept);  // (smaller: keys stays valid)
    for (std::size_t k = 1; k < kept_sorted; ++k) {
      const Sweep_key v = keys[k];
      std::size_t m = k;
      for (; m > 0 && key_less(v, keys[m - 1]); --m) keys[m] = keys[m - 1];
      keys[m] = v;
    }
    if (kept_sorted < kept) {
      const auto mid = visit_.begin() + static_cast<std::ptrdiff_t>(kept_sorted);
      std::sort(mid, visit_.end(), Key_less{});
      merge_new_part(kept_sorted);
    }
    active_.resize(kept);
    int* const out = active_.data();
    for (std::size_t k = 0; k < kept; ++k) out[k] = keys[k].id;
    sorted_ = kept;
    if (o_.verify_sweep_sets) verify_sweep_set();
  }
  // Merges the sorted parts visit_[0, mid) and visit_[mid, end) (what
  // std::inplace_merge does, without its temporary buffer each sweep): the new
  // part is copied to merge_buf_ (it only grows) and merged from the back, so
  // the old part moves only above the least new key. (y, id) is a strict total
  // order: every merge gives the same sequence.
  void merge_new_part(std::size_t mid) {
    const std::size_t n = visit_.size();
    if (mid == 0 || mid == n) return;
    const std::size_t n_new = n - mid;
    if (merge_buf_.size() < n_new) merge_buf_.resize(std::max(n_new, 2 * merge_buf_.size()));
    Sweep_key* const v = visit_.data();
    const Sweep_key* const b = merge_buf_.data();
    std::copy(v + mid, v + n, merge_buf_.data());
    Sweep_key* out = v + n;
    Sweep_key* a = v + mid;  // the old part's unmerged end
    const Sweep_key* e = b + n_new;  // the new part's
    while (e != b) {
      if (a != v && key_less(*(e - 1), *(a - 1)))
        *--out = *--a;
      else
        *--out = *--e;
    }
  }
  // visit_ holds exactly the disks that are unstable, present and not in the
  // group, in the order of their keys (a test's check, see collect_active).
  [[gnu::noinline]] void verify_sweep_set() const {
    std::vector<Sweep_key> all;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const int id = static_cast<int>(i);
      if (!removed_[i] && !is_stable(id) && !(group_ && group_->contains(id))) all.push_back({p_.y[i], id});
    }
    std::sort(all.begin(), all.end(), Key_less{});
    const auto same = [](const Sweep_key& a, const Sweep_key& b) { return a.y == b.y && a.id == b.id; };
    if (!std::equal(all.begin(), all.end(), visit_.begin(), visit_.end(), same))
      throw Error("sweep " + std::to_string(sweep_) + ": " + std::to_string(visit_.size()) +
                  " disks to move, a scan finds " + std::to_string(all.size()) + " unstable");
  }
  // A disk whose turn has come is unstable and present (see collect_active).
  [[gnu::noinline]] void verify_mover(int i) const {
    if (removed_[i] || is_stable(i))
      throw Error("sweep " + std::to_string(sweep_) + ": disk " + std::to_string(i) + " is " +
                  (removed_[i] ? "removed" : "stable") + " at its turn");
  }
  struct Key_less {
    bool operator()(const Sweep_key& a, const Sweep_key& b) const { return key_less(a, b); }
  };

  // ----- setup and the lock-step group ---------------------------------------
  // Members: free-falling disks clear of every other disk by more than margin_
  // (so no move of the eager run can make them touch a disk falling with them).
  // Every member starts dormant (wake_dormant).
  void setup() {
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i) {
      // A wall alone holds nothing.
      if (is_wall(p_.s1[i]) && p_.s2[i] == support_none) p_.s1[i] = support_none;
      if (p_.s1[i] == support_none) start_fall(static_cast<int>(i));
    }
    std::vector<char> member(n, 0);
    if (o_.lazy_free_fall) {
      group_.emplace(take_grid(width_, periodic_, 2 * r_max_ + wake_reach, n), n);
      geo::Cell_grid all = take_grid(width_, periodic_, 2 * r_max_ + margin_, n);
      for (std::size_t i = 0; i < n; ++i) all.insert(static_cast<int>(i), center(static_cast<int>(i)));
      for (std::size_t i = 0; i < n; ++i) {
        if (p_.s1[i] != support_none) continue;
        const int id = static_cast<int>(i);
        bool clear = true;
        all.for_each_within(center(id), p_.r[i] + r_max_ + margin_, [&](int k, double shift) {
          if (k != id && gap_between(id, p_.x[i], p_.y[i], k, p_.x[k] + shift, p_.y[k]) <= margin_) clear = false;
        });
        member[i] = clear;
      }
      give_grid(std::move(all));
    }
    if (group_) compute_far_tops(member);
    front_ = 0;  // the base
    for (std::size_t i = 0; i < n; ++i) {
      const int id = static_cast<int>(i);
      if (member[i]) {
        group_->add_member(id, 0, center(id));
        dormant_.push_back({p_.y[i] - p_.r[i], id});
      } else {
        index_.insert(id, center(id));
        if (!is_stable(id)) activate(id);
        // Falling from the start: in lock-step with the frame until it meets something.
        if (p_.s1[i] == support_none)
          lockstep_[i] = 1;
        else
          front_ = std::max(front_, p_.y[i] + p_.r[i]);
      }
    }
    std::sort(dormant_.begin(), dormant_.end(), [](const Sweep_key& a, const Sweep_key& b) { return key_less(a, b); });
    next_dormant_ = 0;
    sweep_ = 0;
  }

  // Dormant members: every member starts dormant, never examined while its
  // bottom is more than zone_reach_ above front_, the highest top any disk not
  // falling in lock-step (or the base) has had. No disk moves up, so front_
  // bounds every such disk's top; it grows only when a lock-step disk stops
  // falling in lock-step (on_deviation, which also reschedules the members near
  // that disk). A dormant member is so at least zone_reach_ from every obstacle
  // but lock-step disks (which report themselves), and zone_reach_ exceeds what
  // a sweep can close (2 step_bound_ + margin_), so it is safe for the sweep; at
  // the start of each sweep the members that have come within zone_reach_ of
  // front_ (lowest first, dormant_ is sorted by initial bottom) are examined.
  // Ids in dormant_ that left the group meanwhile are skipped.
  void wake_dormant() {
    const double shift = static_cast<double>(sweep_) * o_.delta;
    const double limit = front_ + zone_reach_ + slack_;
    for (; next_dormant_ < dormant_.size(); ++next_dormant_) {
      const Sweep_key& d = dormant_[next_dormant_];
      if (d.y - shift > limit) break;
      if (group_->contains(d.id)) group_->schedule_by(d.id, sweep_);
    }
  }
  // The first sweep at which the next dormant member comes within zone_reach_ of front_.
  std::int64_t next_dormant_due() const {
    if (next_dormant_ >= dormant_.size()) return std::numeric_limits<std::int64_t>::max();
    const double k = std::floor((dormant_[next_dormant_].y - front_ - zone_reach_ - slack_) / o_.delta);
    return k >= 9e15 ? static_cast<std::int64_t>(9e15) : std::max<std::int64_t>(0, static_cast<std::int64_t>(k));
  }

  // For each member m, the highest top (y + r) of the disks that are not
  // entirely above it (bottom <= top of m). A disk entirely above m stays so (it
  // falls at most delta per sweep, m exactly delta), and no top ever rises, so
  // only disks with a top below far_top_[m] can ever reach m: the vertical gap
  // bottom(m) - far_top_[m] bounds its gap to all of them, and closes by delta
  // per sweep. O(n log n): disks sorted by bottom, prefix maxima of the tops.
  void compute_far_tops(const std::vector<char>& member) {
    const std::size_t n = p_.size();
    std::vector<int> by_bottom(n);
    for (std::size_t i = 0; i < n; ++i) by_bottom[i] = static_cast<int>(i);
    auto bottom = [&](int i) { return p_.y[i] - p_.r[i]; };
    std::sort(by_bottom.begin(), by_bottom.end(), [&](int a, int b) { return bottom(a) < bottom(b); });
    struct Top2 {
      double first, second;
      int first_id;
    };
    std::vector<Top2> prefix(n);
    Top2 t{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), -1};
    for (std::size_t k = 0; k < n; ++k) {
      const int i = by_bottom[k];
      const double top = p_.y[i] + p_.r[i];
      if (top > t.first)
        t = {top, t.first, i};
      else if (top > t.second)
        t.second = top;
      prefix[k] = t;
    }
    far_top_.assign(n, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      if (!member[i]) continue;
      const double limit = p_.y[i] + p_.r[i] + slack_;
      const auto end =
          std::upper_bound(by_bottom.begin(), by_bottom.end(), limit, [&](double v, int b) { return v < bottom(b); });
      if (end == by_bottom.begin()) {
        far_top_[i] = -std::numeric_limits<double>::infinity();
        continue;
      }
      const Top2& q = prefix[static_cast<std::size_t>(end - by_bottom.begin() - 1)];
      far_top_[i] = q.first_id == static_cast<int>(i) ? q.second : q.first;
    }
  }

  static double gap_between_centers(double dx, double dy, double ra, double rb) {
    return std::sqrt(dx * dx + dy * dy) - ra - rb;
  }
  double gap_between(int a, double xa, double ya, int b, double xb, double yb) const {
    return gap_between_centers(xb - xa, yb - ya, p_.r[a], p_.r[b]);
  }

  // Height of member g at the start of sweep s.
  double member_y(int g, std::int64_t s) const {
    return anchor_[g] - static_cast<double>(s - group_->base_sweep(g)) * o_.delta;
  }

  // Sweeps for which a clearance c, closing by at most `rate` per sweep, stays safe.
  std::int64_t safe_sweeps(double c, double rate) const {
    if (!(c > margin_)) return 0;
    return floor_sweeps((c - margin_) / rate);
  }
  static std::int64_t floor_sweeps(double x) {
    const double k = std::floor(x);
    return k >= 9e15 ? static_cast<std::int64_t>(9e15) : static_cast<std::int64_t>(k);
  }

  // Examination of a member at the start of the sweep: it stays in the group
  // for every sweep in which neither the base nor a disk that is not falling in
  // lock-step can reach it (the moves of docs/protocol.md section 2 are at most delta long), else it wakes.
  //  - The base: the member alone approaches it, by delta per sweep.
  //  - A disk of the index that is not in lock-step: both may move, but no disk
  //    moves up, so the gap closes by at most sqrt(2) step_bound_ per sweep
  //    (less for most directions: the closing rate below).
  //  - A disk falling in lock-step (lockstep_) keeps its place in the frame; it
  //    is ignored here while its gap exceeds margin_, and reports itself
  //    (on_deviation) the moment it stops falling in lock-step.
  //  - Other members: never closer than margin_, never approach.
  // Nothing within wake_reach: the gap is at least wake_reach, and at least the
  // vertical gap down to the highest top of any other disk (no disk ever moves
  // up, so that bound only grows slower than the member falls).
  void examine_due_members() {
    if (!group_) return;
    wake_dormant();
    int g;
    while (group_->pop_due(sweep_, g)) {
      const double xg = p_.x[g], y = member_y(g, sweep_), rg = p_.r[g];
      double c = wake_reach;
      // Beyond the query every gap exceeds wake_reach and closes by at most
      // sqrt(2) step_bound_ per sweep (the largest closing rate below, in any
      // direction; a lock-step disk reports itself within wake_reach, on_deviation).
      std::int64_t safe =
          std::min(safe_sweeps(y - rg, step_bound_), safe_sweeps(wake_reach, M_SQRT2 * step_bound_ * (1 + 1e-12) + slack_));
      // The least (gap - margin_) / closing over the disks found: the minimum of
      // their safe_sweeps, floored once (floor and the cap are monotone, so the
      // floor of the minimum is the minimum of the floors: the same schedule).
      double q = std::numeric_limits<double>::infinity();
      bool touching = false;
      index_.for_each_within({xg, y}, rg + r_max_ + wake_reach, [&](int k, double shift) {
        const double dx = p_.x[k] + shift - xg, dy = p_.y[k] - y;
        const double d = std::sqrt(dx * dx + dy * dy), gap = d - rg - p_.r[k];
        if (lockstep_[k] && gap > margin_) return;
        c = std::min(c, gap);
        if (!(gap > margin_)) {
          touching = true;
          return;
        }
        // k moves at most step_bound_ per sweep, never up (docs/model.md, point 4).
        // k not above g (dy <= 0): with u the unit vector from k to g now, the
        // distance after s sweeps (g fallen s delta, k displaced by v: at
        // any moment of the sweep) is at least d - u . (v + s delta e_y) >= d -
        // s (step_bound_ |dx| - delta dy) / d (- s slack_: rounding of "never
        // up"). k above g: g's distance to k's start, convex along its fall,
        // does not shrink, so the gap closes by at most k's step_bound_ per sweep.
        const double closing =
            dy > 0 ? step_bound_ : step_bound_ * ((std::fabs(dx) - dy) / d * (1 + 1e-12)) + slack_;
        q = std::min(q, (gap - margin_) / closing);
      });
      if (touching)
        safe = 0;
      else if (q < std::numeric_limits<double>::infinity())
        safe = std::min(safe, floor_sweeps(q));
      if (c >= wake_reach)  // nothing near: the vertical bound may go farther
        safe = std::min(safe_sweeps(y - rg, step_bound_),
                        std::max(safe, safe_sweeps(y - rg - far_top_[g] - slack_, step_bound_)));
      if (safe >= 1)
        group_->schedule_by(g, sweep_ + safe);
      else
        wake(g);
    }
  }

  // Member g becomes an ordinary active disk, still falling in lock-step, at its
  // position at the start of the current sweep.
  void wake(int g) {
    const std::int64_t base = group_->base_sweep(g);
    p_.y[g] = member_y(g, sweep_);
    steps_[g] = sweep_ - base;
    group_->remove_member(g);
    index_.insert(g, center(g));
    on_insert(g);
    activate(g);
    lockstep_[g] = 1;
  }

  // A disk falling in lock-step has just made a move that was not a free lock-step
  // step (it met something, or was blocked): from now on it can move against the
  // frame, closing gaps by up to 2 delta per sweep. Examinations ignored it up to
  // wake_reach, so every member within wake_reach of it is scheduled again from
  // its gap to it. A member that comes later in this sweep's order and is within
  // reach of it now moves this sweep: it is woken at once and takes its place in
  // the order (late_). The others are safe for the rest of the sweep (the disk
  // moves no more in it) and from the next sweep on as scheduled.
  void on_deviation(int i) {
    lockstep_[i] = 0;
    front_ = std::max(front_, p_.y[i] + p_.r[i]);
    if (!group_ || group_->empty()) return;
    const double fy = p_.y[i] + static_cast<double>(sweep_) * o_.delta;
    const double pad = margin_ + 1e-9 + 8 * std::numeric_limits<double>::epsilon() * std::fabs(fy);
    near_.clear();
    group_->for_each_near({p_.x[i], fy}, p_.r[i] + r_max_ + wake_reach + pad, [&](int m, double shift) {
      near_.push_back({m, shift});
    });
    // (Waking changes the group's frame index: collect first, then act.)
    for (const auto& nb : near_) {
      const int m = nb.id;
      const double ym = member_y(m, sweep_);
      const bool later_this_sweep = key_less(current_, {ym, m});
      const double gap = gap_between(i, p_.x[i], p_.y[i], m, p_.x[m] + nb.shift, ym);
      if (later_this_sweep && gap <= 2 * step_bound_ + margin_) {
        wake(m);
        late_.push_back({ym, m});
        std::push_heap(late_.begin(), late_.end(), Later_key{});
      } else {
        group_->schedule_by(m, sweep_ + 1 + safe_sweeps(gap - step_bound_, 2 * step_bound_));
      }
    }
  }
  struct Later_key {
    bool operator()(const Sweep_key& a, const Sweep_key& b) const { return key_less(b, a); }
  };

  // Nothing is active: jump the group ahead to the next scheduled examination.
  void skip_to_next_examination() {
    // (Every member is dormant or queued, so the minimum is finite.)
    const std::int64_t due = std::min(group_->next_due(), next_dormant_due());
    const std::int64_t next = due == std::numeric_limits<std::int64_t>::max() ? sweep_ + 1 : std::max(sweep_ + 1, due);
    stats_.lazy_moves += (next - sweep_) * static_cast<std::int64_t>(group_->size());
    stats_.sweeps += next - sweep_;
    sweep_ = next;
  }

  // ----- moves ---------------------------------------------------------------
  void step(int i) {
    ++stats_.moves;
    const Support s = p_.s1[i];
    if (is_disk(s)) {
      roll(i);
    } else {
      if (s != support_none) start_fall(i);  // a wall alone holds nothing
      fall(i);
    }
  }

  // The candidates of a move of i: every disk of the index within r_i + reach_.
  // In a run they are read from i's near list (near_lists_): the disks within
  // r_i + reach_ + skin when it was built, filtered with the index's own test,
  // so cand_ is exactly the set the query gives (in another order, which no
  // move depends on). A list built at sweep b (before i's move in it) serves
  // i's move in sweep s while (m + (s - b) + 1) step_bound_ <= its skin (skin,
  // or more where the build saw nothing farther: rebuild_near_list), where m is
  // the number of moves i has made since the build (Near_list::moves): every move is
  // at most step_bound_ long, and any other disk has moved at most s - b + 1
  // times since the build (once per sweep: after i in sweep b, in the sweeps
  // between, before i in sweep s), so the distance between i and a disk that
  // was beyond the list's radius has shrunk by at most that much, and no disk
  // can have come from beyond the list's radius into the query's. (m <= s - b;
  // a disk resting or blocked between its moves keeps its list longer than the
  // rule m = s - b would.) Disks entering the index (woken members) and moves
  // longer than a step (a periodic wrap) make the lists they could affect stale
  // (on_insert, move_to), and so do disks leaving it (forget_removed). The
  // list's own data (built, moves, entries) sits in one cache line per disk
  // (Near_list); the rebuild is out of line.
  void gather(int i) {
    const double radius = p_.r[i] + reach_;
    if (!near_cache_) {
      cand_.buf.clear();
      query_within(i, radius, cand_.buf);
      cand_.n = cand_.buf.size();
      return;
    }
    Near_list& nl = near_lists_[static_cast<std::size_t>(i)];
    // (closing(nl) > nl.skin, counted in whole moves and sweeps: see rebuild_near_list)
    if (nl.built < near_epoch_ || nl.moves + sweep_ > nl.limit) rebuild_near_list(i, radius);
    const double r2 = radius * radius, xi = p_.x[i], yi = p_.y[i];
    Candidate* out = cand_.buf.data();
    for (const Candidate& c : nl.list()) {
      const double dx = p_.x[c.id] + c.shift - xi, dy = p_.y[c.id] - yi;
      *out = c;  // (kept or overwritten: no branch on the distance)
      out += dx * dx + dy * dy <= r2;
    }
    cand_.n = static_cast<std::size_t>(out - cand_.buf.data());
    if (verify_) verify_candidates(i);
  }
  // i's near list anew: every disk of the index (but i) within `radius` + skin
  // + 1e-9 of i (radius = r_i + reach_). Its skin: the index's disks beyond
  // that are at least `clear` from i (for_each_within_clear), so the list
  // serves while closing <= clear - radius - 1e-9 - slack_ (the same margin
  // for rounding as skin's 1e-9, and slack_ for the ulps of the cell bounds),
  // at least skin and at most skin_cap (forget_removed, on_insert).
  // The list serves while c step_bound_ <= its skin, c = moves - (moves at the
  // build) + (sweep_ - built) + 1 the count of closing; that holds exactly for
  // c <= serving_count(skin) (a product with a positive double is monotone in
  // c), so gather compares moves + sweep_ with limit = serving_count(skin) +
  // (moves at the build) + built - 1. The candidate buffer is made as long as
  // the list here (gather writes into it without a check; it only grows).
  [[gnu::noinline]] void rebuild_near_list(int i, double radius) {
    Near_list& nl = near_lists_[static_cast<std::size_t>(i)];
    const std::int64_t at_build = nl.moves;
    nl.built = sweep_;
    std::size_t n = 0;
    const double clear = index_.for_each_within_clear(
        center(i), radius + skin_ + 1e-9,
        [&](int k, double shift) {
          if (k == i) return;
          if (n == nl.entries.size()) nl.entries.resize(std::max<std::size_t>(16, 2 * n));
          nl.entries[n++] = {k, shift};
        },
        i);
    nl.n = n;
    nl.skin = std::max(skin_, std::min(skin_cap_, clear - radius - 1e-9 - slack_));
    nl.limit = serving_count(nl.skin) + at_build + nl.built - 1;
    if (cand_.buf.size() < n) cand_.buf.resize(n);
  }
  // The largest count c >= 0 with c step_bound_ <= k (0 if none).
  std::int64_t serving_count(double k) const {
    const double q = std::floor(k / step_bound_);
    auto c = static_cast<std::int64_t>(std::clamp(q, 0.0, 9e15));
    while (static_cast<double>(c + 1) * step_bound_ <= k) ++c;
    while (c > 0 && static_cast<double>(c) * step_bound_ > k) --c;
    return c;
  }
  // i's near list (see gather).
  std::span<const Candidate> near_list(int i) const { return near_lists_[static_cast<std::size_t>(i)].list(); }
  // Appends to `out` every disk of the index (but i) within `radius` of i's center.
  void query_within(int i, double radius, std::vector<Candidate>& out) const {
    index_.for_each_within(
        center(i), radius,
        [&](int k, double shift) {
          if (k != i) out.push_back({k, shift});
        },
        i);
  }
  // The candidates read from i's near list are the index query's (a test's check).
  [[gnu::noinline]] void verify_candidates(int i) const {
    std::vector<Candidate> query;
    query_within(i, p_.r[i] + reach_, query);
    std::vector<Candidate> got(cand_.begin(), cand_.end());
    std::sort(query.begin(), query.end(), precedes);
    std::sort(got.begin(), got.end(), precedes);
    const auto same = [](const Candidate& a, const Candidate& b) { return a.id == b.id && a.shift == b.shift; };
    if (!std::equal(query.begin(), query.end(), got.begin(), got.end(), same))
      throw Error("near list of disk " + std::to_string(i) + " at sweep " + std::to_string(sweep_) + ": " +
                  std::to_string(got.size()) + " candidates, the index query gives " + std::to_string(query.size()));
  }

  // How much the gap from i to any disk outside its near list can have closed
  // since the list was built (see gather).
  double list_closing(int i) const { return closing(near_lists_[static_cast<std::size_t>(i)]); }
  double closing(const Near_list& nl) const {
    return static_cast<double>(nl.moves + sweep_ - nl.limit + serving_count(nl.skin)) * step_bound_;
  }

  // Disk g has entered the index: the near lists that could need it are stale
  // (their owners within r_max + reach_ + skin_cap of it, see gather).
  // The same disks' clearance certificates are void (certify: g was not counted).
  void on_insert(int g) {
    near_lists_[static_cast<std::size_t>(g)].built = stale;
    cert_[static_cast<std::size_t>(g)].until = stale;
    if (!near_cache_ && !certify_) return;
    index_.for_each_within(center(g), r_max_ + reach_ + skin_cap_, [&](int k, double) {
      near_lists_[static_cast<std::size_t>(k)].built = stale;
      cert_[static_cast<std::size_t>(k)].until = stale;
    });
  }

  // ----- clearance certificates ---------------------------------------------
  // A roll of i whose disk is clear of every disk but its support always ends
  // as a plain step (Event::step, nothing blocking, nothing released); the
  // certificate lets such rolls skip gather, the event search and the release
  // of dependents. The rule (docs/model.md, "Clearance certificates"):
  //  - At a full event search of i in sweep s0 (before its move), C is the least
  //    gap from i to the index's disks other than the support's image rolled on
  //    (support, shift): exactly over i's near list, and for the disks outside
  //    it reach_ + k - r_max_ - (m + (s0 - b) + 1) step_bound_ (the list,
  //    built at sweep b with its skin k, had no other disk within r_i + reach_
  //    + k; m: i's moves since; counting as in gather, list_closing). Disks
  //    enter the index only by wake (on_insert voids the certificates within
  //    r_max_ + reach_ + skin_cap, so a disk entering farther away starts at
  //    least reach_ + skin_cap - r_max_ >= reach_ + k - r_max_ from i); removed
  //    disks only add clearance.
  //  - Every move is at most step_bound_ long and each disk moves at most once
  //    per sweep, so before i's move in sweep s > s0 every gap counted is at
  //    least C - (2 (s - s0) + 1) step_bound_. The certificate covers the sweeps
  //    in which that exceeds step_bound_ + tol_ + margin_. Then along the step
  //    (at most step_bound_ long) no disk comes within tol_ + margin_ of i: no
  //    candidate touches i or is crossed, and margin_ is far above the rounding
  //    of every test of the search, so the disk part of the search returns
  //    nothing, bit for bit.
  //  - No dependents: a disk that has i as a support touched i when the support
  //    was recorded, and stays so until i moves (which releases it) or it rolls
  //    on i (staying in contact); so while the certificate holds only the
  //    support itself can depend on i, and the certified step releases it as
  //    the full path does (dependents_touch checks the supports given at the
  //    start).
  //  - The rest of the search is cheap and done each certified step with the
  //    current positions (certified_roll): the side (0: the full search draws a
  //    coin), the support's end, walls and base; anything that could be an
  //    event takes the full path. The position is computed by the full path's
  //    own code (step_end), so the bits are the same.
  //  - Watched disks: up to max_watched disks of the near list too near to be
  //    counted in C are left out of it and put through the search's own tests at
  //    every certified step instead (watched_pass); a watched disk that was a
  //    candidate and depends on i is released (release_watched).
  //  - Void: the support or its image changed (checked), a move longer than a
  //    step (a periodic wrap: near_epoch_), a disk entering the index nearby
  //    (on_insert), every full search (made anew). Only run() makes and uses
  //    certificates (its sweeps bound every disk's moves; single steps do not).
  static constexpr int max_watched = 2;
  struct Certificate {
    std::int64_t until = stale;      // the last sweep whose move it covers
    std::int64_t built = stale;      // the sweep it was made (void if before near_epoch_)
    double shift = 0;                // the image shift of the support excluded
    Support support = support_none;  // the support excluded
    int watched = 0;                 // watch[0, watched): near-list disks not counted in C
    Candidate watch[max_watched];
  };

  // Every disk support recorded at the start is within step_bound_ of the disk
  // (supports the engine records touch; a file could give others).
  bool dependents_touch() const {
    for (std::size_t i = 0; i < p_.size(); ++i)
      for (const Support s : {p_.s1[i], p_.s2[i]}) {
        if (!is_disk(s)) continue;
        const double xs = p_.container.nearest_image_x(p_.x[s], p_.x[i]);
        if (!(gap_between(static_cast<int>(i), p_.x[i], p_.y[i], s, xs, p_.y[s]) <= step_bound_)) return false;
      }
    return true;
  }

  // The certificate of i, made at a full search (after gather) before its move
  // whose only candidate is the support (roll voids i's certificate first, and
  // calls this only then: any other candidate is within reach_ - r_k of i, a
  // small gap unless radii differ widely).
  [[gnu::noinline]] void certify(int i, Support support, double shift) {
    Certificate& c = cert_[static_cast<std::size_t>(i)];
    // (Rebuilding an aged list to lengthen the certificate costs more than it saves.)
    const double clear = list_clearance(i, support, shift, outside_clearance(i), c);
    // Sweeps s > s0 with clear - (2 (s - s0) + 1) step_bound_ > step_bound_ + tol_ + margin_.
    const double x = (clear - 2 * step_bound_ - tol_ - margin_) / (2 * step_bound_);
    if (!(x > 1)) return;
    c.until = sweep_ + static_cast<std::int64_t>(std::ceil(x)) - 1;
    c.built = sweep_;
    c.support = support;
    c.shift = shift;
  }
  // min(bound, the least gap from i to the disks of its near list, the
  // support's image and the watched disks aside); 0 as soon as a gap is too
  // small for a certificate. The disks of the list nearer than too_small (at
  // most max_watched of them) are watched instead: c.watch, checked at every
  // certified step by the search's own tests (certified_roll).
  double list_clearance(int i, Support support, double shift, double bound, Certificate& c) const {
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double too_small = 4 * step_bound_ + tol_ + margin_;  // (covers no sweep)
    double clear = bound;
    int watched = 0;
    for (const Candidate& k : near_list(i)) {
      if ((k.id == support && k.shift == shift) || removed_[k.id]) continue;
      const double dx = p_.x[k.id] + k.shift - xi, dy = p_.y[k.id] - yi, R = ri + p_.r[k.id];
      const double d2 = dx * dx + dy * dy;
      if (d2 <= (R + too_small) * (R + too_small)) {
        if (watched == max_watched) return 0;
        c.watch[watched++] = k;
        continue;
      }
      if (d2 < (R + clear) * (R + clear)) clear = std::min(clear, std::sqrt(d2) - R);
    }
    c.watched = watched;
    return clear;
  }
  // A lower bound on the gap from i to the index's disks outside its near list.
  double outside_clearance(int i) const {
    const Near_list& nl = near_lists_[static_cast<std::size_t>(i)];
    return reach_ + nl.skin - r_max_ - closing(nl);
  }
  bool certificate_holds(int i, Support support) const {
    const Certificate& c = cert_[static_cast<std::size_t>(i)];
    return c.until >= sweep_ && c.built >= near_epoch_ && c.support == support;
  }

  // A certified roll step of i on the image of j at xj (false: take the full path).
  // (Watch: the certificate watches disks; a separate instance, so the common
  // one has nothing more to do than before watched disks.)
  template <bool Watch>
  [[gnu::noinline]] bool certified_roll(int i, int j, double xj) {
    if (!certificate_holds(i, j) || cert_[static_cast<std::size_t>(i)].shift != xj - p_.x[j]) return false;
    Roll_event<Real> e;
    const int side = roll_frame(i, j, xj, e);
    if (side == 0) return false;  // the full search draws a side at random
    const int dir = side > 0 ? -1 : 1;
    e.dir = dir;
    const Real vlen = std::sqrt(e.v.x * e.v.x + e.v.y * e.v.y);
    if (!short_of_support_end(e.v, vlen, step_angle(e.R))) return false;
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double far = step_bound_ + tol_ + margin_;
    if (!periodic_) {  // the wall the roll moves toward (as find_roll_event)
      const double xw = dir < 0 ? width_ - ri : ri;
      const double gap = dir < 0 ? xw - xi : xi - xw;
      if (!(gap > tol_) || (std::fabs(xw - xj) <= static_cast<double>(e.R) && !(gap > far))) return false;
    }
    const double gap = yi - ri;  // the base (as find_roll_event)
    if (!(gap > tol_) || (p_.y[j] < ri && !(gap > far))) return false;
    // The watched disks, by the search's own tests (watched_pass); -1: the full path.
    const Certificate& c = cert_[static_cast<std::size_t>(i)];
    const int watched_candidates = Watch ? watched_pass(i, j, xj, e, vlen, c) : 0;
    if (watched_candidates < 0) return false;
    double nx, ny;
    step_end(e, nx, ny);
    if (periodic_) nx -= width_ * std::floor(nx / width_);
    move_to(i, nx, ny);
    // The support alone may depend on i (release_dependents over the full path's candidates, {j}),
    // and the watched disks that were candidates (every other disk is farther than a contact).
    if (p_.s1[j] == i || p_.s2[j] == i) release(j, i);
    if (Watch && watched_candidates > 0) release_watched(i, c, watched_candidates);
    ++stats_.certified_rolls;
    if (Watch) ++stats_.watched_rolls;
    return true;
  }
  // The watched disks of i's certificate pass the event search of the roll
  // framed in e (dir, v, R set; vlen = |v|): each is either no candidate
  // (gather's test) or one the search passes over without effect: touching, not
  // moved into, its crossings apart (crossings_apart); or not touching and
  // culled by the arc's reach. Returns -1 if one does not, else the bits of
  // the watched disks that are candidates.
  [[gnu::noinline]] int watched_pass(int i, int j, double xj, const Roll_event<Real>& e, Real vlen,
                                     const Certificate& c) {
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i], yj = p_.y[j];
    const double radius = ri + reach_, r2 = radius * radius;
    const Step_angle& sa = step_angle(e.R);
    const auto& v = e.v;
    const int dir = e.dir;
    const geo::Vec<Real> t =
        dir < 0 ? geo::Vec<Real>{v.y / vlen, -v.x / vlen} : geo::Vec<Real>{-v.y / vlen, v.x / vlen};
    const double tx = static_cast<double>(t.x), ty = static_cast<double>(t.y);
    int candidates = 0;
    for (int w = 0; w < c.watched; ++w) {
      const Candidate& cw = c.watch[w];
      const int k = cw.id;
      if (removed_[k]) continue;
      const double xk = p_.x[k] + cw.shift, yk = p_.y[k];
      {
        const double dx = xk - xi, dy = yk - yi;
        if (!(dx * dx + dy * dy <= r2)) continue;  // (gather's filter)
      }
      candidates |= 1 << w;
      const double Rk = ri + p_.r[k];
      const double touch = Rk + tol_;
      if (geo::compare_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch) <= 0) {
        const double wx = xk - xi, wy = yk - yi;
        const double dot = (tx * wx + ty * wy) / std::sqrt(wx * wx + wy * wy);
        if (dot > o_.tolerances.direction) return -1;
        if (sa.away && geo::crossings_apart({static_cast<double>(v.x), static_cast<double>(v.y)}, {wx, wy},
                                            static_cast<double>(e.R), Rk, away_e, sa.chord))
          continue;
        return -1;
      }
      if (!sa.filter) return -1;
      const double ux = dir < 0 ? -ty : ty, uy = dir < 0 ? tx : -tx;  // v / |v|
      const double R_d = static_cast<double>(e.R), half_step = 0.5 * o_.delta;
      const double mx = xj + R_d * ux + half_step * tx, my = yj + R_d * uy + half_step * ty;
      const double mkx = xk - mx, mky = yk - my, lim = Rk + sa.arc_pad;
      if (!(mkx * mkx + mky * mky > lim * lim)) return -1;
    }
    return candidates;
  }
  // The watched disks of i's certificate that were candidates of the step (bits) lose i as a support.
  [[gnu::noinline]] void release_watched(int i, const Certificate& c, int candidates) {
    for (int w = 0; w < c.watched; ++w) {
      const int k = c.watch[w].id;
      if ((candidates >> w & 1) && (p_.s1[k] == i || p_.s2[k] == i)) release(k, i);
    }
  }

  void fall(int i) {
    ++stats_.falls;
    const bool was_lockstep = lockstep_[i] != 0;
    const bool free_step = fall_step(i);
    if (was_lockstep && !free_step && !removed_[i]) on_deviation(i);
  }

  // One fall of disk i; returns true if it was a free step of delta (the
  // lock-step move), false if it met or was blocked by something.
  bool fall_step(int i) {
    gather(i);
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double target = anchor_[i] - static_cast<double>(steps_[i] + 1) * o_.delta;
    double travel = yi - target;
    Event event = Event::step;
    const Candidate* hit = nullptr;
    const Candidate* blocker = nullptr;
    double blocker_dot = -1;
    bool blocked_by_base = false;
    const bool over_hole = over_aperture(xi);
    if (!over_hole) {
      const double gap = yi - ri;
      if (gap <= tol_)
        blocked_by_base = true;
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
      const double touch = R + tol_;
      if (geo::compare_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch) <= 0) {
        const double dot = -dy / std::sqrt(dx * dx + dy * dy);
        if (dot > o_.tolerances.direction && (dot > blocker_dot || (dot == blocker_dot && precedes(c, *blocker)))) {
          blocker = &c;
          blocker_dot = dot;
        }
        continue;
      }
      if (std::fabs(dx) >= R) continue;
      const double yc = static_cast<double>(geo::fall_contact_y<Real>(xi, xk, yk, R));
      const double t = yi - yc;
      if (t < travel || (t == travel && event == Event::disk && precedes(c, *hit))) {
        travel = t;
        event = Event::disk;
        hit = &c;
        contact_y = yc;
      }
    }
    if (blocked_by_base) {
      p_.s1[i] = support_base;
      p_.s2[i] = support_none;
      return false;
    }
    if (blocker) {
      p_.s1[i] = blocker->id;
      p_.s2[i] = support_none;
      return false;
    }
    const double y_new = event == Event::step ? target : event == Event::base ? ri : contact_y;
    if (over_hole && y_new < ri) {
      exit_through_aperture(i);
      return false;
    }
    const int hit_id = hit ? hit->id : -1;
    displace(i, xi, y_new);
    if (event == Event::step) {
      ++steps_[i];
      return true;
    }
    p_.s1[i] = event == Event::base ? support_base : hit_id;
    return false;
  }

  // The contact normal of support s (a disk: its image shifted by `shift` in x).
  geo::Contact_normal normal_of(Support s, double shift) const {
    return support_normal(p_, s, is_disk(s) ? p_.x[s] + shift : 0.0);
  }
  // Shift of the image of disk j nearest to x.
  double image_shift(int j, double x) const { return p_.container.nearest_image_x(p_.x[j], x) - p_.x[j]; }

  void roll(int i) {
    const int j = p_.s1[i];
    const double xi = p_.x[i], yi = p_.y[i];
    const double xj = p_.container.nearest_image_x(p_.x[j], xi), yj = p_.y[j];
    // Trap 2: a support whose center is not below ours holds nothing: fall now.
    if (geo::compare_y({xj, yj}, {xi, yi}) >= 0) {
      start_fall(i);
      fall(i);
      return;
    }
    ++stats_.rolls;
    // (The tests that fail most often inline, the rest out of line: most rolls take the full path.)
    const Certificate& c = cert_[static_cast<std::size_t>(i)];
    if (c.until >= sweep_ && (c.watched > 0 ? certified_roll<true>(i, j, xj) : certified_roll<false>(i, j, xj))) return;
    gather(i);
    cert_[static_cast<std::size_t>(i)].until = stale;
    if (certify_ && cand_.size() <= 1) certify(i, j, xj - p_.x[j]);
    apply_roll(i, find_roll_event(i, j, xj));
  }

  static Real sq(Real a) { return a * a; }
  static Real dist0(Real a) { return std::min(a, Real(two_pi) - a); }
  static constexpr double away_e = 1e-9;

  // The step's angle on a circle of radius R, with its sine and cosine and the
  // chord thresholds of find_roll_event (memoized: monodisperse beds have one R).
  struct Step_angle {
    Real R = -1, angle = 0, sin_step = 0, cos_step = 1, tan_step = 0;
    Real near_chord2 = 0, far_chord2 = 0;  // squared chords just below and well above the step's
    bool filter = false;                   // thresholds usable (the step is well below a half turn)
    double arc_pad = 0;                    // the arc's reach from its tangent midpoint (find_roll_event)
    bool away = false;                     // the pre-test of touching candidates usable (find_roll_event)
    double chord = 0;                      // the step's chord (double)
  };
  const Step_angle& step_angle(Real R) {
    if (R == step_angle_.R) return step_angle_;
    using std::cos, std::sin, std::tan;
    Step_angle& a = step_angle_;
    a.R = R;
    a.angle = Real(o_.delta) / R;
    a.sin_step = sin(a.angle);
    a.cos_step = cos(a.angle);
    a.tan_step = tan(a.angle);
    const Real half = 2 * R * sin(a.angle / 2);  // the step's chord
    a.near_chord2 = sq(half * Real(1 + 1e-7));
    a.far_chord2 = sq(half * Real(1 + 1e-5));
    a.filter = a.angle < Real(1);
    const double ang = static_cast<double>(a.angle);
    a.arc_pad = 0.5 * o_.delta * (1 + ang * ang) + 1e-9 + slack_;
    a.chord = static_cast<double>(half);
    a.away =
        a.filter && geo::crossings_apart_usable(static_cast<double>(R), 2 * r_max_, a.chord, away_e, 1e-9 + slack_);
    return a;
  }

  // The circle of a roll of i on the image of j at xj: sets e.j, xj, R, cj and v;
  // returns the side (compare_x; 0: exactly above).
  int roll_frame(int i, int j, double xj, Roll_event<Real>& e) const {
    const double xi = p_.x[i], yi = p_.y[i], yj = p_.y[j];
    e.j = j;
    e.xj = xj;
    e.R = Real(p_.r[i]) + Real(p_.r[j]);
    e.cj = {Real(xj), Real(yj)};
    e.v = {Real(xi) - e.cj.x, Real(yi) - e.cj.y};
    return geo::compare_x({xi, yi}, {xj, yj});
  }
  // The support's center height is certainly not reached within the step:
  // sin(a_end) = v.y / |v| exceeds sin(a_step) by far more than rounding.
  static bool short_of_support_end(const geo::Vec<Real>& v, Real vlen, const Step_angle& sa) {
    return v.y > vlen * sa.sin_step * Real(1 + 1e-9) && sa.filter;
  }
  // Where a step of the full angle ends (Event::step).
  [[gnu::always_inline]] void step_end(const Roll_event<Real>& e, double& nx, double& ny) {
    using std::sqrt;
    const Step_angle& sa = step_angle(e.R);
    const auto w = geo::rotate<Real>(e.v, sa.cos_step, sa.sin_step, e.dir);
    const Real wl = sqrt(w.x * w.x + w.y * w.y);
    nx = static_cast<double>(e.cj.x + e.R * w.x / wl);
    ny = static_cast<double>(e.cj.y + e.R * w.y / wl);
  }

  // The first event of a roll of i on j (at x image xj): obstacles touched at
  // the start that the motion goes into, else the first crossing along the arc
  // of length delta (ties: lowest candidate, then disk before wall before base).
  Roll_event<Real> find_roll_event(int i, int j, double xj) {
    Roll_event<Real> e;
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i], yj = p_.y[j];
    const double shift_j = xj - p_.x[j];
    int side = roll_frame(i, j, xj, e);
    if (side == 0) side = rng_.coin() ? 1 : -1;  // exactly above: a side at random
    e.side = side;
    e.dir = side > 0 ? -1 : 1;  // right: clockwise; left: counter-clockwise
    const int dir = e.dir;
    const auto& v = e.v;
    using std::atan2, std::sqrt;
    const Real vlen = sqrt(v.x * v.x + v.y * v.y);
    e.t = dir < 0 ? geo::Vec<Real>{v.y / vlen, -v.x / vlen} : geo::Vec<Real>{-v.y / vlen, v.x / vlen};
    const Step_angle& sa = step_angle(e.R);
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
    const Real tangent_angle = Real(o_.tolerances.tangent_angle);
    const Candidate* hit = nullptr;
    const Candidate* blocker = nullptr;
    const Candidate* eq_blocker = nullptr;
    const double dir_tol = o_.tolerances.direction;
    const double tx = static_cast<double>(e.t.x), ty = static_cast<double>(e.t.y);
    // Candidates the step's arc cannot reach. The arc is q(th) = cj + R u(th),
    // th in [0, a_step], u(0) = v / |v|; with m = q(0) + (delta / 2) t (delta =
    // R a_step), |q(th) - m|^2 = R^2 ((sin th - a/2)^2 + (1 - cos th)^2) <=
    // (delta / 2)^2 (1 + a^2) for a = a_step < 1 (then 0 <= sin th <= a and
    // 1 - cos th <= a^2 / 2), so every arc point is within arc_pad - 1e-9 - slack_
    // of m. The crossings circle_intersections computes lie within a few ulps of
    // both circles (the half chord's rounding moves them along the common
    // tangent; the clamp of a tangent pair moves them by ulps), and swept_angle
    // gives their angle to a few ulps. So for a candidate not touching i whose
    // center is farther than Rk + arc_pad from m, no crossing has an angle in
    // [0, a_step]: every angle swept_angle gives exceeds a_step >= e.angle, and
    // the loop below would `continue` or not take it either way. Such a
    // candidate is skipped before circle_intersections; the event is the same.
    // (m is computed at the first candidate that needs it: most rolls have none.)
    const bool cull = sa.filter;
    bool have_m = false;
    double mx = 0, my = 0;
    if (defer_.size() < cand_.size()) defer_.resize(cand_.size());  // (grows only: no capacity checks below)
    Deferred* deferred_end = defer_.data();
    for (const auto& c : cand_) {
      const int k = c.id;
      if (k == j && c.shift == shift_j) continue;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      const double Rk = ri + p_.r[k];
      const double touch = Rk + tol_;
      const bool touching = geo::compare_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch) <= 0;
      if (touching) {
        const double wx = xk - xi, wy = yk - yi;
        const double dot = (tx * wx + ty * wy) / std::sqrt(wx * wx + wy * wy);
        if (dot > dir_tol) {
          if ((!eq_blocker || precedes(c, *eq_blocker)) &&
              geo::is_held_by_disks<exact>({xi, yi}, {p_.x[j] + shift_j, yj}, {xk, yk}))
            eq_blocker = &c;
          if (!blocker || precedes(c, *blocker)) blocker = &c;
          continue;
        }
        // Moving away from k (or along it): its crossings lie one near the
        // start and one beyond the step (geo::crossings_apart), so the loop
        // below would take the `touching` continue (docs/model.md).
        if (sa.away && geo::crossings_apart({static_cast<double>(v.x), static_cast<double>(v.y)}, {wx, wy},
                                            static_cast<double>(e.R), Rk, away_e, sa.chord))
          continue;
      }
      *deferred_end++ = {&c, touching};
    }
    // A roll blocked at once does not move (apply_roll reads the blockers, the
    // wall and the base, never the event on the arc): with a blocker the
    // crossings of the other candidates cannot change the move.
    if (blocker) deferred_end = defer_.data();
    for (const Deferred* dp = defer_.data(); dp != deferred_end; ++dp) {
      const Deferred& dc = *dp;
      const Candidate& c = *dc.c;
      const bool touching = dc.touching;
      const int k = c.id;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      const double Rk = ri + p_.r[k];
      if (!touching && cull) {
        if (!have_m) {
          const double ux = dir < 0 ? -ty : ty, uy = dir < 0 ? tx : -tx;  // v / |v|
          const double R_d = static_cast<double>(e.R), half_step = 0.5 * o_.delta;
          mx = xj + R_d * ux + half_step * tx;
          my = yj + R_d * uy + half_step * ty;
          have_m = true;
        }
        const double mkx = xk - mx, mky = yk - my, lim = Rk + sa.arc_pad;
        if (mkx * mkx + mky * mky > lim * lim) continue;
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
      if (touching && dist0(a) <= Real(o_.tolerances.tangent_angle)) continue;
      if (a < e.angle || (a == e.angle && e.event == Event::disk && precedes(c, *hit))) {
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
      const double xw = dir < 0 ? width_ - ri : ri;
      const double gap = dir < 0 ? xw - xi : xi - xw;
      const double into = dir < 0 ? tx : -tx;
      if (gap <= tol_) {
        if (into > dir_tol) e.wall_block = true;
      } else if (std::fabs(xw - xj) <= static_cast<double>(e.R)) {
        const auto o = geo::circle_at_x<Real>(e.cj, e.R, Real(xw));
        const Real a = geo::swept_angle<Real>(v, o, dir);
        order.settle(v, dir, e.angle);
        if (a < e.angle) {
          e.angle = a;
          e.event = Event::wall;
          e.hit_pos = {Real(xw), e.cj.y + o.y};
        }
      }
      e.wall = dir < 0 ? support_right : support_left;
    }
    // The base level y = r_i, reachable only when the support's center is below it.
    const double gap = yi - ri;
    if (gap <= tol_) {
      if (-ty > dir_tol) e.base_block = true;
    } else if (yj < ri) {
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

  void apply_roll(int i, const Roll_event<Real>& e) {
    const double xi = p_.x[i], yi = p_.y[i];
    const int j = e.j;
    // Blocked at once: no displacement, so nobody is released (trap 1).
    if (e.base_block) {
      if (over_aperture(xi))
        exit_through_aperture(i);
      else {
        p_.s1[i] = support_base;
        p_.s2[i] = support_none;
      }
      return;
    }
    if (e.eq_blocker >= 0) {
      p_.s2[i] = e.eq_blocker;
      return;
    }
    if (e.wall_block && geo::is_in_equilibrium<exact>({xi, yi}, normal_of(j, e.xj - p_.x[j]), normal_of(e.wall, 0))) {
      p_.s2[i] = e.wall;
      return;
    }
    if (e.blocker >= 0) {
      // Trap 3: continue on the disk that blocks, not on the one that is blocked.
      p_.s1[i] = e.blocker;
      p_.s2[i] = support_none;
      return;
    }
    if (e.wall_block) {
      start_fall(i);  // a wall alone holds nothing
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
      exit_through_aperture(i);
      return;
    }
    if (periodic_) nx -= width_ * std::floor(nx / width_);
    displace(i, nx, ny);
    switch (e.event) {
      case Event::support_end: start_fall(i); break;
      case Event::base:
        p_.s1[i] = support_base;
        p_.s2[i] = support_none;
        break;
      case Event::wall:
        if (geo::is_in_equilibrium<exact>({nx, ny}, normal_of(j, image_shift(j, nx)), normal_of(e.wall, 0)))
          p_.s2[i] = e.wall;
        break;
      case Event::disk: {
        const double xk = p_.x[e.hit] + e.hit_shift;
        if (geo::is_held_by_disks<exact>({nx, ny}, {p_.x[j] + image_shift(j, nx), p_.y[j]}, {xk, p_.y[e.hit]})) {
          p_.s2[i] = e.hit;
        } else if (geo::compare_y({xk, p_.y[e.hit]}, {e.xj, p_.y[j]}) < 0) {
          p_.s1[i] = e.hit;  // the lower of the two carries the roll on
        }
        break;
      }
      default: break;
    }
  }

  // Moves disk i and releases the disks it supported (docs/protocol.md section 2: after every move,
  // each disk that had the moved disk as a support loses that support).
  void displace(int i, double nx, double ny) {
    move_to(i, nx, ny);
    release_dependents(i);
  }
  // The move alone (a certified step: i supports nothing, see certify).
  void move_to(int i, double nx, double ny) {
    const double dx = nx - p_.x[i], dy = ny - p_.y[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 > 1e-24) moved_this_sweep_ = true;
    // Longer than a step (a periodic wrap): every near list is stale (gather).
    if (d2 > step_bound_ * step_bound_) near_epoch_ = sweep_ + 1;
    p_.x[i] = nx;
    p_.y[i] = ny;
    ++near_lists_[static_cast<std::size_t>(i)].moves;
    index_.move(i, {nx, ny});
  }

  // The dependents of i are among its candidates (they touch it).
  void release_dependents(int i) {
    for (const auto& c : cand_)
      if (p_.s1[c.id] == i || p_.s2[c.id] == i) release(c.id, i);
  }
  // Disk d loses its support i.
  void release(int d, int i) {
    if (p_.s1[d] == i) {
      p_.s1[d] = p_.s2[d];
      p_.s2[d] = support_none;
    } else {
      p_.s2[d] = support_none;
    }
    if (p_.s1[d] == support_none || is_wall(p_.s1[d])) start_fall(d);
    activate(d);
  }

  void exit_through_aperture(int i) {
    removed_[i] = 1;
    lockstep_[i] = 0;
    moved_this_sweep_ = true;
    removed_order_.push_back(i);
    index_.remove(i);
    release_dependents(i);
    if (near_cache_) forget_removed(i);
  }
  // Disk i has left the index: the near lists that could still serve with i in
  // them are stale. A list of k built at sweep b that holds i had i within r_k
  // + reach_ + skin + 1e-9 of k then; since then k has moved m times and i at
  // most s - b + 1 times, and the list serves in a sweep s' >= s only while (m
  // + s - b + 1) step_bound_ <= its skin <= skin_cap (gather): so k is now within
  // r_max_ + reach_ + skin + skin_cap + 1e-9 of i if its list can still serve.
  [[gnu::noinline]] void forget_removed(int i) {
    index_.for_each_within(center(i), r_max_ + reach_ + skin_ + skin_cap_ + 2e-9,
                           [&](int k, double) { near_lists_[static_cast<std::size_t>(k)].built = stale; });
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

  // Extra radius of the near lists (diameters): a list serves 7 sweeps at delta = 0.0062.
  static constexpr double skin = 0.1;
  // The most a near list's own skin can be (rebuild_near_list).
  static constexpr double skin_cap = 0.3;
  // The same for a discharge (an aperture in the base): its flow rebuilds the
  // lists less often with a wider skin (docs/performance-tapping.md, branch disc).
  static constexpr double discharge_skin = 0.3;
  static constexpr double discharge_skin_cap = 0.6;
  static_assert(skin <= skin_cap && discharge_skin <= discharge_skin_cap);
  static constexpr std::int64_t stale = stale_sweep;
  // How far an examination looks for obstacles (diameters).
  static constexpr double wake_reach = 0.5;
  // How close to front_ a dormant member comes before it is examined (diameters).
  // (zone_reach_: at least 0.5, and more than a sweep can close, 2 step_bound_ + margin_.)
  static constexpr double zone_reach_min = 0.5;

  Packing& p_;
  const Deposition_options& o_;
  Rng rng_;
  // The near lists' skin and its cap (skin, skin_cap; for a discharge discharge_skin, discharge_skin_cap).
  double skin_ = skin, skin_cap_ = skin_cap;
  double width_ = 0, r_max_ = 0, tol_ = 0, reach_ = 0, margin_ = 0, slack_ = 0, step_bound_ = 0, zone_reach_ = 0;
  bool periodic_ = false;
  double hole_lo_ = std::numeric_limits<double>::infinity(), hole_hi_ = -std::numeric_limits<double>::infinity();
  Index index_;
  std::vector<double> anchor_;
  std::vector<std::int64_t> steps_;
  // removed_: left through the aperture; lockstep_: falling in lock-step since
  // its anchor (free steps only).
  std::vector<char> removed_, in_active_, lockstep_;
  Growing_buffer<int> active_;
  std::vector<int> removed_order_;
  std::size_t sorted_ = 0;  // active_[0, sorted_) was sorted at the last sweep
  Growing_buffer<Sweep_key> visit_;
  std::vector<Sweep_key> late_, merge_buf_;
  Sweep_key current_{0, -1};
  std::optional<Free_fall_group> group_;
  std::vector<double> far_top_;     // per member: see compute_far_tops
  double front_ = 0;                // see wake_dormant
  std::vector<Sweep_key> dormant_;  // members by initial bottom (y - r), then id
  std::size_t next_dormant_ = 0;    // dormant_[0, next_dormant_) are no longer dormant
  Step_angle step_angle_;
  std::int64_t sweep_ = 0;
  // The candidates of the move being made (gather): a buffer that only grows,
  // so the near-list filter writes into it without capacity checks.
  struct Candidates {
    std::vector<Candidate> buf;
    std::size_t n = 0;
    const Candidate* begin() const { return buf.data(); }
    const Candidate* end() const { return buf.data() + n; }
    std::size_t size() const { return n; }
  };
  Candidates cand_;
  struct Deferred {
    const Candidate* c;
    bool touching;
  };
  std::vector<Deferred> defer_;  // find_roll_event's candidates whose crossings are searched
  std::vector<Candidate> near_;
  std::vector<Near_list> near_lists_;
  std::int64_t near_epoch_ = 0;
  bool near_cache_ = false;
  bool verify_ = false;  // o_.verify_near_lists
  // Per disk: its clearance certificate (certify); certify_: made and used.
  std::vector<Certificate> cert_;
  bool certify_ = false;
  bool moved_this_sweep_ = false;
  bool set_up_ = false;
  Deposition_stats stats_;
};

template <class Policy, class Index>
Deposition_result run_engine(Packing& packing, const Deposition_options& options) {
  Engine<Policy, Index> engine(packing, options);
  return engine.run();
}

template <class Policy>
Deposition_result run_engine(Packing& packing, const Deposition_options& options) {
  if (options.index == geo::Index_kind::grid) return run_engine<Policy, Grid_index_view>(packing, options);
  return run_engine<Policy, Generic_index>(packing, options);
}

template <class Policy>
std::unique_ptr<Engine_base> make_engine(Packing& packing, const Deposition_options& options) {
  if (options.index == geo::Index_kind::grid)
    return std::make_unique<Engine<Policy, Grid_index_view>>(packing, options);
  return std::make_unique<Engine<Policy, Generic_index>>(packing, options);
}

std::unique_ptr<Engine_base> make_engine(Packing& packing, const Deposition_options& options) {
  switch (options.numeric) {
    case geo::Numeric_mode::plain_double: return make_engine<Plain_policy>(packing, options);
    case geo::Numeric_mode::extended: return make_engine<Extended_policy>(packing, options);
    default: return make_engine<Filtered_policy>(packing, options);
  }
}

}  // namespace detail

Single_stepper::Single_stepper(Packing& packing, const Deposition_options& options) : options_(options) {
  options_.lazy_free_fall = false;
  engine_ = detail::make_engine(packing, options_);
}
Single_stepper::~Single_stepper() = default;
void Single_stepper::step(int i) { engine_->single_step(i); }

Deposition_result deposit(Packing& packing, const Deposition_options& options) {
  require_delta(options.delta, "delta");
  if (packing.size() == 0) return {};
  switch (options.numeric) {
    case geo::Numeric_mode::plain_double: return detail::run_engine<Plain_policy>(packing, options);
    case geo::Numeric_mode::extended: return detail::run_engine<Extended_policy>(packing, options);
    default: return detail::run_engine<Filtered_policy>(packing, options);
  }
}

}  // namespace silo

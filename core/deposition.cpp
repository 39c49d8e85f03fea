// The deposition engine (docs/protocol.md section 2): the state, the sweep
// loop, the fall, the release of dependents and the dispatch of each move.
// Per-disk state lives in the Packing's arrays (x, y, r, s1, s2) plus the
// engine's fall anchors and flags; the active set holds the disks the sweeps
// move. The roll rule and the accelerators (the lock-step group, the near
// lists, the clearance certificates) are in core/engine/ (docs/ARCHITECTURE.md).
#include "core/deposition.h"

#include <algorithm>
#include <new>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "core/check.h"
#include "core/engine/certificates.h"
#include "core/engine/checks.h"
#include "core/engine/free_fall_group.h"
#include "core/engine/index_view.h"
#include "core/engine/member_test.h"
#include "core/engine/near_lists.h"
#include "core/engine/policies.h"
#include "core/engine/renumber.h"
#include "core/engine/roll.h"
#include "core/engine/types.h"
#include "core/error.h"
#include "core/random.h"
#include "core/validate.h"
#include "geometry/cell_grid.h"
#include "geometry/equilibrium.h"
#include "geometry/motion.h"

namespace silo {

namespace {

using geo::Point;
using engine::Candidate, engine::Certificate, engine::Event, engine::Free_fall_group, engine::Generic_index,
    engine::Grid_index_view, engine::Growing_buffer, engine::Near_list, engine::Sweep_key, engine::key_less,
    engine::precedes, engine::rests;

using engine::Filtered_policy, engine::Plain_policy, engine::Extended_policy;

// Storage one engine run hands on to the next on the same thread (a chain of
// taps deposits once per tap): the grids' cells and the near lists' entries
// keep their allocations. Only storage: every run starts from empty grids
// (Cell_grid::reset) and stale, empty near lists, as with new ones.
struct Engine_spares {
  std::vector<geo::Cell_grid> grids;
  engine::Near_list_storage near_lists;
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

}  // namespace

namespace detail {

class Engine_base {
 public:
  virtual ~Engine_base() = default;
  virtual void single_step(int i) = 0;
  virtual bool is_removed(int i) const = 0;
};

template <class Policy, class Index>
class Engine final : public Engine_base {
  using Real = typename Policy::Real;
  static constexpr bool exact = Policy::exact;
  using Rule = engine::Roll_rule<Policy>;
  using Fall_hit = typename engine::Slope_rule<Policy>::Fall_hit;
  template <class R>
  using Roll_event = engine::Roll_event<R>;

 public:
  // rn: the run's renumbering (core/engine/renumber.h), null if none.
  Engine(Packing& p, const Deposition_options& o, const engine::Renumbering* rn = nullptr)
      : p_(p), o_(o), rng_(o.seed, 0x5e1f), index_(make_engine_index(p, o)), rule_(p, o) {
    if (rn) {
      ord_ = rn->ord();
      slot_ = rn->slot();
      rule_.set_order(ord_);
    }
    const std::size_t n = p_.size();
    width_ = p_.container.width;
    periodic_ = p_.container.periodic;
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
    rule_.set_bounds(slack_, r_max_);
    anchor_.assign(n, 0.0);
    steps_.assign(n, 0);
    removed_.assign(n, 0);
    in_active_.assign(n, 0);
    lockstep_.assign(n, 0);
    near_lists_.start(std::move(engine_spares.near_lists), n, p_.container.aperture > 0.0, step_bound_, slack_,
                      checks_.pool_collect_min);
    cert_.start(n, checks_.pool_collect_min);
  }

  ~Engine() override {
    // The spares are a cache: out of memory while keeping them (a destructor must not throw),
    // the next run allocates its own.
    try {
      if constexpr (std::is_same_v<Index, Grid_index_view>) give_grid(std::move(static_cast<geo::Cell_grid&>(index_)));
      engine_spares.near_lists = near_lists_.storage();
    } catch (const std::bad_alloc&) {
    }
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
    if (!std::exchange(set_up_, true)) setup();
    if (!removed_[i] && !is_stable(i)) step(i);
  }
  bool is_removed(int i) const override { return removed_[i] != 0; }

  Deposition_result run() {
    setup();
    near_cache_ = true;  // sweeps bound every disk's moves (single steps do not)
    certify_ = checks_.certificates && engine::dependents_touch(p_, step_bound_);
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
      if (checks_.sweep_sets)
        sweep<true>();
      else
        sweep<false>();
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
    // (A renumbered run's caller erases them, in the original numbering.)
    if (!removed_order_.empty() && !ord_) engine::erase_removed(p_, removed_);
    return result;
  }

 private:
  // One sweep's moves, in the sweep order (Check: each mover checked, core/engine/checks.h).
  template <bool Check>
  void sweep() {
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
      if (Check) engine::check_mover(p_, removed_.data(), current_.id, sweep_);
      step(current_.id);
    }
  }

  // ----- state ------------------------------------------------------------
  bool is_stable(int i) const { return rests(p_.s1[i], p_.s2[i]); }
  // Disk i's original id (the run is renumbered: ord_, core/engine/renumber.h).
  int ord(int i) const { return ord_ ? ord_[i] : i; }
  Sweep_key key(double y, int i) const { return {y, i, ord(i)}; }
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

  // The disks unstable at the start of the sweep, lowest center first, as
  // sweep keys in visit_ (and their ids in active_, in the same order).
  // Stability changes only by a disk's own move (fall, roll: the mover's
  // supports), by release (a support lost: unstable) and by leave (removed in
  // its own move), so each of them is still unstable and present at its turn
  // (docs/model.md, "The sweep's movers"). Disks
  // activated since the last sweep sit at the end: the old part is nearly in
  // order (disks move by at most delta), so it gets engine::insertion_sort; the new
  // part, nearly in order too (activated in the sweep's order), gets
  // engine::sort_nearly_sorted; then the two are merged. The keys are sorted, not the ids, so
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
    const int* const ord = ord_;
    char* const in_active = in_active_.data();
    std::size_t kept = 0;
    const auto scan = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        const int i = ids[k];
        if (!removed[i] && !rests(s1[i], s2[i]))
          keys[kept++] = {y[i], i, ord ? ord[i] : i};
        else
          in_active[i] = 0;
      }
    };
    scan(0, sorted_);
    const std::size_t kept_sorted = kept;
    scan(sorted_, n_active);
    visit_.resize(kept);  // (smaller: keys stays valid)
    engine::insertion_sort(keys, keys + kept_sorted);
    if (kept_sorted < kept) {
      engine::sort_nearly_sorted(keys + kept_sorted, keys + kept);
      engine::merge_sorted_parts(visit_.data(), kept_sorted, visit_.size(), merge_buf_);
    }
    active_.resize(kept);
    int* const out = active_.data();
    for (std::size_t k = 0; k < kept; ++k) out[k] = keys[k].id;
    sorted_ = kept;
    if (checks_.sweep_sets) engine::check_sweep_set(p_, removed_.data(), group_ ? &*group_ : nullptr, ord_, visit_.contents(), sweep_);
  }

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
      {
        const engine::Packed_cells all(p_, 2 * r_max_ + margin_);  // (dropped at the end of the block)
        for (std::size_t i = 0; i < n; ++i) {
          if (p_.s1[i] != support_none) continue;
          const int id = static_cast<int>(i);
          bool clear = true;
          all.for_each_within(p_.x[i], p_.y[i], p_.r[i] + r_max_ + margin_, [&](int k, double shift) {
            if (k != id && gap_between(id, p_.x[i], p_.y[i], k, p_.x[k] + shift, p_.y[k]) <= margin_) clear = false;
          });
          member[i] = clear;
        }
      }
      // The frame: the members at their centers now (frame y = y + 0 delta).
      group_.emplace(engine::Packed_cells(p_, 2 * r_max_ + wake_reach, &member), n);
      group_->set_order(ord_, slot_);
    }
    if (group_) far_top_ = engine::far_tops(p_, member, slack_);
    front_ = rule_.slopes().top();  // the base (and the hopper walls)
    dormant_.reserve(static_cast<std::size_t>(std::count(member.begin(), member.end(), 1)));
    for (std::size_t i = 0; i < n; ++i) {
      const int id = static_cast<int>(i);
      if (member[i]) {
        group_->add_member(id);
        dormant_.push_back(key(p_.y[i] - p_.r[i], id));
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
    // (A large bed: the part no longer dormant freed once it is most of the array.)
    if (dormant_.size() >= dormant_trim_min && 2 * next_dormant_ > dormant_.size()) {
      dormant_.erase(dormant_.begin(), dormant_.begin() + static_cast<std::ptrdiff_t>(next_dormant_));
      dormant_.shrink_to_fit();
      next_dormant_ = 0;
    }
  }
  static constexpr std::size_t dormant_trim_min = std::size_t{1} << 16;
  // The first sweep at which the next dormant member comes within zone_reach_ of front_.
  std::int64_t next_dormant_due() const {
    if (next_dormant_ >= dormant_.size()) return std::numeric_limits<std::int64_t>::max();
    const double k = std::floor((dormant_[next_dormant_].y - front_ - zone_reach_ - slack_) / o_.delta);
    return k >= 9e15 ? static_cast<std::int64_t>(9e15) : std::max<std::int64_t>(0, static_cast<std::int64_t>(k));
  }

  double gap_between(int a, double xa, double ya, int b, double xb, double yb) const {
    const double dx = xb - xa, dy = yb - ya;
    return std::sqrt(dx * dx + dy * dy) - p_.r[a] - p_.r[b];
  }

  // Height of member g at the start of sweep s (every member's fall starts at sweep 0).
  double member_y(int g, std::int64_t s) const { return anchor_[g] - static_cast<double>(s) * o_.delta; }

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
    if (group_->empty()) {  // (no member left: the group's storage is dropped, as if none had been made)
      group_.reset();
      far_top_ = {};
      dormant_ = {};
      return;
    }
    wake_dormant();
    int g;
    while (group_->pop_due(sweep_, g)) {
      const double xg = p_.x[g], y = member_y(g, sweep_), rg = p_.r[g];
      // (Read with g's other data, not after the query: in a large bed each is
      // a cache miss, and these overlap; docs/performance.md, "Large beds".)
      const double far_top = far_top_[g];
      double c = wake_reach;
      // Beyond the query every gap exceeds wake_reach and closes by at most
      // sqrt(2) step_bound_ per sweep (the largest closing rate below, in any
      // direction; a lock-step disk reports itself within wake_reach, on_deviation).
      const double floor = rule_.slopes().on() ? rule_.slopes().floor_gap(xg, y, rg) : y - rg;
      std::int64_t safe =
          std::min(safe_sweeps(floor, step_bound_), safe_sweeps(wake_reach, M_SQRT2 * step_bound_ * (1 + 1e-12) + slack_));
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
        safe = std::min(safe_sweeps(floor, step_bound_),
                        std::max(safe, safe_sweeps(y - rg - far_top - slack_, step_bound_)));
      if (safe >= 1)
        group_->schedule_by(g, sweep_ + safe);
      else
        wake(g);
    }
  }

  // Member g becomes an ordinary active disk, still falling in lock-step, at its
  // position at the start of the current sweep.
  void wake(int g) {
    p_.y[g] = member_y(g, sweep_);
    steps_[g] = sweep_;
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
      const bool later_this_sweep = key_less(current_, key(ym, m));
      const double gap = gap_between(i, p_.x[i], p_.y[i], m, p_.x[m] + nb.shift, ym);
      if (later_this_sweep && gap <= 2 * step_bound_ + margin_) {
        wake(m);
        late_.push_back(key(ym, m));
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
    } else if (is_slope(s)) {
      slide(i);
    } else {
      if (s != support_none) start_fall(i);  // a wall alone holds nothing
      fall(i);
    }
  }

  // The candidates of a move of i into cand_: every disk of the index within r_i
  // + reach_; in a run from i's near list (core/engine/near_lists.h).
  [[gnu::always_inline]] void gather(int i) {
    const double radius = p_.r[i] + reach_;
    if (!near_cache_) {
      cand_.resize(0);
      query_within(i, radius, cand_);
      return;
    }
    Near_list& nl = near_lists_[i];
    if (!near_lists_.serves(nl, sweep_)) near_lists_.rebuild(i, index_, center(i), radius, sweep_, cand_);
    near_lists_.read(nl, p_, p_.x[i], p_.y[i], radius, cand_);
    if (checks_.near_lists) verify_candidates(i, radius);
  }
  // Appends to `out` every disk of the index (but i) within `radius` of i's center.
  template <class Out>
  void query_within(int i, double radius, Out& out) const {
    index_.for_each_within(
        center(i), radius,
        [&](int k, double shift) {
          if (k != i) out.push_back({k, shift});
        },
        i);
  }
  // The candidates read from i's near list are the index query's (a test's check).
  [[gnu::noinline]] void verify_candidates(int i, double radius) const {
    std::vector<Candidate> query;
    query_within(i, radius, query);
    engine::check_candidates(i, cand_.contents(), std::move(query), sweep_);
  }

  // Disk g has entered the index: the near lists that could need it are stale
  // (their owners within r_max + reach_ + skin_cap of it, see gather).
  // The same disks' clearance certificates are void (certify: g was not counted).
  void on_insert(int g) {
    near_lists_.make_stale(g);
    cert_.void_one(g);
    if (!near_cache_ && !certify_) return;
    index_.for_each_within(center(g), r_max_ + reach_ + near_lists_.skin_cap_now(), [&](int k, double) {
      near_lists_.make_stale(k);
      cert_.void_one(k);
    });
  }

  // ----- clearance certificates (core/engine/certificates.h) ----------------
  // The certificate of i, made at a full search (after gather) before its move
  // whose only candidate is the support (roll voids i's certificate first).
  [[gnu::noinline]] void certify(int i, Support support, double shift) {
    cert_.make(i, support, shift, near_lists_.list(i), outside_clearance(i),
               rule_.slopes().wall_gap(p_.x[i], p_.y[i], p_.r[i]), p_, removed_.data(), {step_bound_, tol_, margin_},
               sweep_);
  }
  // A lower bound on the gap from i to the index's disks outside its near list.
  double outside_clearance(int i) const {
    return reach_ + near_lists_[i].skin - r_max_ - near_lists_.closing(i, sweep_);
  }

  // A certified roll step of i on the image of j at xj (false: take the full path).
  // (Watch: the certificate watches disks; a separate instance, so the common
  // one has nothing more to do than before watched disks.)
  template <bool Watch>
  [[gnu::noinline]] bool certified_roll(int i, int j, double xj, const Certificate& c) {
    if (!engine::Certificates::holds(c, j, sweep_, near_lists_.epoch()) || c.shift != xj - p_.x[j]) return false;
    Roll_event<Real> e;
    const int side = rule_.frame(i, j, xj, e);
    if (side == 0) return false;  // the full search draws a side at random
    e.dir = side > 0 ? -1 : 1;
    const Real vlen = std::sqrt(e.v.x * e.v.x + e.v.y * e.v.y);
    // The support's end, the wall and the base (as the full search).
    if (!rule_.plain_step_ahead(i, e, vlen, step_bound_ + tol_ + margin_)) return false;
    // The watched disks, by the search's own tests (watched_pass); -1: the full path.
    const int watched_candidates =
        Watch ? engine::watched_pass(rule_, c, p_, removed_.data(), i, e, vlen, p_.r[i] + reach_) : 0;
    if (watched_candidates < 0) return false;
    double nx, ny;
    rule_.step_end(e, nx, ny);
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
  [[gnu::always_inline]] bool fall_step(int i) {
    gather(i);
    const double xi = p_.x[i], yi = p_.y[i], ri = p_.r[i];
    const double target = anchor_[i] - static_cast<double>(steps_[i] + 1) * o_.delta;
    double travel = yi - target;
    Event event = Event::step;
    const Candidate* hit = nullptr;
    const Candidate* blocker = nullptr;
    double blocker_dot = -1;
    bool blocked_by_base = false;
    const bool over_hole = rule_.over_aperture(xi);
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
    const auto wall = rule_.slopes().on() ? rule_.slopes().fall_ahead(xi, yi, ri, travel) : Fall_hit{};
    if (wall.wall != support_none) std::tie(travel, event, contact_y) = std::tuple(wall.travel, Event::slope, wall.y);
    for (const auto& c : cand_) {
      const int k = c.id;
      const double xk = p_.x[k] + c.shift, yk = p_.y[k];
      if (!(yk < yi)) continue;  // level or above: a fall moves away from it
      const double R = ri + p_.r[k];
      const double dx = xk - xi, dy = yk - yi;
      const double touch = R + tol_;
      if (geo::within_squared_distance<exact>({xi, yi}, {xk, yk}, touch * touch)) {
        const double dot = -dy / std::sqrt(dx * dx + dy * dy);
        if (dot > o_.tolerances.direction && (dot > blocker_dot || (dot == blocker_dot && precedes(c, *blocker, ord_)))) {
          blocker = &c;
          blocker_dot = dot;
        }
        continue;
      }
      if (std::fabs(dx) >= R) continue;
      const double yc = static_cast<double>(geo::fall_contact_y<Real>(xi, xk, yk, R));
      const double t = yi - yc;
      if (t < travel || (t == travel && event == Event::disk && precedes(c, *hit, ord_))) {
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
    if (blocker || wall.block != support_none) {
      p_.s1[i] = blocker ? blocker->id : wall.block;
      p_.s2[i] = support_none;
      return false;
    }
    const double y_new = event == Event::step ? target : event == Event::base ? ri : contact_y;
    if (over_hole && y_new < ri) {
      exit_through_aperture(i, cand_.contents());
      return false;
    }
    const int hit_id = hit ? hit->id : -1;
    displace(i, xi, y_new, cand_.contents());
    if (event == Event::step) {
      ++steps_[i];
      return true;
    }
    p_.s1[i] = event == Event::base ? support_base : event == Event::slope ? wall.wall : hit_id;
    return false;
  }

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
    const Certificate& c = cert_[i];
    if (c.until >= sweep_ && (c.watched > 0 ? certified_roll<true>(i, j, xj, c) : certified_roll<false>(i, j, xj, c)))
      return;
    gather(i);
    cert_.void_one(i);
    if (certify_ && cand_.size() <= 1) certify(i, j, xj - p_.x[j]);
    apply_roll(i, rule_.find_event(i, j, xj, cand_, rng_));
  }

  // What a roll's event does (Roll_rule::apply) or a slide's (Slope_rule::apply_slide), done.
  struct Effects {
    Engine& en;
    int i;
    void exit() { en.exit_through_aperture(i, en.cand_.contents()); }
    [[gnu::always_inline]] void move(double nx, double ny) { en.displace(i, nx, ny, en.cand_.contents()); }
    void fall() { en.start_fall(i); }
    void set_s1(Support s) { en.p_.s1[i] = s; }
    void set_s2(Support s) { en.p_.s2[i] = s; }
  };
  void apply_roll(int i, const Roll_event<Real>& e) { rule_.apply(i, e, Effects{*this, i}); }
  [[gnu::noinline]] void slide(int i) {  // down a hopper wall (core/engine/walls.h)
    gather(i);
    rule_.slopes().apply_slide(i, rule_.slopes().find_slide(i, p_.s1[i], cand_), Effects{*this, i});
  }

  // Moves disk i and releases the disks it supported (docs/protocol.md section
  // 2: after every move, each disk that had the moved disk as a support loses
  // that support); cand: the candidates of the move (gather), among which they are.
  [[gnu::always_inline]] void displace(int i, double nx, double ny, std::span<const Candidate> cand) {
    move_to(i, nx, ny);
    release_dependents(i, cand);
  }
  // The move alone (a certified step: i supports nothing, see certify).
  [[gnu::always_inline]] void move_to(int i, double nx, double ny) {
    const double dx = nx - p_.x[i], dy = ny - p_.y[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 > 1e-24) moved_this_sweep_ = true;
    // Longer than a step (a periodic wrap): every near list is stale (gather).
    if (d2 > step_bound_ * step_bound_) near_lists_.void_all_from(sweep_ + 1);
    p_.x[i] = nx;
    p_.y[i] = ny;
    near_lists_.moved(i);
    index_.move(i, {nx, ny});
  }

  // The dependents of i are among its candidates `cand` (they touch it).
  void release_dependents(int i, std::span<const Candidate> cand) {
    for (const auto& c : cand)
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

  // Disk i leaves the silo through the aperture in its move (cand: the move's candidates, gather).
  void exit_through_aperture(int i, std::span<const Candidate> cand) {
    removed_[i] = 1;
    lockstep_[i] = 0;
    moved_this_sweep_ = true;
    removed_order_.push_back(i);
    index_.remove(i);
    release_dependents(i, cand);
    if (near_cache_) forget_removed(i);
  }
  // Disk i has left the index: the near lists that could still serve with i in
  // them are stale. A list of k built at sweep b that holds i had i within r_k
  // + reach_ + skin + 1e-9 of k then; since then k has moved m times and i at
  // most s - b + 1 times, and the list serves in a sweep s' >= s only while (m
  // + s - b + 1) step_bound_ <= its skin <= skin_cap (gather): so k is now within
  // r_max_ + reach_ + skin + skin_cap + 1e-9 of i if its list can still serve.
  [[gnu::noinline]] void forget_removed(int i) {
    index_.for_each_within(center(i), r_max_ + reach_ + near_lists_.skin_now() + near_lists_.skin_cap_now() + 2e-9,
                           [&](int k, double) { near_lists_.make_stale(k); });
  }

  [[noreturn]] void report_stall() const {
    std::string ids;
    int count = 0;
    for (const int i : active_) {
      if (removed_[i] || is_stable(i)) continue;
      if (count < 12) ids += (ids.empty() ? "" : ", ") + std::to_string(ord(i));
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

  // How far an examination looks for obstacles (diameters).
  static constexpr double wake_reach = 0.5;
  // How close to front_ a dormant member comes before it is examined (diameters).
  // (zone_reach_: at least 0.5, and more than a sweep can close, 2 step_bound_ + margin_.)
  static constexpr double zone_reach_min = 0.5;

  Packing& p_;
  const Deposition_options& o_;
  const engine::Checks checks_ = engine::checks();  // (test-only switches, core/engine/checks.h)
  // A renumbered run: run id -> original id, and back (core/engine/renumber.h); null if not.
  const int* ord_ = nullptr;
  const int* slot_ = nullptr;
  Rng rng_;
  double width_ = 0, r_max_ = 0, tol_ = 0, reach_ = 0, margin_ = 0, slack_ = 0, step_bound_ = 0, zone_reach_ = 0;
  bool periodic_ = false;
  Index index_;
  Rule rule_;  // the roll rule (core/engine/roll.h)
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
  Sweep_key current_{0, -1, -1};
  std::optional<Free_fall_group> group_;
  std::vector<double> far_top_;     // per member: see engine::far_tops
  double front_ = 0;                // see wake_dormant
  std::vector<Sweep_key> dormant_;  // members by initial bottom (y - r), then id
  std::size_t next_dormant_ = 0;    // dormant_[0, next_dormant_) are no longer dormant
  std::int64_t sweep_ = 0;
  // The candidates of the move being made (gather): a buffer that only grows,
  // so the near-list filter writes into it without capacity checks.
  Growing_buffer<Candidate> cand_;
  std::vector<Candidate> near_;
  engine::Near_lists near_lists_;
  bool near_cache_ = false;
  // Per disk: its clearance certificate (certify); certify_: made and used.
  engine::Certificates cert_;
  bool certify_ = false;
  bool moved_this_sweep_ = false;
  bool set_up_ = false;
  Deposition_stats stats_;
};

template <class Policy, class Index>
Deposition_result run_engine(Packing& packing, const Deposition_options& options) {
  if (packing.size() < engine::Renumbering::min_disks && !engine::checks().force_renumbering) {
    Engine<Policy, Index> engine(packing, options);
    return engine.run();
  }
  // A large bed: its disks renumbered by position for the run (core/engine/renumber.h).
  const engine::Renumbering rn(packing);
  Deposition_result result;
  {
    Engine<Policy, Index> engine(packing, options, &rn);
    result = engine.run();
  }
  rn.restore(packing, result.removed);
  if (!result.removed.empty()) {
    std::vector<char> removed(packing.size(), 0);
    for (const int i : result.removed) removed[static_cast<std::size_t>(i)] = 1;
    engine::erase_removed(packing, removed);
  }
  return result;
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
  obstacles_ = std::make_unique<engine::Obstacles_in_run>(packing);
  engine_ = detail::make_engine(packing, options_);
}
Single_stepper::~Single_stepper() = default;
void Single_stepper::step(int i) { engine_->single_step(i); }
bool Single_stepper::removed(int i) const { return engine_->is_removed(i); }

Deposition_result deposit(Packing& packing, const Deposition_options& options) {
  require_delta(options.delta, "delta");
  if (packing.size() == 0) return {};
  engine::Obstacles_in_run obstacles(packing);  // (none in a box: nothing done)
  switch (options.numeric) {
    case geo::Numeric_mode::plain_double: return detail::run_engine<Plain_policy>(packing, options);
    case geo::Numeric_mode::extended: return detail::run_engine<Extended_policy>(packing, options);
    default: return detail::run_engine<Filtered_policy>(packing, options);
  }
}

}  // namespace silo

// The near lists (docs/model.md, "Near lists"): per disk, the disks of the
// index within its candidate radius plus a skin, kept while the owner's moves
// and the sweeps since the build bound how far any disk can have come.
//
// The candidates of a move of i are every disk of the index within r_i +
// reach. In a run (core/deposition.cpp, Engine::gather) they are read from i's
// near list: the disks within r_i + reach + skin when it was built, filtered
// with the index's own test (read), so they are exactly the set the query gives
// (in another order, which no move depends on). A list built at sweep b
// (before i's move in it) serves i's move in sweep s while (m + (s - b) + 1)
// step_bound <= its skin (skin, or more where the build saw nothing farther:
// rebuild), where m is the number of moves i has made since the build
// (Near_list::moves): every move is at most step_bound long, and any other
// disk has moved at most s - b + 1 times since the build (once per sweep: after
// i in sweep b, in the sweeps between, before i in sweep s), so the distance
// between i and a disk that was beyond the list's radius has shrunk by at most
// that much, and no disk can have come from beyond the list's radius into the
// query's. (m <= s - b; a disk resting or blocked between its moves keeps its
// list longer than the rule m = s - b would.) Disks entering the index (woken
// members) and moves longer than a step (a periodic wrap) make the lists they
// could affect stale (Engine::on_insert, void_all), and so do disks leaving it
// (Engine::forget_removed). The list's own data (built, moves, entries) sits
// in one cache line per disk (Near_list); the rebuild is out of line.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/engine/types.h"
#include "core/packing.h"
#include "geometry/predicates.h"

namespace silo::engine {

// Per disk (one cache line): its near list, entries[0, n) (gather; entries
// only grows), the sweep it was built (lists built before Near_lists::epoch()
// are stale), the disk's moves so far, the list's own skin and the last count
// moves + sweep it serves for (limit, from the skin: serving_count).
struct alignas(64) Near_list {
  std::int64_t built = stale_sweep;
  std::int64_t moves = 0, limit = 0;
  double skin = 0;  // the list's own skin: skin, or more where the build found nothing farther (rebuild)
  std::size_t n = 0;
  std::vector<Candidate> entries;
  std::span<const Candidate> list() const { return {entries.data(), n}; }
  // A new list's state, keeping the entries' storage.
  void clear() {
    built = stale_sweep;
    moves = limit = 0;
    skin = 0;
    n = 0;
  }
};

// The near lists of one run.
class Near_lists {
 public:
  // Extra radius of the near lists (diameters): a list serves 7 sweeps at delta = 0.0062.
  static constexpr double skin = 0.1;
  // The most a near list's own skin can be (rebuild).
  static constexpr double skin_cap = 0.3;
  // The same for a discharge (an aperture in the base): its flow rebuilds the
  // lists less often with a wider skin (docs/performance-tapping.md, "Decisions: the candidates of a move").
  static constexpr double discharge_skin = 0.3;
  static constexpr double discharge_skin_cap = 0.6;
  static_assert(skin <= skin_cap && discharge_skin <= discharge_skin_cap);
  // The first storage of a list (entries): a list of a deposit holds about 6, of a discharge about
  // 12 (16 before: 128 bytes more per disk of a large bed, docs/performance.md "Large beds").
  static constexpr std::size_t min_entries = 8;

  // n stale, empty lists, in the storage of `spare` (a former run's lists);
  // discharge: the wider skin; step_bound: the longest move; slack: the
  // rounding margin of positions.
  void start(std::vector<Near_list>&& spare, std::size_t n, bool discharge, double step_bound, double slack) {
    lists_ = std::move(spare);
    for (Near_list& nl : lists_) nl.clear();
    lists_.resize(n);
    skin_ = discharge ? discharge_skin : skin;
    skin_cap_ = discharge ? discharge_skin_cap : skin_cap;
    step_bound_ = step_bound;
    slack_ = slack;
  }
  // The lists' storage, for the next run (these lists are not used after this).
  std::vector<Near_list>&& storage() { return std::move(lists_); }

  double skin_now() const { return skin_; }
  double skin_cap_now() const { return skin_cap_; }
  Near_list& operator[](int i) { return lists_[static_cast<std::size_t>(i)]; }
  const Near_list& operator[](int i) const { return lists_[static_cast<std::size_t>(i)]; }
  std::span<const Candidate> list(int i) const { return (*this)[i].list(); }

  // Every list is stale from `sweep` on (a move longer than a step: a periodic wrap).
  void void_all_from(std::int64_t sweep) { epoch_ = sweep; }
  std::int64_t epoch() const { return epoch_; }
  void make_stale(int i) { (*this)[i].built = stale_sweep; }
  void moved(int i) { ++(*this)[i].moves; }

  // i's list serves its move in `sweep` (closing <= its skin, counted in whole moves and sweeps: see rebuild).
  bool serves(const Near_list& nl, std::int64_t sweep) const { return nl.built >= epoch_ && nl.moves + sweep <= nl.limit; }

  // The candidates of i (at xi, yi) within `radius` from its list, into cand
  // (as long as the list: rebuild made it so).
  [[gnu::always_inline]] void read(const Near_list& nl, const Packing& p, double xi, double yi, double radius,
                                   Growing_buffer<Candidate>& cand) const {
    const double r2 = radius * radius;
    Candidate* out = cand.data();
    for (const Candidate& c : nl.list()) {
      const double dx = p.x[c.id] + c.shift - xi, dy = p.y[c.id] - yi;
      *out = c;  // (kept or overwritten: no branch on the distance)
      out += dx * dx + dy * dy <= r2;
    }
    cand.n = static_cast<std::size_t>(out - cand.data());
  }

  // i's near list anew at `sweep`: every disk of the index (but i) within
  // `radius` + skin + 1e-9 of i's center c (radius = r_i + reach). Its skin:
  // the index's disks beyond that are at least `clear` from i
  // (for_each_within_clear), so the list serves while closing <= clear -
  // radius - 1e-9 - slack (the same margin for rounding as skin's 1e-9, and
  // slack for the ulps of the cell bounds), at least skin and at most skin_cap
  // (Engine::forget_removed, Engine::on_insert). The list serves while c
  // step_bound <= its skin, c = moves - (moves at the build) + (sweep - built)
  // + 1 the count of closing; that holds exactly for c <= serving_count(skin)
  // (a product with a positive double is monotone in c), so serves compares
  // moves + sweep with limit = serving_count(skin) + (moves at the build) +
  // built - 1. The candidate buffer is made as long as the list here (read
  // writes into it without a check; it only grows).
  template <class Index>
  [[gnu::noinline]] void rebuild(int i, const Index& index, geo::Point c, double radius, std::int64_t sweep,
                                 Growing_buffer<Candidate>& cand) {
    Near_list& nl = (*this)[i];
    const std::int64_t at_build = nl.moves;
    nl.built = sweep;
    std::size_t n = 0;
    const double clear = index.for_each_within_clear(
        c, radius + skin_ + 1e-9,
        [&](int k, double shift) {
          if (k == i) return;
          if (n == nl.entries.size()) nl.entries.resize(std::max<std::size_t>(min_entries, 2 * n));
          nl.entries[n++] = {k, shift};
        },
        i);
    nl.n = n;
    nl.skin = std::max(skin_, std::min(skin_cap_, clear - radius - 1e-9 - slack_));
    nl.limit = serving_count(nl.skin) + at_build + nl.built - 1;
    cand.reserve(n);
  }

  // The largest count c >= 0 with c step_bound <= k (0 if none).
  std::int64_t serving_count(double k) const {
    const double q = std::floor(k / step_bound_);
    auto c = static_cast<std::int64_t>(std::clamp(q, 0.0, 9e15));
    while (static_cast<double>(c + 1) * step_bound_ <= k) ++c;
    while (c > 0 && static_cast<double>(c) * step_bound_ > k) --c;
    return c;
  }
  // How much the gap from i to any disk outside its near list can have closed
  // since the list was built, at `sweep` (see the top).
  double closing(int i, std::int64_t sweep) const {
    const Near_list& nl = (*this)[i];
    return static_cast<double>(nl.moves + sweep - nl.limit + serving_count(nl.skin)) * step_bound_;
  }

 private:
  std::vector<Near_list> lists_;
  std::int64_t epoch_ = 0;  // lists built before it are stale
  double skin_ = skin, skin_cap_ = skin_cap, step_bound_ = 0, slack_ = 0;
};

}  // namespace silo::engine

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
// (Near_list::budget counts them): every move is at most step_bound long, and any other
// disk has moved at most s - b + 1 times since the build (once per sweep: after
// i in sweep b, in the sweeps between, before i in sweep s), so the distance
// between i and a disk that was beyond the list's radius has shrunk by at most
// that much, and no disk can have come from beyond the list's radius into the
// query's. (m <= s - b; a disk resting or blocked between its moves keeps its
// list longer than the rule m = s - b would.) Disks entering the index (woken
// members) and moves longer than a step (a periodic wrap) make the lists they
// could affect stale (Engine::on_insert, void_all), and so do disks leaving it
// (Engine::forget_removed). Lists are stored only for the disks that have
// one that can still serve: a list's own data (built, budget, skin, its block:
// Near_list, 40 bytes) is in a pool with a 4-byte slot per disk
// (core/engine/slot_pool.h; its sink is a stale list that serves nobody), its entries
// 8 bytes each in blocks of one arena (Near_entry_arena), and a list that can
// never serve again (built before the epoch, or its budget below the current
// sweep: sweeps only advance and the budget only falls) is collected with its
// block when the pool is full, before the pool grows (a disk at rest keeps
// nothing once its list has aged: docs/performance.md, "Large beds"). A disk
// without a list and one with a list that does not serve are the same to
// gather (it rebuilds). The rebuild is out of line.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/engine/slot_pool.h"
#include "core/engine/types.h"
#include "core/packing.h"
#include "geometry/predicates.h"

namespace silo::engine {

// An entry of a near list (8 bytes): a disk and the code of its image's
// x-shift (Near_lists::shift_of: a small table of the run's shifts, compared
// bit for bit, so the shift read back is the index's own double).
struct Near_entry {
  std::int32_t id;
  std::int32_t image;
};

// The blocks of near-list entries of one run: 8 << c entries for class c,
// carved from chunks of chunk_entries (a block larger than that has a chunk
// of its own), kept on a free list per class when a list outgrows them. No
// per-list heap vector: a large bed's lists cost their entries and no
// allocator overhead (docs/performance.md, "Large beds").
class Near_entry_arena {
 public:
  static constexpr std::size_t min_entries = 8;
  static constexpr std::size_t chunk_entries = std::size_t{1} << 14;
  // A block of min_entries << c entries (unspecified contents).
  Near_entry* take(int c) {
    if (static_cast<std::size_t>(c) < free_.size() && !free_[static_cast<std::size_t>(c)].empty()) {
      Near_entry* b = free_[static_cast<std::size_t>(c)].back();
      free_[static_cast<std::size_t>(c)].pop_back();
      return b;
    }
    const std::size_t m = min_entries << c;
    if (m > chunk_entries) {
      big_.emplace_back(new Near_entry[m]);
      return big_.back().get();
    }
    if (chunk_ == chunks_.size() || used_ + m > chunk_entries) {
      if (chunk_ < chunks_.size()) ++chunk_;
      if (chunk_ == chunks_.size()) chunks_.emplace_back(new Near_entry[chunk_entries]);
      used_ = 0;
    }
    Near_entry* b = chunks_[chunk_].get() + used_;
    used_ += m;
    return b;
  }
  // Block b of class c is free again.
  void give(Near_entry* b, int c) {
    if (free_.size() <= static_cast<std::size_t>(c)) free_.resize(static_cast<std::size_t>(c) + 1);
    free_[static_cast<std::size_t>(c)].push_back(b);
  }
  // Every block is free (the chunks kept for the next run; the blocks larger than a chunk freed).
  void reset() {
    for (auto& f : free_) f.clear();
    big_.clear();
    chunk_ = 0;
    used_ = 0;
  }

 private:
  std::vector<std::unique_ptr<Near_entry[]>> chunks_, big_;
  std::size_t chunk_ = 0, used_ = 0;  // the chunk being carved, and its entries given out
  std::vector<std::vector<Near_entry*>> free_;
};

// A disk's near list (40 bytes, in Near_lists' pool): entries[0, n) of a
// block of cap entries (Near_entry_arena), the sweep it was built (lists built
// before Near_lists::epoch() are stale), the list's own skin and the last sweep
// it serves for (budget: the sweep limit of the count moves + sweep less the
// moves since, so each move takes one off: serving_count).
struct Near_list {
  std::int64_t built = stale_sweep;
  std::int64_t budget = 0;
  double skin = 0;  // the list's own skin: skin, or more where the build found nothing farther (rebuild)
  Near_entry* entries = nullptr;
  std::uint32_t n = 0, cap = 0;
};

// The storage one run hands on to the next (Engine_spares): the lists' pool and the entries' chunks.
struct Near_list_storage {
  std::vector<Slot_pool<Near_list>::Entry> lists;
  Near_entry_arena arena;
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
  static constexpr std::size_t min_entries = Near_entry_arena::min_entries;

  // n stale, empty lists, in the storage of `spare` (a former run's);
  // discharge: the wider skin; step_bound: the longest move; slack: the
  // rounding margin of positions; collect_min: the pool is not collected
  // while smaller (a small bed keeps its lists as a dense array would).
  void start(Near_list_storage&& spare, std::size_t n, bool discharge, double step_bound, double slack,
             std::size_t collect_min) {
    lists_.start(n, collect_min, std::move(spare.lists));
    arena_ = std::move(spare.arena);
    arena_.reset();
    now_ = stale_sweep;
    shifts_.assign(1, 0.0);
    skin_ = discharge ? discharge_skin : skin;
    skin_cap_ = discharge ? discharge_skin_cap : skin_cap;
    step_bound_ = step_bound;
    slack_ = slack;
  }
  // The lists' storage, for the next run (these lists are not used after this).
  Near_list_storage storage() { return {lists_.storage(), std::move(arena_)}; }

  double skin_now() const { return skin_; }
  double skin_cap_now() const { return skin_cap_; }
  // i's list (a new, stale one if it has none).
  [[gnu::always_inline]] Near_list& operator[](int i) { return lists_.has(i) ? lists_[i] : take(i); }
  // i's list (it has one: gathered since its list last served).
  const Near_list& operator[](int i) const { return lists_[i]; }
  // Lists stored (for tests: the pool's entries in use).
  std::size_t stored() const { return lists_.stored(); }
  // i's list as candidates (decoded into a buffer valid until the next call).
  std::span<const Candidate> list(int i) const {
    const Near_list& nl = (*this)[i];
    decoded_.resize(nl.n);
    for (std::uint32_t k = 0; k < nl.n; ++k) decoded_[k] = {nl.entries[k].id, shift_of(nl.entries[k].image)};
    return {decoded_.data(), decoded_.size()};
  }

  // Every list is stale from `sweep` on (a move longer than a step: a periodic wrap).
  void void_all_from(std::int64_t sweep) { epoch_ = sweep; }
  std::int64_t epoch() const { return epoch_; }
  // (A disk without a list writes the sink, which stays stale.)
  void make_stale(int i) { lists_[i].built = stale_sweep; }
  void moved(int i) { --lists_[i].budget; }

  // i's list serves its move in `sweep` (closing <= its skin, counted in whole moves and sweeps: see rebuild).
  bool serves(const Near_list& nl, std::int64_t sweep) const { return nl.built >= epoch_ && sweep <= nl.budget; }

  // The candidates of i (at xi, yi) within `radius` from its list, into cand
  // (as long as the list: rebuild made it so).
  [[gnu::always_inline]] void read(const Near_list& nl, const Packing& p, double xi, double yi, double radius,
                                   Growing_buffer<Candidate>& cand) const {
    const double r2 = radius * radius;
    Candidate* out = cand.data();
    const Near_entry* const end = nl.entries + nl.n;
    if (shifts_.size() == 1) {  // no image shift (dx differs from x + 0.0 - xi at most in its sign)
      for (const Near_entry* e = nl.entries; e != end; ++e) {
        const double dx = p.x[e->id] - xi, dy = p.y[e->id] - yi;
        *out = {e->id, 0.0};  // (kept or overwritten: no branch on the distance)
        out += dx * dx + dy * dy <= r2;
      }
    } else {
      const double* const shifts = shifts_.data();
      for (const Near_entry* e = nl.entries; e != end; ++e) {
        const double shift = shifts[e->image];
        const double dx = p.x[e->id] + shift - xi, dy = p.y[e->id] - yi;
        *out = {e->id, shift};
        out += dx * dx + dy * dy <= r2;
      }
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
  // sweep with budget = serving_count(skin) + built - 1 less the moves since
  // the build (moved). The candidate buffer is made as long as the list here
  // (read writes into it without a check; it only grows).
  template <class Index>
  [[gnu::noinline]] void rebuild(int i, const Index& index, geo::Point c, double radius, std::int64_t sweep,
                                 Growing_buffer<Candidate>& cand) {
    Near_list& nl = lists_[i];  // (gather made it)
    nl.built = sweep;
    std::uint32_t n = 0;
    const double clear = index.for_each_within_clear(
        c, radius + skin_ + 1e-9,
        [&](int k, double shift) {
          if (k == i) return;
          if (n == nl.cap) grow(nl, n);
          nl.entries[n++] = {k, image_of(shift)};
        },
        i);
    nl.n = n;
    nl.skin = std::max(skin_, std::min(skin_cap_, clear - radius - 1e-9 - slack_));
    nl.budget = serving_count(nl.skin) + nl.built - 1;
    now_ = sweep;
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
    return static_cast<double>(sweep - nl.budget + serving_count(nl.skin)) * step_bound_;
  }

 private:
  // A new, stale list for i; the lists that can never serve again (built
  // before the epoch, or their budget below now_, the sweep of the last
  // rebuild: at most the current one) are collected first, their blocks back
  // to the arena, if the pool is full.
  Near_list& take(int i) {
    return lists_.take(i, [this](Near_list& nl) {
      if (nl.built >= epoch_ && nl.budget >= now_) return false;
      if (nl.cap > 0) arena_.give(nl.entries, std::countr_zero(nl.cap / min_entries));
      return true;
    });
  }
  // A full list (its first n entries written) moves to a block twice as large (the first: min_entries).
  [[gnu::noinline]] void grow(Near_list& nl, std::uint32_t n) {
    const int c = nl.cap == 0 ? -1 : std::countr_zero(nl.cap / min_entries);
    Near_entry* b = arena_.take(c + 1);
    if (nl.cap > 0) {
      std::copy(nl.entries, nl.entries + n, b);
      arena_.give(nl.entries, c);
    }
    nl.entries = b;
    nl.cap = static_cast<std::uint32_t>(min_entries << (c + 1));
  }
  // The code of an image shift: its place in shifts_ (bit for bit), added if new.
  std::int32_t image_of(double shift) {
    const auto bits = std::bit_cast<std::uint64_t>(shift);
    if (bits == 0) return 0;  // (+0.0, shifts_[0])
    for (std::size_t k = 1; k < shifts_.size(); ++k)
      if (std::bit_cast<std::uint64_t>(shifts_[k]) == bits) return static_cast<std::int32_t>(k);
    shifts_.push_back(shift);
    return static_cast<std::int32_t>(shifts_.size() - 1);
  }
  double shift_of(std::int32_t image) const { return shifts_[static_cast<std::size_t>(image)]; }

  Slot_pool<Near_list> lists_;         // (its sink: a stale list that serves nobody)
  Near_entry_arena arena_;             // the lists' entries
  std::int64_t now_ = stale_sweep;     // the sweep of the last rebuild (sweeps only advance)
  std::vector<double> shifts_{0.0};  // the image shifts of the entries, by code (0: no shift)
  mutable std::vector<Candidate> decoded_;  // list's buffer
  std::int64_t epoch_ = 0;  // lists built before it are stale
  double skin_ = skin, skin_cap_ = skin_cap, step_bound_ = 0, slack_ = 0;
};

}  // namespace silo::engine

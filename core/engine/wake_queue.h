// The wake-up schedule of the lock-step group (core/engine/free_fall_group.h,
// Free_fall_group): a multiset of (sweep, id) entries taken out smallest first
// (by sweep, then id), exactly as a binary heap under that order would give
// them, but with a bucket per sweep for the next `span` sweeps (a push there is
// an append; a bucket is sorted by id once, when its sweep is reached) and a
// heap only for entries beyond them (or before the current sweep).
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace silo::engine {

class Wake_queue {
 public:
  struct Wake {
    std::int64_t sweep;
    int id;
  };
  static constexpr std::int64_t span = 128;  // a power of two

  bool empty() const { return in_buckets_ == 0 && far_.empty(); }

  void push(std::int64_t sweep, int id) {
    if (sweep >= now_ && sweep - now_ < span) {
      std::vector<int>& b = buckets_[static_cast<std::size_t>(sweep & (span - 1))];
      if (sweep == now_ && sorted_)
        b.insert(std::upper_bound(b.begin() + static_cast<std::ptrdiff_t>(cursor_), b.end(), id), id);
      else
        b.push_back(id);
      ++in_buckets_;
    } else {
      far_.push_back({sweep, id});
      std::push_heap(far_.begin(), far_.end(), Later{});
    }
  }

  // Takes out the smallest entry if its sweep is at most `limit`.
  bool pop(std::int64_t limit, Wake& out) {
    for (;;) {
      bool have_bucket = false;
      int id = 0;
      if (in_buckets_ == 0 && now_ < limit) {
        advance_to(limit);
        if (in_buckets_ > 0) continue;
      }
      if (in_buckets_ > 0 && now_ <= limit) {
        std::vector<int>& b = buckets_[static_cast<std::size_t>(now_ & (span - 1))];
        if (cursor_ == b.size()) {  // the current sweep's bucket is exhausted
          b.clear();
          advance_to(now_ + 1);
          continue;
        }
        if (!sorted_) {
          std::sort(b.begin() + static_cast<std::ptrdiff_t>(cursor_), b.end());
          sorted_ = true;
        }
        have_bucket = true;
        id = b[cursor_];
      }
      const bool have_far = !far_.empty() && far_.front().sweep <= limit;
      if (have_far && (!have_bucket || Later{}(Wake{now_, id}, far_.front()))) {
        std::pop_heap(far_.begin(), far_.end(), Later{});
        out = far_.back();
        far_.pop_back();
        return true;
      }
      if (!have_bucket) return false;
      ++cursor_;
      --in_buckets_;
      out = {now_, id};
      return true;
    }
  }

  // The smallest entry's sweep (the largest sweep if empty).
  std::int64_t min_sweep() const {
    std::int64_t m = far_.empty() ? std::numeric_limits<std::int64_t>::max() : far_.front().sweep;
    if (in_buckets_ == 0) return m;
    for (std::int64_t t = now_;; ++t) {
      const std::vector<int>& b = buckets_[static_cast<std::size_t>(t & (span - 1))];
      if (b.size() > (t == now_ ? cursor_ : 0)) return std::min(m, t);
    }
  }

 private:
  // (A function object, not a function pointer: the heap operations inline it.)
  struct Later {
    bool operator()(const Wake& a, const Wake& b) const {
      return a.sweep > b.sweep || (a.sweep == b.sweep && a.id > b.id);
    }
  };
  // The bucket of now_ is empty (consumed and cleared, or in_buckets_ = 0).
  void advance_to(std::int64_t sweep) {
    buckets_[static_cast<std::size_t>(now_ & (span - 1))].clear();  // (its entries all taken out)
    now_ = sweep;
    cursor_ = 0;
    sorted_ = false;
    // Entries of the far heap now within the buckets' sweeps move there.
    while (!far_.empty() && far_.front().sweep >= now_ && far_.front().sweep - now_ < span) {
      const Wake w = far_.front();
      std::pop_heap(far_.begin(), far_.end(), Later{});
      far_.pop_back();
      buckets_[static_cast<std::size_t>(w.sweep & (span - 1))].push_back(w.id);
      ++in_buckets_;
    }
  }

  std::array<std::vector<int>, span> buckets_;  // bucket of sweep t: t mod span, for now_ <= t < now_ + span
  std::int64_t now_ = 0;                        // the sweep of the bucket being taken out
  std::size_t cursor_ = 0;                      // entries of now_'s bucket taken out
  bool sorted_ = false;                         // now_'s bucket sorted from cursor_ on
  std::size_t in_buckets_ = 0;                  // entries in the buckets, not taken out
  std::vector<Wake> far_;                       // heap: the other entries
};

}  // namespace silo::engine

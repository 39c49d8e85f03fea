// Per-disk values stored only for the disks that have one (the near lists and
// the clearance certificates of a run: core/engine/near_lists.h,
// certificates.h). Per disk a 4-byte slot into a pool of entries; slot 0 is a
// sink, a value T{} that every disk without one points to (its owner writes
// and reads there, so no access needs a test: the sink must stand for "none"
// whatever is written to it). Entries that their owner will never use again
// are collected when the pool is full, before it grows, once it holds
// collect_min entries (a small bed keeps every entry, as a dense array would):
// docs/performance.md, "Large beds".
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace silo::engine {

template <class T>
class Slot_pool {
 public:
  struct Entry {
    T value{};
    std::int32_t owner = none;  // none: free, or the sink
  };

  // n disks without a value, in the pool's storage of a former run (`spare`).
  void start(std::size_t n, std::size_t collect_min, std::vector<Entry>&& spare = {}) {
    pool_ = std::move(spare);
    pool_.assign(1, Entry{});  // (the sink)
    slot_.assign(n, sink);
    free_.clear();
    collect_min_ = collect_min;
  }
  // The pool's storage, for the next run (this pool is not used after this).
  std::vector<Entry>&& storage() { return std::move(pool_); }

  // i's value (the sink's if it has none).
  T& operator[](int i) { return pool_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(i)])].value; }
  const T& operator[](int i) const {
    return pool_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(i)])].value;
  }
  bool has(int i) const { return slot_[static_cast<std::size_t>(i)] != sink; }
  // Entries in use (for tests).
  std::size_t stored() const { return pool_.size() - 1 - free_.size(); }

  // A new value T{} for i, which has none; dead(T&): whether an entry will never
  // be used again (it gives back what the value holds when it says so), asked
  // of every entry in use when the pool is collected.
  template <class Dead>
  [[gnu::noinline]] T& take(int i, Dead&& dead) {
    if (free_.empty() && pool_.size() == pool_.capacity() && pool_.size() >= collect_min_) collect(dead);
    std::int32_t s;
    if (free_.empty()) {
      s = static_cast<std::int32_t>(pool_.size());
      pool_.emplace_back();
    } else {
      s = free_.back();
      free_.pop_back();
      pool_[static_cast<std::size_t>(s)].value = T{};
    }
    pool_[static_cast<std::size_t>(s)].owner = i;
    slot_[static_cast<std::size_t>(i)] = s;
    return pool_[static_cast<std::size_t>(s)].value;
  }

 private:
  static constexpr std::int32_t sink = 0, none = -1;
  // The dead entries leave the pool; the pool doubles if that frees less than a
  // quarter of it (so each collection is paid for by as many new entries as the
  // pool holds, or a fourth of them).
  template <class Dead>
  void collect(Dead& dead) {
    for (std::size_t k = 1; k < pool_.size(); ++k) {
      Entry& e = pool_[k];
      if (e.owner == none || !dead(e.value)) continue;
      slot_[static_cast<std::size_t>(e.owner)] = sink;
      e.owner = none;
      free_.push_back(static_cast<std::int32_t>(k));
    }
    if (4 * free_.size() < pool_.size()) pool_.reserve(2 * pool_.size());
  }

  std::vector<std::int32_t> slot_;  // per disk: its entry (sink: none)
  std::vector<Entry> pool_;
  std::vector<std::int32_t> free_;  // entries of pool_ not in use
  std::size_t collect_min_ = 0;
};

}  // namespace silo::engine

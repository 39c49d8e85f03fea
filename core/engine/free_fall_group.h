// The lock-step scheduler: the free-fall group and its wake-up schedule
// (core/engine/wake_queue.h). The engine's examinations of its members are in
// core/deposition.cpp (examine_due_members, wake, on_deviation); docs/model.md,
// "Lock-step free fall", proves the lazy run gives the eager run's bits.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/engine/member_test.h"
#include "core/engine/wake_queue.h"
#include "core/packing.h"

namespace silo::engine {

using geo::Point;

// The lock-step free-fall group: disks in free fall that the sweeps do not move.
// Every member starts its fall (anchor a, step count 0) at sweep 0 (the group
// is made at the start of the run and none enters it later), so it is at
// a - s delta at the start of sweep s: the eager fall's own formula.
// Members are kept at fixed positions in a frame that falls delta per sweep
// (frame y = y + s delta), where they do not move (frame: the members at the
// start, at their positions then, base sweep 0, as Packed_cells; a member
// leaves it when it wakes and none enters it later); the group keeps the wake-up
// schedule (core/engine/wake_queue.h: (sweep, id) smallest first, stale entries skipped).
// Per disk 8 bytes: the sweep of its queued examination (not_queued: none;
// not_member: not in the group). The engine drops the group once it is empty
// (Engine::examine_due_members).
class Free_fall_group {
 public:
  Free_fall_group(Packed_cells&& frame, std::size_t n) : frame_(std::move(frame)), scheduled_(n, not_member) {}

  bool contains(int g) const { return scheduled_[g] != not_member; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  // g (in the frame) is a member (since sweep 0).
  void add_member(int g) {
    scheduled_[g] = not_queued;
    ++count_;
  }
  void remove_member(int g) {
    scheduled_[g] = not_member;
    frame_.remove(g);
    --count_;
  }
  // A renumbered run (core/engine/renumber.h): the queue holds original ids
  // ord[g], so the examinations of a sweep come in original id order; slot
  // is ord's inverse. (Null: ids are original.)
  void set_order(const int* ord, const int* slot) {
    ord_ = ord;
    slot_ = slot;
  }
  // Examine member g at the start of `sweep` at the latest (sweep >= 0).
  void schedule_by(int g, std::int64_t sweep) {
    if (sweep >= scheduled_[g]) return;
    scheduled_[g] = sweep;
    queue_.push(sweep, ord_ ? ord_[g] : g);
  }
  // The next member due for examination at `sweep` (false if none).
  bool pop_due(std::int64_t sweep, int& g) {
    Wake_queue::Wake w;
    while (queue_.pop(sweep, w)) {
      const int id = slot_ ? slot_[w.id] : w.id;
      if (scheduled_[id] != w.sweep) continue;  // stale entry (or not a member: never a sweep)
      scheduled_[id] = not_queued;
      g = id;
      return true;
    }
    return false;
  }
  // Earliest scheduled examination (the largest sweep if none is queued).
  std::int64_t next_due() const {
    return queue_.min_sweep();
  }
  // Calls f(id, shift) for the members whose frame position lies within `radius` of frame point p.
  template <class F>
  void for_each_near(Point p, double radius, F&& f) const {
    frame_.for_each_within(p.x, p.y, radius, f);
  }

 private:
  static constexpr std::int64_t not_queued = std::numeric_limits<std::int64_t>::max();
  static constexpr std::int64_t not_member = std::numeric_limits<std::int64_t>::min();
  Packed_cells frame_;
  std::vector<std::int64_t> scheduled_;
  Wake_queue queue_;
  std::size_t count_ = 0;
  const int* ord_ = nullptr;
  const int* slot_ = nullptr;
};

// For each member m (member[m] set), the highest top (y + r) of the disks that
// are not entirely above it (bottom <= top of m + slack); the others +infinity.
// A disk entirely above m stays so (it falls at most delta per sweep, m
// exactly delta), and no top ever rises, so only disks with a top below
// far_top[m] can ever reach m: the vertical gap bottom(m) - far_top[m] bounds
// its gap to all of them, and closes by delta per sweep (Engine::
// examine_due_members). O(n log n): disks sorted by bottom, prefix maxima of
// the tops.
inline std::vector<double> far_tops(const Packing& p, const std::vector<char>& member, double slack) {
  const std::size_t n = p.size();
  std::vector<int> by_bottom(n);
  for (std::size_t i = 0; i < n; ++i) by_bottom[i] = static_cast<int>(i);
  auto bottom = [&](int i) { return p.y[i] - p.r[i]; };
  std::sort(by_bottom.begin(), by_bottom.end(), [&](int a, int b) { return bottom(a) < bottom(b); });
  struct Top2 {
    double first, second;
    int first_id;
  };
  std::vector<Top2> prefix(n);
  Top2 t{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), -1};
  for (std::size_t k = 0; k < n; ++k) {
    const int i = by_bottom[k];
    const double top = p.y[i] + p.r[i];
    if (top > t.first)
      t = {top, t.first, i};
    else if (top > t.second)
      t.second = top;
    prefix[k] = t;
  }
  std::vector<double> far_top(n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    if (!member[i]) continue;
    const double limit = p.y[i] + p.r[i] + slack;
    const auto end =
        std::upper_bound(by_bottom.begin(), by_bottom.end(), limit, [&](double v, int b) { return v < bottom(b); });
    if (end == by_bottom.begin()) {
      far_top[i] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const Top2& q = prefix[static_cast<std::size_t>(end - by_bottom.begin() - 1)];
    far_top[i] = q.first_id == static_cast<int>(i) ? q.second : q.first;
  }
  return far_top;
}

}  // namespace silo::engine

// The lock-step group's wake-up schedule (core/engine/wake_queue.h) takes entries out
// in exactly the order of a binary heap under (sweep, id), and reports the
// same smallest sweep, over random pushes (near, far, into the sweep being
// taken out, before it), takes and jumps.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "core/random.h"
#include "core/engine/wake_queue.h"

namespace silo {
namespace {

using engine::Wake_queue;

struct Heap_queue {
  std::vector<Wake_queue::Wake> q;
  static bool later(const Wake_queue::Wake& a, const Wake_queue::Wake& b) {
    return a.sweep > b.sweep || (a.sweep == b.sweep && a.id > b.id);
  }
  void push(std::int64_t s, int id) {
    q.push_back({s, id});
    std::push_heap(q.begin(), q.end(), later);
  }
  bool pop(std::int64_t limit, Wake_queue::Wake& out) {
    if (q.empty() || q.front().sweep > limit) return false;
    std::pop_heap(q.begin(), q.end(), later);
    out = q.back();
    q.pop_back();
    return true;
  }
  std::int64_t min_sweep() const { return q.empty() ? std::numeric_limits<std::int64_t>::max() : q.front().sweep; }
};

TEST(WakeQueue, TakesEntriesOutInTheHeapsOrder) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed, 3);
    Wake_queue a;
    Heap_queue b;
    std::int64_t sweep = static_cast<std::int64_t>(rng.below(3)) * 1000;
    std::int64_t taken = 0;
    for (int round = 0; round < 400; ++round) {
      const int pushes = static_cast<int>(rng.below(12));
      for (int k = 0; k < pushes; ++k) {
        const std::uint64_t kind = rng.below(10);
        std::int64_t s = sweep + static_cast<std::int64_t>(rng.below(8));        // near
        if (kind == 0) s = sweep + 100 + static_cast<std::int64_t>(rng.below(400));  // beyond the buckets
        if (kind == 1) s = sweep - static_cast<std::int64_t>(rng.below(3));        // before (or at) now
        const int id = static_cast<int>(rng.below(50));
        a.push(s, id);
        b.push(s, id);
      }
      ASSERT_EQ(a.min_sweep(), b.min_sweep()) << "seed " << seed << " round " << round;
      Wake_queue::Wake wa{}, wb{};
      for (;;) {
        const bool ha = a.pop(sweep, wa), hb = b.pop(sweep, wb);
        ASSERT_EQ(ha, hb) << "seed " << seed << " round " << round;
        if (!ha) break;
        ASSERT_EQ(wa.sweep, wb.sweep);
        ASSERT_EQ(wa.id, wb.id);
        ++taken;
        if (rng.below(4) == 0) {  // pushes while taking out, into this sweep too
          const std::int64_t s = sweep + static_cast<std::int64_t>(rng.below(2));
          const int id = static_cast<int>(rng.below(50));
          a.push(s, id);
          b.push(s, id);
        }
      }
      ASSERT_EQ(a.empty(), b.q.empty());
      ASSERT_EQ(a.min_sweep(), b.min_sweep());
      // Next sweep, or a jump to the next entry (the engine's skip), or far beyond.
      const std::uint64_t step = rng.below(10);
      if (step == 0 && !b.q.empty()) sweep = std::max(sweep + 1, b.min_sweep());
      else if (step == 1) sweep += 300;
      else sweep += 1;
    }
    EXPECT_GT(taken, 1000);
  }
}

}  // namespace
}  // namespace silo

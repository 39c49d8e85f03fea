// The near lists (docs/model.md, "Near lists"): per disk, the disks of the
// index within its candidate radius plus a skin, kept while the owner's moves
// and the sweeps since the build bound how far any disk can have come.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/engine/types.h"

namespace silo::engine {

// Per disk (one cache line): its near list, entries[0, n) (gather; entries
// only grows), the sweep it was built (lists built before the engine's
// near_epoch_ are stale), the disk's moves so far, the list's own skin and the
// last count moves + sweep it serves for (limit, from the skin: serving_count).
struct alignas(64) Near_list {
  std::int64_t built = stale_sweep;
  std::int64_t moves = 0, limit = 0;
  double skin = 0;  // the list's own skin: skin, or more where the build found nothing farther (rebuild_near_list)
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

}  // namespace silo::engine

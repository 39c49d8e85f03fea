// Test-only switches of the engine: verifications that throw silo::Error on a
// broken invariant, and the clearance certificates off. They are not options a
// user sets (core/deposition.h has those) and this header is not installed;
// tests set them around the runs they check (Scoped_checks). Every engine run
// reads them once, when it starts: set them before a run, never during one.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/engine/free_fall_group.h"
#include "core/engine/types.h"
#include "core/packing.h"

namespace silo::engine {

struct Checks {
  // Check every near-list candidate set against a query of the index
  // (docs/model.md, "Near lists"). Slow.
  bool near_lists = false;
  // Check every sweep's set of movers against a scan of all disks, and every
  // mover for being unstable at its turn (docs/model.md, "The sweep's movers"). Slow.
  bool sweep_sets = false;
  // Clearance certificates (docs/model.md, "Clearance certificates"): scheduling
  // only, the results are the same bits either way (off: to test that).
  bool certificates = true;
  // The near lists' and the certificates' pools are collected once they hold
  // this many entries (core/engine/near_lists.h, certificates.h): small in a
  // test, so that a small bed exercises the collection (it changes no bit).
  std::size_t pool_collect_min = std::size_t{1} << 12;
  // Renumber the disks by position for every engine run, whatever its size
  // (core/engine/renumber.h; by default only large beds are): it changes no bit.
  bool force_renumbering = false;
};

// The switches every engine run of this process reads when it starts (core/deposition.cpp).
Checks& checks();

// The verifications (each throws silo::Error naming the sweep on a difference):
// visit holds exactly the disks that are unstable, present and not members of
// the group, in the order of their keys (Engine::collect_active; ord: the
// original ids, null if the run is not renumbered);
void check_sweep_set(const Packing& p, const char* removed, const Free_fall_group* group, const int* ord,
                     std::span<const Sweep_key> visit, std::int64_t sweep);
// a disk whose turn has come is unstable and present;
void check_mover(const Packing& p, const char* removed, int i, std::int64_t sweep);
// the candidates of i read from its near list are the index query's (in any order).
void check_candidates(int i, std::span<const Candidate> got, std::vector<Candidate> query, std::int64_t sweep);

// Sets the switches for the life of the object, then puts the former ones back.
class Scoped_checks {
 public:
  explicit Scoped_checks(const Checks& c) : saved_(checks()) { checks() = c; }
  ~Scoped_checks() { checks() = saved_; }
  Scoped_checks(const Scoped_checks&) = delete;
  Scoped_checks& operator=(const Scoped_checks&) = delete;

 private:
  Checks saved_;
};

}  // namespace silo::engine

// Validation of a packing (used by `silo check` and the tests): overlaps between
// disks and with the container, gaps between recorded supports and their disks,
// and the stability of every disk (SPEC section 2) with exact predicates.
#pragma once
#include <string>
#include <vector>

#include "core/packing.h"

namespace silo {

struct Check_report {
  double tolerance = 1e-9;
  double max_overlap = 0;                          // largest penetration: disk-disk, disk-wall, disk-base (>= 0)
  double max_support_gap = 0;                      // largest |distance - contact distance| over recorded supports
  std::vector<int> unstable;                       // disks neither on the base nor in equilibrium on two supports
  int worst_overlap_a = -1, worst_overlap_b = -1;  // disks of the largest overlap (b = -1: container)
  int worst_gap_disk = -1;
  bool valid() const { return max_overlap <= tolerance && max_support_gap <= tolerance && unstable.empty(); }
};

// Checks every pair of disks (nearest x-images when periodic), every disk
// against the base and the walls, every recorded support and every disk's
// stability; `tolerance` decides valid(). Read-only: reports, does not throw.
Check_report check_packing(const Packing& packing, double tolerance = 1e-9);

// Packing fraction of the whole bed: disk area / (width * highest top).
double global_packing_fraction(const Packing& packing);

}  // namespace silo

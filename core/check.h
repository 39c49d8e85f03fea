// Validation of a packing (used by `silo check` and the tests): overlaps between
// disks and with the container, gaps between recorded supports and their disks,
// and the stability of every disk (docs/protocol.md section 2) with exact predicates.
#pragma once
#include <string>
#include <vector>

#include "core/packing.h"
#include "geometry/equilibrium.h"

namespace silo {

struct Check_report {
  double tolerance = 1e-9;
  double max_overlap = 0;                          // largest penetration: disk-disk, disk-wall, disk-base (>= 0)
  double max_support_gap = 0;                      // largest |distance - contact distance| over recorded supports
  std::vector<int> unstable;                       // disks neither on the base nor in equilibrium on two supports
  int worst_overlap_a = -1, worst_overlap_b = -1;  // disks of the largest overlap (b = -1: container)
  int worst_gap_disk = -1;
  // A disk whose center lies inside another (their overlap exceeds the smaller radius): never a
  // packing, whatever the tolerance (disks smaller than it would otherwise pass on top of each
  // other). -1 when there is none.
  int nested_inner = -1, nested_outer = -1;
  bool valid() const {
    return max_overlap <= tolerance && max_support_gap <= tolerance && unstable.empty() && nested_inner < 0;
  }
};

// Checks every pair of disks (nearest x-images when periodic), every disk
// against the base and the walls, every recorded support and every disk's
// stability; `tolerance` decides valid(). Read-only: reports, does not throw.
Check_report check_packing(const Packing& packing, double tolerance = 1e-9);

// The contact normal of support s on a disk (docs/protocol.md section 2: from the obstacle
// toward the disk; (1, 0) left wall, (-1, 0) right wall, (0, 1) base). For a
// disk support, `xs` is the x of the image of s that is meant (periodic beds).
// The one definition for the engine and the checks.
geo::Contact_normal support_normal(const Packing& packing, Support s, double xs);

// Packing fraction of the whole bed: disk area / (width * highest top).
double global_packing_fraction(const Packing& packing);

}  // namespace silo

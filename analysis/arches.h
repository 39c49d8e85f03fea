// Arches (docs/protocol.md section 5): chains of mutually stable disks, read from the recorded
// supports of a packing. Nothing here changes the packing; rules in docs/arches.md.
//
// Guarantees:
// - Left/right sides are decided exactly (geometry/horizontal_side.h): a support's
//   contact point lies on the segment between the centers, so its side is the side
//   of the support's center (an obstacle's: its center); the left wall and the
//   left hopper wall are always left, the right ones right.
// - A support exactly above or below the center (equal x) is neither left nor right,
//   so it never forms a mutual pair. A disk with a base support, with fewer than two
//   supports, or with both supports on one side has no left/right support at all.
// - Every disk has at most one left and one right support, so arches are simple
//   chains; each arch lists its disk ids from left to right.
// - Arches are ordered lowest first (smallest lowest center height, then leftmost
//   center, then smallest id), so `blocking` is the first arch spanning the aperture.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "core/packing.h"

namespace silo::analysis {

// The left and right supports of one disk, or support_none.
struct Lateral_supports {
  Support left = support_none;
  Support right = support_none;
};

// Left/right supports of disk `i`; throws silo::Error if a support names no disk.
Lateral_supports lateral_supports(const Packing& packing, std::size_t i);

// True if disks a and b are mutually stable: one is the left support of the other
// and the other its right support.
bool are_mutually_stable(const Packing& packing, std::size_t a, std::size_t b);

struct Arch {
  std::vector<std::size_t> disks;  // ids, left to right along the chain (size >= 2)
  // Extents of the disk centers. In a periodic container x is unwrapped along the
  // chain starting from the left end disk's stored x, so x_max may exceed the width.
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  // Where the arch rests on each side, in the same (unwrapped) x: the center of the
  // left end disk's left support (0 for the left wall, the width for the right
  // wall), or the end disk's own center when it has no left support; likewise right.
  // A hopper wall's anchor is the x of the end disk's contact point on it; an
  // obstacle's, its center. obstacle_left/right: the obstacle K an end rests on, or -1.
  double anchor_left = 0, anchor_right = 0;
  int obstacle_left = -1, obstacle_right = -1;

  std::size_t size() const { return disks.size(); }
  double span() const { return x_max - x_min; }    // horizontal extent of the centers
  double height() const { return y_max - y_min; }  // vertical extent of the centers
  // True if the arch bridges the interval [lo, hi] of the base: anchor_left <= lo and
  // anchor_right >= hi (in a periodic container for some shift by whole periods).
  bool spans(double lo, double hi, double width, bool periodic) const;
};

struct Arch_report {
  std::vector<Arch> arches;             // lowest first (see above)
  double fraction_in_arches = 0;        // disks in arches / all disks (0 for no disks)
  // The lowest arch spanning the aperture, if any; failing that (obstacles), the
  // lowest arch that spans together with the arches it meets on obstacles.
  std::optional<std::size_t> blocking;
};

// All arches of a packing, and the blocking arch over the container's aperture
// (none when the aperture is 0).
Arch_report analyse_arches(const Packing& packing);

// Per disk of a packing of `n` disks: the index in report.arches of its arch,
// or -1 for a disk in no arch. Throws silo::Error if an arch names a disk >= n.
std::vector<int> arch_labels(const Arch_report& report, std::size_t n);

// Index of the lowest arch of `arches` (ordered as in Arch_report) spanning [lo, hi].
std::optional<std::size_t> lowest_spanning_arch(std::span<const Arch> arches, double lo, double hi, double width,
                                                bool periodic);

// Index of the lowest arch that spans [lo, hi] together with the arches resting
// on the other sides of the obstacles it ends on (and so on, through several
// obstacles): the clog of an outlet with an obstacle above it is an arch on each
// side. `obstacles` is the container's obstacle count.
std::optional<std::size_t> lowest_spanning_through_obstacles(std::span<const Arch> arches, double lo, double hi,
                                                             std::size_t obstacles);

// Mutually stable pairs (left id, right id), e.g. for drawing arches.
std::vector<std::pair<std::size_t, std::size_t>> mutually_stable_pairs(const Arch_report& report);

// Ensemble statistics over the reports of several packings.
struct Arch_statistics {
  std::size_t packings = 0;
  std::size_t arches = 0;
  std::vector<std::size_t> size_counts;   // size_counts[s] = number of arches of s disks
  double mean_size = 0;                   // over all arches (0 if none)
  double mean_span = 0, mean_height = 0;  // over all arches (0 if none)
  double mean_fraction_in_arches = 0;     // over packings
  double sem_fraction_in_arches = 0;      // standard error of that mean (0 for < 2 packings)
  std::size_t blocked = 0;                // packings with a blocking arch
  double mean_blocking_size = 0;          // over blocked packings (0 if none)
};

// Ensemble statistics of the arch reports of several packings (one report per
// packing); all means are 0 when there is nothing to average.
Arch_statistics arch_statistics(std::span<const Arch_report> reports);

// Arch size histogram: counts[s] = number of arches with s disks (indices 0, 1 are 0).
std::vector<std::size_t> arch_size_histogram(std::span<const Arch_report> reports);

// Mean fraction of disks in arches over the reports (0 for none).
double mean_fraction_in_arches(std::span<const Arch_report> reports);

// What the ensemble summaries of a study keep of one packing's arches: the report
// without the disk ids and extents of every arch (a few numbers instead of every
// arch, so thousands of packings fit in little memory).
struct Arch_summary {
  double fraction_in_arches = 0;
  std::vector<std::size_t> size_counts;      // size_counts[s] = number of arches of s disks
  std::optional<std::size_t> blocking_size;  // disks in the blocking arch, if any
};
Arch_summary summarize_arches(const Arch_report& report);

// Arch size histogram summed over the summaries (as arch_size_histogram of the reports).
std::vector<std::size_t> arch_size_histogram(std::span<const Arch_summary> summaries);

}  // namespace silo::analysis

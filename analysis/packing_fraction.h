// Packing fraction of a deposit in a window (docs/protocol.md section 3): the exact area of
// the disks inside an axis-aligned window divided by the window's area, with
// exact disk-rectangle intersection areas. The bulk window excludes a band next
// to the base and the walls and below the free surface (docs/model.md).
#pragma once
#include <vector>

#include "core/packing.h"

namespace silo {

struct Window {
  double x0, x1, y0, y1;
};

// Exact area fraction covered by disks in `w`.
double packing_fraction_in(const Packing& p, const Window& w);

// The documented bulk window: `margin` diameters (default 2) from the walls and
// the base, and `margin` below the lowest disk top among the highest disks of
// each column of width 1 (the free surface), so the window sees only bulk.
Window bulk_window(const Packing& p, double margin = 2.0);

// Highest disk top y + r in each of the floor(W) columns of equal width (about one
// diameter; at least one column); 0 for an empty column.
std::vector<double> column_tops(const Packing& p);

// Height of the bed: the mean of column_tops, the level of the free surface averaged
// over its hills and valleys (less noisy than the highest disk; docs/statistics.md).
double bed_height(const Packing& p);

// packing_fraction_in(p, bulk_window(p, margin)): the bulk packing fraction;
// NaN when the bed is too small for a bulk window.
double bulk_packing_fraction(const Packing& p, double margin = 2.0);

}  // namespace silo

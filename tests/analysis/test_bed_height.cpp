// Height of the bed (analysis/packing_fraction.h): the mean of the column tops, and the
// bulk window's surface as the lowest of the same tops.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/packing_fraction.h"

namespace silo {
namespace {

TEST(Bed_height, MeanOfTheColumnTops) {
  // W = 4: four columns of width 1. Column 0: a stack of two disks (top 2); column 1:
  // one disk (top 1); column 2: empty (0); column 3: a disk of radius 0.25 resting at
  // y = 0.25 under another at y = 3 (top 3.25).
  Packing p;
  p.container.width = 4;
  p.add_disk(0.5, 0.5, 0.5);
  p.add_disk(0.5, 1.5, 0.5);
  p.add_disk(1.5, 0.5, 0.5);
  p.add_disk(3.5, 0.25, 0.25);
  p.add_disk(3.5, 3.0, 0.25);
  const auto tops = column_tops(p);
  ASSERT_EQ(tops.size(), 4u);
  EXPECT_DOUBLE_EQ(tops[0], 2.0);
  EXPECT_DOUBLE_EQ(tops[1], 1.0);
  EXPECT_DOUBLE_EQ(tops[2], 0.0);
  EXPECT_DOUBLE_EQ(tops[3], 3.25);
  EXPECT_DOUBLE_EQ(bed_height(p), (2.0 + 1.0 + 0.0 + 3.25) / 4);
  // The bulk window stops `margin` below the lowest column top.
  EXPECT_DOUBLE_EQ(bulk_window(p, 0.5).y1, -0.5);
}

TEST(Bed_height, NarrowContainerHasOneColumn) {
  Packing p;
  p.container.width = 1.2;
  p.add_disk(0.6, 0.5, 0.5);
  p.add_disk(0.6, 1.5, 0.5);
  EXPECT_EQ(column_tops(p).size(), 1u);
  EXPECT_DOUBLE_EQ(bed_height(p), 2.0);
}

// A container a trillion diameters wide has 1e12 columns, nearly all empty: the mean and the
// surface count them (the tops were a dense vector, 8 GB at W = 1e9, and at W = 1e12 the
// column count overflowed an int into one column: the bed height was the highest top).
TEST(Bed_height, AContainerATrillionDiametersWideCountsItsEmptyColumns) {
  Packing p;
  p.container.width = 1e12;
  p.add_disk(0.5, 0.5, 0.5);
  p.add_disk(0.5, 1.5, 0.5);  // the same column: its top is 2
  p.add_disk(5e11, 0.5, 0.5);
  p.add_disk(1e12 - 0.5, 0.5, 0.5);
  EXPECT_DOUBLE_EQ(bed_height(p), (2.0 + 1.0 + 1.0) / 1e12);
  EXPECT_DOUBLE_EQ(bulk_window(p, 0.5).y1, -0.5);
  EXPECT_TRUE(std::isnan(bulk_packing_fraction(p)));
}

}  // namespace
}  // namespace silo

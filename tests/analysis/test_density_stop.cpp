// A stop request (Ctrl-C, core/stop.h) is heard inside the density loops: a map of a million
// sectors took 32 s before `silo run` noticed it.
#include <gtest/gtest.h>

#include <atomic>

#include "analysis/density.h"
#include "core/error.h"
#include "core/stop.h"

namespace silo::analysis {
namespace {

TEST(DensityStop, AMillionSectorsStopOnRequest) {
  Density_parameters params;
  params.family = Density_family::sectors;
  params.dtheta = 180.0 / 1e6;
  Container c;
  c.width = 20;
  std::atomic<bool> stop{true};
  set_process_stop_flag(&stop);
  EXPECT_THROW(make_density_cells(params, c, 10), Interrupted);
  set_process_stop_flag(nullptr);
  // Without a request the cells are made (and the poll costs nothing visible).
  params.dtheta = 180.0 / 1e4;
  EXPECT_EQ(make_density_cells(params, c, 10).size(), 10000u);
  stop = false;
  set_process_stop_flag(&stop);
  EXPECT_EQ(make_density_cells(params, c, 10).size(), 10000u);
  set_process_stop_flag(nullptr);
}

}  // namespace
}  // namespace silo::analysis

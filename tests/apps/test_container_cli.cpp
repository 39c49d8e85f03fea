// End to end: the container flags of silo deposit (--wall-angle, --hopper-outlet,
// --obstacle, --aperture-x) and silo discharge --aperture-x (docs/containers.md):
// the header carries the container, the packings check, and every bad value is one
// line naming the flag and its value, a non-zero exit and no file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/io/packing_io.h"
#include "support/check_cli.h"
#include "support/test_util.h"

namespace silo {
namespace {

using test::run_silo;

using test::expect_valid;

TEST(ContainerCli, AHopperWithAnObstacleDepositsAndDischarges) {
  const auto dir = test::temp_dir("container-cli");
  const auto dep = dir / "h.csv", out = dir / "o.csv";
  auto r = run_silo("deposit --n 200 --width 12 --seed 2 --wall-angle 45 --hopper-outlet 3 --obstacle 6,3,0.8 "
                    "--obstacle 3,8,0.5 --quiet --out " + dep.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Packing p = io::read_packing(dep.string());
  EXPECT_EQ(p.size(), 200u);
  EXPECT_EQ(p.container.wall_angle, 45);
  EXPECT_EQ(p.container.hopper_outlet, 3);
  ASSERT_EQ(p.container.obstacles.size(), 2u);
  EXPECT_EQ(p.container.obstacles[1].x, 3);
  EXPECT_EQ(p.container.obstacles[1].radius, 0.5);
  expect_valid(dep);
  r = run_silo("discharge --in " + dep.string() + " --aperture 2 --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const Packing after = io::read_packing(out.string());
  EXPECT_EQ(after.size() + j["removed"].get<std::size_t>(), 200u);  // every disk kept or removed
  EXPECT_EQ(after.container.obstacles.size(), 2u);
  expect_valid(out);
  std::filesystem::remove_all(dir);
}

TEST(ContainerCli, AnOffCentreOutletDrainsThere) {
  const auto dir = test::temp_dir("container-cli-x");
  const auto dep = dir / "b.csv", out = dir / "o.csv";
  ASSERT_EQ(run_silo("deposit --n 150 --width 10 --seed 1 --quiet --out " + dep.string()).exit_code, 0);
  const auto r = run_silo("discharge --in " + dep.string() + " --aperture 2 --aperture-x 2.5 --quiet --out " +
                          out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Packing after = io::read_packing(out.string());
  EXPECT_EQ(after.container.aperture_x, 2.5);
  // Every disk left over the opening (1.5, 3.5) is held by an arch: the JSON's over_aperture.
  std::size_t over = 0;
  for (std::size_t i = 0; i < after.size(); ++i) over += after.x[i] > 1.5 && after.x[i] < 3.5;
  EXPECT_EQ(over, nlohmann::json::parse(r.out)["over_aperture"].size());
  EXPECT_GT(nlohmann::json::parse(r.out)["removed"].get<int>(), 0);
  expect_valid(out);
  std::filesystem::remove_all(dir);
}

// One line naming the flag and the value, a non-zero exit, no file.
void expect_refused(const std::string& command, const std::filesystem::path& out, const std::string& names) {
  std::filesystem::remove(out);
  const auto r = run_silo(command + " --quiet --out " + out.string());
  EXPECT_NE(r.exit_code, 0) << command;
  EXPECT_EQ(test::count_lines(r.err), 1) << command << ": " << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << command << ": " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << command;
}

TEST(ContainerCli, BadContainersAreOneLineErrorsAndNoFile) {
  const auto dir = test::temp_dir("container-cli-bad");
  const auto out = dir / "p.csv";
  const std::string d = "deposit --n 50 --width 12 ";
  expect_refused(d + "--wall-angle 90 --hopper-outlet 3", out, "--wall-angle 90 must be in [0, 90)");
  expect_refused(d + "--wall-angle -1 --hopper-outlet 3", out, "--wall-angle -1 must be in [0, 90)");
  expect_refused(d + "--wall-angle 30", out, "--wall-angle 30 needs --hopper-outlet");
  expect_refused(d + "--hopper-outlet 3", out, "--hopper-outlet 3 needs --wall-angle");
  expect_refused(d + "--wall-angle 30 --hopper-outlet 12", out, "--hopper-outlet 12 centred at 6 leaves no room");
  expect_refused(d + "--wall-angle 30 --hopper-outlet 4 --aperture-x 1", out, "--hopper-outlet 4 centred at 1");
  expect_refused(d + "--obstacle 0.5,3,1", out, "--obstacle 0.5,3,1 overlaps a wall or the base");
  expect_refused(d + "--obstacle 6,0.5,1", out, "--obstacle 6,0.5,1 overlaps a wall or the base");
  expect_refused(d + "--obstacle 6,3,1 --obstacle 7,3.5,1", out, "--obstacle 7,3.5,1 overlaps --obstacle 6,3,1");
  // (2, 1.5) lies (2 - 4.5 + 1.5) / sqrt 2 < 0 from the 45-degree wall through (4.5, 0): in its solid.
  expect_refused(d + "--wall-angle 45 --hopper-outlet 3 --obstacle 2,1.5,0.5", out,
                 "--obstacle 2,1.5,0.5 lies in the solid below the hopper-left wall");
  expect_refused(d + "--obstacle 6,3", out, "--obstacle '6,3' must be X,Y,R");
  expect_refused(d + "--obstacle 6,3,0.5,1", out, "--obstacle '6,3,0.5,1' must be X,Y,R");
  expect_refused(d + "--obstacle 6,3,-1", out, "--obstacle 6,3,-1: x, y and a radius > 0");
  expect_refused(d + "--periodic --obstacle 6,3,1", out, "periodic");
  // discharge: the outlet wider than the hopper's bottom, off its centre, outside the base.
  const auto hopper = dir / "h.csv", box = dir / "b.csv";
  ASSERT_EQ(run_silo(d + "--wall-angle 30 --hopper-outlet 3 --quiet --out " + hopper.string()).exit_code, 0);
  ASSERT_EQ(run_silo(d + "--quiet --out " + box.string()).exit_code, 0);
  const std::string h = "discharge --in " + hopper.string(), b = "discharge --in " + box.string();
  expect_refused(h + " --aperture 3.5", out, "--aperture 3.5 is wider than the hopper's bottom (hopper_outlet 3)");
  expect_refused(h + " --aperture 2 --aperture-x 5", out, "--aperture-x 5 moves the outlet off the centre 6");
  expect_refused(b + " --aperture 2 --aperture-x 0.5", out, "--aperture-x 0.5 puts the outlet (width 2) outside");
  expect_refused(b + " --aperture 2 --aperture-x 11.5", out, "--aperture-x 11.5 puts the outlet");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo

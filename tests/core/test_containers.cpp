// Containers beyond the flat box (docs/containers.md): hopper walls and fixed
// obstacles in the engine, against hand-computed positions, and the closed-cone
// test with a wall's normal at its boundary cases.
#include <gtest/gtest.h>

#include <cmath>

#include "core/check.h"
#include "core/deposition.h"
#include "core/discharge.h"
#include "core/filling.h"
#include "core/io/packing_io.h"
#include "core/mc_index.h"
#include "core/tapping.h"
#include "core/unclog.h"
#include "core/container_checks.h"
#include "core/error.h"
#include "core/random.h"
#include "core/walls.h"
#include "geometry/equilibrium.h"

namespace silo {
namespace {

constexpr double delta = 0.0062;

Deposition_options opts() {
  Deposition_options o;
  o.delta = delta;
  return o;
}

// Width 10, a 45-degree hopper whose flat bottom (3, 7) is closed.
Packing hopper45() {
  Packing p;
  p.container.width = 10;
  p.container.wall_angle = 45;
  p.container.hopper_outlet = 4;
  return p;
}

TEST(Hopper, WallsOfTheContainer) {
  const Slopes s = slopes_of(hopper45().container);
  ASSERT_TRUE(s.on);
  EXPECT_EQ(s.wall[0].x0, 3.0);
  EXPECT_EQ(s.wall[1].x0, 7.0);
  EXPECT_NEAR(s.wall[0].top, 3.0, 1e-15);
  EXPECT_NEAR(s.wall[0].ux, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.wall[1].ux, -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.wall[0].dx, std::sqrt(0.5), 1e-15);   // down the left wall: to the right
  EXPECT_NEAR(s.wall[1].dx, -std::sqrt(0.5), 1e-15);  // down the right wall: to the left
  EXPECT_NEAR(s.wall[0].gap(2, 1), 0.0, 1e-15);       // (2, 1) is on the left wall
  EXPECT_FALSE(slopes_of(Packing{}.container).on);
}

// The corner of the flat bottom and a 45-degree wall: y = r, x = xl + r tan(22.5 deg).
void expect_in_left_corner(const Packing& p, int i) {
  EXPECT_NEAR(p.x[i], 3 + 0.5 * std::tan(M_PI / 8), 1e-12);
  EXPECT_EQ(p.y[i], 0.5);
  EXPECT_EQ(p.s1[i], support_base);
}

TEST(Hopper, ADiskSlidingDownA45DegreeWallStopsInTheCorner) {
  Packing p = hopper45();
  const double c = std::sqrt(0.5);
  // On the left wall, its foot 2 up the wall from the lower end (3, 0).
  p.add_disk(3 - 2 * c + 0.5 * c, 2 * c + 0.5 * c, 0.5, support_hopper_left);
  const auto res = deposit(p, opts());
  ASSERT_EQ(p.size(), 1u);
  expect_in_left_corner(p, 0);
  // About (2 - r tan(22.5 deg)) / delta slides.
  EXPECT_NEAR(static_cast<double>(res.stats.moves), (2 - 0.5 * std::tan(M_PI / 8)) / delta, 3);
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Hopper, AFallMeetsTheWallAndSlides) {
  Packing p = hopper45();
  p.add_disk(2, 5, 0.5);
  Single_stepper s(p, opts());
  // The wall's contact line (x - 3) c + y c = 0.5 at x = 2: y = 1 + 0.5 sqrt(2).
  for (int k = 0; k < 2000 && p.s1[0] == support_none; ++k) s.step(0);
  EXPECT_EQ(p.s1[0], support_hopper_left);
  EXPECT_EQ(p.x[0], 2.0);
  EXPECT_NEAR(p.y[0], 1 + 0.5 * std::sqrt(2.0), 1e-14);
  for (int k = 0; k < 2000 && p.s1[0] != support_base; ++k) s.step(0);
  expect_in_left_corner(p, 0);
}

TEST(Hopper, HeldByTheWallAndADisk) {
  Packing p = hopper45();
  p.add_disk(3 + 0.5 * std::tan(M_PI / 8), 0.5, 0.5, support_base);  // in the corner
  p.add_disk(1.2, 3.0, 0.5);
  deposit(p, opts());
  // On the wall's contact line x + y = 3 + 0.5 sqrt(2), at distance 1 from disk 0.
  const double a = 3 + 0.5 * std::sqrt(2.0), x0 = p.x[0], y0 = 0.5;
  // x + y = a, (x - x0)^2 + (y - y0)^2 = 1: with u = x - x0, u^2 + (a - x0 - y0 - u)^2 = 1.
  const double k = a - x0 - y0, u = (k - std::sqrt(2 - k * k)) / 2;
  EXPECT_NEAR(p.x[1], x0 + u, 1e-9);
  EXPECT_NEAR(p.y[1], a - x0 - u, 1e-9);
  EXPECT_EQ(p.s1[1], support_hopper_left);
  EXPECT_EQ(p.s2[1], 0);
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Hopper, OutletTheWholeBottomLetsDisksOut) {
  Packing p = hopper45();
  p.container.aperture = 4;  // D = b: the walls end at the outlet's edges
  p.add_disk(2, 5, 0.5);
  p.add_disk(8.5, 6, 0.5);
  const auto res = deposit(p, opts());
  EXPECT_EQ(p.size(), 0u);
  EXPECT_EQ(res.removed.size(), 2u);
}

TEST(Obstacle, ADiskFallingOnItsTopRollsOffTheSideItIsOn) {
  for (const double dx : {0.1, -0.1}) {
    Packing p;
    p.container.width = 10;
    p.container.obstacles.push_back({5, 2, 0.5});
    p.add_disk(5 + dx, 6, 0.5);
    deposit(p, opts());
    ASSERT_EQ(p.size(), 1u);
    // It leaves the obstacle at its center height, R = 1 to the side, and falls to the base.
    EXPECT_EQ(p.x[0], dx > 0 ? 6.0 : 4.0);
    EXPECT_EQ(p.y[0], 0.5);
    EXPECT_EQ(p.s1[0], support_base);
    EXPECT_EQ(p.container.obstacles.size(), 1u);
  }
}

TEST(Obstacle, RestsOnTwoObstaclesWithTheirSupportCodes) {
  Packing p;
  p.container.width = 10;
  p.container.obstacles.push_back({4.2, 1, 0.5});
  p.container.obstacles.push_back({5.8, 1, 0.5});
  p.add_disk(5, 4, 0.5);
  deposit(p, opts());
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.x[0], 5.0);
  EXPECT_NEAR(p.y[0], 1.6, 1e-14);  // 1 + sqrt(1 - 0.8^2)
  EXPECT_EQ(p.s1[0], obstacle_support(0));
  EXPECT_EQ(p.s2[0], obstacle_support(1));
  EXPECT_TRUE(check_packing(p).valid());
  // A redeposit keeps it: the codes read back as the obstacles, which hold it.
  const double y = p.y[0];
  const auto res = deposit(p, opts());
  EXPECT_EQ(res.stats.moves, 0);
  EXPECT_EQ(p.y[0], y);
  EXPECT_EQ(p.s1[0], obstacle_support(0));
}

TEST(Obstacle, CheckSeesAnOverlap) {
  Packing p;
  p.container.width = 10;
  p.container.obstacles.push_back({5, 2, 0.5});
  p.add_disk(5.5, 2, 0.5, support_base);
  const Check_report rep = check_packing(p);
  EXPECT_NEAR(rep.max_overlap, 0.5, 1e-15);
  EXPECT_FALSE(rep.valid());
}

// The closed cone of a hopper wall's normal (exact vector) and a disk's: a disk
// on the left wall is held by a support whose normal is vertical or tilted left.
TEST(HopperCone, BoundaryCasesWithAWallAndADisk) {
  const Slopes s = slopes_of(hopper45().container);
  const auto wall = geo::Contact_normal::vector(s.wall[0].nx, s.wall[0].ny);
  const geo::Point c{4, 2};
  const auto below = [&](double x) { return geo::Contact_normal::disk({x, 1}); };
  EXPECT_TRUE(geo::is_in_equilibrium(c, wall, below(4)));                          // exactly below: closed cone
  EXPECT_TRUE(geo::is_in_equilibrium(c, wall, below(std::nextafter(4.0, 5.0))));   // normal tilted left
  EXPECT_FALSE(geo::is_in_equilibrium(c, wall, below(std::nextafter(4.0, 3.0))));  // tilted right, by an ulp
  EXPECT_TRUE(geo::is_in_equilibrium(c, below(4), wall));                          // either order
  // The right wall's normal tilts the other way.
  const auto right = geo::Contact_normal::vector(s.wall[1].nx, s.wall[1].ny);
  EXPECT_TRUE(geo::is_in_equilibrium(c, right, below(4)));
  EXPECT_TRUE(geo::is_in_equilibrium(c, right, below(std::nextafter(4.0, 3.0))));
  EXPECT_FALSE(geo::is_in_equilibrium(c, right, below(std::nextafter(4.0, 5.0))));
  // Both walls: held (a disk wedged between them).
  EXPECT_TRUE(geo::is_in_equilibrium(c, wall, right));
  // The wall and the base: held; the wall and its own direction's parallel: a ray, not vertical.
  EXPECT_TRUE(geo::is_in_equilibrium(c, wall, geo::Contact_normal::axis(0, 1)));
  EXPECT_FALSE(geo::is_in_equilibrium(c, wall, geo::Contact_normal::vector(2 * s.wall[0].nx, 2 * s.wall[0].ny)));
  // Normals exactly opposite span a line, not vertical (the wall is inclined).
  EXPECT_FALSE(geo::is_in_equilibrium(c, wall, geo::Contact_normal::vector(-s.wall[0].nx, -s.wall[0].ny)));
}

// A small hopper with an obstacle over the outlet: the deposit is a valid
// packing (walls and obstacle included); opening the outlet lets disks out and
// the rest is valid again; the obstacle never moves.
TEST(Containers, HopperWithAnObstacleDepositsAndDischarges) {
  Container c;
  c.width = 12;
  c.wall_angle = 30;
  c.hopper_outlet = 3;
  c.aperture_x = 5.5;
  c.obstacles.push_back({5.5, 2.2, 0.6});
  Rng rng(3, 0);
  Packing p = random_filling(c, std::vector<double>(150, 0.5), Filling_options{}, rng);
  ASSERT_EQ(p.size(), 150u);
  deposit(p, opts());
  const Check_report rep = check_packing(p);
  EXPECT_TRUE(rep.valid()) << rep.max_overlap << " " << rep.max_support_gap << " " << rep.unstable.size();
  int on_walls = 0, on_obstacle = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Support s : {p.s1[i], p.s2[i]}) {
      on_walls += is_slope(s);
      on_obstacle += s == obstacle_support(0);
    }
  EXPECT_GT(on_walls, 0);
  EXPECT_GT(on_obstacle, 0);
  const auto res = discharge(p, 3, opts());
  EXPECT_GT(res.removed.size(), 0u);
  EXPECT_EQ(p.size() + res.removed.size(), 150u);
  EXPECT_TRUE(check_packing(p).valid());
  EXPECT_EQ(p.container.obstacles[0].y, 2.2);
}

// A Monte Carlo move of a tap in a hopper: the left wall of hopper45 is the line
// x + y = 3, so a disk of radius 0.5 may go down to x + y = 3 + 0.5 sqrt 2 = 3.7071.
TEST(TapInContainer, AMoveIntoTheWallIsRejected) {
  Packing p = hopper45();
  p.add_disk(3.5, 1.5, 0.5);
  Mc_index index(p);
  const Mc_walls walls(p.container);
  EXPECT_TRUE(try_displacement(p, index, walls, 0, -1.0, 0.0));   // (2.5, 1.5): x + y = 4
  EXPECT_FALSE(try_displacement(p, index, walls, 0, -0.3, 0.0));  // (2.2, 1.5): 3.7 < 3.7071
  EXPECT_EQ(p.x[0], 2.5);
  EXPECT_TRUE(try_displacement(p, index, walls, 0, -0.29, 0.0));  // (2.21, 1.5): 3.71
  Packing box = p;  // the box's move knows no hopper wall
  Mc_index box_index(box);
  EXPECT_TRUE(try_displacement(box, box_index, 0, -0.3, 0.0));
}

TEST(TapInContainer, AMoveOntoAnObstacleIsRejected) {
  Packing p;
  p.container.width = 10;
  p.container.obstacles.push_back({5, 5, 1});
  p.add_disk(5, 7, 0.5);
  Mc_index index(p);
  const Mc_walls walls(p.container);
  EXPECT_FALSE(try_displacement(p, index, walls, 0, 0.0, -0.6));  // 1.4 from the obstacle's centre
  EXPECT_TRUE(try_displacement(p, index, walls, 0, 0.0, -0.5));   // 1.5: touching
  EXPECT_EQ(p.y[0], 6.5);
}

// y -> A y, except where that overlaps an obstacle: the free height nearest A y, not below y.
TEST(TapInContainer, TheExpansionGoesAroundObstacles) {
  Packing p;
  p.container.width = 10;
  p.container.obstacles.push_back({5, 3, 1});
  p.add_disk(5, 1.5, 0.5);  // under the obstacle, touching it: 2 x 1.5 = 3 is inside it
  p.add_disk(8, 1.0, 0.5);  // clear: to 2
  p.add_disk(5, 4.5, 0.5);  // on its top: to 9
  expand_in_container(p, 2);
  EXPECT_EQ(p.y[0], 1.5);  // the free heights are <= 1.5 and >= 4.5: 1.5 is nearer to 3
  EXPECT_EQ(p.y[1], 2.0);
  EXPECT_EQ(p.y[2], 9.0);
  // Beside the axis, 1.4 from it: the obstacle blocks 3 +- sqrt(1.5^2 - 1.4^2) = 3 +- 0.5385;
  // 1.3 -> 2.6 is in it, and its lower end is the nearest free height.
  Packing q;
  q.container = p.container;
  q.add_disk(6.4, 1.3, 0.5);
  expand_in_container(q, 2);
  EXPECT_NEAR(q.y[0], 3 - std::sqrt(2.25 - 1.96), 1e-8);
  EXPECT_GE(std::hypot(q.x[0] - 5, q.y[0] - 3), 1.5);
  // Squeezed from below: the disk under it at (4.2, 0.5) rises to 1, so 1.5 is taken too,
  // and the nearest free height is the obstacle's top 4.5 (docs/model.md: the disk passes it).
  p.y = {1.5, 1.0, 4.5};
  p.add_disk(4.2, 0.5, 0.5);
  expand_in_container(p, 2);
  EXPECT_EQ(p.y[3], 1.0);
  EXPECT_NEAR(p.y[0], 4.5, 1e-8);
  EXPECT_GT(p.y[0], 4.5);
  EXPECT_EQ(p.y[2], 9.0);
  // A hopper alone: y -> A y exactly (its walls only move away from a rising disk).
  Packing h = hopper45();
  h.add_disk(2.5, 1.2071067811865475, 0.5);
  expand_in_container(h, 1.5);
  EXPECT_EQ(h.y[0], 1.2071067811865475 * 1.5);
}

// A tapped bed of a hopper with an obstacle: every disk kept, inside the walls, off
// the obstacle, and the bed passes check; the obstacle has not moved.
TEST(TapInContainer, ATappedHopperBedStaysInsideAndChecks) {
  Container c;
  c.width = 12;
  c.wall_angle = 45;
  c.hopper_outlet = 3;
  c.obstacles.push_back({6, 3, 0.8});
  Rng rng(5, 0);
  Packing p = random_filling(c, std::vector<double>(200, 0.5), Filling_options{}, rng);
  deposit(p, opts());
  Tap_options t;
  t.amplitude = 1.5;
  t.deposition = opts();
  Tap_stats stats;
  for (int k = 0; k < 3; ++k) stats = tap(p, t, rng);
  EXPECT_GT(stats.mc_accepted, 0);
  ASSERT_EQ(p.size(), 200u);
  const Slopes walls = slopes_of(p.container);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const Slope& w : walls.wall) EXPECT_GE(w.gap(p.x[i], p.y[i]), p.r[i] - 1e-9) << i;
    EXPECT_GE(std::hypot(p.x[i] - 6, p.y[i] - 3), p.r[i] + 0.8 - 1e-9) << i;
  }
  const Check_report rep = check_packing(p);
  EXPECT_TRUE(rep.valid()) << rep.max_overlap << " " << rep.max_support_gap << " " << rep.unstable.size();
  EXPECT_EQ(p.container.obstacles[0], (Obstacle{6, 3, 0.8}));
  // An unclogging tap with the outlet open in the same container keeps the walls too.
  const auto res = discharge(p, 2, opts());
  Unclog_options u;
  u.kind = Unclog_kind::tap;
  u.amplitude = 1.5;
  const std::size_t left = p.size();
  const Unclog_stats us = unclog(p, u, rng);
  EXPECT_EQ(p.size() + us.removed.size(), left);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] < p.r[i]) continue;  // leaving through the outlet
    for (const Slope& w : walls.wall) EXPECT_GE(w.gap(p.x[i], p.y[i]), p.r[i] - 1e-9) << i;
  }
  EXPECT_EQ(res.initial, 200u);
}

// The container and the new supports in a packing file: written only when set
// (an old box file is unchanged), read back exactly; bad values refused in one line.
TEST(ContainerFile, RoundTripAndRefusals) {
  Packing box;
  box.container.width = 10;
  box.add_disk(5, 0.5, 0.5, support_base);
  EXPECT_EQ(io::format_packing(box).find("wall_angle"), std::string::npos);
  Packing p = hopper45();
  p.container.aperture_x = 5;
  p.container.aperture = 2;
  p.container.obstacles.push_back({5, 3, 0.5});
  p.container.obstacles.push_back({8.5, 6.25, 0.25});
  p.add_disk(5, 4, 0.5, obstacle_support(0), support_hopper_right);
  p.add_disk(2, 2, 0.5, support_hopper_left, obstacle_support(1));
  const std::string text = io::format_packing(p);
  EXPECT_NE(text.find(" aperture_x=5 wall_angle=45 hopper_outlet=4 obstacles=5,3,0.5;8.5,6.25,0.25"), std::string::npos)
      << text;
  EXPECT_NE(text.find("obstacle-0,hopper-right"), std::string::npos);
  const Packing q = io::parse_packing(text, "p.csv");
  EXPECT_EQ(q.container.aperture_x, 5.0);
  EXPECT_EQ(q.container.wall_angle, 45.0);
  EXPECT_EQ(q.container.hopper_outlet, 4.0);
  ASSERT_EQ(q.container.obstacles.size(), 2u);
  EXPECT_EQ(q.container.obstacles[1].radius, 0.25);
  EXPECT_EQ(q.s1[0], obstacle_support(0));
  EXPECT_EQ(q.s2[0], support_hopper_right);
  EXPECT_EQ(q.s1[1], support_hopper_left);
  EXPECT_EQ(q.s2[1], obstacle_support(1));
  EXPECT_EQ(io::format_packing(q), text);
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    try {
      io::parse_packing(t, "p.csv");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refused("wall_angle=45", "wall_angle=90").find("p.csv:2: wall_angle 90 must be in [0, 90)"),
            std::string::npos);
  EXPECT_NE(refused("aperture=2", "aperture=5").find("wider than the hopper's bottom"), std::string::npos);
  EXPECT_NE(refused("8.5,6.25,0.25", "5.2,3,0.25").find("overlaps obstacle 0"), std::string::npos);
  EXPECT_NE(refused("8.5,6.25,0.25", "1,0.5,0.25").find("solid below the hopper-left wall"), std::string::npos);
  EXPECT_NE(refused("obstacle-0,", "obstacle-2,").find("names no obstacle"), std::string::npos);
}

TEST(ContainerFile, ProblemsNameTheKey) {
  Container c;
  c.width = 10;
  EXPECT_EQ(container_problem(c), "");
  c.aperture_x = 9.5;
  c.aperture = 2;
  EXPECT_NE(container_problem(c).find("aperture_x 9.5"), std::string::npos);
  c.aperture_x = 5;
  c.wall_angle = 30;
  c.hopper_outlet = 12;
  EXPECT_NE(container_problem(c).find("hopper_outlet 12"), std::string::npos);
  c.hopper_outlet = 3;
  EXPECT_EQ(container_problem(c), "");
  c.periodic = true;
  EXPECT_NE(container_problem(c).find("periodic"), std::string::npos);
}

}  // namespace
}  // namespace silo

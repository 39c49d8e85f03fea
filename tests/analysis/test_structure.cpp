// Structure of packings (analysis/structure.h): lattices whose cells, contacts, bond order
// and fabric are known by hand, and deposits checked against brute force (every pair for
// contacts, exact half-plane clipping for the cells).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/structure.h"
#include "core/deposition.h"
#include "core/error.h"
#include "core/size_distributions.h"
#include "support/containers.h"
#include "support/exact_power_cells.h"

namespace silo::analysis {
namespace {

const double h60 = std::sqrt(3.0) / 2;

// A triangular patch of touching unit disks, `rows` x `cols`: row j at y = 0.5 + j h, odd
// rows shifted by half a diameter. Walls: x = 0.5 + i (+ 0.5), width cols + 0.5, so even rows
// touch the left wall and odd rows the right one. Periodic: x = i (+ 0.5), width cols.
Packing triangular_patch(int rows, int cols, bool periodic) {
  Packing p;
  p.container.periodic = periodic;
  p.container.width = periodic ? cols : cols + 0.5;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      p.add_disk((periodic ? 0.0 : 0.5) + i + 0.5 * (j % 2), 0.5 + j * h60, 0.5, j == 0 ? support_base : support_none);
  return p;
}

Packing square_lattice(int n) {
  Packing p;
  p.container.width = n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.add_disk(0.5 + i, 0.5 + j, 0.5);
  return p;
}

Packing bidisperse_deposit(std::size_t n, double width, bool periodic, std::uint64_t seed) {
  Filling_spec spec;
  spec.n = n;
  spec.width = width;
  spec.distribution = Size_distribution::bidisperse;
  spec.radius = 0.5;
  spec.radius2 = 0.35;
  spec.fraction2 = 0.5;
  spec.periodic = periodic;
  spec.seed = seed;
  Packing p = make_filling(spec);
  deposit(p, {});
  return p;
}

TEST(Structure, TriangularPatchHasHexagonalCellsAndPerfectOrder) {
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "walls");
    const int rows = 8, cols = 9;
    const Packing p = triangular_patch(rows, cols, periodic);
    const Packing_structure s = analyse_structure(p);
    const double top = 0.5 + (rows - 1) * h60 + 0.5;
    EXPECT_DOUBLE_EQ(s.region.y_hi, top);
    EXPECT_NEAR(s.cell_area_sum, p.container.width * top, 1e-12);
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) {
        const std::size_t k = static_cast<std::size_t>(j * cols + i);
        const bool inner_row = j > 0 && j < rows - 1, inner_col = periodic || (i > 0 && i < cols - 1);
        EXPECT_NEAR(s.psi6[k], 1.0, 1e-12) << k;
        EXPECT_EQ(s.free_surface[k], j == rows - 1) << k;
        EXPECT_EQ(s.base_contacts[k], j == 0) << k;
        if (inner_row && inner_col) {
          EXPECT_NEAR(s.cell_area[k], h60, 1e-12) << k;  // sqrt(3)/2 d^2
          EXPECT_NEAR(s.local_phi[k], std::numbers::pi / (2 * std::sqrt(3.0)), 1e-12) << k;
          EXPECT_EQ(s.coordination[k], 6) << k;
        }
        if (!periodic) {
          const int walls = (j % 2 == 0 && i == 0) + (j % 2 == 1 && i == cols - 1);
          EXPECT_EQ(s.wall_contacts[k], walls) << k;
        } else {
          EXPECT_EQ(s.wall_contacts[k], 0);
          EXPECT_EQ(s.coordination[k], inner_row ? 6 : 4) << k;
        }
      }
    EXPECT_NEAR(s.psi6_global, 1.0, 1e-12);
    if (periodic) {
      // `rows` rows of `cols` horizontal contacts, and 2 cols contacts at +-60 degrees
      // between consecutive rows: <n_x^2> = (rows cols + 2 (rows - 1) cols / 4) / contacts.
      const Fabric& f = s.summary(Structure_region::all).fabric;
      const double horizontal = rows * cols, inclined = 2.0 * (rows - 1) * cols;
      ASSERT_EQ(f.contacts, static_cast<std::size_t>(horizontal + inclined));
      EXPECT_NEAR(f.xx, (horizontal + 0.25 * inclined) / (horizontal + inclined), 1e-14);
      EXPECT_NEAR(f.xy, 0.0, 1e-14);
      EXPECT_NEAR(f.major, f.xx, 1e-14);
      EXPECT_NEAR(std::min(f.direction_deg, 180 - f.direction_deg), 0.0, 1e-9);
    }
  }
}

TEST(Structure, TriangularPatchPsi6IsOneUnderEveryWeighting) {
  const Packing p = triangular_patch(6, 7, false);
  for (auto w : {Psi6_weighting::cell_neighbors, Psi6_weighting::contacts}) {
    Structure_options o;
    o.psi6 = w;
    const Packing_structure s = analyse_structure(p, o);
    for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(s.psi6[k], 1.0, 1e-12) << k;
  }
}

TEST(Structure, SquareLatticeHasNoSixfoldOrderAndAnIsotropicFabric) {
  const int n = 7;
  const Packing p = square_lattice(n);
  const Packing_structure s = analyse_structure(p);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * n + i);
      const int sides = (i == 0) + (i == n - 1) + (j == 0) + (j == n - 1);
      // Four neighbours at right angles cancel; the diagonal neighbours of the degenerate
      // (cocircular) lattice share an edge of zero length and weigh nothing. A disk on a side
      // misses one neighbour: (1 + 1 - 1) / 3; in a corner two at right angles cancel.
      EXPECT_NEAR(s.psi6[k], sides == 1 ? 1.0 / 3.0 : 0.0, 1e-12) << k;
      EXPECT_NEAR(s.cell_area[k], 1.0, 1e-12) << k;
      EXPECT_NEAR(s.local_phi[k], std::numbers::pi / 4, 1e-12) << k;
      EXPECT_EQ(s.coordination[k], 4 - sides) << k;
      EXPECT_EQ(s.wall_contacts[k], (i == 0) + (i == n - 1)) << k;
      EXPECT_EQ(s.free_surface[k], j == n - 1) << k;
    }
  const Fabric& f = s.summary(Structure_region::all).fabric;
  EXPECT_EQ(f.contacts, static_cast<std::size_t>(2 * n * (n - 1)));
  EXPECT_DOUBLE_EQ(f.major + f.minor, 1.0);
  EXPECT_NEAR(f.major, 0.5, 1e-14);
  EXPECT_NEAR(f.anisotropy, 0.0, 1e-14);
  EXPECT_NEAR(f.xy, 0.0, 1e-15);
  EXPECT_NEAR(s.summary(Structure_region::all).mean_coordination, 4.0 - 4.0 / n, 1e-14);
  EXPECT_NEAR(s.summary(Structure_region::bulk).psi6_mean, 0.0, 1e-12);
  EXPECT_GT(s.summary(Structure_region::bulk).disks, 0u);

  // Equal weights over cell neighbours: the zero-length diagonal edges are no neighbours.
  for (auto w : {Psi6_weighting::cell_neighbors, Psi6_weighting::contacts}) {
    Structure_options o;
    o.psi6 = w;
    const Packing_structure u = analyse_structure(p, o);
    EXPECT_NEAR(u.psi6[3], 1.0 / 3.0, 1e-12);    // bottom row
    EXPECT_NEAR(u.psi6[3 * n + 3], 0.0, 1e-12);  // inner disk
    EXPECT_NEAR(u.psi6[0], 0.0, 1e-12);          // corner: right and up cancel
  }
}

TEST(Fabric, KnownNormals) {
  const std::vector<double> nx{1, -1, 1}, ny{0, 0, 0};
  const Fabric h = fabric_tensor(nx, ny);
  EXPECT_EQ(h.contacts, 3u);
  EXPECT_DOUBLE_EQ(h.major, 1.0);
  EXPECT_DOUBLE_EQ(h.minor, 0.0);
  EXPECT_DOUBLE_EQ(h.anisotropy, 2.0);
  EXPECT_NEAR(std::min(h.direction_deg, 180 - h.direction_deg), 0.0, 1e-12);
  // Normals at 30 and 60 degrees (and their opposites): major axis at 45, eigenvalues
  // (1 +- cos 30) / 2.
  const double a = std::numbers::pi / 6, b = std::numbers::pi / 3;
  const std::vector<double> mx{std::cos(a), std::cos(b), -std::cos(a)}, my{std::sin(a), std::sin(b), -std::sin(a)};
  const Fabric d = fabric_tensor(mx, my);
  // <n n> = (I + [[C, S], [S, -C]]) / 2 with C, S the means of cos 2 theta, sin 2 theta.
  const double C = (2 * std::cos(2 * a) + std::cos(2 * b)) / 3, S = (2 * std::sin(2 * a) + std::sin(2 * b)) / 3;
  const double c = std::hypot(C, S);
  EXPECT_NEAR(d.major, 0.5 * (1 + c), 1e-14);
  EXPECT_NEAR(d.minor, 0.5 * (1 - c), 1e-14);
  EXPECT_NEAR(d.anisotropy, 2 * c, 1e-14);
  const double expected_dir = 0.5 *
                              std::atan2(2 * std::sin(2 * a) + std::sin(2 * b), 2 * std::cos(2 * a) + std::cos(2 * b)) *
                              180 / std::numbers::pi;
  EXPECT_NEAR(d.direction_deg, expected_dir, 1e-10);
  EXPECT_TRUE(std::isnan(fabric_tensor({}, {}).major));
}

// Contacts by brute force over every pair (and x-image), with the same tolerance.
std::vector<int> brute_force_coordination(const Packing& p, double tolerance) {
  std::vector<int> z(p.size(), 0);
  const double W = p.container.width;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i; j < p.size(); ++j)
      for (int k = -2; k <= 2; ++k) {
        if (!p.container.periodic && k != 0) continue;
        if (j == i && k <= 0) continue;
        const double dx = p.x[j] + k * W - p.x[i], dy = p.y[j] - p.y[i];
        if (std::hypot(dx, dy) - p.r[i] - p.r[j] <= tolerance) {
          ++z[i];
          ++z[j];
        }
      }
  return z;
}

// A hopper of width 10 (45-degree walls from the ends of the bottom (4, 6), solid triangles
// of area 8 each) with an obstacle of radius 0.5 at (5, 3): the clipped cells tile the
// region [0, 10] x [0, y_top] ∩ container less the obstacle. Disk 1 touches the left wall,
// disk 4 the obstacle from above.
TEST(Structure, CellsClippedToAHopperTileTheFreeArea) {
  Packing p;
  p.container = test::hopper_with_obstacle();
  const double tangent = 4 + 0.5 * std::sqrt(2.0);  // x + y on the left wall's line moved 0.5 inwards
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {5, 0.5}, {2, tangent - 2}, {8, 3.5}, {3, 6}, {5, 4}, {7, 6}, {1.5, 5}, {8.6, 5.2}})
    p.add_disk(x, y, 0.5);
  const auto s = analyse_structure(p);
  const double y_top = 6.5, free = 10 * y_top - 16 - std::numbers::pi * 0.25;
  EXPECT_NEAR(s.cell_area_sum, free, 1e-10);
  double sum = 0;
  for (const double a : s.cell_area) {
    EXPECT_GT(a, 0);
    sum += a;
  }
  EXPECT_NEAR(sum, free, 1e-10);
  EXPECT_NEAR(s.phi, 8 * std::numbers::pi * 0.25 / free, 1e-12);
  // No cell vertex lies in the solid below a wall: x + y >= 4 and (10 - x) + y >= 4.
  for (const auto& v : s.cells.vertex) {
    EXPECT_GE(v.x + v.y, 4 - 1e-12);
    EXPECT_GE(10 - v.x + v.y, 4 - 1e-12);
  }
  // The bottom disk's cell is bounded by both walls.
  bool left = false, right = false;
  for (std::size_t v = s.cells.offset[0]; v < s.cells.offset[1]; ++v) {
    left |= s.cells.edge_bound[v] == geo::side_clip;
    right |= s.cells.edge_bound[v] == geo::side_clip - 1;
  }
  EXPECT_TRUE(left && right);
  // Contacts with the wall and the obstacle.
  EXPECT_EQ(s.wall_contacts[1], 1);
  EXPECT_EQ(s.wall_contacts[4], 1);
  std::vector<Support> bodies;
  for (const auto& c : s.boundary_contacts) bodies.push_back(c.j);
  EXPECT_NE(std::find(bodies.begin(), bodies.end(), support_hopper_left), bodies.end());
  EXPECT_NE(std::find(bodies.begin(), bodies.end(), obstacle_support(0)), bodies.end());
}

TEST(Structure, DepositsMatchBruteForceContactsAndExactCells) {
  for (bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "walls");
    const Packing p = bidisperse_deposit(110, 7.0, periodic, periodic ? 12 : 11);
    const Packing_structure s = analyse_structure(p);
    EXPECT_EQ(s.coordination, brute_force_coordination(p, 1e-9));
    // A coarser tolerance finds more contacts, still exactly the pairs brute force finds.
    Structure_options loose;
    loose.contact_tolerance = 0.05;
    EXPECT_EQ(analyse_structure(p, loose).coordination, brute_force_coordination(p, 0.05));

    const double region_area = s.region.x_hi * s.region.y_hi;
    EXPECT_NEAR(s.cell_area_sum / region_area, 1.0, 1e-9);
    std::size_t disk_supports = 0;
    int surface = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Every recorded support is a contact; the cell contains its disk.
      int supports_here = 0;
      for (Support sup : {p.s1[i], p.s2[i]}) {
        if (is_disk(sup)) ++supports_here;
        if (sup == support_base) {
          EXPECT_EQ(s.base_contacts[i], 1) << i;
        }
        if (is_wall(sup)) {
          EXPECT_GE(s.wall_contacts[i], 1) << i;
        }
      }
      EXPECT_GE(s.coordination[i], supports_here) << i;
      disk_supports += static_cast<std::size_t>(supports_here);
      EXPECT_LE(s.local_phi[i], 1.0) << i;
      if (!s.free_surface[i]) {
        EXPECT_GT(s.local_phi[i], 0.3) << i;
      }
      EXPECT_GE(s.psi6[i], 0.0);
      EXPECT_LE(s.psi6[i], 1.0 + 1e-12);
      surface += s.free_surface[i];
      // The cell agrees with exact brute-force clipping.
      const test::Exact_cell e =
          test::exact_power_cell(s.cells.center_x, p.y, p.r, i, 0, s.region.x_hi, 0, s.region.y_hi, periodic);
      EXPECT_NEAR(s.cell_area[i], CGAL::to_double(e.area()), 1e-12) << i;
      EXPECT_LE(test::hausdorff_vertices(s.cells, i, e), 1e-12) << i;
      EXPECT_EQ(test::bounds_of(s.cells, i), test::bounds_of(e)) << i;
    }
    EXPECT_GT(surface, 3);
    EXPECT_GE(s.contacts.size(), disk_supports / 2);
    // Fabric eigenvalues sum to 1; gravity deposits carry more vertical contacts.
    const Fabric& f = s.summary(Structure_region::all).fabric;
    EXPECT_EQ(f.contacts, s.contacts.size());
    EXPECT_DOUBLE_EQ(f.major + f.minor, 1.0);
    EXPECT_GE(f.major, f.minor);
    // The arch index names the arch of each disk.
    const Arch_report arches = analyse_arches(p);
    std::size_t in_arches = 0;
    for (std::size_t k = 0; k < arches.arches.size(); ++k)
      for (std::size_t d : arches.arches[k].disks) EXPECT_EQ(s.arch[d], static_cast<int>(k));
    for (int a : s.arch) in_arches += a >= 0;
    std::size_t expected = 0;
    for (const auto& a : arches.arches) expected += a.size();
    EXPECT_EQ(in_arches, expected);
  }
}

TEST(Structure, RegionsSelectCentersAndContactPoints) {
  const Packing p = square_lattice(12);  // width 12, cone apex at (6, 0), radius 6
  const Packing_structure s = analyse_structure(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[i], y = p.y[i];
    const bool walls = x < 2 || x > 10;
    const double dx = x - 6, r = std::hypot(dx, y), theta = std::atan2(y, dx) * 180 / std::numbers::pi;
    const bool cone = r < 6 && theta >= 60 && theta < 120;
    const bool bulk = x >= 2 && x < 10 && y >= 2 && y < 10;
    EXPECT_EQ((s.region_mask[i] >> static_cast<int>(Structure_region::walls)) & 1, walls) << i;
    EXPECT_EQ((s.region_mask[i] >> static_cast<int>(Structure_region::cone)) & 1, cone) << i;
    EXPECT_EQ((s.region_mask[i] >> static_cast<int>(Structure_region::bulk)) & 1, bulk) << i;
  }
  // Square lattice: 8 x 8 centers in the bulk window, each with 4 contacts.
  EXPECT_EQ(s.summary(Structure_region::bulk).disks, 64u);
  EXPECT_DOUBLE_EQ(s.summary(Structure_region::bulk).mean_coordination, 4.0);
  EXPECT_NEAR(s.summary(Structure_region::bulk).phi, std::numbers::pi / 4, 1e-12);
  EXPECT_EQ(s.summary(Structure_region::walls).disks, 48u);
  // Contacts in the cone: points of the lattice's contact grid with 60 <= theta < 120, r < 6.
  std::size_t cone_contacts = 0;
  for (const Contact& c : s.contacts) {
    const double dx = c.px - 6, r = std::hypot(dx, c.py), theta = std::atan2(c.py, dx) * 180 / std::numbers::pi;
    cone_contacts += r < 6 && theta >= 60 && theta < 120;
  }
  EXPECT_GT(cone_contacts, 5u);
  EXPECT_EQ(s.summary(Structure_region::cone).fabric.contacts, cone_contacts);
}

TEST(Structure, BaseContactsStopAtTheAperture) {
  Packing p;
  p.container.width = 6;
  p.container.aperture = 2;   // open over (2, 4)
  p.add_disk(3.0, 0.5, 0.5);  // over the aperture: no base
  p.add_disk(1.0, 0.5, 0.5);  // beside it
  const Packing_structure s = analyse_structure(p);
  EXPECT_EQ(s.base_contacts[0], 0);
  EXPECT_EQ(s.base_contacts[1], 1);
  ASSERT_EQ(s.boundary_contacts.size(), 1u);
  EXPECT_EQ(s.boundary_contacts[0].j, support_base);
  EXPECT_DOUBLE_EQ(s.boundary_contacts[0].py, 0.0);
}

TEST(Structure, TallerRegionOnlyGrowsTheSurfaceCells) {
  const Packing p = square_lattice(5);
  Structure_options o;
  o.y_top = 7.0;
  const Packing_structure s = analyse_structure(p, o);
  EXPECT_DOUBLE_EQ(s.region.y_hi, 7.0);
  EXPECT_NEAR(s.cell_area_sum, 35.0, 1e-12);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(s.cell_area[i], i >= 20 ? 3.0 : 1.0, 1e-12) << i;
  // Surface cells are left out of the mean local packing fraction.
  EXPECT_NEAR(s.summary(Structure_region::all).mean_local_phi, std::numbers::pi / 4, 1e-12);
}

std::string error_of(const Packing& p, const Structure_options& o = {}) {
  try {
    analyse_structure(p, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Structure, ImpossibleRequestsAreRefusedInOneLine) {
  EXPECT_NE(error_of(Packing{}).find("no disks"), std::string::npos);
  Packing p = square_lattice(3);
  Structure_options low;
  low.y_top = 2.5;
  EXPECT_NE(error_of(p, low).find("y_top = 2.5 is below the highest disk top 3"), std::string::npos)
      << error_of(p, low);
  Packing out = p;
  out.x[4] = 3.5;
  EXPECT_NE(error_of(out).find("disk 4"), std::string::npos) << error_of(out);
  Packing hidden = p;
  hidden.add_disk(1.5, 1.5, 0.2);  // inside disk 4
  EXPECT_NE(error_of(hidden).find("disk 9 has an empty power cell"), std::string::npos) << error_of(hidden);
  EXPECT_THROW(parse_psi6_weighting("hexatic", "--psi6"), Error);
  EXPECT_EQ(parse_psi6_weighting("contacts", "--psi6"), Psi6_weighting::contacts);
}

}  // namespace
}  // namespace silo::analysis

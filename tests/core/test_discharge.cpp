// Discharge through the aperture (docs/protocol.md section 4): hand-built scenes with known
// outcomes, conservation and validity on real deposits, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/check.h"
#include "core/discharge.h"
#include "core/error.h"
#include "core/filling.h"
#include "core/io/packing_io.h"

namespace silo {
namespace {

Packing empty_silo(double width) {
  Packing p;
  p.container.width = width;
  return p;
}

// n disks of radius 0.5 from a random filling, deposited on a closed base.
Packing random_deposit(std::size_t n, double width, std::uint64_t seed) {
  Container c;
  c.width = width;
  Rng rng(seed, 1);
  Filling_options fill;
  Deposition_options o;
  o.seed = seed;
  fill.clearance = 2 * o.delta + 1e-6;
  Packing p = random_filling(c, std::vector<double>(n, 0.5), fill, rng);
  deposit(p, o);
  return p;
}

const Packing& deposit_400() {
  static const Packing p = random_deposit(400, 24.78, 7);
  return p;
}

void expect_valid(const Packing& p) {
  const Check_report rep = check_packing(p);
  EXPECT_TRUE(rep.valid()) << "overlap " << rep.max_overlap << " gap " << rep.max_support_gap << " unstable "
                           << rep.unstable.size();
}

TEST(Discharge, RejectsBadApertures) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double d : {0.0, -1.0, 10.0, 11.0, nan, inf, -inf}) {
    Packing p = empty_silo(10);
    p.add_disk(5, 0.5, 0.5, support_base);
    EXPECT_THROW(discharge(p, d, {}), Error) << d;
    EXPECT_EQ(p.container.aperture, 0.0) << "a rejected aperture must leave the packing untouched";
  }
  try {
    Packing p = empty_silo(10);
    discharge(p, nan, {});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nan"), std::string::npos) << e.what();
  }
}

// W = 1.5: disks dropped at x = 0.75 settle into a zigzag column leaning on the
// walls; every center then lies over an aperture of 1.2, and walls alone hold
// nothing, so the column empties completely.
TEST(Discharge, SingleColumnEmptiesCompletely) {
  Packing p = empty_silo(1.5);
  const int n = 12;
  for (int k = 0; k < n; ++k) p.add_disk(0.75, 0.6 + 1.3 * k, 0.5);
  deposit(p, {});
  expect_valid(p);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
  const Discharge_result res = discharge(p, 1.2, {});
  EXPECT_EQ(res.avalanche(), static_cast<std::size_t>(n));
  EXPECT_EQ(res.remaining(), 0u);
  EXPECT_EQ(p.size(), 0u);
  EXPECT_FALSE(res.clogged);
  EXPECT_TRUE(res.over_aperture.empty());
  std::set<int> ids(res.removed.begin(), res.removed.end());
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(res.removed.front(), 0) << "the bottom disk leaves first";
}

// The lowest remaining disk must be on the base, and no base is left under any
// center: the silo empties and nothing is over the aperture.
TEST(Discharge, ApertureAsWideAsTheBaseLeavesNothing) {
  Packing p = deposit_400();
  const Discharge_result res = discharge(p, p.container.width - 0.01, {});
  EXPECT_FALSE(res.clogged);
  EXPECT_TRUE(res.over_aperture.empty());
  EXPECT_EQ(res.avalanche(), deposit_400().size());
  EXPECT_EQ(p.size(), 0u);
}

// Two base disks beside the aperture hold a third over it: an arch of one span.
// Nothing moves, and the run is clogged.
TEST(Discharge, BridgeOverTheApertureHoldsAndClogs) {
  const double W = 10, c = W / 2;
  Packing p = empty_silo(W);
  p.add_disk(c - 0.9, 0.5, 0.5, support_base);
  p.add_disk(c + 0.9, 0.5, 0.5, support_base);
  p.add_disk(c, 0.5 + std::sqrt(1 - 0.81), 0.5, 0, 1);
  expect_valid(p);
  const Packing before = p;
  const Discharge_result res = discharge(p, 1.5, {});
  EXPECT_EQ(res.avalanche(), 0u);
  EXPECT_TRUE(res.clogged);
  EXPECT_EQ(res.over_aperture, std::vector<int>{2});
  EXPECT_EQ(p.x, before.x);
  EXPECT_EQ(p.y, before.y);
  EXPECT_EQ(p.s1, before.s1);
  EXPECT_EQ(p.s2, before.s2);
  EXPECT_EQ(p.container.aperture, 1.5);
  expect_valid(p);
}

// The same with base disks at W/2 +- 1.3 (too far apart for a unit disk to
// touch both): a disk of radius 1 rests on them.
TEST(Discharge, PolydisperseBridgeHolds) {
  const double W = 10, c = W / 2;
  Packing p = empty_silo(W);
  p.add_disk(c - 1.3, 0.5, 0.5, support_base);
  p.add_disk(c + 1.3, 0.5, 0.5, support_base);
  p.add_disk(c, 0.5 + std::sqrt(1.5 * 1.5 - 1.3 * 1.3), 1.0, 0, 1);
  expect_valid(p);
  const Discharge_result res = discharge(p, 1.5, {});
  EXPECT_EQ(res.avalanche(), 0u);
  EXPECT_TRUE(res.clogged);
  EXPECT_EQ(res.over_aperture, std::vector<int>{2});
  expect_valid(p);
}

// Disks whose centers are over the base stay, even when their rim hangs over the
// opening; a center exactly on an edge is over the base (open interval). A disk
// whose center is over the opening falls through even if its rim overlaps the
// base: edges are never obstacles.
TEST(Discharge, DisksBesideTheApertureStayAndEdgesAreNoObstacles) {
  const double W = 10;  // aperture 2: (4, 6)
  {
    Packing p = empty_silo(W);
    p.add_disk(3.7, 0.5, 0.5, support_base);  // rim over the opening
    p.add_disk(4.1, 2.0, 0.5);                // lands on disk 0, rolls off toward the opening, falls through
    p.add_disk(6.3, 0.5, 0.5, support_base);
    p.add_disk(5.9, 0.5, 0.5, support_base);  // on the base over the opening, rim over the base
    const Discharge_result res = discharge(p, 2.0, {});
    EXPECT_FALSE(res.clogged);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p.x, (std::vector<double>{3.7, 6.3}));
    EXPECT_EQ(p.y, (std::vector<double>{0.5, 0.5}));
    EXPECT_EQ(p.s1, (std::vector<Support>{support_base, support_base}));
    std::vector<int> removed = res.removed;
    std::sort(removed.begin(), removed.end());
    EXPECT_EQ(removed, (std::vector<int>{1, 3}));
    expect_valid(p);
  }
  {
    Packing p = empty_silo(W);
    p.add_disk(4.0, 0.5, 0.5, support_base);  // centers exactly on the edges
    p.add_disk(6.0, 0.5, 0.5, support_base);
    const Discharge_result res = discharge(p, 2.0, {});
    EXPECT_EQ(res.avalanche(), 0u);
    EXPECT_FALSE(res.clogged);
    expect_valid(p);
  }
}

// A disk resting on a disk over the opening and on one beside it: the lower one
// falls through, the upper one rolls off its remaining support to the base. With
// the left base disk at x = 3 the roll ends exactly above the edge x = 4, which
// is base (the aperture is open).
TEST(Discharge, DiskOnAFallingDiskRollsToTheBase) {
  const double W = 10;  // aperture 2: (4, 6)
  for (const double x0 : {2.8, 3.0}) {
    Packing p = empty_silo(W);
    const double xm = 0.5 * (x0 + 4.2), half = 0.5 * (4.2 - x0);
    p.add_disk(x0, 0.5, 0.5, support_base);
    p.add_disk(4.2, 0.5, 0.5, support_base);
    p.add_disk(xm, 0.5 + std::sqrt(1 - half * half), 0.5, 0, 1);
    expect_valid(p);
    const Discharge_result res = discharge(p, 2.0, {});
    EXPECT_EQ(res.removed, std::vector<int>{1});
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p.s1[1], support_base) << "the upper disk ends on the base beside the aperture";
    EXPECT_DOUBLE_EQ(p.x[1], x0 + 1.0);
    EXPECT_EQ(p.y[1], 0.5);
    EXPECT_FALSE(res.clogged);
    expect_valid(p);
  }
}

// docs/protocol.md section 4: a disk rolling over small disks in and beside the opening
// meets the base beside it, an ordinary base contact. Opening (4.7, 5.3); a
// small arch A, j, B (r = 0.2) blocks it; a unit disk dropped left of j's top
// lands on j, rolls onto A (lower than j), and reaches the base level y = 0.5
// at x = 4.65 - sqrt(0.7^2 - 0.3^2), beside the opening.
TEST(Discharge, DiskRollingOverSmallDisksMeetsTheBaseBesideTheOpening) {
  Packing p = empty_silo(10);
  p.add_disk(4.65, 0.2, 0.2, support_base);
  p.add_disk(5.35, 0.2, 0.2, support_base);
  p.add_disk(5.0, 0.2 + std::sqrt(0.16 - 0.35 * 0.35), 0.2, 0, 1);
  p.add_disk(4.95, 2.0, 0.5);
  const Discharge_result res = discharge(p, 0.6, {});
  EXPECT_EQ(res.avalanche(), 0u);
  EXPECT_TRUE(res.clogged);
  EXPECT_EQ(res.over_aperture, std::vector<int>{2});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p.s1[3], support_base);
  EXPECT_NEAR(p.x[3], 4.65 - std::sqrt(0.4), 1e-12);
  EXPECT_EQ(p.y[3], 0.5);
  expect_valid(p);
}

// Bidisperse bed (radii 0.5 and 0.25): a large disk rolling on a small one can
// reach its own base level y = r, beside the opening (a base contact) or inside
// it (removal); the engine must not assume equal radii.
TEST(Discharge, BidisperseBedConservesDisksAndEndsValid) {
  Container c;
  c.width = 14.0;
  Rng rng(11, 1);
  std::vector<double> radii(300, 0.5);
  for (std::size_t k = 0; k < radii.size(); k += 3) radii[k] = 0.25;
  Filling_options fill;
  fill.clearance = 2 * Deposition_options{}.delta + 1e-6;
  const Packing stored = [&] {
    Packing p = random_filling(c, radii, fill, rng);
    deposit(p, {});
    return p;
  }();
  expect_valid(stored);
  for (const double aperture : {1.2, 2.5}) {
    Packing p = stored;
    const Discharge_result res = discharge(p, aperture, {});
    EXPECT_EQ(p.size() + res.avalanche(), radii.size()) << aperture;
    EXPECT_EQ(res.clogged, !disks_over_aperture(p).empty());
    for (const int id : res.over_aperture) EXPECT_NE(p.s1[id], support_base) << id;
    expect_valid(p);
  }
}

// Periodic lateral boundaries (no walls): the aperture is still centered at W/2.
TEST(Discharge, PeriodicSiloConservesDisksAndEndsValid) {
  Container c;
  c.width = 12.0;
  c.periodic = true;
  Rng rng(5, 1);
  Filling_options fill;
  fill.clearance = 2 * Deposition_options{}.delta + 1e-6;
  Packing p = random_filling(c, std::vector<double>(250, 0.5), fill, rng);
  deposit(p, {});
  expect_valid(p);
  const Discharge_result res = discharge(p, 2.5, {});
  EXPECT_EQ(p.size() + res.avalanche(), 250u);
  EXPECT_GT(res.avalanche(), 0u);
  EXPECT_EQ(res.clogged, !disks_over_aperture(p).empty());
  expect_valid(p);
}

// Conservation and validity on real deposits, two apertures.
class Real_deposit : public ::testing::TestWithParam<std::tuple<std::size_t, double>> {};

TEST_P(Real_deposit, ConservesDisksAndEndsValid) {
  const auto [n, aperture] = GetParam();
  Packing p = n == 400 ? deposit_400() : random_deposit(n, 24.78, 3);
  ASSERT_EQ(p.size(), n);
  expect_valid(p);
  const Discharge_result res = discharge(p, aperture, {});
  EXPECT_EQ(res.initial, n);
  EXPECT_EQ(p.size() + res.avalanche(), n);
  EXPECT_EQ(res.remaining(), p.size());
  EXPECT_GT(res.avalanche(), 0u);
  std::set<int> ids(res.removed.begin(), res.removed.end());
  EXPECT_EQ(ids.size(), res.avalanche());
  for (const int id : res.removed) EXPECT_TRUE(id >= 0 && static_cast<std::size_t>(id) < n);
  EXPECT_EQ(res.over_aperture, disks_over_aperture(p));
  EXPECT_EQ(res.clogged, !res.over_aperture.empty());
  for (const int id : res.over_aperture) EXPECT_NE(p.s1[id], support_base) << id;
  expect_valid(p);
}

INSTANTIATE_TEST_SUITE_P(Apertures, Real_deposit,
                         ::testing::Combine(::testing::Values(std::size_t{300}, std::size_t{400}, std::size_t{500}),
                                            ::testing::Values(2.5, 4.0)));

TEST(Discharge, BarelyWiderThanADisk) {
  Packing p = deposit_400();
  const Discharge_result res = discharge(p, 1.01, {});
  EXPECT_EQ(p.size() + res.avalanche(), deposit_400().size());
  expect_valid(p);
}

// The engine's documented guarantee (lazy and eager free fall, grid and
// Delaunay index give identical packings) must hold with an aperture too,
// including the wide one through which the whole bed falls freely.
TEST(Discharge, LazyEagerAndIndexesAgree) {
  for (const double aperture : {2.5, 4.0, deposit_400().container.width - 0.01}) {
    Packing reference = deposit_400();
    const Discharge_result ref = discharge(reference, aperture, {});
    Deposition_options eager;
    eager.lazy_free_fall = false;
    Packing e = deposit_400();
    const Discharge_result re = discharge(e, aperture, eager);
    EXPECT_EQ(re.removed, ref.removed) << aperture;
    EXPECT_EQ(io::format_packing(e), io::format_packing(reference)) << aperture;
    Deposition_options delaunay;
    delaunay.index = geo::Index_kind::delaunay;
    Packing d = deposit_400();
    const Discharge_result rd = discharge(d, aperture, delaunay);
    EXPECT_EQ(rd.removed, ref.removed) << aperture;
    EXPECT_EQ(io::format_packing(d), io::format_packing(reference)) << aperture;
  }
}

TEST(Discharge, EnsembleIsIdenticalForAnyThreadCount) {
  std::vector<Packing> inputs;
  for (std::uint64_t s = 1; s <= 4; ++s) inputs.push_back(random_deposit(200, 12.0, s));
  auto one = inputs, two = inputs;
  const auto r1 = discharge_all(one, 2.5, {}, 42, 1);
  const auto r2 = discharge_all(two, 2.5, {}, 42, 2);
  ASSERT_EQ(r1.size(), inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    EXPECT_EQ(io::format_packing(one[k]), io::format_packing(two[k])) << k;
    EXPECT_EQ(r1[k].removed, r2[k].removed);
    EXPECT_EQ(r1[k].clogged, r2[k].clogged);
    // Each is the discharge of its deposit with its own seed.
    Packing alone = inputs[k];
    Deposition_options o;
    o.seed = discharge_seed(42, k);
    discharge(alone, 2.5, o);
    EXPECT_EQ(io::format_packing(alone), io::format_packing(one[k])) << k;
  }
  EXPECT_NE(discharge_seed(42, 0), discharge_seed(42, 1));
  EXPECT_NE(discharge_seed(42, 0), discharge_seed(43, 0));
}

TEST(Discharge, EnsembleRethrowsTheFirstError) {
  std::vector<Packing> inputs(3, empty_silo(10));
  inputs[1].container.width = 2;  // aperture 2.5 too wide for this one
  EXPECT_THROW(discharge_all(inputs, 2.5, {}, 1, 2), Error);
}

}  // namespace
}  // namespace silo

// Ensemble aggregates of the structure (analysis/structure_ensemble.h): distributions and
// per-configuration series of hand-countable lattices, and independence of the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/structure_ensemble.h"
#include "core/deposition.h"
#include "core/error.h"
#include "core/size_distributions.h"

namespace silo::analysis {
namespace {

Packing square_lattice(int n, double spacing = 1.0) {
  Packing p;
  p.container.width = n * spacing;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.add_disk(spacing * (0.5 + i), spacing * (0.5 + j), 0.5);
  return p;
}

TEST(Histogram, BinsAreHalfOpenButTheLastIsClosed) {
  Histogram h;
  h.lo = 0;
  h.hi = 1;
  h.counts.assign(4, 0);
  for (double v : {-0.1, 0.0, 0.25, 0.2499, 0.999, 1.0, 1.01, std::nan("")}) h.add(v);
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{2, 1, 0, 2}));
  EXPECT_EQ(h.total(), 7u);  // NaN is not counted
  EXPECT_DOUBLE_EQ(h.bin_width(), 0.25);
}

TEST(Structure_ensemble, LatticesGiveHandCountedDistributions) {
  const int n = 6;
  // Two configurations: touching disks (phi = pi/4 per cell) and a looser lattice
  // (spacing 1.25: no contacts, cells 1.5625).
  const std::vector<Packing> packings{square_lattice(n), square_lattice(n, 1.25)};
  Structure_ensemble_options o;
  o.phi_bins = 20;  // bins of 0.05
  const Structure_ensemble e = structure_ensemble(packings, o);
  EXPECT_EQ(e.configurations, 2u);
  const auto& all = e.region(Structure_region::all);
  EXPECT_EQ(all.disks, 2u * n * n);
  EXPECT_EQ(all.contacts, static_cast<std::size_t>(2 * n * (n - 1)));
  // Z: 36 disks with none (the loose lattice); 4 corners with 2, 16 sides with 3, 16 inner with 4.
  EXPECT_EQ(all.coordination_counts, (std::vector<std::size_t>{36, 0, 4, 16, 16}));
  // local_phi of the cells below the surface: 30 at pi/4 = 0.785 (bin 15), 30 at 0.503 (bin 10).
  ASSERT_EQ(all.local_phi.counts.size(), 20u);
  EXPECT_EQ(all.local_phi.counts[15], 30u);
  EXPECT_EQ(all.local_phi.counts[10], 30u);
  EXPECT_EQ(all.local_phi.total(), 60u);
  ASSERT_EQ(all.mean_coordination.size(), 2u);
  EXPECT_NEAR(all.mean_coordination[0], 4.0 - 4.0 / n, 1e-14);
  EXPECT_EQ(all.mean_coordination[1], 0.0);
  const Mean_sem z = finite_mean_sem(all.mean_coordination);
  EXPECT_NEAR(z.mean, (4.0 - 4.0 / n) / 2, 1e-14);
  EXPECT_NEAR(z.sem, (4.0 - 4.0 / n) / 2, 1e-14);  // two values a apart: sem = a / 2
  // The loose lattice has no contacts: its fabric is NaN and left out of the mean.
  EXPECT_TRUE(std::isnan(all.anisotropy[1]));
  EXPECT_EQ(finite_mean_sem(all.anisotropy).n, 1u);
  EXPECT_NEAR(finite_mean_sem(all.anisotropy).mean, 0.0, 1e-14);
  EXPECT_EQ(e.psi6_global.size(), 2u);
}

TEST(Structure_ensemble, SameResultOnAnyThreadCount) {
  std::vector<Packing> packings;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    Filling_spec spec;
    spec.n = 120;
    spec.width = 8;
    spec.seed = seed;
    Packing p = make_filling(spec);
    deposit(p, {});
    packings.push_back(std::move(p));
  }
  const Structure_ensemble one = structure_ensemble(packings, {}, {}, 1);
  const Structure_ensemble two = structure_ensemble(packings, {}, {}, 2);
  for (Structure_region r : structure_regions) {
    const auto &a = one.region(r), &b = two.region(r);
    EXPECT_EQ(a.coordination_counts, b.coordination_counts);
    EXPECT_EQ(a.local_phi.counts, b.local_phi.counts);
    for (std::size_t c = 0; c < packings.size(); ++c) {
      EXPECT_EQ(std::isnan(a.psi6_mean[c]), std::isnan(b.psi6_mean[c]));
      if (!std::isnan(a.psi6_mean[c])) {
        EXPECT_EQ(a.psi6_mean[c], b.psi6_mean[c]);
      }
    }
  }
  // Each configuration's values are those of analyse_structure on its own.
  const Packing_structure third = analyse_structure(packings[2]);
  EXPECT_EQ(one.region(Structure_region::bulk).mean_coordination[2],
            third.summary(Structure_region::bulk).mean_coordination);
}

TEST(Structure_ensemble, LoadedOneBlockAtATimeGivesTheSameResultsInOrder) {
  // 70 configurations: more than one block of the streamed variant.
  std::vector<Packing> packings;
  for (int k = 0; k < 70; ++k) packings.push_back(square_lattice(3 + k % 4, 1.0 + 0.01 * k));
  std::vector<std::size_t> order;
  std::vector<double> psi6_streamed;
  for (const int threads : {1, 2}) {
    order.clear();
    psi6_streamed.clear();
    for_each_structure(
        packings.size(), [&](std::size_t k) { return packings.at(k); }, {}, threads,
        [&](std::size_t k, const Packing& p, const Packing_structure& s) {
          order.push_back(k);
          EXPECT_EQ(p.x, packings[k].x);
          psi6_streamed.push_back(s.summary(Structure_region::all).mean_coordination);
        });
    ASSERT_EQ(order.size(), packings.size());
    for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], k);
    std::vector<double> expected;
    for_each_structure(packings, {}, {}, threads, [&](std::size_t, const Packing_structure& s) {
      expected.push_back(s.summary(Structure_region::all).mean_coordination);
    });
    EXPECT_EQ(psi6_streamed, expected);
  }
  // A loader's error passes through; an analysis error names the configuration.
  try {
    for_each_structure(
        3, [](std::size_t k) -> Packing { throw Error("file " + std::to_string(k) + " unreadable"); }, {}, 1,
        [](std::size_t, const Packing&, const Packing_structure&) {});
    FAIL();
  } catch (const Error& err) {
    EXPECT_EQ(std::string(err.what()), "file 0 unreadable");
  }
  try {
    for_each_structure(
        2, [](std::size_t k) { return k == 1 ? Packing{} : square_lattice(3); }, {}, 2,
        [](std::size_t, const Packing&, const Packing_structure&) {});
    FAIL();
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("configuration 1"), std::string::npos) << err.what();
  }
}

TEST(Structure_ensemble, BadRequestsAreRefused) {
  const std::vector<Packing> packings{square_lattice(3)};
  const std::vector<Arch_report> none(2);
  EXPECT_THROW(structure_ensemble(packings, {}, none), Error);
  Structure_ensemble_options o;
  o.phi_bins = 0;
  EXPECT_THROW(structure_ensemble(packings, o), Error);
  std::vector<Packing> with_empty{square_lattice(3), Packing{}};
  try {
    structure_ensemble(with_empty);
    FAIL();
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("configuration 1"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace silo::analysis

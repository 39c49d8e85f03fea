// Unclogging protocols and avalanche sequences (core/unclog.h): conservation of
// disks, stable states after every clog, the open outlet under a Monte Carlo
// move, the local shake leaving the rest of the bed in place, reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/check.h"
#include "core/discharge.h"
#include "core/error.h"
#include "core/unclog.h"
#include "support/deposits.h"

namespace silo {
namespace {

Sequence_options sequence_options(Unclog_kind kind, double aperture, std::int64_t clogs) {
  Sequence_options o;
  o.aperture = aperture;
  o.unclog.kind = kind;
  o.unclog.amplitude = 1.5;
  o.max_clogs = clogs;
  o.seed = 7;
  return o;
}

// Every avalanche: the counts add up and the state is a stable packing.
void expect_conserved_and_stable(Unclog_kind kind) {
  Packing p = test::deposit_of(400, 12.0, 3);
  const std::size_t n = p.size();
  std::size_t out = 0, rows = 0;
  const Sequence_result r =
      run_avalanche_sequence(p, sequence_options(kind, 2.6, 8), [&](const Avalanche& a, const Packing& now) {
        out += a.size;
        ++rows;
        EXPECT_EQ(a.remaining, now.size());
        EXPECT_EQ(now.size(), n - out) << "avalanche " << a.index;
        EXPECT_EQ(a.clogged, !disks_over_aperture(now).empty());
        if (a.index > 1 && a.clogged) {
          EXPECT_GT(a.size, 0u) << "a clog after an unclogging that let nothing out";
        }
        const Check_report check = check_packing(now);
        EXPECT_TRUE(check.valid()) << "avalanche " << a.index << ": overlap " << check.max_overlap << ", gap "
                                   << check.max_support_gap << ", unstable " << check.unstable.size();
      });
  EXPECT_EQ(rows, r.avalanches.size());
  EXPECT_EQ(p.size(), n - out);
  ASSERT_FALSE(r.avalanches.empty());
  EXPECT_EQ(r.avalanches.front().attempts, 0);
  if (r.end == Sequence_end::clogs) {
    EXPECT_EQ(r.clogs(), 8u);
  }
  if (r.end == Sequence_end::emptied) {
    EXPECT_FALSE(r.avalanches.back().clogged);
  }
  EXPECT_GE(r.clogs(), 3u);  // a 2.6 d outlet under 400 disks clogs again and again
}

TEST(Unclog, TapSequenceConservesDisksAndEndsEveryAvalancheStable) { expect_conserved_and_stable(Unclog_kind::tap); }
TEST(Unclog, LocalSequenceConservesDisksAndEndsEveryAvalancheStable) {
  expect_conserved_and_stable(Unclog_kind::local);
}

TEST(Unclog, SameSeedSameSequenceOtherSeedAnother) {
  const auto sizes = [](std::uint64_t seed) {
    Packing p = test::deposit_of(300, 12.0, 5);
    Sequence_options o = sequence_options(Unclog_kind::tap, 2.8, 6);
    o.seed = seed;
    std::vector<std::size_t> s;
    for (const Avalanche& a : run_avalanche_sequence(p, o).avalanches) s.push_back(a.size);
    s.push_back(p.size());
    return std::make_pair(s, p.x);
  };
  EXPECT_EQ(sizes(1), sizes(1));
  EXPECT_NE(sizes(1), sizes(2));
}

// Over the opening the base is absent: a disk moved below the base level there
// leaves; beside it the base holds. One sweep (steps up to 1) of a disk 0.05
// above the base level over a 4 d opening: it leaves when the step goes down by
// more than 0.05, probability 1/2 - E[arcsin(0.05 / L) / pi] ~ 0.45.
TEST(Unclog, MonteCarloMoveBelowTheBaseOverTheOpeningLeavesTheSilo) {
  int left = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Packing p;
    p.container.width = 10;
    p.container.aperture = 4;
    p.add_disk(5.0, 0.55, 0.5);               // over the opening, just above the base level
    p.add_disk(1.0, 0.5, 0.5, support_base);  // on the base, away from the opening
    Unclog_options o;
    o.kind = Unclog_kind::local;
    o.amplitude = 2.0;
    o.radius = 5.0;  // both disks shaken
    o.mc_sweeps = 1;
    Rng rng(seed, 0);
    const Unclog_stats s = unclog(p, o, rng);
    EXPECT_EQ(s.shaken, 2u);
    EXPECT_EQ(p.size() + s.removed.size(), 2u);
    if (!s.removed.empty()) {
      ++left;
      EXPECT_EQ(s.removed, std::vector<int>{0});
    }
    const std::size_t base_disk = p.size() - 1;  // disk 1, renumbered 0 if disk 0 left
    EXPECT_GE(p.y[base_disk] - p.r[base_disk], 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_FALSE(p.container.is_over_aperture(p.x[i]) && p.y[i] < p.r[i]);
  }
  EXPECT_GE(left, 15);
  EXPECT_LE(left, 40);
}

TEST(Unclog, TapExpandsTheBedAndClearsEverySupport) {
  Packing p;
  p.container.width = 10;
  p.container.aperture = 2;
  p.add_disk(1.0, 0.5, 0.5, support_base);
  p.add_disk(2.0, 0.5, 0.5, support_base);
  p.add_disk(1.5, 0.5 + std::sqrt(0.75), 0.5, 0, 1);
  Unclog_options o;
  o.kind = Unclog_kind::tap;
  o.amplitude = 1.5;
  o.mc_sweeps = 0;
  Rng rng(1, 0);
  const Unclog_stats s = unclog(p, o, rng);
  EXPECT_EQ(s.shaken, 3u);
  EXPECT_DOUBLE_EQ(p.y[0], 0.75);
  EXPECT_DOUBLE_EQ(p.y[2], 1.5 * (0.5 + std::sqrt(0.75)));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(p.s1[i], support_none);
}

TEST(Unclog, ClosedOutletIsRefused) {
  Packing p = test::deposit_of(50, 8.0, 1);
  Rng rng(1, 0);
  EXPECT_THROW(unclog(p, {}, rng), Error);
}

// The local shake moves only the disks within the radius; the others keep their
// place, and their supports unless a support moved or left.
TEST(Unclog, LocalShakeLeavesTheRestOfTheBedInPlace) {
  Packing p = test::deposit_of(400, 12.0, 3);
  const Discharge_result d = discharge(p, 2.6, {});
  ASSERT_TRUE(d.clogged);
  const Packing before = p;
  Unclog_options o;
  o.kind = Unclog_kind::local;
  o.amplitude = 1.3;
  o.radius = 3.0;
  Rng rng(11, unclog_stream(Unclog_kind::local));
  const Unclog_stats s = unclog(p, o, rng);
  // Map the survivors back to their ids before the shake.
  std::vector<std::size_t> old_id;
  std::vector<char> gone(before.size(), 0);
  for (int id : s.removed) gone[static_cast<std::size_t>(id)] = 1;
  for (std::size_t i = 0; i < before.size(); ++i)
    if (!gone[i]) old_id.push_back(i);
  ASSERT_EQ(old_id.size(), p.size());
  std::size_t inside = 0, moved = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = old_id[k];
    const double dx = before.x[i] - 0.5 * before.container.width, dy = before.y[i];
    if (dx * dx + dy * dy <= 9.0) {
      ++inside;
      moved += p.x[k] != before.x[i] || p.y[k] != before.y[i];
      continue;
    }
    EXPECT_EQ(p.x[k], before.x[i]);
    EXPECT_EQ(p.y[k], before.y[i]);
  }
  EXPECT_EQ(inside + s.removed.size(), s.shaken);
  EXPECT_GT(moved, 0u);
  EXPECT_EQ(s.mc_trials > 0, true);
  // The flow goes on from there and the counts add up.
  const Discharge_result after = discharge(p, 2.6, {});
  EXPECT_EQ(after.initial, before.size() - s.removed.size());
  EXPECT_TRUE(check_packing(p).valid());
}

TEST(Unclog, OptionsAreValidated) {
  Unclog_options o;
  o.amplitude = 1.0;
  EXPECT_THROW(validate_unclog_options(o, Parameter_style::flag), Error);
  o.amplitude = 1.5;
  o.radius = -1;
  EXPECT_THROW(validate_unclog_options(o, Parameter_style::flag), Error);
  o.radius = 0;
  EXPECT_NO_THROW(validate_unclog_options(o, Parameter_style::flag));
  EXPECT_DOUBLE_EQ(unclog_radius(o, 3.0), 4.0);
  EXPECT_EQ(parse_unclog_kind("local", "--unclog"), Unclog_kind::local);
  EXPECT_THROW(parse_unclog_kind("blow", "--unclog"), Error);
  EXPECT_NE(unclog_stream(Unclog_kind::tap), unclog_stream(Unclog_kind::local));
}

}  // namespace
}  // namespace silo

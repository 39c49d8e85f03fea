// The commands as library calls (study/commands.h): the same result as the engine
// calls they stand for, messages named in the caller's style, the header keys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "study/commands.h"
#include "support/error_message.h"

namespace {

using namespace silo;
using namespace silo::study;
using silo::test::error_message;
using testing::HasSubstr;

TEST(Commands, ParameterNamesFollowTheStyle) {
  EXPECT_EQ(parameter_name("radius_min", Parameter_style::flag), "--radius-min");
  EXPECT_EQ(parameter_name("radius_min", Parameter_style::keyword), "radius_min");
  EXPECT_EQ(parameter_name("n", Parameter_style::flag), "--n");
}

TEST(Commands, DepositFillingIsTheFillingDeposited) {
  Deposit_parameters a;
  a.n = 120;
  a.width = 7;
  a.seed = 5;
  a.engine.delta = 0.01;
  const Deposit_outcome out = deposit_filling(a, Parameter_style::keyword);
  Filling_spec spec;
  spec.n = 120;
  spec.width = 7;
  spec.seed = 5;
  spec.delta = 0.01;
  Packing expected = make_filling(spec);
  Deposition_options o;
  o.delta = 0.01;
  o.seed = 5;
  deposit(expected, o);
  EXPECT_EQ(out.packing.x, expected.x);
  EXPECT_EQ(out.packing.y, expected.y);
  EXPECT_EQ(out.packing.s1, expected.s1);
  EXPECT_EQ(out.packing.meta("seed"), "5");
  EXPECT_EQ(out.packing.meta("delta"), "0.01");
  EXPECT_EQ(out.packing.meta("fill_fraction"), "0.3");
  EXPECT_GT(out.result.stats.total_moves(), 0);
}

TEST(Commands, MessagesNameFlagsOrKeywords) {
  Deposit_parameters a;
  a.n = 10;
  a.width = 10;
  a.radius_min = 0.3;
  EXPECT_EQ(error_message([&] { deposit_filling(a, Parameter_style::flag); }),
            "--radius-min and --radius-max need --distribution uniform or gaussian");
  EXPECT_EQ(error_message([&] { deposit_filling(a, Parameter_style::keyword); }),
            "radius_min and radius_max need distribution 'uniform' or 'gaussian'");
  Engine_settings e;
  e.index = "kdtree";
  EXPECT_EQ(error_message([&] { engine_options(e, 1, Parameter_style::keyword); }),
            "index 'kdtree' is not one of grid, delaunay");
  Tap_parameters t;
  t.mc_sweeps = 1LL << 40;
  EXPECT_THAT(error_message([&] { checked_tap_options(t, Parameter_style::flag); }),
              HasSubstr("--mc-sweeps = 1099511627776 must be <= 1000000000"));
}

TEST(Commands, TapSeriesAddsToTheTapCountAndStopsWhenAsked) {
  Deposit_parameters a;
  a.n = 80;
  a.width = 6;
  Packing p = deposit_filling(a, Parameter_style::flag).packing;
  Tap_parameters t;
  t.amplitude = 1.3;
  t.taps = 2;
  t.mc_sweeps = 3;
  const Tap_options options = checked_tap_options(t, Parameter_style::flag);
  std::vector<std::int64_t> seen;
  tap_series(p, t, options, "p", [&](std::int64_t k) { seen.push_back(k); });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(p.meta("taps"), "2");
  EXPECT_EQ(p.meta("amplitude"), "1.3");
  tap_series(p, t, options, "p");
  EXPECT_EQ(p.meta("taps"), "4");
  // A callback that throws stops the series before the tap it precedes.
  const Packing before = p;
  EXPECT_THROW(tap_series(p, t, options, "p", [](std::int64_t) { throw std::runtime_error("stop"); }),
               std::runtime_error);
  EXPECT_EQ(p.y, before.y);
  Packing open = p;
  open.container.aperture = 2;
  EXPECT_EQ(error_message([&] { tap_series(open, t, options, "open.packing"); }),
            "open.packing: has aperture 2; tapping needs a closed base");
}

TEST(Commands, DischargeDepositRecordsTheHeaderKeys) {
  Deposit_parameters a;
  a.n = 150;
  a.width = 8;
  Packing p = deposit_filling(a, Parameter_style::flag).packing;
  EXPECT_EQ(error_message([&] {
              Packing q = p;
              discharge_deposit(q, 9, Deposition_options{}, "d.packing", Parameter_style::keyword);
            }),
            "aperture = 9 must be > 0 and < the container width 8 of d.packing");
  Deposition_options o;
  o.seed = 3;
  const Discharge_result res = discharge_deposit(p, 2.5, o, "d.packing", Parameter_style::flag);
  EXPECT_EQ(p.meta("removed"), std::to_string(res.avalanche()));
  EXPECT_EQ(p.meta("discharge_seed"), "3");
  EXPECT_EQ(p.size() + res.avalanche(), 150u);
}

TEST(Commands, WellFormedPackings) {
  Packing p;
  p.container.width = 4;
  p.add_disk(1, 0.5, 0.5, support_base);
  p.add_disk(2, 0.5, 0.5, support_base);
  EXPECT_NO_THROW(io::require_well_formed(p, "p"));
  Packing q = p;
  q.s1[1] = 7;
  EXPECT_EQ(error_message([&] { io::require_well_formed(q, "q"); }),
            "q: disk 1 has support 7, which is neither a disk id nor a support code");
  q = p;
  q.s1[0] = support_none;
  q.s2[0] = 1;
  EXPECT_EQ(error_message([&] { io::require_well_formed(q, "q"); }), "q: disk 0 has s2 without s1");
  q = p;
  q.s2[0] = support_base;
  EXPECT_EQ(error_message([&] { io::require_well_formed(q, "q"); }), "q: disk 0 has s1 and s2 the same support");
  q = p;
  q.r[1] = -1;
  EXPECT_EQ(error_message([&] { io::require_well_formed(q, "q"); }), "q: disk 1 has radius -1 (must be > 0)");
  q = p;
  q.container.aperture = 4;
  EXPECT_THAT(error_message([&] { io::require_well_formed(q, "q"); }), HasSubstr("aperture 4 must be"));
}

TEST(Commands, FileErrorsKeepTheirErrno) {
  const auto missing = std::filesystem::temp_directory_path() / "silo-no-such-folder" / "x.packing";
  try {
    io::read_packing(missing);
    FAIL() << "no error";
  } catch (const File_error& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_EQ(std::string(e.what()), missing.string() + ": cannot open file");
  }
  try {
    io::write_file_atomically(missing, "x");
    FAIL() << "no error";
  } catch (const File_error& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
  }
  try {
    io::read_file(std::filesystem::temp_directory_path());
    FAIL() << "no error";
  } catch (const File_error& e) {
    EXPECT_EQ(e.error_number(), EISDIR);
  }
}

}  // namespace

namespace {

using namespace silo;
using namespace silo::study;
using silo::test::error_message;
using ::testing::HasSubstr;

Packing small_deposit() {
  Deposit_parameters a;
  a.n = 80;
  a.width = 6;
  return deposit_filling(a, Parameter_style::flag).packing;
}

Tap_parameters tap_parameters(std::int64_t taps) {
  Tap_parameters t;
  t.amplitude = 1.4;
  t.taps = taps;
  t.mc_sweeps = 3;
  t.seed = 11;
  return t;
}

TEST(Commands, ContinuedChainsEqualOneSeriesByteForByte) {
  const Packing start = small_deposit();
  Packing whole = start;
  tap_series(whole, tap_parameters(5), checked_tap_options(tap_parameters(5), Parameter_style::flag), "p");
  Packing step = start;
  tap_series(step, tap_parameters(1), checked_tap_options(tap_parameters(1), Parameter_style::flag), "p");
  for (int k = 1; k < 5; ++k) {
    step = io::parse_packing(io::format_packing(step), "step");  // through the file, as silo tap --continue
    const Tap_parameters t = continue_tap_chain(step, tap_parameters(1), {}, "step", Parameter_style::flag);
    EXPECT_EQ(t.continues->taps, k);
    tap_series(step, t, checked_tap_options(t, Parameter_style::flag), "step");
  }
  EXPECT_EQ(io::format_packing(step), io::format_packing(whole));
  const auto chain = read_tap_chain(whole, "whole");
  ASSERT_TRUE(chain);
  EXPECT_EQ(chain->seed, 11u);
  EXPECT_EQ(chain->taps, 5);
  EXPECT_EQ(chain->mc_sweeps, 3);
  EXPECT_EQ(chain->amplitude, 1.4);
  EXPECT_EQ(whole.meta("chain_engine"), "grid,filtered,lock-step");
  // The stream's position: a generator of seed 11 after the draws of 5 taps differs from a fresh one.
  EXPECT_NE(chain->rng, Rng(11, 0).state());
}

TEST(Commands, ChainsAreRefusedWhenMissingMalformedOrOfOtherSettings) {
  const Packing start = small_deposit();
  EXPECT_FALSE(read_tap_chain(start, "d"));
  EXPECT_THAT(error_message([&] { continue_tap_chain(start, tap_parameters(1), {}, "d.packing", Parameter_style::flag); }),
              HasSubstr("d.packing: carries no chain to continue"));
  Packing p = start;
  tap_series(p, tap_parameters(1), checked_tap_options(tap_parameters(1), Parameter_style::flag), "p");
  Tap_parameters other = tap_parameters(1);
  other.mc_sweeps = 4;
  EXPECT_EQ(error_message([&] { continue_tap_chain(p, other, {.mc_sweeps = true}, "q", Parameter_style::keyword); }),
            "mc_sweeps = 4 differs from the chain's 3 (q); a continued chain keeps its settings, a new seed starts a "
            "new chain");
  // Not given: the chain's value is taken.
  EXPECT_EQ(continue_tap_chain(p, other, {}, "q", Parameter_style::keyword).mc_sweeps, 3);
  other = tap_parameters(1);
  other.amplitude = 1.5;
  EXPECT_THAT(error_message([&] { continue_tap_chain(p, other, {}, "q", Parameter_style::flag); }),
              HasSubstr("--amplitude = 1.5 differs from the chain's 1.4"));
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"chain_rng", "1,2,3,4"}, {"chain_taps", "-1"}, {"chain_seed", "x"}, {"chain_engine", "grid,filtered"}}) {
    Packing bad = p;
    bad.set_meta(key, value);
    EXPECT_EQ(error_message([&] { read_tap_chain(bad, "b"); }),
              "b: header " + key + "=" + value + " is not a chain's value");
  }
  Packing partial = p;
  std::erase_if(partial.metadata, [](const auto& kv) { return kv.first == "chain_rng"; });
  EXPECT_THAT(error_message([&] { read_tap_chain(partial, "b"); }), HasSubstr("no chain_rng="));
  // A discharge ends the chain.
  Packing open = p;
  discharge_deposit(open, 2.0, engine_options({}, 1, Parameter_style::flag), "p", Parameter_style::flag);
  EXPECT_FALSE(read_tap_chain(open, "open"));
  EXPECT_EQ(open.meta("amplitude"), "1.4");
}

}  // namespace

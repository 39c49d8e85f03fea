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

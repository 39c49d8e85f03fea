// Scene files: the shipped scenes load, every kind of bad input gets its one-line
// message naming the file and the key, and scene_to_toml round-trips.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "study/scene_io.h"
#include "support/error_message.h"
#include "support/replaced.h"

namespace {

using silo::study::load_scene;
using silo::study::parse_scene;
using silo::study::Scene;
using silo::study::scene_to_toml;
using silo::test::error_message;
using testing::HasSubstr;
using testing::StartsWith;

const std::filesystem::path scenes = std::filesystem::path(SILO_SOURCE_DIR) / "data" / "scenes";

// A minimal valid scene; tests append or replace lines to break it.
const std::string minimal = R"(
[container]
width = 10.0
aperture = 2.5
[particles]
count = 50
[tapping]
amplitudes = [1.5]
production_taps = 20
)";

using silo::test::replaced;

std::string parse_error(const std::string& text) {
  return error_message([&] { parse_scene(text, "bad.toml"); });
}

// The limits of the later stages, checked when the scene loads and named by their scene key
// (they used to fail after the tapping and discharges, naming the command line's --rho).
TEST(Scene, StageLimitsAndRepeatsAreRefusedAtLoadByTheirKey) {
  EXPECT_EQ(parse_error(minimal + "[analysis]\nrho = 1e-9\n"),
            "bad.toml: analysis.rho = 1e-09 gives 5e+10 rings cells over 5 container.width = 50 (at most 100000); "
            "use analysis.rho >= 5e-04");
  // A wide container with the default rho: 5e6 rings.
  EXPECT_THAT(parse_error(replaced(minimal, "width = 10.0", "width = 1e6") + "[analysis]\n"),
              StartsWith("bad.toml: analysis.rho = 1 gives 5e+06 rings cells over 5 container.width = 5e+06"));
  EXPECT_THAT(parse_error(minimal + "[analysis]\ncone_rho = 1e-9\n"),
              StartsWith("bad.toml: analysis.cone_rho = 1e-09 gives 5e+09 cone-rings cells"));
  EXPECT_THAT(parse_error(minimal + "[analysis]\nheight = 1e9\ncolumn_rho = 1\n"),
              StartsWith("bad.toml: analysis.height = 1e+09 gives 1e+09 column cells"));
  // Without the family, its rho bounds nothing.
  EXPECT_NO_THROW(parse_scene(minimal + "[analysis]\nrho = 1e-9\nfamilies = [\"sectors\"]\n", "ok.toml"));
  EXPECT_EQ(parse_error(minimal + "[analysis]\ndtheta = [1.0, 10.0, 1.0]\n"),
            "bad.toml: analysis.dtheta[2] = 1 is listed twice");
  EXPECT_EQ(parse_error(replaced(minimal, "aperture = 2.5", "aperture = [2.5, 2.5]")),
            "bad.toml: container.aperture[1] = 2.5 is listed twice");
  EXPECT_EQ(parse_error(minimal + "[run]\nname = \"a\\u0000b\"\n"),
            "bad.toml: run.name = \"a\\0b\" must be usable as a file name (no '/', '\\', newline, NUL)");
}

TEST(Scene, ExampleScenesLoad) {
  for (const char* name : {"reference.toml", "quick.toml", "tiny.toml", "clogging.toml"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(load_scene(scenes / name));
  }
}

TEST(Scene, ReferenceSceneIsTheStudyProtocol) {
  const Scene s = load_scene(scenes / "reference.toml");
  EXPECT_EQ(s.particles.count, 1500);
  EXPECT_EQ(s.container.width, 24.78);
  EXPECT_EQ(s.container.apertures, (std::vector<double>{2.5, 2.75}));
  EXPECT_EQ(s.deposition.delta, 0.0062);
  EXPECT_EQ(s.tapping.amplitudes, (std::vector<double>{1.05, 1.1, 1.5, 2.0}));
  EXPECT_EQ(s.tapping.equilibration_taps, 1000);
  EXPECT_EQ(s.tapping.production_taps, 5000);
  EXPECT_EQ(s.tapping.save_every, 10);
  EXPECT_EQ(s.tapping.mc_sweeps, 20);
  ASSERT_TRUE(s.analysis.has_value());
  EXPECT_EQ(s.analysis->rho, 1.0);
  EXPECT_EQ(s.analysis->dtheta, (std::vector<double>{1.0, 10.0}));
  EXPECT_DOUBLE_EQ(s.analysis->cone_rho * silo::study::Scene_analysis::au_per_d, 2.0);
  EXPECT_DOUBLE_EQ(s.analysis->column_rho * silo::study::Scene_analysis::au_per_d, 2.0);
  EXPECT_EQ(s.analysis->families.size(), 5u);
  ASSERT_TRUE(s.structure.has_value());  // the study explains its maps by order: it computes the structure
  EXPECT_EQ(s.structure->psi6, silo::analysis::Psi6_weighting::cell_edges);
}

TEST(Scene, DefaultsOfAMinimalScene) {
  const Scene s = parse_scene(minimal, "min.toml");
  EXPECT_EQ(s.particles.radius, 0.5);
  EXPECT_EQ(s.particles.distribution, silo::Size_distribution::mono);
  EXPECT_EQ(s.deposition.delta, 0.0062);
  EXPECT_EQ(s.deposition.fill_fraction, 0.3);
  EXPECT_EQ(s.deposition.index, silo::geo::Index_kind::grid);
  EXPECT_EQ(s.deposition.numeric, silo::geo::Numeric_mode::filtered);
  EXPECT_EQ(s.tapping.mc_sweeps, 20);
  EXPECT_EQ(s.tapping.equilibration_taps, 1000);
  EXPECT_EQ(s.tapping.save_every, 10);
  EXPECT_EQ(s.tapping.replicas, 1);
  EXPECT_FALSE(s.analysis.has_value());
  EXPECT_EQ(s.run.seed, 1u);
  EXPECT_EQ(s.run.threads, 0);
  EXPECT_TRUE(s.figures.enabled);
  EXPECT_FALSE(s.container.periodic);
}

TEST(Scene, ApertureAsNumberListZeroOrDischargeTable) {
  EXPECT_EQ(parse_scene(minimal, "a").container.apertures, std::vector<double>{2.5});
  EXPECT_EQ(parse_scene(replaced(minimal, "aperture = 2.5", "aperture = [2.5, 3]"), "a").container.apertures,
            (std::vector<double>{2.5, 3.0}));
  EXPECT_TRUE(parse_scene(replaced(minimal, "aperture = 2.5", "aperture = 0"), "a").container.apertures.empty());
  EXPECT_TRUE(parse_scene(replaced(minimal, "aperture = 2.5", ""), "a").container.apertures.empty());
  const auto from_discharge = replaced(minimal, "aperture = 2.5", "") + "[discharge]\naperture = [2.75]\n";
  EXPECT_EQ(parse_scene(from_discharge, "a").container.apertures, std::vector<double>{2.75});
  EXPECT_THAT(parse_error(minimal + "[discharge]\naperture = 3.0\n"), HasSubstr("not both"));
}

TEST(Scene, AnalysisDefaultsFollowTheUnit) {
  const Scene d = parse_scene(minimal + "[analysis]\n", "a");
  ASSERT_TRUE(d.analysis);
  EXPECT_EQ(d.analysis->rho, 1.0);
  EXPECT_DOUBLE_EQ(d.analysis->cone_rho, 2.0 / 1.61);
  const Scene au = parse_scene(minimal + "[analysis]\nunit = \"au\"\n", "a");
  EXPECT_DOUBLE_EQ(au.analysis->rho, 1.61);
  EXPECT_DOUBLE_EQ(au.analysis->cone_rho, 2.0);
  EXPECT_DOUBLE_EQ(au.analysis->to_d(au.analysis->column_rho), 2.0 / 1.61);
  // Without an aperture there is no column to sample.
  const Scene closed = parse_scene(replaced(minimal, "aperture = 2.5", "") + "[analysis]\n", "a");
  EXPECT_EQ(closed.analysis->families.size(), 4u);
  EXPECT_THAT(parse_error(replaced(minimal, "aperture = 2.5", "") + "[analysis]\nfamilies = [\"column\"]\n"),
              HasSubstr("needs an aperture"));
}

TEST(SceneErrors, UnknownKeyNamesSectionAndKey) {
  EXPECT_EQ(parse_error(minimal + "[deposition]\ndelt = 0.01\n"), "bad.toml: unknown key 'deposition.delt'");
  EXPECT_EQ(parse_error(minimal + "[extra]\n"), "bad.toml: unknown key 'extra'");
}

TEST(SceneErrors, WrongTypeNamesKeyAndType) {
  EXPECT_EQ(parse_error(minimal + "[deposition]\ndelta = \"small\"\n"),
            "bad.toml: key 'deposition.delta' must be a number (got string)");
  EXPECT_EQ(parse_error(replaced(minimal, "count = 50", "count = 50.5")),
            "bad.toml: key 'particles.count' must be an integer (got floating-point)");
  EXPECT_EQ(parse_error(replaced(minimal, "amplitudes = [1.5]", "amplitudes = [1.5, \"x\"]")),
            "bad.toml: key 'tapping.amplitudes[1]' must be a number (got string)");
  EXPECT_EQ(parse_error("container = 3\n" + minimal.substr(minimal.find("[particles]"))),
            "bad.toml: key 'container' must be a table (got integer)");
}

TEST(SceneErrors, NegativeDelta) {
  EXPECT_EQ(parse_error(minimal + "[deposition]\ndelta = -1\n"), "bad.toml: deposition.delta = -1 must be > 0");
}

TEST(SceneErrors, AmplitudeNotAboveOne) {
  EXPECT_THAT(parse_error(replaced(minimal, "amplitudes = [1.5]", "amplitudes = [1.5, 1.0]")),
              StartsWith("bad.toml: tapping.amplitudes[1] = 1 must be > 1"));
  EXPECT_THAT(parse_error(replaced(minimal, "amplitudes = [1.5]", "amplitudes = [0.5]")),
              StartsWith("bad.toml: tapping.amplitudes[0] = 0.5 must be > 1"));
}

TEST(SceneErrors, ApertureNotInsideTheWidth) {
  EXPECT_THAT(parse_error(replaced(minimal, "aperture = 2.5", "aperture = 10")),
              StartsWith("bad.toml: container.aperture = 10 must be > 0 and < the container width 10"));
  EXPECT_THAT(parse_error(replaced(minimal, "aperture = 2.5", "aperture = [2.5, -1]")),
              StartsWith("bad.toml: container.aperture[1] = -1 must be > 0"));
}

TEST(SceneErrors, NanIsNotFinite) {
  EXPECT_EQ(parse_error(minimal + "[deposition]\ndelta = nan\n"),
            "bad.toml: deposition.delta = nan must be a finite number");
  EXPECT_EQ(parse_error(replaced(minimal, "width = 10.0", "width = inf")),
            "bad.toml: container.width = inf must be a finite number");
}

TEST(SceneErrors, CountZeroOrAbsurd) {
  EXPECT_EQ(parse_error(replaced(minimal, "count = 50", "count = 0")),
            "bad.toml: particles.count = 0 must be an integer >= 1");
  EXPECT_EQ(parse_error(replaced(minimal, "count = 50", "count = 100000000")),
            "bad.toml: particles.count = 100000000 must be <= 10000000");
}

TEST(SceneErrors, WidthBelowOneDiameter) {
  EXPECT_THAT(parse_error(replaced(replaced(minimal, "width = 10.0", "width = 0.9"), "aperture = 2.5", "")),
              StartsWith("bad.toml: container.width = 0.9 must be >= the largest disk diameter 1"));
}

TEST(SceneErrors, MissingRequiredKey) {
  EXPECT_EQ(parse_error(replaced(minimal, "count = 50", "")), "bad.toml: missing key 'particles.count'");
  EXPECT_EQ(parse_error(replaced(minimal, "[tapping]", "[run]")), "bad.toml: missing section [tapping]");
}

TEST(SceneErrors, OtherRangeRules) {
  EXPECT_THAT(parse_error(minimal + "[deposition]\nindex = \"kd-tree\"\n"),
              HasSubstr("deposition.index = \"kd-tree\" must be one of \"grid\", \"delaunay\""));
  EXPECT_THAT(parse_error(replaced(minimal, "production_taps = 20", "production_taps = 5")),
              HasSubstr("tapping.save_every = 10 must be <= tapping.production_taps = 5"));
  EXPECT_THAT(parse_error(minimal + "[deposition]\nfill_fraction = 0.8\n"),
              StartsWith("bad.toml: deposition.fill_fraction = 0.8 must be > 0 and <= 0.5"));
  EXPECT_THAT(parse_error(replaced(minimal, "count = 50", "count = 50\nradius2 = 0.3")),
              HasSubstr("key 'particles.radius2' is not used by distribution = \"mono\""));
  EXPECT_THAT(parse_error(replaced(minimal, "count = 50",
                                   "count = 50\ndistribution = \"uniform\"\nradius_min = 0.5\nradius_max = 0.4")),
              HasSubstr("particles.radius_min = 0.5 must be <= particles.radius_max = 0.4"));
  EXPECT_THAT(parse_error(minimal + "[analysis]\ndtheta = [200]\n"), HasSubstr("analysis.dtheta[0] = 200"));
  EXPECT_THAT(parse_error(minimal + "[run]\nseed = -3\n"), HasSubstr("run.seed = -3 must be an integer >= 0"));
}

// The whole scene is checked when it loads, with the engine's own rules, so that a
// scene that loads runs to its end (issues #13 and #14: sigma = 0 used to load and
// die after ensembles/ was written; dtheta = 7 after all of tapping).
TEST(SceneErrors, WholeSceneIsValidatedAtLoad) {
  const std::string gaussian =
      "count = 50\ndistribution = \"gaussian\"\nsigma = 0.0\nmean = 0.5\nradius_min = 0.4\nradius_max = 0.6";
  EXPECT_THAT(parse_error(replaced(minimal, "count = 50", gaussian)),
              StartsWith("bad.toml: particles.sigma = 0 must be > 0"));
  EXPECT_THAT(parse_error(replaced(minimal, "count = 50", replaced(gaussian, "sigma = 0.0", "sigma = nan"))),
              StartsWith("bad.toml: particles.sigma = nan must be > 0"));
  EXPECT_THAT(parse_error(replaced(
                  minimal, "count = 50",
                  replaced(replaced(gaussian, "sigma = 0.0", "sigma = 0.05"), "radius_min = 0.4", "radius_min = 0.6"))),
              StartsWith("bad.toml: particles.radius_min = 0.6 must be < particles.radius_max = 0.6"));
  // The mean may lie outside the truncation, as in the engine (the mass piles up at radius_max).
  EXPECT_NO_THROW(
      parse_scene(replaced(minimal, "count = 50",
                           replaced(replaced(gaussian, "sigma = 0.0", "sigma = 0.05"), "mean = 0.5", "mean = 0.7")),
                  "ok.toml"));
  EXPECT_NO_THROW(
      parse_scene(replaced(minimal, "count = 50", replaced(gaussian, "sigma = 0.0", "sigma = 0.05")), "ok.toml"));
  EXPECT_THAT(parse_error(minimal + "[analysis]\ndtheta = [7.0]\n"),
              StartsWith("bad.toml: analysis.dtheta[0] = 7 must divide 180 degrees"));
  EXPECT_THAT(parse_error(minimal + "[run]\nthreads = 100000\n"),
              StartsWith("bad.toml: run.threads = 100000 must be an integer in [0, 1024]"));
  EXPECT_EQ(parse_error(minimal + "[deposition]\ndelta = 2.0\n"),
            "bad.toml: deposition.delta = 2 must be <= 1 (diameter)");
  EXPECT_EQ(parse_error(replaced(minimal, "production_taps = 20", "production_taps = 9223372036854775807")),
            "bad.toml: tapping.production_taps = 9223372036854775807 must be <= 1000000000");
  EXPECT_EQ(parse_error(replaced(minimal, "production_taps = 20",
                                 "production_taps = 20\nequilibration_taps = "
                                 "9223372036854775806")),
            "bad.toml: tapping.equilibration_taps = 9223372036854775806 must be <= 1000000000");
  EXPECT_EQ(parse_error(replaced(minimal, "production_taps = 20", "production_taps = 20\nmc_sweeps = 4294967316")),
            "bad.toml: tapping.mc_sweeps = 4294967316 must be <= 1000000000");
  EXPECT_EQ(parse_error(replaced(minimal, "production_taps = 20", "production_taps = 20\nreplicas = 1000000")),
            "bad.toml: tapping.replicas = 1000000 must be <= 100000");
  EXPECT_EQ(parse_error(replaced(minimal, "amplitudes = [1.5]", "amplitudes = [1.5, 2.0, 1.5]")),
            "bad.toml: tapping.amplitudes[2] = 1.5 is listed twice");
  EXPECT_THAT(parse_error(replaced(minimal, "amplitudes = [1.5]", "amplitudes = [1e15]")),
              StartsWith("bad.toml: tapping.amplitudes[0] = 1e+15 must be <= 100"));
  // One rule for the width, as the engine's: the largest disk fits, equality is one column.
  EXPECT_NO_THROW(parse_scene(replaced(replaced(minimal, "width = 10.0", "width = 1.0"), "aperture = 2.5", ""), "ok"));
  // Scenes built in code go through the same check (run_study calls it before writing).
  Scene s = parse_scene(minimal, "ok.toml");
  EXPECT_NO_THROW(silo::study::validate_scene(s, "code"));
  // A parsed scene carries the values its one validation passed; a change in code
  // (even one that is valid) makes study_work_job validate it, and undoing it does not.
  EXPECT_TRUE(silo::study::scene_is_validated(s));
  EXPECT_TRUE(silo::study::scene_is_validated(Scene(s)));
  s.deposition.delta = 1e-3;
  EXPECT_FALSE(silo::study::scene_is_validated(s));
  s.deposition.delta = parse_scene(minimal, "ok.toml").deposition.delta;
  EXPECT_TRUE(silo::study::scene_is_validated(s));
  EXPECT_FALSE(silo::study::scene_is_validated(Scene{}));
  s.particles.distribution = silo::Size_distribution::gaussian;
  s.particles.mean = 0.5, s.particles.radius_min = 0.4, s.particles.radius_max = 0.6, s.particles.sigma = 0;
  EXPECT_THAT(error_message([&] { silo::study::validate_scene(s, "code"); }),
              StartsWith("code: particles.sigma = 0 must be > 0"));
  s.particles.sigma = 0.05;
  s.run.threads = 5000;
  EXPECT_THAT(error_message([&] { silo::study::validate_scene(s, "code"); }), StartsWith("code: run.threads = 5000"));
}

TEST(SceneErrors, MalformedTomlGivesTheLine) {
  const std::string text = "[container]\nwidth = 10.0\n\n[particles\ncount = 4\n";
  const std::string msg = parse_error(text);
  EXPECT_THAT(msg, StartsWith("bad.toml:4: "));
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

// Found by fuzz/fuzz_scene_loader.cpp: toml++ 3.3 asserts (or, in clang release
// builds, runs into undefined behaviour) on these headers; the loader rejects them first.
TEST(SceneErrors, FuzzRegressionMalformedTableHeaders) {
  EXPECT_EQ(parse_error("[container]\nwidth = 10.0\n[|apping]\n"),
            "bad.toml:3: table header must start with a key, got '|'");
  EXPECT_THAT(parse_error("[&"), StartsWith("bad.toml:1: table header must start with a key"));
  EXPECT_THAT(parse_error("\xEF\xBB\xBF  [[ [1]]]\n"), StartsWith("bad.toml:1: table header must start with a key"));
  EXPECT_THAT(parse_error("[[[1]]]"), StartsWith("bad.toml:1: table header must start with a key"));
  EXPECT_EQ(parse_error("[\ncount = 5\n"), "bad.toml:1: table header must start with a key, got the line end");
  EXPECT_THAT(parse_error("x = 1\n[[ "), StartsWith("bad.toml:2: table header must start with a key"));
  // Valid headers with indentation, quotes and spaces still reach toml++.
  EXPECT_NO_THROW(
      parse_scene("  [ container ]\nwidth = 10.0\n[\"particles\"]\ncount = 5\n[tapping]\n"
                  "amplitudes = [\n  1.5,\n]\nproduction_taps = 10\n",
                  "ok.toml"));
}

// Found by fuzz/fuzz_scene_loader.cpp: toml++ 3.3 reaches undefined behaviour on
// some non-ASCII code points outside strings; the loader rejects them first.
TEST(SceneErrors, FuzzRegressionNonAsciiOutsideStrings) {
  EXPECT_EQ(parse_error("\xcd\xaf"
                        "contain\\r\nwilth @ = 3\n"),
            "bad.toml:1: non-ASCII character outside a string or comment");
  EXPECT_EQ(parse_error(minimal + "[run]\nseed = 1 \xc3\xa9\n"),
            "bad.toml:11: non-ASCII character outside a string or comment");
  // Inside strings (all four kinds) and comments non-ASCII text is fine.
  const Scene s = parse_scene(minimal + "# d\xc3\xa9p\xc3\xb4t\n[run]\nname = \"caf\xc3\xa9 \\\" #\"\n", "ok.toml");
  EXPECT_EQ(s.run.name, "caf\xc3\xa9 \" #");
  EXPECT_NO_THROW(parse_scene(minimal + "[run]\nname = '\xc3\xa9'\n", "ok.toml"));
  EXPECT_NO_THROW(parse_scene(minimal + "[run]\nname = \"\"\"\xc3\xa9\\\n  x\"\"\"\n", "ok.toml"));
  EXPECT_NO_THROW(parse_scene(minimal + "[run]\nname = \'\'\'\xc3\xa9\'\'\'\n", "ok.toml"));
}

// Found by fuzz/fuzz_scene_loader.cpp: a debug assertion of toml++ 3.3 inside
// parse_array (not guarded here, see docs/reliability.md); the normal build
// reports a clean error with the line.
TEST(SceneErrors, FuzzRegressionArrayValueTerminator) {
  EXPECT_THAT(parse_error(minimal + "[analysis]\nfamilies = [\"rings\", }sectors\"]\n"), StartsWith("bad.toml:11: "));
}

TEST(Scene, StructureSectionIsOptionalWithTheDefaultsOfSiloStructure) {
  EXPECT_FALSE(parse_scene(minimal, "a").structure.has_value());
  const Scene s = parse_scene(minimal + "[structure]\n", "a");
  ASSERT_TRUE(s.structure.has_value());
  EXPECT_EQ(s.structure->psi6, silo::analysis::Psi6_weighting::cell_edges);
  EXPECT_EQ(s.structure->contact_tolerance, 1e-9);
  EXPECT_EQ(s.structure->wall_band, 2.0);
  EXPECT_EQ(s.structure->bulk_margin, 2.0);
  EXPECT_EQ(s.structure->local_phi_bins, 100);
  const Scene t = parse_scene(minimal +
                                  "[structure]\npsi6 = \"contacts\"\ncontact_tolerance = 0.05\nwall_band = 0\n"
                                  "bulk_margin = 3\nlocal_phi_bins = 40\n",
                              "a");
  EXPECT_EQ(t.structure->psi6, silo::analysis::Psi6_weighting::contacts);
  EXPECT_EQ(t.structure->contact_tolerance, 0.05);
  EXPECT_EQ(t.structure->wall_band, 0.0);
  EXPECT_EQ(t.structure->bulk_margin, 3.0);
  EXPECT_EQ(t.structure->local_phi_bins, 40);
}

TEST(SceneErrors, StructureKeysNameFileAndKey) {
  const std::string s = minimal + "[structure]\n";
  EXPECT_EQ(parse_error(s + "psi_6 = \"contacts\"\n"), "bad.toml: unknown key 'structure.psi_6'");
  EXPECT_EQ(parse_error(s + "psi6 = \"hexatic\"\n"),
            "bad.toml: structure.psi6 = \"hexatic\" must be one of \"cell-edges\", \"cell-neighbors\", \"contacts\"");
  EXPECT_EQ(parse_error(s + "contact_tolerance = \"tight\"\n"),
            "bad.toml: key 'structure.contact_tolerance' must be a number (got string)");
  EXPECT_THAT(parse_error(s + "contact_tolerance = -1e-9\n"), StartsWith("bad.toml: structure.contact_tolerance = "));
  EXPECT_THAT(parse_error(s + "wall_band = -2\n"), StartsWith("bad.toml: structure.wall_band = -2"));
  EXPECT_THAT(parse_error(s + "bulk_margin = nan\n"), StartsWith("bad.toml: structure.bulk_margin = nan"));
  EXPECT_THAT(parse_error(s + "local_phi_bins = 0\n"), StartsWith("bad.toml: structure.local_phi_bins = 0"));
  EXPECT_EQ(parse_error(s + "local_phi_bins = 100000000\n"),
            "bad.toml: structure.local_phi_bins = 100000000 must be <= 10000");
  EXPECT_EQ(parse_error(s + "local_phi_bins = 2.5\n"),
            "bad.toml: key 'structure.local_phi_bins' must be an integer (got floating-point)");
  EXPECT_EQ(parse_error("structure = true\n" + minimal), "bad.toml: key 'structure' must be a table (got boolean)");
}

TEST(SceneErrors, EveryMessageIsOneLine) {
  for (const std::string& bad :
       {minimal + "[x]\n", minimal + "[deposition]\ndelta = -1\n", std::string("a = \"\n"), std::string("= 3")}) {
    const std::string msg = parse_error(bad);
    EXPECT_THAT(msg, StartsWith("bad.toml")) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(SceneErrors, LoadSceneNamesAMissingFile) {
  EXPECT_THAT(error_message([] { load_scene("/nonexistent/scene.toml"); }), HasSubstr("/nonexistent/scene.toml"));
}

TEST(SceneRoundTrip, ExampleScenes) {
  for (const char* name : {"reference.toml", "quick.toml", "tiny.toml", "clogging.toml"}) {
    SCOPED_TRACE(name);
    const Scene s = load_scene(scenes / name);
    const std::string text = scene_to_toml(s);
    EXPECT_EQ(parse_scene(text, "roundtrip.toml"), s) << text;
    EXPECT_EQ(scene_to_toml(parse_scene(text, "roundtrip.toml")), text);
  }
}

TEST(SceneRoundTrip, EveryDistributionAndOptionalKey) {
  Scene s = parse_scene(minimal, "a");
  s.container.periodic = true;
  s.container.apertures = {0.1, 2.5, 9.999999999999998};
  s.deposition = {1e-5, 0.25, silo::geo::Index_kind::delaunay,
                  silo::geo::Numeric_mode::extended};
  s.tapping.amplitudes = {1.0000000000000002, 3};
  s.tapping.equilibration_taps = 0;
  s.tapping.mc_sweeps = 0;
  s.run = {123456789012345, 4, "my \"run\"\tname é"};
  s.figures.enabled = false;
  silo::study::Scene_analysis a;
  a.unit = silo::study::Scene_analysis::Unit::au;
  a.height = 33.3;
  a.families = {"column", "rings"};
  s.analysis = a;
  s.structure = silo::study::Scene_structure{silo::analysis::Psi6_weighting::cell_neighbors, 0.0625, 1.5, 0, 7};
  using D = silo::Size_distribution;
  for (D d : {D::mono, D::bidisperse, D::uniform, D::gaussian}) {
    s.particles = silo::study::Scene_particles{};
    s.particles.count = 77;
    s.particles.distribution = d;
    if (d == D::bidisperse) s.particles.radius2 = 0.35, s.particles.fraction2 = 0.5;
    if (d == D::uniform) s.particles.radius_min = 0.4, s.particles.radius_max = 0.6;
    if (d == D::gaussian)
      s.particles.mean = 0.5, s.particles.sigma = 0.05, s.particles.radius_min = 0.4, s.particles.radius_max = 0.6;
    SCOPED_TRACE(silo::to_string(d));
    const std::string text = scene_to_toml(s);
    EXPECT_EQ(parse_scene(text, "roundtrip.toml"), s) << text;
  }
}

}  // namespace

namespace {

// [tapping] equilibration, store and target_sem (docs/statistics.md): loaded, written
// back, and rejected with the file and the key before any output.
TEST(SceneProtocolOptions, LoadAndRoundTrip) {
  const Scene plain = parse_scene(minimal, "a");
  using Protocol = silo::study::Ensemble_protocol;
  EXPECT_EQ(plain.tapping.equilibration, Protocol::Equilibration::fixed);
  EXPECT_EQ(plain.tapping.store, Protocol::Store::every);
  EXPECT_FALSE(plain.tapping.target_sem.has_value());
  const Scene s = parse_scene(
      replaced(minimal, "production_taps = 20",
               "production_taps = 20\nequilibration = \"auto\"\nstore = \"decorrelated\"\ntarget_sem = 2e-4"),
      "a");
  EXPECT_EQ(s.tapping.equilibration, Protocol::Equilibration::automatic);
  EXPECT_EQ(s.tapping.store, Protocol::Store::decorrelated);
  EXPECT_EQ(s.tapping.target_sem, 2e-4);
  EXPECT_EQ(parse_scene(scene_to_toml(s), "roundtrip.toml"), s);
  EXPECT_EQ(parse_scene(scene_to_toml(plain), "roundtrip.toml"), plain);
}

TEST(SceneProtocolOptions, BadValuesNameTheFileAndTheKey) {
  const auto with = [](const std::string& lines) {
    return parse_error(replaced(minimal, "production_taps = 20", "production_taps = 20\n" + lines));
  };
  EXPECT_THAT(with("equilibration = \"sometimes\""),
              StartsWith("bad.toml: tapping.equilibration = \"sometimes\" must be one of \"fixed\", \"auto\""));
  EXPECT_THAT(with("equilibration = 1000"), HasSubstr("key 'tapping.equilibration' must be a string"));
  EXPECT_THAT(with("store = \"all\""),
              StartsWith("bad.toml: tapping.store = \"all\" must be one of \"every\", \"decorrelated\""));
  EXPECT_THAT(with("target_sem = -1e-4"), StartsWith("bad.toml: tapping.target_sem"));
  EXPECT_THAT(with("target_sem = 0"), StartsWith("bad.toml: tapping.target_sem"));
  EXPECT_THAT(with("target_sem = \"small\""), HasSubstr("key 'tapping.target_sem' must be a number"));
  EXPECT_THAT(with("equilibration = \"auto\"\nequilibration_taps = 10"),
              StartsWith("bad.toml: tapping.equilibration_taps = 10 must be >= 20 with tapping.equilibration = "
                         "\"auto\""));
}

// [discharge]: mode "single" (the default) writes no [discharge] table (scene.toml as before
// the keys existed); "sequence" reads and writes its keys, and the defaults are those documented.
TEST(Scene, DischargeModeKeys) {
  const Scene single = parse_scene(minimal, "a.toml");
  EXPECT_EQ(single.discharge.mode, silo::study::Scene_discharge::Mode::single);
  EXPECT_EQ(scene_to_toml(single).find("[discharge]"), std::string::npos);
  std::string text = minimal;
  text.replace(text.find("[particles]"), 11,
               "[discharge]\nmode = \"sequence\"\nunclog = \"local\"\nunclog_radius = 3.5\nmax_avalanches = 7\n"
               "[particles]");
  const Scene s = parse_scene(text, "b.toml");
  EXPECT_EQ(s.discharge.mode, silo::study::Scene_discharge::Mode::sequence);
  EXPECT_EQ(s.discharge.unclog, silo::Unclog_kind::local);
  EXPECT_EQ(s.discharge.unclog_amplitude, 1.5);
  EXPECT_EQ(s.discharge.unclog_radius, 3.5);
  EXPECT_EQ(s.discharge.max_avalanches, 7);
  EXPECT_EQ(parse_scene(scene_to_toml(s), "c.toml"), s);
  const Scene clogging = load_scene(scenes / "clogging.toml");
  EXPECT_EQ(clogging.discharge.mode, silo::study::Scene_discharge::Mode::sequence);
  EXPECT_GE(clogging.container.apertures.size(), 3u);
  EXPECT_EQ(clogging.particles.count, 1500);
}

}  // namespace

// The pieces of multi-process jobs that need no MPI: the dynamic scheduler
// (dependencies, list order), the discharge names of replicas, the planned
// deposit files against the ones a run stores.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "study/discharge_folder.h"
#include "study/ensemble_folder.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "study/work_job.h"
#include "support/error_message.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

TEST(UnitScheduler, HandsOutReadyUnitsInListOrderAndWaitsForNeeds) {
  // 0, 1: chains; 2, 3 need 0; 4 needs 1.
  Unit_scheduler s(std::vector<std::vector<std::size_t>>{{}, {}, {0}, {0}, {1}});
  EXPECT_EQ(s.next(), 0u);
  EXPECT_EQ(s.next(), 1u);
  EXPECT_EQ(s.next(), std::nullopt);  // 2..4 wait for the chains
  s.done(1);
  EXPECT_EQ(s.next(), 4u);  // 4's chain finished first
  EXPECT_EQ(s.next(), std::nullopt);
  s.done(0);
  EXPECT_EQ(s.next(), 2u);
  EXPECT_EQ(s.next(), 3u);
  EXPECT_FALSE(s.all_done());
  for (std::size_t u : {2u, 3u, 4u}) s.done(u);
  EXPECT_TRUE(s.all_done());
  EXPECT_EQ(s.finished(), 5u);
  EXPECT_EQ(s.next(), std::nullopt);
  EXPECT_THROW(s.done(2), Error);  // reported twice
}

TEST(UnitScheduler, RefusesImpossibleNeeds) {
  using Needs = std::vector<std::vector<std::size_t>>;
  EXPECT_THROW(Unit_scheduler(Needs{{1}, {5}}), Error);  // no unit 5
  EXPECT_THROW(Unit_scheduler(Needs{{0}}), Error);       // a unit needing itself
}

TEST(DischargeOutputNames, PlainStemsUnlessTheyCollideThenTheChainFolder) {
  EXPECT_EQ(
      discharge_output_names({"e/A1.1_r0/deposit_000010.csv", "e/A1.1_r0/deposit_000020.csv"}, 2.5),
      (std::vector<std::string>{"deposit_000010.discharge-D2.5.packing", "deposit_000020.discharge-D2.5.packing"}));
  EXPECT_EQ(discharge_output_names({"e/A1.1_r0/deposit_000010.csv", "e/A1.1_r1/deposit_000010.csv"}, 2.5),
            (std::vector<std::string>{"A1.1_r0_deposit_000010.discharge-D2.5.packing",
                                      "A1.1_r1_deposit_000010.discharge-D2.5.packing"}));
  EXPECT_THROW(discharge_output_names({"e/a/d.csv", "e/a/d.csv"}, 2.5), Error);  // the same file twice
  EXPECT_THROW(discharge_output_names({"e/a,b/d.csv"}, 2.5), Error);             // a comma in the CSV
}

TEST(StudyWorkJob, DischargesNeedTheChainThatStoresTheirDeposit) {
  Study st;
  st.scene.tapping.amplitudes = {1.5, 2.0};
  st.scene.tapping.replicas = 2;
  st.scene.tapping.equilibration_taps = 2;
  st.scene.tapping.production_taps = 4;
  st.scene.tapping.save_every = 2;
  st.scene.container.apertures = {2.5, 3.0};
  st.out = "unused";
  const Work_job job = study_work_job(st);
  // 4 chains, then 2 amplitudes x 2 apertures x (2 replicas x 2 stored deposits), the
  // analysis of each amplitude, the report's viewer, and the figures in 2 x 2 parts.
  ASSERT_EQ(job.units.size(), 4u + 2 * 2 * 4 + 2 + 1 + 4);
  // The chains of the larger (costlier) amplitude first.
  EXPECT_EQ(job.units[0], "chain A2_r0");
  EXPECT_EQ(job.units[1], "chain A2_r1");
  EXPECT_EQ(job.units[3], "chain A1.5_r1");
  for (std::size_t u = 0; u < 4; ++u) EXPECT_TRUE(job.needs[u].empty());
  // Amplitude 2.0, aperture 3.0: deposits 0, 1 of replica 0 (unit 0), 2, 3 of replica 1 (unit 1).
  const std::size_t first = 4 + 8 + 4;
  EXPECT_EQ(job.units[first], "discharge A2 D=3 #0");
  EXPECT_EQ(job.needs[first], std::vector<std::size_t>{0});
  EXPECT_EQ(job.needs[first + 1], std::vector<std::size_t>{0});
  EXPECT_EQ(job.needs[first + 2], std::vector<std::size_t>{1});
  EXPECT_EQ(job.needs[first + 3], std::vector<std::size_t>{1});
  // Amplitude 1.5, aperture 2.5, replica 1: unit 3.
  EXPECT_EQ(job.units[4 + 2], "discharge A1.5 D=2.5 #2");
  EXPECT_EQ(job.needs[4 + 2], std::vector<std::size_t>{3});
  // The analysis of A = 1.5 needs its chains (units 2, 3) and its 8 discharges (4..11).
  const std::size_t analysis = 4 + 16;
  EXPECT_EQ(job.units[analysis], "analysis A1.5");
  std::vector<std::size_t> needs{2, 3};
  for (std::size_t u = 4; u < 12; ++u) needs.push_back(u);
  EXPECT_EQ(job.needs[analysis], needs);
  EXPECT_EQ(job.units[analysis + 1], "analysis A2");
  // The report and every part of the figures need both analyses.
  EXPECT_EQ(job.units[analysis + 2], "report");
  EXPECT_EQ(job.units[analysis + 3], "figures 1/4");
  for (std::size_t u = analysis + 2; u < job.units.size(); ++u)
    EXPECT_EQ(job.needs[u], (std::vector<std::size_t>{analysis, analysis + 1})) << job.units[u];
}

// Runs a job's units in one process, in the scheduler's order (what the MPI
// coordinator does with one slot), without `finish`.
void run_units(const Work_job& job) {
  job.prepare();
  Unit_scheduler s(job.needs);
  while (const auto u = s.next()) {
    job.run_unit(*u, Run_control{});
    s.done(*u);
  }
  ASSERT_TRUE(s.all_done());
}

Study tiny_study(const std::filesystem::path& out) {
  std::string text = test::slurp(std::filesystem::path(SILO_SOURCE_DIR) / "data" / "scenes" / "tiny.toml");
  text.replace(text.find("aperture = 2.5"), 14, "aperture = 1.6");  // discharges that clog
  text.replace(text.find("save_every = 2"), 14, "save_every = 2\nreplicas = 2");
  text += "\n[structure]\nlocal_phi_bins = 20\n";
  Study st;
  st.scene = parse_scene(text, "tiny.toml");
  st.out = out;
  return st;
}

TEST(StudyWorkJob, FinishedAnalysisUnitsAreKeptAndGiveTheFilesOfOneProcess) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_dir("analysis_units");
  Study one = tiny_study(dir / "one");
  run_study(one);
  EXPECT_FALSE(fs::exists(dir / "one" / "analysis"));  // removed once the study is written

  Study st = tiny_study(dir / "units");
  const Work_job job = study_work_job(st);
  run_units(job);
  const fs::path cache = dir / "units" / "analysis" / "A1.5.bin";
  ASSERT_TRUE(fs::exists(cache));
  // Damage every discharged state and stored deposit: a finished analysis unit, run
  // again (a resumed job), and `finish` must not read them.
  std::size_t damaged = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "units"))
    if (e.path().extension() == ".packing" || e.path().filename().string().rfind("deposit_", 0) == 0) {
      std::ofstream(e.path()) << "damaged\n";
      ++damaged;
    }
  ASSERT_EQ(damaged, 2u * 2 * 2);  // 2 replicas x 2 stored deposits, each discharged once
  for (std::size_t u = 0; u < job.units.size(); ++u)
    if (job.units[u] == "analysis A1.5") job.run_unit(u, Run_control{});
  const std::string bytes = test::slurp(cache);
  job.finish(Run_control{});
  EXPECT_FALSE(fs::exists(dir / "units" / "analysis"));
  for (const char* file : {"summary.json", "index.html", "structure/configurations.csv", "structure/distributions.csv",
                           "discharges/A1.5/discharge-D1.6.csv"})
    EXPECT_EQ(test::slurp(dir / "units" / file), test::slurp(dir / "one" / file)) << file;
  // A damaged analysis file is reported, not taken for a result.
  fs::create_directories(cache.parent_path());
  std::ofstream(cache, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    job.finish(Run_control{});
    FAIL() << "a truncated analysis file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("A1.5.bin: truncated"), std::string::npos) << e.what();
  }
}

TEST(PlanDeposits, NamesTheFilesOfTheManifestInItsOrder) {
  Study st;
  st.scene.tapping.amplitudes = {1.5};
  st.scene.tapping.replicas = 2;
  st.scene.tapping.equilibration_taps = 1;
  st.scene.tapping.production_taps = 4;
  st.scene.tapping.save_every = 2;
  st.out = "o";
  plan_deposits(st);
  ASSERT_EQ(st.amplitudes.size(), 1u);
  const std::vector<std::filesystem::path> expect{
      "o/ensembles/A1.5_r0/deposit_000003.csv", "o/ensembles/A1.5_r0/deposit_000005.csv",
      "o/ensembles/A1.5_r1/deposit_000003.csv", "o/ensembles/A1.5_r1/deposit_000005.csv"};
  EXPECT_EQ(st.amplitudes[0].deposit_files, expect);
}

TEST(StudyWorkJob, ChainsThatDecideWhatTheyStoreLeaveTheDischargesToTheAnalysisUnits) {
  for (int variant = 0; variant < 3; ++variant) {
    Study st;
    st.scene.tapping.amplitudes = {1.5, 2.0};
    st.scene.tapping.replicas = 2;
    st.scene.tapping.equilibration_taps = 40;
    st.scene.tapping.production_taps = 40;
    st.scene.tapping.save_every = 2;
    using Protocol = Ensemble_protocol;
    if (variant == 0) st.scene.tapping.equilibration = Protocol::Equilibration::automatic;
    if (variant == 1) st.scene.tapping.store = Protocol::Store::decorrelated;
    if (variant == 2) st.scene.tapping.target_sem = 1e-3;
    st.scene.container.apertures = {2.5};
    st.scene.figures.enabled = false;
    st.out = "unused";
    plan_deposits(st);
    ASSERT_EQ(st.amplitudes.size(), 2u);
    for (const auto& a : st.amplitudes) EXPECT_TRUE(a.deposit_files.empty());
    // The 4 chains, no discharge unit; each amplitude's analysis needs its own 2 chains
    // (it discharges what they stored); the report needs both analyses.
    const Work_job job = study_work_job(st);
    const std::vector<std::string> units{"chain A2_r0",  "chain A2_r1", "chain A1.5_r0", "chain A1.5_r1",
                                         "analysis A1.5", "analysis A2", "report"};
    ASSERT_EQ(job.units, units) << "variant " << variant;
    EXPECT_EQ(job.needs[4], (std::vector<std::size_t>{2, 3}));
    EXPECT_EQ(job.needs[5], (std::vector<std::size_t>{0, 1}));
    EXPECT_EQ(job.needs[6], (std::vector<std::size_t>{4, 5}));
  }
}

// A study always taps: a scene built in code without amplitudes is refused before
// anything is planned, with the message of a scene file without them.
TEST(StudyWorkJob, ASceneWithoutAmplitudesIsRefused) {
  Study st;
  st.out = "unused";
  try {
    study_work_job(st);
    FAIL() << "a scene without amplitudes was planned";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "scene: tapping.amplitudes must list at least one amplitude");
  }
  EXPECT_FALSE(std::filesystem::exists("unused"));
}

// A loaded scene is validated at its load only; one changed in code afterwards is
// validated again before planning, its messages named after run.name.
TEST(StudyWorkJob, ASceneChangedAfterItsLoadIsValidatedAgain) {
  Study st = tiny_study("unused");
  ASSERT_TRUE(scene_is_validated(st.scene));
  st.scene.run.name = "changed";
  st.scene.tapping.amplitudes = {1.5, 1.5};
  EXPECT_EQ(test::error_message([&] { study_work_job(st); }), "changed: tapping.amplitudes[1] = 1.5 is listed twice");
  EXPECT_FALSE(std::filesystem::exists("unused"));
}

TEST(ChainUnits, ADamagedCheckpointIsReportedByItsOwnChainsUnit) {
  namespace fs = std::filesystem;
  Ensemble_folder_options o;
  o.out = test::temp_dir("chain_units") / "ens";
  o.amplitudes = {1.5};
  o.replicas = 2;
  o.protocol.equilibration_taps = 1;
  o.protocol.production_taps = 2;
  o.protocol.save_every = 1;
  o.protocol.mc_sweeps = 2;
  o.start.n = 30;
  o.start.container.width = 6;
  o.start_description = "random filling";
  o.chains = {0};
  EXPECT_FALSE(run_ensemble_folder(o).complete);  // chain 1 not run yet
  o.chains = {1};
  EXPECT_TRUE(run_ensemble_folder(o).complete);  // the last chain's unit writes the manifest
  fs::remove(o.out / "manifest.csv");
  std::ofstream(o.out / "A1.5_r1" / "checkpoint.csv") << "damaged\n";
  // Chain 0's unit is not blamed: chain 1 counts as unfinished, no manifest.
  o.chains = {0};
  EXPECT_FALSE(run_ensemble_folder(o).complete);
  EXPECT_FALSE(fs::exists(o.out / "manifest.csv"));
  // Chain 1's unit reports its file.
  o.chains = {1};
  try {
    run_ensemble_folder(o);
    FAIL() << "a damaged checkpoint was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("A1.5_r1/checkpoint.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace silo::study

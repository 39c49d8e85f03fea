// End-to-end test of `silo stats`: the fields of docs/formats.md for a series file, the verdicts
// (stationary, drifting with the tap of the jump, frozen by values and by positions), the
// same numbers as the library, and one-line errors naming the file, line or column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/statistics.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "core/random.h"
#include "support/synthetic_series.h"
#include "support/test_util.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using silo::test::run_silo;

// phi_bulk of a chain: AR(1) about `level` (phi = 0.8, marginal sd ~0.0017), taps from 0.
std::vector<double> chain(std::uint64_t seed, std::size_t n, double level) {
  silo::Rng rng(seed, 0);
  return silo::test::ar1_series(rng, n, 0.8, level, 0.001);
}

std::string series_csv(const std::vector<double>& phi, std::size_t first_tap = 0) {
  std::string s = "tap,phi_bulk,phi_global\n";
  for (std::size_t i = 0; i < phi.size(); ++i)
    s += std::to_string(first_tap + i) + "," + silo::format_double(phi[i]) + "," + silo::format_double(phi[i] - 0.04) +
         "\n";
  return s;
}

class Stats_cli : public ::testing::Test {
 protected:
  fs::path dir = silo::test::temp_dir("stats");
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
  json stats(const std::string& args) {
    const auto r = run_silo("stats " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  }
  std::string error_of(const std::string& args) {
    const auto r = run_silo("stats " + args);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(silo::test::count_lines(r.err), 1) << r.err;
    return r.err;
  }
};

TEST_F(Stats_cli, StationarySeriesHasTheContractFieldsAndTheLibraryNumbers) {
  const auto phi = chain(1, 3000, 0.85);
  const auto f = write("phi.csv", series_csv(phi));
  const json j = stats("--in " + f.string() + " --column phi_bulk");
  for (const char* key : {"n", "t0", "g", "n_eff", "mean", "sem", "sem_corrected", "verdict"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["verdict"], "stationary");
  EXPECT_EQ(j["n"], 3000);
  EXPECT_TRUE(j["warnings"].empty());
  const auto a = silo::analysis::analyse_series(phi);
  EXPECT_EQ(j["t0"].get<double>(), static_cast<double>(a.equilibration.t0));
  EXPECT_DOUBLE_EQ(j["mean"].get<double>(), a.region.mean);
  EXPECT_DOUBLE_EQ(j["sem"].get<double>(), a.region.sem);
  EXPECT_DOUBLE_EQ(j["g"].get<double>(), a.region.g);
  EXPECT_DOUBLE_EQ(j["sem_corrected"].get<double>(), a.region.sem_corrected);
  EXPECT_NEAR(j["g"].get<double>(), 9, 2.5);  // (1 + 0.8) / (1 - 0.8)
  EXPECT_NEAR(j["n_eff"].get<double>() * j["g"].get<double>(), 3000.0 - j["t0_index"].get<double>(), 1e-6);
  // --acf prints the autocorrelation function of the region.
  const json k = stats("--in " + f.string() + " --column phi_bulk --acf 5");
  ASSERT_EQ(k["acf"].size(), 6u);
  EXPECT_DOUBLE_EQ(k["acf"][0].get<double>(), 1.0);
  EXPECT_NEAR(k["acf"][1].get<double>(), 0.8, 0.05);
}

TEST_F(Stats_cli, JumpInTheProductionRegionIsDriftingWithItsTap) {
  // Taps 0..5999 with production from 1001 and a jump at tap 4000 (A = 1.1 in issue 19).
  auto phi = chain(2, 6000, 0.849);
  for (std::size_t t = 4000; t < phi.size(); ++t) phi[t] += 0.031;
  const auto f = write("jump.csv", series_csv(phi));
  const auto r = run_silo("stats --in " + f.string() + " --column phi_bulk --from 1001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["verdict"], "drifting");
  EXPECT_EQ(j["region_start"], 1001);
  ASSERT_EQ(j["change_points"].size(), 1u);
  EXPECT_NEAR(j["change_points"][0]["tap"].get<double>(), 4000, 10);
  EXPECT_NEAR(j["change_points"][0]["mean_before"].get<double>(), 0.849, 0.001);
  EXPECT_NEAR(j["change_points"][0]["mean_after"].get<double>(), 0.880, 0.001);
  // The warning is one sentence, in the JSON and on stderr.
  ASSERT_EQ(j["warnings"].size(), 1u);
  const std::string w = j["warnings"][0];
  EXPECT_NE(w.find("phi_bulk jumps from 0.849 to 0.880 at tap ~4000; the production region is not stationary"),
            std::string::npos)
      << w;
  EXPECT_EQ(r.err, w + "\n");
  // Without --from the region starts at the detected t0, after the jump: stationary there.
  const json auto_region = stats("--in " + f.string() + " --column phi_bulk");
  EXPECT_GE(auto_region["t0"].get<double>(), 4000);
  EXPECT_EQ(auto_region["verdict"], "stationary");
  EXPECT_NEAR(auto_region["mean"].get<double>(), 0.880, 0.001);
}

TEST_F(Stats_cli, ConstantSeriesIsFrozen) {
  const auto f = write("frozen.csv", series_csv(std::vector<double>(200, 0.8796)));
  const json j = stats("--in " + f.string() + " --column phi_bulk");
  EXPECT_EQ(j["verdict"], "frozen");
  EXPECT_DOUBLE_EQ(j["n_eff"].get<double>(), 1.0);
  EXPECT_TRUE(j["sem_corrected"].is_null());
  EXPECT_DOUBLE_EQ(j["repeat_fraction"].get<double>(), 1.0);
}

TEST_F(Stats_cli, SelectKeepsOneChainOfAnEnsembleFile) {
  const auto a = chain(3, 500, 0.85), b = chain(4, 500, 0.88);
  std::string s = "amplitude,replica,tap,phi_bulk,phi_global\n";
  for (std::size_t i = 0; i < a.size(); ++i) {
    s += "1.1,0," + std::to_string(i) + "," + silo::format_double(a[i]) + ",0.8\n";
    s += "1.5,0," + std::to_string(i) + "," + silo::format_double(b[i]) + ",0.8\n";
  }
  const auto f = write("ensemble.csv", s);
  const json j = stats("--in " + f.string() + " --column phi_bulk --select amplitude=1.5 --select replica=0");
  EXPECT_EQ(j["n"], 500);
  EXPECT_NEAR(j["mean"].get<double>(), 0.88, 0.001);
  EXPECT_NE(error_of("--in " + f.string() + " --column phi_bulk --select A=1.5").find("no column 'A'"),
            std::string::npos);
  EXPECT_NE(error_of("--in " + f.string() + " --column phi_bulk --select amplitude").find("COLUMN=NUMBER"),
            std::string::npos);
}

TEST_F(Stats_cli, ReplicasAreAnalysedAndCombined) {
  // Three replicas of one amplitude; the third sits in another state.
  std::string s = "amplitude,replica,tap,phi_bulk,phi_global\n";
  const std::vector<std::vector<double>> chains = {chain(6, 800, 0.849), chain(7, 800, 0.849), chain(8, 800, 0.880)};
  for (std::size_t r = 0; r < chains.size(); ++r)
    for (std::size_t i = 0; i < chains[r].size(); ++i)
      s += "1.1," + std::to_string(r) + "," + std::to_string(i) + "," + silo::format_double(chains[r][i]) + ",0.8\n";
  const auto f = write("replicas.csv", s);
  const auto r = run_silo("stats --in " + f.string() + " --column phi_bulk --replica-column replica --from 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["replicas"].size(), 3u);
  EXPECT_EQ(j["replicas"][2]["replica"], 2);
  EXPECT_EQ(j["replicas"][0]["region_start"], 100);
  EXPECT_EQ(j["n"], 3 * 700);
  EXPECT_FALSE(j["replicas_agree"].get<bool>());
  EXPECT_GT(j["rhat"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["sem_corrected"].get<double>(), j["sem_between"].get<double>());
  EXPECT_NEAR(j["mean"].get<double>(), (2 * 0.849 + 0.880) / 3, 0.001);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("the replicas disagree on phi_bulk"), std::string::npos);
  // The first two agree.
  const json k =
      stats("--in " + f.string() + " --column phi_bulk --replica-column replica --select replica=0 --select replica=0");
  EXPECT_FALSE(k.contains("replicas"));  // one chain: the plain fields
  std::string two = "replica,tap,phi_bulk\n";
  for (std::size_t r2 = 0; r2 < 2; ++r2)
    for (std::size_t i = 0; i < chains[r2].size(); ++i)
      two += std::to_string(r2) + "," + std::to_string(i) + "," + silo::format_double(chains[r2][i]) + "\n";
  const json a = stats("--in " + write("two.csv", two).string() + " --column phi_bulk --replica-column replica");
  EXPECT_TRUE(a["replicas_agree"].get<bool>());
  EXPECT_LT(a["rhat"].get<double>(), 1.1);
  EXPECT_EQ(a["verdict"], "stationary");
  EXPECT_NE(error_of("--in " + f.string() + " --column phi_bulk --replica-column replica --deposits " + f.string())
                .find("--deposits: one chain's deposits"),
            std::string::npos);
}

TEST_F(Stats_cli, FrozenBedFromTheStoredDeposits) {
  // Healthy-looking values (white noise) but stored deposits whose disks never leave
  // their cages: frozen. The same values with rearranged deposits: stationary.
  silo::Rng rng(9, 0);
  std::vector<double> phi;
  for (int i = 0; i < 100; ++i) phi.push_back(0.8796 + 0.0008 * rng.normal());
  const auto f = write("phi.csv", series_csv(phi));
  std::string caged, moved;
  for (int k = 0; k < 4; ++k) {
    silo::Packing p;
    p.container.width = 6;
    for (int i = 0; i < 5; ++i) p.add_disk(0.5 + i + 0.01 * k, 0.5, 0.5);
    const auto file = dir / ("caged_" + std::to_string(k) + ".csv");
    silo::io::write_packing(file, p);
    caged += " " + file.string();
    silo::Packing q = p;
    if (k > 0) std::swap(q.x[0], q.x[4]);  // two disks trade places
    const auto file2 = dir / ("moved_" + std::to_string(k) + ".csv");
    silo::io::write_packing(file2, q);
    moved += " " + file2.string();
  }
  const json j = stats("--in " + f.string() + " --column phi_bulk --deposits" + caged);
  EXPECT_EQ(j["verdict"], "frozen");
  EXPECT_EQ(j["verdict_values"], "stationary");
  EXPECT_EQ(j["positions"]["deposits"], 4);
  EXPECT_TRUE(j["positions"]["frozen"].get<bool>());
  const json k = stats("--in " + f.string() + " --column phi_bulk --deposits" + moved);
  EXPECT_EQ(k["verdict"], "stationary");
  EXPECT_DOUBLE_EQ(k["positions"]["max_escaped_fraction"].get<double>(), 0.4);
}

TEST_F(Stats_cli, BadInputGivesOneLineNamingTheFileLineOrColumn) {
  const auto good = series_csv(chain(5, 50, 0.85));
  const auto f = write("good.csv", good);
  std::string err = error_of("--in " + f.string() + " --column phi");
  EXPECT_NE(err.find(f.string() + ": no column 'phi' (columns: tap, phi_bulk, phi_global)"), std::string::npos) << err;

  std::string bad = good;
  bad.replace(bad.find("\n7,") + 1, 0, "7,abc,0.8\n");
  const auto g = write("bad_cell.csv", bad);
  err = error_of("--in " + g.string() + " --column phi_bulk");
  EXPECT_NE(err.find(g.string() + ":9: column 'phi_bulk': 'abc' is not a finite number"), std::string::npos) << err;

  const auto h = write("short_row.csv", "tap,phi_bulk\n0,0.8\n1\n");
  err = error_of("--in " + h.string() + " --column phi_bulk");
  EXPECT_NE(err.find(h.string() + ":3: 1 fields, the header has 2"), std::string::npos) << err;

  const auto few = write("few.csv", "tap,phi_bulk\n0,0.8\n1,0.81\n2,0.82\n");
  err = error_of("--in " + few.string() + " --column phi_bulk");
  EXPECT_NE(err.find(few.string() + ": 3 values in column 'phi_bulk'; silo stats needs at least 10"), std::string::npos)
      << err;

  const auto nan = write("nan.csv", "tap,phi_bulk\n0,nan\n");
  err = error_of("--in " + nan.string() + " --column phi_bulk");
  EXPECT_NE(err.find(nan.string() + ":2: column 'phi_bulk': 'nan' is not a finite number"), std::string::npos) << err;

  err = error_of("--in " + (dir / "missing.csv").string() + " --column phi_bulk");
  EXPECT_NE(err.find("missing.csv"), std::string::npos) << err;

  err = error_of("--in " + f.string() + " --column phi_bulk --from 45");
  EXPECT_NE(err.find("--from 45: leaves 5 values"), std::string::npos) << err;

  const auto empty = write("empty.csv", "");
  err = error_of("--in " + empty.string() + " --column phi_bulk");
  EXPECT_NE(err.find("empty file"), std::string::npos) << err;
}

}  // namespace

// The [structure] stage of `silo run`: the summary's structure of the stored deposits and
// of the clogged discharged states agrees with brute-force pair counts over the very
// packings of the run, the CSVs are complete and self-consistent, the figures are drawn,
// the result does not depend on the thread count, and a scene without [structure] gets
// none of it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/packing_io.h"
#include "study/pipeline.h"
#include "study/scene_io.h"
#include "support/test_util.h"

namespace silo::study {
namespace {

namespace fs = std::filesystem;

// The tiny end-to-end scene with a narrower outlet (so that discharges clog) and, if asked,
// a [structure] section.
Scene tiny_scene(bool with_structure) {
  std::string text = test::slurp(fs::path(SILO_SOURCE_DIR) / "data" / "scenes" / "tiny.toml");
  text.replace(text.find("aperture = 2.5"), 14, "aperture = 1.6");
  if (with_structure) text += "\n[structure]\nlocal_phi_bins = 20\n";
  return parse_scene(text, "tiny.toml");
}

// Mean over the disks of the number of other disks whose surface is within 1e-9: every pair.
double brute_force_mean_coordination(const Packing& p) {
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]) - p.r[i] - p.r[j] <= 1e-9) ++contacts;
  return 2.0 * static_cast<double>(contacts) / static_cast<double>(p.size());
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::istringstream in(test::slurp(file));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(io::split_csv_line(line));
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(StructureStage, SummaryAgreesWithBruteForceOverTheRunsPackings) {
  const fs::path dir = test::temp_dir("structure-stage");
  Study st;
  st.scene = tiny_scene(true);
  st.out = dir / "run";
  run_study(st);
  ASSERT_EQ(st.amplitudes.size(), 1u);
  const Amplitude_results& a = st.amplitudes[0];
  ASSERT_EQ(a.apertures.size(), 1u);
  const auto& r = a.apertures[0];
  ASSERT_GT(r.stats.clogged, 0u) << "the test needs a clogged run";

  // Brute force over the packing files of the run, not the copies in memory.
  std::vector<double> z_deposits, z_before, z_after;
  for (std::size_t k = 0; k < a.deposit_files.size(); ++k) {
    const Packing p = io::read_packing(a.deposit_files[k]);
    z_deposits.push_back(brute_force_mean_coordination(p));
    if (r.outcomes[k].clogged) {
      z_before.push_back(z_deposits.back());
      z_after.push_back(brute_force_mean_coordination(io::read_packing(r.discharged_files[k])));
    }
  }
  const auto summary = nlohmann::json::parse(test::slurp(st.out / "summary.json"));
  const auto& sa = summary["amplitudes"][0]["structure"];
  EXPECT_EQ(sa["configurations"].get<std::size_t>(), a.deposit_files.size());
  EXPECT_NEAR(sa["regions"]["all"]["mean_coordination"].get<double>(), mean_of(z_deposits), 1e-12);
  const auto& res = summary["results"][0];
  EXPECT_EQ(res["structure_before"]["configurations"].get<std::size_t>(), r.stats.clogged);
  EXPECT_EQ(res["structure_after"]["configurations"].get<std::size_t>(), r.stats.clogged);
  EXPECT_NEAR(res["structure_before"]["regions"]["all"]["mean_coordination"].get<double>(), mean_of(z_before), 1e-12);
  EXPECT_NEAR(res["structure_after"]["regions"]["all"]["mean_coordination"].get<double>(), mean_of(z_after), 1e-12);
  // The discharge removed disks: the "after" ensemble counts only what is left.
  std::size_t left = 0, deposited = 0;
  for (std::size_t k = 0; k < r.outcomes.size(); ++k)
    if (r.outcomes[k].clogged)
      left += io::read_packing(r.discharged_files[k]).size(), deposited += io::read_packing(a.deposit_files[k]).size();
  EXPECT_EQ(res["structure_after"]["regions"]["all"]["disks"].get<std::size_t>(), left);
  EXPECT_EQ(res["structure_before"]["regions"]["all"]["disks"].get<std::size_t>(), deposited);
  EXPECT_LT(left, deposited);
  // The coordination distribution is a distribution whose mean is the mean Z.
  double total = 0, mean = 0;
  const auto& dist = sa["regions"]["all"]["coordination_distribution"];
  for (std::size_t z = 0; z < dist.size(); ++z) total += dist[z].get<double>(), mean += z * dist[z].get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(mean, mean_of(z_deposits), 1e-12);  // every deposit has the same number of disks
  // psi6 magnitudes and fabric anisotropy are in range; the fabric of a bed is not isotropic.
  const double psi6 = sa["regions"]["all"]["psi6_mean"].get<double>();
  EXPECT_GT(psi6, 0.0);
  EXPECT_LE(psi6, 1.0);
  const double anisotropy = sa["regions"]["all"]["anisotropy"].get<double>();
  EXPECT_GT(anisotropy, 0.0);
  EXPECT_LE(anisotropy, 2.0);

  // configurations.csv: four regions for every deposit and every clogged discharged state.
  const auto rows = csv_rows(st.out / "structure" / "configurations.csv");
  ASSERT_FALSE(rows.empty());
  const auto& h = rows[0];
  EXPECT_EQ(rows.size() - 1, 4 * (a.deposit_files.size() + r.stats.clogged));
  const std::size_t cs = column(h, "stage"), cr = column(h, "region"), cd = column(h, "disks"),
                    cc = column(h, "configuration"), cz = column(h, "mean_coordination");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i][cr] != "all") continue;
    const std::size_t k = std::stoul(rows[i][cc]);
    const bool after = rows[i][cs] == "after";
    ASSERT_TRUE(after || rows[i][cs] == "deposit") << rows[i][cs];
    const Packing p = io::read_packing(after ? r.discharged_files[k] : a.deposit_files[k]);
    EXPECT_EQ(std::stoul(rows[i][cd]), p.size());
    EXPECT_NEAR(std::stod(rows[i][cz]), brute_force_mean_coordination(p), 1e-12);
  }
  // distributions.csv: the coordination counts of the deposits add up to their disks, the
  // local_phi fractions of every ensemble and region to 1.
  const auto drows = csv_rows(st.out / "structure" / "distributions.csv");
  const auto& dh = drows[0];
  const std::size_t ds = column(dh, "stage"), dr = column(dh, "region"), dq = column(dh, "quantity"),
                    dn = column(dh, "count"), df = column(dh, "fraction");
  std::size_t counted = 0, phi_bins = 0;
  std::map<std::string, double> phi_fraction;
  for (std::size_t i = 1; i < drows.size(); ++i) {
    const auto& row = drows[i];
    if (row[ds] == "deposit" && row[dr] == "all" && row[dq] == "coordination") counted += std::stoul(row[dn]);
    if (row[dq] == "local_phi" && row[df] != "nan") phi_fraction[row[ds] + row[dr]] += std::stod(row[df]);
    if (row[ds] == "deposit" && row[dr] == "all" && row[dq] == "local_phi") ++phi_bins;
  }
  EXPECT_EQ(counted, a.deposit_files.size() * io::read_packing(a.deposit_files[0]).size());
  EXPECT_EQ(phi_bins, 20u);
  ASSERT_TRUE(phi_fraction.count("depositall") && phi_fraction.count("afterall") && phi_fraction.count("beforeall"));
  for (const auto& [key, sum] : phi_fraction) EXPECT_NEAR(sum, 1.0, 1e-12) << key;

  // The figures of the structure are drawn and listed.
  std::set<std::string> figures;
  for (const auto& f : summary["figures"]) figures.insert(f.get<std::string>());
  for (const std::string f :
       {"local_phi_map_A1.5_D1.6_before.png", "local_phi_map_A1.5_D1.6_after.png", "local_phi_distribution.png",
        "coordination_distribution.png", "coordination_vs_amplitude.png", "psi6_vs_amplitude.png",
        "fabric_anisotropy_vs_amplitude.png"}) {
    EXPECT_TRUE(figures.count(f)) << f;
    EXPECT_GT(fs::file_size(st.out / "figures" / f), 1000u) << f;
  }
  EXPECT_NE(test::slurp(st.out / "index.html").find("<h2>Structure</h2>"), std::string::npos);

  // The same files on two threads.
  Study two_threads;
  two_threads.scene = st.scene;
  two_threads.out = dir / "two";
  Run_control two;
  two.threads = 2;
  run_study(two_threads, two);
  for (const char* file : {"configurations.csv", "distributions.csv"})
    EXPECT_EQ(test::slurp(two_threads.out / "structure" / file), test::slurp(st.out / "structure" / file)) << file;
  fs::remove_all(dir);
}

TEST(StructureStage, SceneWithoutStructureGetsNone) {
  const fs::path dir = test::temp_dir("structure-none");
  Study st;
  st.scene = tiny_scene(false);
  st.scene.figures.enabled = false;
  st.out = dir / "run";
  run_study(st);
  EXPECT_FALSE(st.amplitudes[0].structure.has_value());
  EXPECT_FALSE(st.amplitudes[0].apertures[0].structure_after.has_value());
  EXPECT_FALSE(fs::exists(st.out / "structure"));
  const auto summary = nlohmann::json::parse(test::slurp(st.out / "summary.json"));
  EXPECT_FALSE(summary["amplitudes"][0].contains("structure"));
  EXPECT_FALSE(summary["results"][0].contains("structure_after"));
  EXPECT_EQ(test::slurp(st.out / "index.html").find("<h2>Structure</h2>"), std::string::npos);

  // The finished study may gain its [structure] section: the same folder, the stored packings
  // reused (not one rewritten), the structure computed.
  const auto deposit_time = fs::last_write_time(st.amplitudes[0].deposit_files[0]);
  Study with;
  with.scene = tiny_scene(true);
  with.scene.figures.enabled = false;
  with.out = st.out;
  run_study(with);
  EXPECT_EQ(fs::last_write_time(with.amplitudes[0].deposit_files[0]), deposit_time);
  EXPECT_TRUE(fs::exists(st.out / "structure" / "configurations.csv"));
  const auto gained = nlohmann::json::parse(test::slurp(st.out / "summary.json"));
  EXPECT_EQ(gained["amplitudes"][0]["structure"]["configurations"].get<std::size_t>(),
            with.amplitudes[0].deposit_files.size());
  EXPECT_EQ(load_scene(st.out / "scene.toml").structure, with.scene.structure);
  // Any other change is still refused.
  Study other;
  other.scene = tiny_scene(true);
  other.scene.run.seed = 8;
  other.out = st.out;
  EXPECT_THROW(run_study(other), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo::study

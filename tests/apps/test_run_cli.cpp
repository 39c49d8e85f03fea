// End to end: a tiny scene through `silo run`: every promised file exists, the
// summary agrees with the packing files, the figures decode and are not blank,
// the report links every figure; resuming changes nothing; scene errors.
#include <cairo.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <cmath>
#include <set>

#include "analysis/density.h"
#include "core/container.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "study/avalanche_files.h"
#include "study/discharge_folder.h"
#include "support/test_util.h"

namespace silo {
namespace {

namespace fs = std::filesystem;

const std::string tiny = std::string(SILO_SOURCE_DIR) + "/data/scenes/tiny.toml";

bool png_has_content(const fs::path& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return false;
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < h; y += 3)
    for (int x = 0; x < w; x += 3) colours.insert(*reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x));
  cairo_surface_destroy(s);
  return w > 100 && h > 100 && colours.size() > 4;
}

TEST(RunCli, TinySceneProducesEveryPromisedFile) {
  const auto dir = test::temp_dir("run");
  const auto out = dir / "tiny";
  auto r = test::run_silo("run " + tiny + " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"summary.json", "index.html", "scene.toml", "ensembles/manifest.csv", "ensembles/phi_vs_tap.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(test::slurp(out / "summary.json"));
  ASSERT_FALSE(summary["results"].empty());
  for (const auto& e : summary["results"]) EXPECT_FALSE(e.contains("segregation"));  // equal disks: no key
  // The chain statistics of every amplitude (docs/formats.md: the fields of silo stats).
  for (const auto& a : summary["amplitudes"]) {
    for (const char* k : {"n", "t0", "g", "tau_int", "n_eff", "mean", "sem", "sem_corrected", "verdict", "warnings",
                          "statistics", "chains", "production_start"})
      EXPECT_TRUE(a.contains(k)) << k;
    EXPECT_LE(a["n"].get<int>(), a["deposits"].get<int>());
    EXPECT_EQ(a["production_start"], 3);  // equilibration_taps + 1
    EXPECT_TRUE(a["statistics"].contains("fraction_in_arches"));
    // The positions test saw every stored deposit of the chains (read one at a time).
    int tracked = 0;
    for (const auto& c : a["chains"])
      if (c.contains("positions")) tracked += c["positions"]["deposits"].get<int>();
    EXPECT_EQ(tracked, a["deposits"].get<int>());
  }
  EXPECT_TRUE(fs::exists(out / "ensembles" / "chains.csv"));
  const std::string html = test::slurp(out / "index.html");
  EXPECT_NE(html.find("Chains: equilibration, correlation, stationarity"), std::string::npos);
  for (const auto& res : summary["results"]) {
    const double D = res["aperture"].get<double>();
    const int deposits = res["deposits"].get<int>();
    EXPECT_EQ(res["discharges"].get<int>(), deposits);
    // The discharged packing files agree with the summary.
    int clogged = 0, removed = 0, files = 0;
    for (const auto& e : fs::recursive_directory_iterator(out / "discharges")) {
      if (e.path().extension() != ".packing") continue;
      const Packing after = io::read_packing(e.path());
      if (after.container.aperture != D) continue;
      ++files;
      const int initial = std::stoi(after.meta("initial"));
      const int gone = std::stoi(after.meta("removed"));
      EXPECT_EQ(static_cast<int>(after.size()) + gone, initial) << e.path();
      bool over = false;
      for (std::size_t i = 0; i < after.size(); ++i) over = over || after.container.is_over_aperture(after.x[i]);
      EXPECT_EQ(over, after.meta("clogged") == "1") << e.path();
      clogged += over;
      removed += gone;
    }
    EXPECT_EQ(files, deposits);
    EXPECT_EQ(res["clogged"].get<int>(), clogged);
    EXPECT_NEAR(res["mean_avalanche"].get<double>(), static_cast<double>(removed) / files, 1e-12);
    for (const auto& csv : res["density_csvs"]) EXPECT_TRUE(fs::exists(out / "density" / csv.get<std::string>()));
  }
  ASSERT_FALSE(summary["figures"].empty());
  for (const auto& f : summary["figures"]) {
    const std::string name = f.get<std::string>();
    EXPECT_TRUE(png_has_content(out / "figures" / name)) << name;
    EXPECT_TRUE(fs::exists(out / "figures" / (name.substr(0, name.size() - 4) + ".svg"))) << name;
    EXPECT_NE(html.find("figures/" + name), std::string::npos) << name;
  }
  // Every figure inline, its glyph ids prefixed with its own rank.
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, summary["figures"].size());
  EXPECT_NE(html.find("id=\"f0-"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  // The viewer: one set per amplitude and aperture, every deposit and its discharged state, the
  // structure fields, and the density CSVs as overlays.
  const std::string marker = "class=\"silo-viewer-data\">";
  const auto from = html.find(marker, html.find("<body>"));  // the viewer's script names it too
  ASSERT_NE(from, std::string::npos);
  const auto to = html.find("</script>", from);
  const auto view = nlohmann::json::parse(html.substr(from + marker.size(), to - from - marker.size()));
  ASSERT_EQ(view["groups"].size(), summary["results"].size());
  for (std::size_t g = 0; g < view["groups"].size(); ++g) {
    const auto& res = summary["results"][g];
    const auto& group = view["groups"][g];
    EXPECT_EQ(group["snapshots"].size(), 2 * res["deposits"].get<std::size_t>());
    EXPECT_EQ(group["density"].size(), res["density_csvs"].size());
    for (std::size_t k = 1; k < group["snapshots"].size(); k += 2) {
      const auto& after = group["snapshots"][k];
      EXPECT_FALSE(after["previous"].is_null());  // matched to its deposit through removed_ids
      EXPECT_EQ(after["fields"]["psi6"].size(), after["x"].size());
      EXPECT_EQ(group["snapshots"][k - 1]["x"].size(),
                after["x"].size() + std::stoul(after["meta"]["removed"].get<std::string>()));
    }
  }
  // Running again resumes: nothing changes.
  const std::string before = test::slurp(out / "summary.json");
  r = test::run_silo("run " + tiny + " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::slurp(out / "summary.json"), before);
  fs::remove_all(dir);
}

// The density maps are computed streaming the packings from the folder, one at a
// time: they equal the maps of the clogged runs' packings held in memory, on the
// sampling height of all the deposits.
TEST(RunCli, StreamedDensityMapsEqualTheInMemoryMaps) {
  const auto dir = test::temp_dir("run-density");
  const auto out = dir / "tiny";
  const auto r = test::run_silo("run " + tiny + " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<Packing> deposits, before, after;
  for (const auto& f : study::read_deposit_list(out / "ensembles" / "manifest.csv"))
    deposits.push_back(io::read_packing(f));
  const auto records =
      study::read_discharge_manifest(out / "discharges" / "A1.5" / study::discharge_manifest_name(2.5));
  ASSERT_EQ(records.size(), deposits.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (!records[k].clogged) continue;
    before.push_back(deposits[k]);
    after.push_back(io::read_packing(out / "discharges" / "A1.5" / records[k].output_file));
  }
  ASSERT_FALSE(before.empty());
  analysis::Density_parameters rings;
  rings.family = analysis::Density_family::rings;
  rings.rho = 1.0;
  const auto maps =
      analysis::compute_density_before_after(before, after, rings, analysis::default_sampling_height(deposits));
  EXPECT_EQ(test::slurp(out / "density" / "A1.5_D2.5_rings.csv"), analysis::format_density_csv(maps));
  fs::remove_all(dir);
}

TEST(RunCli, BidisperseSceneRunsTheWholePipeline) {
  const auto dir = test::temp_dir("run-bi");
  std::string text = test::slurp(tiny);
  text.replace(text.find("count = 40"), 10,
               "count = 40\ndistribution = \"bidisperse\"\nradius2 = 0.7\nfraction2 = 0.25");
  std::ofstream(dir / "bi.toml") << text;
  const auto r = test::run_silo("run " + (dir / "bi.toml").string() + " --out " + (dir / "o").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::slurp(dir / "o" / "summary.json"));
  EXPECT_FALSE(summary["results"].empty());
  // A size distribution: the segregation index before and after the discharge, on the rings.
  for (const auto& e : summary["results"]) {
    ASSERT_TRUE(e.contains("segregation")) << e.dump();
    const auto& s = e["segregation"];
    EXPECT_EQ(s["cells"], "rings");
    for (const char* k : {"before", "before_sem", "before_configurations", "after", "after_sem", "after_configurations"})
      EXPECT_TRUE(s.contains(k)) << k;
    if (s["before"].is_number()) {
      EXPECT_LE(std::abs(s["before"].get<double>()), 1.0);
    }
  }
  int big = 0, files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "o" / "ensembles")) {
    if (e.path().filename().string().rfind("deposit_", 0) != 0) continue;
    const Packing p = io::read_packing(e.path());
    ++files;
    for (double radius : p.r) big += radius == 0.7;
  }
  ASSERT_GT(files, 0);
  EXPECT_EQ(big, 10 * files);  // the fraction of each size is conserved through the taps
  fs::remove_all(dir);
}

// Replicas store deposits of the same names in different chain folders
// (A1.5_r0/deposit_000004.csv, A1.5_r1/deposit_000004.csv, ...); their
// discharged states must not collide, and each replica's discharge is its own.
TEST(RunCli, ReplicasDischargeEveryDepositOfEveryReplica) {
  const auto dir = test::temp_dir("run-replicas");
  std::string text = test::slurp(tiny);
  text.replace(text.find("save_every = 2"), 14, "save_every = 2\nreplicas = 3");
  std::ofstream(dir / "rep.toml") << text;
  const auto out = dir / "o";
  const auto r = test::run_silo("run " + (dir / "rep.toml").string() + " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(test::slurp(out / "summary.json"));
  ASSERT_EQ(summary["results"].size(), 1u);
  EXPECT_EQ(summary["results"][0]["deposits"].get<int>(), 3 * 2);  // 3 replicas x 4/2 stored deposits
  EXPECT_EQ(summary["results"][0]["discharges"].get<int>(), 3 * 2);
  // The replicas compared (docs/statistics.md): R-hat and Cochran's test, in the summary and the report.
  const auto& amp = summary["amplitudes"][0];
  EXPECT_EQ(amp["chains"].size(), 3u);
  for (const char* k : {"rhat", "replicas_agree", "sem_between", "heterogeneity"}) EXPECT_TRUE(amp.contains(k)) << k;
  for (const char* k : {"q", "p_value", "i2"}) EXPECT_TRUE(amp["heterogeneity"].contains(k)) << k;
  EXPECT_TRUE(amp["statistics"]["phi_bulk"].contains("heterogeneity"));
  EXPECT_NE(test::slurp(out / "index.html").find("Replicas: split R-hat"), std::string::npos);
  std::set<std::string> initial_states;
  for (int rep = 0; rep < 3; ++rep)
    for (const char* tap : {"000004", "000006"}) {
      const std::string name = "A1.5_r" + std::to_string(rep) + "_deposit_" + tap + ".discharge-D2.5.packing";
      const fs::path file = out / "discharges" / "A1.5" / name;
      ASSERT_TRUE(fs::exists(file)) << name;
      const Packing after = io::read_packing(file);
      EXPECT_EQ(std::stoi(after.meta("initial")), 40) << name;
      const Packing before = io::read_packing(out / "ensembles" / ("A1.5_r" + std::to_string(rep)) /
                                              (std::string("deposit_") + tap + ".csv"));
      EXPECT_EQ(before.meta("replica"), std::to_string(rep));
      initial_states.insert(
          test::slurp(out / "ensembles" / ("A1.5_r" + std::to_string(rep)) / (std::string("deposit_") + tap + ".csv")));
    }
  EXPECT_EQ(initial_states.size(), 6u);  // the replicas are different chains
  const std::string manifest = test::slurp(out / "discharges" / "A1.5" / "discharge-D2.5.csv");
  EXPECT_NE(manifest.find("A1.5_r2_deposit_000006.discharge-D2.5.packing"), std::string::npos) << manifest;
  fs::remove_all(dir);
}

// Chains that decide what they store: each amplitude's analysis unit discharges what
// its chains stored; the tapping task is reported once, and the files do not depend
// on the thread count.
TEST(RunCli, AutoEquilibrationDischargesInTheAnalysisUnits) {
  const auto dir = test::temp_dir("run-auto");
  std::string text = test::slurp(tiny);
  text.replace(text.find("equilibration_taps = 2"), 22, "equilibration_taps = 20");
  text.replace(text.find("save_every = 2"), 14, "save_every = 2\nequilibration = \"auto\"");
  text.replace(text.find("enabled = true"), 14, "enabled = false");
  std::ofstream(dir / "auto.toml") << text;
  const auto r = test::run_silo("run " + (dir / "auto.toml").string() + " --out " + (dir / "o").string() +
                                " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t count = 0;
  for (std::size_t at = r.err.find("ensemble: done"); at != std::string::npos;
       at = r.err.find("ensemble: done", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << r.err;
  EXPECT_NE(r.err.find("analysis: done"), std::string::npos) << r.err;
  // Every stored deposit was discharged once.
  const auto summary = nlohmann::json::parse(test::slurp(dir / "o" / "summary.json"));
  const auto& res = summary["results"][0];
  EXPECT_GT(res["deposits"].get<int>(), 0);
  EXPECT_EQ(res["discharges"], res["deposits"]);
  EXPECT_EQ(study::read_deposit_list(dir / "o" / "ensembles" / "manifest.csv").size(),
            res["deposits"].get<std::size_t>());
  const auto two = test::run_silo("run " + (dir / "auto.toml").string() + " --out " + (dir / "two").string() +
                                  " --threads 2 --quiet");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(test::folder_files(dir / "two"), test::folder_files(dir / "o"));
  fs::remove_all(dir);
}

// The tiny scene with discharge.mode = "sequence" through three apertures.
std::string sequence_scene(const std::string& extra = "") {
  std::string text = test::slurp(tiny);
  text.replace(text.find("aperture = 2.5"), 14, "aperture = [1.6, 2.0, 2.5]");
  text.replace(text.find("[particles]"), 11, "[discharge]\nmode = \"sequence\"\nmax_avalanches = 4\n" + extra + "\n[particles]");
  return text;
}

// discharge.mode = "sequence": one sequence folder per stored deposit and aperture; every
// saved state is a valid packing with the disks the avalanches left (40 minus the sizes so
// far); the summary's sequence keys agree with the CSVs; the same files on 1 and 2 threads,
// and after a sequence killed midway is resumed.
TEST(RunCli, SequenceModeRunsOneSequencePerDepositAndAperture) {
  const auto dir = test::temp_dir("run-sequence");
  std::ofstream(dir / "seq.toml") << sequence_scene();
  const auto r = test::run_silo("run " + (dir / "seq.toml").string() + " --out " + (dir / "one").string() +
                                " --threads 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path seqs = dir / "one" / "sequences" / "A1.5";
  const auto summary = nlohmann::json::parse(test::slurp(dir / "one" / "summary.json"));
  const auto& amp = summary["amplitudes"][0];
  ASSERT_EQ(amp["apertures"].size(), 3u);
  for (const char* k : {"power_law", "exponential", "preferred", "delta_aic"})
    EXPECT_TRUE(amp["clogging_fit"].contains(k)) << k;
  std::size_t states = 0;
  for (const auto& e : amp["apertures"]) {
    const std::string D = format_double(e["aperture"].get<double>());
    std::size_t complete = 0, clogs_with_next = 0;
    double sum = 0, removed = 0, clogs = 0;
    for (const char* tap : {"000004", "000006"}) {
      const fs::path folder = seqs / ("deposit_" + std::string(tap) + ".sequence-D" + D);
      ASSERT_TRUE(fs::exists(folder / "avalanches.csv")) << folder;
      const auto rows = study::read_avalanches_csv(folder / "avalanches.csv");
      ASSERT_FALSE(rows.empty());
      std::size_t out_so_far = 0;
      for (const auto& row : rows) {
        out_so_far += row.avalanche.size;
        EXPECT_EQ(row.avalanche.remaining, 40 - out_so_far);
        if (row.avalanche.index >= 2 && row.avalanche.clogged) {
          ++complete;
          sum += static_cast<double>(row.avalanche.size);
        }
        removed += static_cast<double>(row.avalanche.size);
        clogs += row.avalanche.clogged ? 1 : 0;
        if (!row.avalanche.clogged) continue;
        ++clogs_with_next;
        const fs::path state = folder / study::state_file_name(row.clogs);
        ASSERT_TRUE(fs::exists(state)) << state;
        ++states;
        EXPECT_EQ(io::read_packing(state).size(), 40 - out_so_far) << state;
        const auto check = test::run_silo("check --in " + state.string());
        EXPECT_EQ(check.exit_code, 0) << state << check.out << check.err;
      }
    }
    const auto& q = e["sequence"];
    EXPECT_EQ(q["sequences"].get<std::size_t>(), 2u);
    EXPECT_EQ(q["avalanches"].get<std::size_t>(), complete);
    EXPECT_EQ(q["removed"].get<double>(), removed);
    EXPECT_EQ(q["clogs"].get<double>(), clogs);
    if (complete > 0) {
      EXPECT_NEAR(q["mean_size"].get<double>(), sum / static_cast<double>(complete), 1e-12);
    }
    for (const char* k : {"sem", "exp_rate", "ks_p", "clog_probability_per_disk"}) EXPECT_TRUE(q.contains(k)) << k;
  }
  EXPECT_GT(states, 0u);
  const std::string report = test::slurp(dir / "one" / "index.html");
  EXPECT_NE(report.find("sequence_mean_vs_aperture.png"), std::string::npos);
  const auto two = test::run_silo("run " + (dir / "seq.toml").string() + " --out " + (dir / "two").string() +
                                  " --threads 2 --quiet");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(test::folder_files(dir / "two"), test::folder_files(dir / "one"));
  // A sequence killed midway: its folder half written as FOLDER.partial, the study unfinished.
  const fs::path victim = dir / "two" / "sequences" / "A1.5" / "deposit_000004.sequence-D2";
  fs::rename(victim, fs::path(victim.string() + ".partial"));
  fs::remove(fs::path(victim.string() + ".partial") / "avalanches.csv");
  {  // the folder's record as the kill left it: the files under the .partial name
    const fs::path record = dir / "two" / ".silo.files";
    std::string text = test::slurp(record);
    const std::string from = " sequences/A1.5/deposit_000004.sequence-D2/";
    for (std::size_t at; (at = text.find(from)) != std::string::npos;)
      text.replace(at, from.size(), " sequences/A1.5/deposit_000004.sequence-D2.partial/");
    std::ofstream(record, std::ios::binary) << text;
  }
  fs::remove(dir / "two" / "summary.json");
  fs::remove(dir / "two" / "index.html");
  const auto resumed = test::run_silo("run " + (dir / "seq.toml").string() + " --out " + (dir / "two").string() +
                                      " --threads 2 --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(test::folder_files(dir / "two"), test::folder_files(dir / "one"));
  fs::remove_all(dir);
}

TEST(RunCli, SceneErrorsGiveOneLineMessages) {
  const auto dir = test::temp_dir("run-bad");
  struct Case {
    std::string text, expect;
  };
  // Each case is the tiny scene with one line changed.
  const std::string base = test::slurp(tiny);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::vector<Case> cases = {
      {with("width = 6.0", "width = 6.0\nwobble = 1"), "unknown key"},
      {with("width = 6.0", "width = \"wide\""), "container.width"},
      {with("delta = 0.01", "delta = -1"), "deposition.delta"},
      {with("amplitudes = [1.5]", "amplitudes = [0.9]"), "amplitude"},
      {with("aperture = 2.5", "aperture = 11"), "aperture"},
      {with("[container]", "[container"), "bad.toml"},
      {with("save_every = 2", "save_every = 2\nequilibration = \"sometimes\""), "tapping.equilibration"},
      {with("save_every = 2", "save_every = 2\nstore = \"all\""), "tapping.store"},
      {with("save_every = 2", "save_every = 2\ntarget_sem = -1"), "tapping.target_sem"},
      {with("save_every = 2", "save_every = 2\nequilibration = \"auto\""), "tapping.equilibration_taps = 2"},
      {with("[run]", "[structure]\npsi6 = \"hexatic\"\n[run]"), "structure.psi6"},
      {with("[run]", "[structure]\nwall_band = -1\n[run]"), "structure.wall_band"},
      {with("[run]", "[structure]\nlocal_phi_bins = 0\n[run]"), "structure.local_phi_bins"},
      {with("[run]", "[discharge]\nmode = \"sequences\"\n[run]"), "discharge.mode"},
      {with("[run]", "[discharge]\nunclog = \"tap\"\n[run]"), "discharge.unclog"},
      {with("[run]", "[discharge]\nmode = \"sequence\"\nunclog_amplitude = 0.5\n[run]"), "discharge.unclog_amplitude"},
      {with("[run]", "[discharge]\nmode = \"sequence\"\nunclog_radius = 2\n[run]"), "discharge.unclog_radius"},
      {with("[run]", "[discharge]\nmode = \"sequence\"\nunclog = \"local\"\nunclog_radius = -1\n[run]"),
       "discharge.unclog_radius"},
      {with("[run]", "[discharge]\nmode = \"sequence\"\nmax_avalanches = 0\n[run]"), "discharge.max_avalanches"},
      {with("aperture = 2.5", "aperture = 0.0\n[discharge]\nmode = \"sequence\""), "discharge.mode"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "bad.toml") << c.text;
    const auto r = test::run_silo("run " + (dir / "bad.toml").string() + " --out " + (dir / "o").string());
    EXPECT_NE(r.exit_code, 0) << c.text;
    EXPECT_EQ(test::count_lines(r.err), 1) << c.text << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.text << r.err;
    EXPECT_NE(r.err.find("bad.toml"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o")) << c.text;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace silo
